/// @file problem.hpp
/// The Problem interface: what is optimised.
///
/// Implemented by problem plugins (the functions library, the Khepera task,
/// third-party problems); called only through the Objective by optimizers and
/// through the Assessment by the runner. A problem evaluates a *batch*: the
/// columns of a matrix are candidates, one value per column comes back.
///
/// Deterministic problems implement `evaluate_true` and report
/// `has_true_value`; noise then comes from the matrix's noise stack.
/// Intrinsically stochastic problems (a robot trial) draw every random number
/// from the `Rng` they are handed and have no noise-free value.
#pragma once

#include <noisebench/error.hpp>
#include <noisebench/neighbourhood.hpp>
#include <noisebench/rng.hpp>
#include <noisebench/types.hpp>

#include <optional>
#include <string>

namespace noisebench {

/// Static facts about a problem instance, kept as data.
struct ProblemInfo {
  int dimension = 0;
  Sense sense = Sense::minimize;
  /// Hard bounds; candidates outside them are invalid. Empty: unbounded.
  std::optional<Box> bounds;
  /// Where optimizers should initialise; equals `bounds` for bounded problems.
  std::optional<Box> init_box;
  /// Known optimal value, when there is one.
  std::optional<double> optimum;
  /// True when `evaluate_true` gives a noise-free value.
  bool has_true_value = true;
  /// True when `evaluate` itself is random (uses its Rng).
  bool stochastic = false;

  /// The box to initialise in: `init_box`, else `bounds`, else nothing.
  const Box* initialisation_box() const noexcept {
    if (init_box) return &*init_box;
    if (bounds) return &*bounds;
    return nullptr;
  }
};

/// A problem. Implementations may throw from any method; the plugin shim
/// hands the exception to the host, which refuses the matrix when it comes
/// from the constructor or `info` during validation, and otherwise fails the
/// run with its message.
class Problem {
 public:
  virtual ~Problem() = default;

  /// Facts about this instance (called once after creation).
  virtual ProblemInfo info() const = 0;

  /// Evaluates each column of `x` into `out` (`out.size() == x.cols()`).
  /// `rng` is the problem's own stream; deterministic problems ignore it.
  /// Must not allocate per call on the hot path.
  virtual void evaluate(const CandidatesRef& x, ValuesRef out, Rng& rng) = 0;

  /// Noise-free value of each column. The default throws: only problems with
  /// `has_true_value` override it.
  virtual void evaluate_true(const CandidatesRef& /*x*/, ValuesRef /*out*/) {
    throw EvaluationError("this problem has no noise-free value");
  }

  /// Optional: writes a JSON description of one evaluation (a trajectory for
  /// the robot task) of candidate `x` to `path`. Default: not supported.
  virtual void record(const Eigen::Ref<const Eigen::VectorXd>& /*x*/, Rng& /*rng*/, const std::string& /*path*/) {
    throw EvaluationError("this problem cannot record an evaluation");
  }

  /// Optional: the neighbourhood graph of the columns of the latest
  /// `evaluate` batch (neighbourhood.hpp), e.g. which robots of a shared
  /// arena could communicate. Writes it to `out` (sized to that batch) and
  /// returns true; returns false when the problem publishes no graph for it
  /// (the default). Called by the host at most once per `evaluate`: when the
  /// optimizer first asks for that batch's graph (Objective::neighbourhood)
  /// or, if that comes first, before anything else uses the problem (the
  /// trace's `evaluate_true` of a recommendation).
  virtual bool neighbourhood(NeighbourhoodGraph& /*out*/) const { return false; }
};

}  // namespace noisebench
