#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>

#include "host_ports.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string_view>
#include <utility>

namespace noisebench {

namespace detail {

void throw_not_finite(const ConstValuesRef& values, std::string_view who) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw EvaluationError(fmt::format("{} returned {} for candidate {} of the batch", who, values[i], i));
    }
  }
  throw EvaluationError(fmt::format("{} returned a value that is not finite", who));
}

}  // namespace detail

void NoiseStack::push(std::unique_ptr<NoiseModel> model, std::string label, const ProblemInfo& info) {
  model->bind(info);
  NoisePort* port = detail::port_of(*model);
  layers_.push_back({std::move(model), std::move(label), port});
  ported_ = ported_ && port != nullptr;
}

void NoiseStack::apply(const CandidatesRef& x, ValuesRef values, Rng& rng) {
  for (auto& layer : layers_) {
    layer.model->apply(x, values, rng);
    // The message is built only on failure: this runs for every batch.
    if (!all_finite(values)) [[unlikely]]
      detail::throw_not_finite(values, "noise '" + layer.label + "'");
  }
}

BudgetedObjective::BudgetedObjective(Problem& problem, const ProblemInfo& info, NoiseStack& noise, std::int64_t budget,
                                     Rng& problem_rng, Rng& noise_rng)
    : problem_(problem),
      info_(info),
      noise_(noise),
      budget_(budget),
      problem_rng_(problem_rng),
      noise_rng_(noise_rng),
      problem_port_(detail::port_of(problem)) {}

// This is the path of every evaluation of every run (one call per point for
// optimizers that evaluate one at a time): nothing is allocated, no message
// is formatted and no value is written twice unless something fails. What is
// not the usual case (a failed run, a malformed batch, a spent budget, an
// exception) is handled out of line, so that this stays a short function.
EvalResult BudgetedObjective::evaluate(const CandidatesRef& x, ValuesRef out) noexcept {
  const Eigen::Index cols = x.cols();
  const std::int64_t left = budget_ - used_;
  graph_ = Graph::none;
  if (failed_ || x.rows() != info_.dimension || out.size() != cols || left <= 0) [[unlikely]] {
    return refuse(x, out);
  }
  // NaN first, so that an entry the problem leaves unwritten fails the
  // finiteness check instead of passing on what the buffer held.
  out.setConstant(std::numeric_limits<double>::quiet_NaN());
  const Eigen::Index n = cols <= left ? cols : static_cast<Eigen::Index>(left);
  if (calls_ports()) [[likely]] {
    const int step = n == cols ? observe_ports(x, out) : observe_ports(x.leftCols(n), out.head(n));
    if (step != 0) [[unlikely]]
      return port_failure(step, n, out);
  } else {
    try {
      if (n == cols) {
        // The whole batch: the caller's views as they are, no narrower copies.
        observe(x, out);
      } else {
        observe(x.leftCols(n), out.head(n));
      }
    } catch (const std::exception& e) {
      return fail(e.what(), out);
    }
  }
  used_ += n;
  ++batches_;
  graph_ = Graph::pending;
  return {n, n == cols ? EvalStatus::ok : EvalStatus::budget_exhausted};
}

[[gnu::noinline, gnu::cold]] EvalResult BudgetedObjective::refuse(const CandidatesRef& x, ValuesRef out) noexcept {
  out.setConstant(std::numeric_limits<double>::quiet_NaN());
  if (failed_) return {0, EvalStatus::failed};
  if (x.rows() != info_.dimension || out.size() != x.cols()) {
    std::string why;
    try {
      why = fmt::format("optimizer passed a batch of {}x{} candidates with {} outputs; the problem has dimension {}",
                        x.rows(), x.cols(), out.size(), info_.dimension);
    } catch (...) {
      // Out of memory for the message: the run still fails, without it.
    }
    fail_with(std::move(why));
    return {0, EvalStatus::failed};
  }
  return {0, EvalStatus::budget_exhausted};
}

void BudgetedObjective::fail_with(std::string why) const noexcept {
  failed_ = true;
  failure_ = std::move(why);
}

[[gnu::noinline, gnu::cold]] EvalResult BudgetedObjective::fail(const char* why, ValuesRef out) noexcept {
  std::string message;
  try {
    message = why;
  } catch (...) {
    // Out of memory for the message: the run still fails, without it.
  }
  fail_with(std::move(message));
  graph_ = Graph::none;
  out.setConstant(std::numeric_limits<double>::quiet_NaN());
  return {0, EvalStatus::failed};
}

void BudgetedObjective::observe(const CandidatesRef& x, ValuesRef values) {
  problem_.evaluate(x, values, problem_rng_);
  check_finite(values, "problem");
  if (!noise_.empty()) noise_.apply(x, values, noise_rng_);
}

// Steps: 1 the problem's evaluate failed, 2 its values are not all finite;
// 2k + 3 and 2k + 4 the same for noise layer k (from 0). A failed port call
// keeps its message in the port until the wrapper asks for it.
inline int BudgetedObjective::observe_ports(const CandidatesRef& x, ValuesRef values) noexcept {
  if (problem_port_->evaluate(x, values, problem_rng_) != ErrorCode::none) [[unlikely]]
    return 1;
  if (!all_finite(values)) [[unlikely]]
    return 2;
  int step = 3;
  for (const auto& layer : noise_.layers_) {
    if (layer.port->apply(x, values, noise_rng_) != ErrorCode::none) [[unlikely]]
      return step;
    if (!all_finite(values)) [[unlikely]]
      return step + 1;
    step += 2;
  }
  return 0;
}

[[gnu::noinline, gnu::cold]] EvalResult BudgetedObjective::port_failure(int step, Eigen::Index n,
                                                                        ValuesRef out) noexcept {
  // The message observe() would give: the wrapper's rethrown failure, or the
  // finiteness check's.
  try {
    if (step == 1) detail::rethrow_evaluate_failure(problem_);
    if (step == 2) detail::throw_not_finite(out.head(n), "problem");
    const auto& layer = noise_.layers_[static_cast<std::size_t>((step - 3) / 2)];
    if (step % 2 == 1) detail::rethrow_apply_failure(*layer.model);
    detail::throw_not_finite(out.head(n), "noise '" + layer.label + "'");
  } catch (const std::exception& e) {
    return fail(e.what(), out);
  } catch (...) {
    // Only error.hpp's types and std::bad_alloc are thrown above.
  }
  return fail("", out);
}

const NeighbourhoodGraph* BudgetedObjective::neighbourhood() const noexcept {
  settle();
  return graph_ == Graph::published ? &graph_data_ : nullptr;
}

void BudgetedObjective::settle() const noexcept {
  if (graph_ != Graph::pending) return;
  std::string why;
  try {
    graph_ = problem_.neighbourhood(graph_data_) ? Graph::published : Graph::none;
    return;
  } catch (const std::exception& e) {
    try {
      why = e.what();
    } catch (...) {
      // Out of memory for the message: the run still fails, without it.
    }
  }
  // The next evaluate() reports the failure; the batch itself was observed.
  graph_ = Graph::none;
  fail_with(std::move(why));
}

}  // namespace noisebench
