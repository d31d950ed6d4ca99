// rotated_ellipsoid: a shifted, rotated, ill-conditioned ellipsoid.
//
//   f(x) = sum_{i=1..n} c^((i-1)/(n-1)) z_i^2,   z = Q^T (x - x_opt)
//
// with condition number c (the ratio of the largest to the smallest axis
// weight), optimum 0 at x_opt. This is the rotated ellipsoid of the BBOB
// suite (N. Hansen et al., Real-parameter black-box optimization
// benchmarking 2009: noiseless functions definitions, INRIA RR-6829, f10),
// except that here:
//  - Q is the orthogonal factor of the QR decomposition of a matrix of
//    standard normal deviates, with the signs fixed so that Q is uniformly
//    (Haar) distributed, instead of BBOB's own rotation generator;
//  - x_opt is uniform in [-4, 4]^n, the bounds are [-5, 5]^n;
//  - n = 1 gives f(x) = (x - x_opt)^2.
// Both Q and x_opt come from noisebench::Rng seeded with `seed`, so an
// instance depends only on its parameters: the same on every machine.
#include "components.hpp"

#include <noisebench/problem.hpp>
#include <noisebench/rng.hpp>

#include <Eigen/QR>

#include <cmath>

namespace example {

namespace {

constexpr double kBound = 5.0;
constexpr double kShift = 4.0;

class RotatedEllipsoid final : public noisebench::Problem {
 public:
  explicit RotatedEllipsoid(const nlohmann::json& p)
      : dimension_(p.at("dimension").get<int>()),
        weights_(dimension_),
        rotation_(dimension_, dimension_),
        shift_(dimension_),
        diff_(dimension_),
        z_(dimension_) {
    const double condition = p.at("condition").get<double>();
    noisebench::Rng rng(p.at("seed").get<std::uint64_t>());
    for (int i = 0; i < dimension_; ++i) {
      const double t = dimension_ == 1 ? 0.0 : static_cast<double>(i) / (dimension_ - 1);
      weights_[i] = std::pow(condition, t);
    }
    Eigen::MatrixXd g(dimension_, dimension_);
    for (Eigen::Index j = 0; j < g.cols(); ++j) {
      for (Eigen::Index i = 0; i < g.rows(); ++i) g(i, j) = rng.normal();
    }
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
    rotation_ = qr.householderQ();
    // Q R = G is unique once diag(R) > 0: flip the columns of Q where it is not.
    const Eigen::MatrixXd& r = qr.matrixQR();
    for (int j = 0; j < dimension_; ++j) {
      if (r(j, j) < 0.0) rotation_.col(j) *= -1.0;
    }
    for (int i = 0; i < dimension_; ++i) shift_[i] = rng.uniform(-kShift, kShift);
  }

  noisebench::ProblemInfo info() const override {
    noisebench::ProblemInfo i;
    i.dimension = dimension_;
    i.bounds = noisebench::Box::uniform(dimension_, -kBound, kBound);
    i.init_box = i.bounds;
    i.optimum = 0.0;
    i.has_true_value = true;
    i.stochastic = false;
    return i;
  }

  // Deterministic: the observed value is the true value; noise comes from
  // the matrix's noise stack.
  void evaluate(const noisebench::CandidatesRef& x, noisebench::ValuesRef out, noisebench::Rng& /*rng*/) override {
    evaluate_true(x, out);
  }

  void evaluate_true(const noisebench::CandidatesRef& x, noisebench::ValuesRef out) override {
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      diff_ = x.col(j) - shift_;
      z_.noalias() = rotation_.transpose() * diff_;
      out[j] = weights_.dot(z_.cwiseAbs2());
    }
  }

 private:
  int dimension_;
  Eigen::VectorXd weights_;
  Eigen::MatrixXd rotation_;  // orthogonal; z = rotation_^T (x - shift_)
  Eigen::VectorXd shift_;
  Eigen::VectorXd diff_, z_;  // scratch, so that evaluation allocates nothing
};

noisebench::Schema schema() {
  using noisebench::Param;
  noisebench::Schema s;
  s.add(Param::integer("dimension", 10, "number of variables").at_least(1).at_most(1000));
  s.add(
      Param::number("condition", 1e6, "ratio of the largest to the smallest axis weight").at_least(1.0).at_most(1e12));
  s.add(Param::integer("seed", 1, "seed of the rotation and the shift (the instance)").at_least(0));
  return s;
}

}  // namespace

void add_rotated_ellipsoid(noisebench::PluginBuilder& plugin) {
  plugin.problem<RotatedEllipsoid>("rotated_ellipsoid", "1.0.0",
                                   "shifted, randomly rotated ellipsoid with a given condition number (BBOB f10)",
                                   schema());
}

}  // namespace example

// The library's one entry block: it may sit in any one source file.
NOISEBENCH_PLUGIN(plugin) {
  example::add_one_plus_one_es(plugin);
  example::add_rotated_ellipsoid(plugin);
}
