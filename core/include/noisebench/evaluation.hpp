/// @file evaluation.hpp
/// The host's Objective: problem + noise stack + budget + counters.
///
/// Implemented in core; created by the runner for each run and handed to the
/// optimizer. `evaluate` evaluates at most what is left of the budget, checks
/// every value the problem and the noise models return (NaN or infinity fails
/// the run with a message naming the culprit), and turns any failure into
/// EvalStatus::failed with the message kept for the run record.
#pragma once

#include <noisebench/noise.hpp>
#include <noisebench/objective.hpp>
#include <noisebench/problem.hpp>
#include <noisebench/rng.hpp>

#include <bit>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace noisebench {

class ProblemPort;
class NoisePort;

/// Noise models applied in order. Empty: noise-free.
class NoiseStack {
 public:
  NoiseStack() = default;
  /// Adds a layer, bound to `info`; `label` names it in messages.
  void push(std::unique_ptr<NoiseModel> model, std::string label, const ProblemInfo& info);
  bool empty() const noexcept { return layers_.empty(); }
  std::size_t size() const noexcept { return layers_.size(); }
  /// Applies every layer in order to `values`. Throws EvaluationError.
  void apply(const CandidatesRef& x, ValuesRef values, Rng& rng);

 private:
  friend class BudgetedObjective;
  struct Layer {
    std::unique_ptr<NoiseModel> model;
    std::string label;
    NoisePort* port;  // the plugin's port behind `model`, or null
  };
  std::vector<Layer> layers_;
  bool ported_ = true;  // every layer has a port
};

/// The Objective the runner hands an optimizer.
class BudgetedObjective final : public Objective {
 public:
  /// `problem` and `noise` must outlive the objective. `problem_rng` feeds an
  /// intrinsically stochastic problem, `noise_rng` the noise stack.
  BudgetedObjective(Problem& problem, const ProblemInfo& info, NoiseStack& noise, std::int64_t budget, Rng& problem_rng,
                    Rng& noise_rng);

  const ProblemInfo& info() const noexcept override { return info_; }
  std::int64_t budget() const noexcept override { return budget_; }
  std::int64_t used() const noexcept override { return used_; }
  bool stopped() const noexcept override { return failed_ || used_ >= budget_; }
  EvalResult evaluate(const CandidatesRef& x, ValuesRef out) noexcept override;
  /// The graph the problem published with the latest batch, or null. It is
  /// asked of the problem on the first call after the batch (most optimizers
  /// never ask: their batches cost no call for it); a problem that throws
  /// there fails the run from the next evaluate() on.
  const NeighbourhoodGraph* neighbourhood() const noexcept override;
  /// Fetches the latest batch's graph now if it is still to be asked for:
  /// call before anything else uses the problem (another evaluation, such as
  /// a trace's noise-free value, may change what it would publish).
  void settle() const noexcept;

  /// True when an evaluation failed; `failure()` says why.
  bool failed() const noexcept { return failed_; }
  const std::string& failure() const noexcept { return failure_; }
  /// Number of evaluate() calls (batches).
  std::int64_t batches() const noexcept { return batches_; }
  /// True when the problem and every noise layer are plugin components the
  /// Registry created: each batch then calls their ports straight, without
  /// the host wrappers' calls and exceptions in between (the same values,
  /// counts and failure messages as through the wrappers).
  bool calls_ports() const noexcept { return problem_port_ != nullptr && noise_.ported_; }

 private:
  Problem& problem_;
  ProblemInfo info_;
  NoiseStack& noise_;
  std::int64_t budget_;
  std::int64_t used_ = 0;
  std::int64_t batches_ = 0;
  Rng& problem_rng_;
  Rng& noise_rng_;
  ProblemPort* problem_port_;  // the plugin's port behind problem_, or null
  // A failed neighbourhood fetch (in a const call) fails the run too.
  mutable bool failed_ = false;
  mutable std::string failure_;
  // The latest batch's graph: none, still to be asked for, or in graph_data_.
  enum class Graph : unsigned char { none, pending, published };
  mutable Graph graph_ = Graph::none;
  mutable NeighbourhoodGraph graph_data_;

  // Problem, finiteness check, noise stack on a batch within the budget,
  // through the components' interfaces (a failure throws).
  void observe(const CandidatesRef& x, ValuesRef values);
  // The same steps through the plugins' ports when calls_ports(): returns 0,
  // or the step that failed (see port_failure), without throwing.
  int observe_ports(const CandidatesRef& x, ValuesRef values) noexcept;
  // Step `step` of observe_ports failed on the first `n` values of `out`:
  // fails the run with the message observe() would have thrown.
  EvalResult port_failure(int step, Eigen::Index n, ValuesRef out) noexcept;
  // A batch not evaluated: the run failed before, the batch is malformed
  // (which fails the run), or the budget is spent.
  EvalResult refuse(const CandidatesRef& x, ValuesRef out) noexcept;
  // The batch threw `why`: the run fails.
  EvalResult fail(const char* why, ValuesRef out) noexcept;
  // Marks the run failed with `why` (a moved string: nothing can throw).
  void fail_with(std::string why) const noexcept;
};

namespace detail {
/// Throws EvaluationError naming `who` and the first NaN or infinite value.
[[noreturn]] void throw_not_finite(const ConstValuesRef& values, std::string_view who);
}  // namespace detail

/// Whether every value is finite, on the bits: a double is NaN or infinite
/// exactly when its exponent field is all ones, and adding 1 to that field
/// then carries into the sign bit. The OR of all the sums has its sign bit
/// set when any value is not finite. The loop has no branch and is only
/// integer operations, so the compiler vectorises it; allFinite() takes one
/// compare and one branch per value.
inline bool all_finite(const ConstValuesRef& values) noexcept {
  const double* v = values.data();
  std::uint64_t acc = 0;
  for (Eigen::Index i = 0, n = values.size(); i < n; ++i) {
    const auto bits = std::bit_cast<std::uint64_t>(v[i]);
    acc |= (bits & 0x7FF0000000000000ULL) + 0x0010000000000000ULL;
  }
  return (acc >> 63) == 0;
}

/// Throws EvaluationError naming `who` when any value is NaN or infinite.
/// Inline and vectorised on the (usual) path where every value is finite.
inline void check_finite(const ConstValuesRef& values, std::string_view who) {
  if (!all_finite(values)) [[unlikely]]
    detail::throw_not_finite(values, who);
}

}  // namespace noisebench
