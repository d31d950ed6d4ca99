/// @file objective.hpp
/// The Objective: what an optimizer sees of a problem.
///
/// Implemented by the host (core's BudgetedObjective, runner/execute); called
/// by optimizer plugins. It owns the problem, the noise stack, the evaluation
/// budget and the counters. `evaluate` never exceeds the budget: it evaluates
/// what is left and says so with a status, never with an exception, so that
/// nothing unwinds through plugin frames.
///
/// Example (inside an optimizer):
///   Eigen::VectorXd f(x.cols());
///   auto r = objective.evaluate(x, f);
///   if (r.status != noisebench::EvalStatus::ok) { /* use r.evaluated columns, then stop */ }
#pragma once

#include <noisebench/neighbourhood.hpp>
#include <noisebench/problem.hpp>
#include <noisebench/types.hpp>

#include <cstdint>

namespace noisebench {

/// Why a call to Objective::evaluate did not evaluate everything.
enum class EvalStatus {
  ok,                ///< every column was evaluated
  budget_exhausted,  ///< the budget ran out: only the first `evaluated` columns hold values
  failed,            ///< the problem or a noise model failed; the run is over
};

/// What Objective::evaluate did.
struct EvalResult {
  Eigen::Index evaluated = 0;
  EvalStatus status = EvalStatus::ok;
  bool ok() const noexcept { return status == EvalStatus::ok; }
};

/// An optimizer's view of a noisy, budgeted problem.
class Objective {
 public:
  virtual ~Objective() = default;

  /// The problem's facts (dimension, sense, bounds, initialisation box).
  virtual const ProblemInfo& info() const noexcept = 0;

  /// Total number of evaluations allowed.
  virtual std::int64_t budget() const noexcept = 0;

  /// Evaluations used so far.
  virtual std::int64_t used() const noexcept = 0;

  /// True once the budget is spent or an evaluation failed: stop and return.
  virtual bool stopped() const noexcept = 0;

  /// Observes each column of `x` (dimension rows) into `out` (size x.cols()).
  /// Evaluates at most `remaining()` columns; the entries not evaluated are
  /// set to NaN. Never throws.
  virtual EvalResult evaluate(const CandidatesRef& x, ValuesRef out) noexcept = 0;

  /// The neighbourhood graph the problem published with the latest
  /// `evaluate` call (nodes: that call's evaluated columns), or null when it
  /// published none, evaluated nothing or failed. Valid until the next
  /// `evaluate`. Optional for optimizers (docs/swarm-learning.md); the
  /// default, for objectives that never have one, is null.
  virtual const NeighbourhoodGraph* neighbourhood() const noexcept { return nullptr; }

  std::int64_t remaining() const noexcept { return budget() - used(); }
  int dimension() const noexcept { return info().dimension; }
  Sense sense() const noexcept { return info().sense; }
  /// True when a is strictly better than b for this problem.
  bool better(double a, double b) const noexcept { return noisebench::better(sense(), a, b); }
};

}  // namespace noisebench
