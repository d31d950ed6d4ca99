/// @file bbob.hpp
/// COCO's bbob functions f1-f24 and the noise-free cores of bbob-noisy f101-f130.
///
/// Definitions: N. Hansen, S. Finck, R. Ros and A. Auger, "Real-parameter
/// black-box optimization benchmarking 2009: noiseless functions definitions"
/// (INRIA RR-6829) and "... noisy functions definitions" (RR-6869), with the
/// exact behaviour of COCO's current C code where the two differ (the list is
/// in docs/bbob.md). A `Function` is one instance (function id, instance,
/// dimension): x_opt, f_opt, the rotation matrices, Gallagher's peaks and every
/// other coefficient are computed once in the constructor from COCO's legacy
/// generator (legacy.hpp), so that `value` only does arithmetic and allocates
/// nothing.
///
/// For an id in 101-130 `value` is COCO's noise-free value of that function
/// (its "last noise-free value"): the noise and the 100 * f_pen boundary
/// penalty of bbob-noisy are applied by the bbob_noisy component (noisy.hpp).
///
/// Example:
///   noisebench::bbob::Function f(15, 1, 10);   // rotated Rastrigin, instance 1, 10-D
///   double v = f.value(x.data());              // x has 10 coordinates
#pragma once

#include <Eigen/Dense>

#include <string>

namespace noisebench::bbob {

/// Largest dimension accepted (the instance data grow as D^2; COCO's own C
/// code stops at 44 for its rotated functions).
inline constexpr int kMaxDimension = 1000;
/// The largest instance: its seeds (function + 10000 instance, plus 1000000
/// for the rotations) stay far inside the legacy generator's 32-bit range.
inline constexpr int kMaxInstance = 100000;

/// Short English name of a function id ("sphere", "rotated Rastrigin", ...).
const char* function_name(int id) noexcept;

/// Empty when (id, instance, dimension) is valid, else the rule broken as
/// "<field> must <rule>, got <value>" (for the component's one-line error).
std::string check(int id, int instance, int dimension, bool noisy);

/// One instance of one function.
class Function {
 public:
  /// `id` in 1-24 or 101-130, `instance` in [1, kMaxInstance], `dimension` in [2, kMaxDimension].
  /// Throws std::invalid_argument with check()'s message otherwise.
  Function(int id, int instance, int dimension);

  /// The value at `x` (`dimension()` coordinates). Not thread-safe: uses the
  /// object's scratch space.
  double value(const double* x) const;

  int id() const noexcept { return id_; }
  int instance() const noexcept { return instance_; }
  int dimension() const noexcept { return n_; }
  double f_opt() const noexcept { return f_opt_; }
  /// The optimum's location as COCO gives it (its best_parameter).
  const Eigen::VectorXd& x_opt() const noexcept { return x_opt_; }

  /// Instance data, read-only (for benchmarks that rebuild a formula by hand):
  /// the rotation R (seed + 1000000; Gallagher: its only rotation), the combined
  /// map (R Lambda Q for f15), T_asy's coefficients beta i / (D - 1), and
  /// Gallagher's peaks (rotated local optima and axis scales, one per column)
  /// and heights.
  const Eigen::MatrixXd& rotation() const noexcept { return r_; }
  const Eigen::MatrixXd& linear_map() const noexcept { return m_; }
  const Eigen::VectorXd& asymmetry() const noexcept { return c1_; }
  const Eigen::MatrixXd& peaks() const noexcept { return peaks_; }
  const Eigen::MatrixXd& peak_scales() const noexcept { return scales_; }
  const Eigen::VectorXd& peak_heights() const noexcept { return heights_; }

 private:
  double raw(const double* x) const;

  int id_, base_, instance_, n_;
  double f_opt_ = 0.0;
  Eigen::VectorXd x_opt_;    // COCO's best_parameter
  Eigen::VectorXd shift_;    // the x_opt the transformations subtract (differs from x_opt_ for f5, f8, f20 ...)
  Eigen::MatrixXd r_, q_;    // rotations (R from seed + 1000000, Q from seed)
  Eigen::MatrixXd m_;        // combined linear map where one is used
  Eigen::VectorXd c1_, c2_;  // per-coordinate coefficients (conditioning, exponents, signs)
  double p1_ = 0.0, p2_ = 0.0, p3_ = 0.0;  // function constants (conditioning, penalty scale, ...)
  // Gallagher
  Eigen::MatrixXd peaks_;   // local optima in rotated space, one per column
  Eigen::MatrixXd scales_;  // per-peak axis scales, one per column
  Eigen::VectorXd heights_;
  // Weierstrass
  double ak_[12] = {}, bk_[12] = {}, w0_ = 0.0;
  mutable Eigen::VectorXd t1_, t2_, t3_;
};

}  // namespace noisebench::bbob
