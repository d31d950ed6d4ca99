#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <string_view>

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
  layers_.push_back({std::move(model), std::move(label)});
}

void NoiseStack::apply(const CandidatesRef& x, ValuesRef values, Rng& rng) {
  for (auto& layer : layers_) {
    layer.model->apply(x, values, rng);
    // The message is built only on failure: this runs for every batch.
    if (!values.allFinite()) detail::throw_not_finite(values, "noise '" + layer.label + "'");
  }
}

BudgetedObjective::BudgetedObjective(Problem& problem, const ProblemInfo& info, NoiseStack& noise, std::int64_t budget,
                                     Rng& problem_rng, Rng& noise_rng)
    : problem_(problem),
      info_(info),
      noise_(noise),
      budget_(budget),
      problem_rng_(problem_rng),
      noise_rng_(noise_rng) {}

// This is the path of every evaluation of every run (one call per point for
// optimizers that evaluate one at a time): nothing is allocated, no message
// is formatted and no value is written twice unless something fails.
EvalResult BudgetedObjective::evaluate(const CandidatesRef& x, ValuesRef out) noexcept {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Index cols = x.cols();
  has_graph_ = false;
  if (failed_) {
    out.setConstant(kNaN);
    return {0, EvalStatus::failed};
  }
  if (x.rows() != info_.dimension || out.size() != cols) {
    out.setConstant(kNaN);
    failed_ = true;
    failure_ = fmt::format("optimizer passed a batch of {}x{} candidates with {} outputs; the problem has dimension {}",
                           x.rows(), cols, out.size(), info_.dimension);
    return {0, EvalStatus::failed};
  }
  const std::int64_t left = budget_ - used_;
  if (left <= 0) {
    out.setConstant(kNaN);
    return {0, EvalStatus::budget_exhausted};
  }
  // NaN first, so that an entry the problem leaves unwritten fails the
  // finiteness check instead of passing on what the buffer held.
  out.setConstant(kNaN);
  try {
    if (cols <= left) {
      // The whole batch: the caller's views as they are, no narrower copies.
      observe(x, out);
    } else {
      observe(x.leftCols(static_cast<Eigen::Index>(left)), out.head(static_cast<Eigen::Index>(left)));
    }
  } catch (const std::exception& e) {
    failed_ = true;
    failure_ = e.what();
    has_graph_ = false;
    out.setConstant(kNaN);
    return {0, EvalStatus::failed};
  }
  const Eigen::Index n = cols <= left ? cols : static_cast<Eigen::Index>(left);
  used_ += n;
  ++batches_;
  return {n, n == cols ? EvalStatus::ok : EvalStatus::budget_exhausted};
}

void BudgetedObjective::observe(const CandidatesRef& x, ValuesRef values) {
  problem_.evaluate(x, values, problem_rng_);
  has_graph_ = problem_.neighbourhood(graph_);
  check_finite(values, "problem");
  if (!noise_.empty()) noise_.apply(x, values, noise_rng_);
}

}  // namespace noisebench
