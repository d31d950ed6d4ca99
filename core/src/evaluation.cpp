#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace noisebench {

void check_finite(const ConstValuesRef& values, const std::string& who) {
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw EvaluationError(fmt::format("{} returned {} for candidate {} of the batch", who, values[i], i));
    }
  }
}

void NoiseStack::push(std::unique_ptr<NoiseModel> model, std::string label, const ProblemInfo& info) {
  model->bind(info);
  layers_.push_back({std::move(model), std::move(label)});
}

void NoiseStack::apply(const CandidatesRef& x, ValuesRef values, Rng& rng) {
  for (auto& layer : layers_) {
    layer.model->apply(x, values, rng);
    // The message is built only on failure: this runs for every batch.
    if (!values.allFinite()) check_finite(values, "noise '" + layer.label + "'");
  }
}

BudgetedObjective::BudgetedObjective(Problem& problem, const ProblemInfo& info, NoiseStack& noise,
                                     std::int64_t budget, Rng& problem_rng, Rng& noise_rng)
    : problem_(problem), info_(info), noise_(noise), budget_(budget), problem_rng_(problem_rng),
      noise_rng_(noise_rng) {}

EvalResult BudgetedObjective::evaluate(const CandidatesRef& x, ValuesRef out) noexcept {
  out.setConstant(std::numeric_limits<double>::quiet_NaN());
  has_graph_ = false;
  if (failed_) return {0, EvalStatus::failed};
  if (x.rows() != info_.dimension || out.size() != x.cols()) {
    failed_ = true;
    failure_ = fmt::format("optimizer passed a batch of {}x{} candidates with {} outputs; the problem has dimension {}",
                           x.rows(), x.cols(), out.size(), info_.dimension);
    return {0, EvalStatus::failed};
  }
  const std::int64_t n = std::min<std::int64_t>(x.cols(), budget_ - used_);
  if (n <= 0) return {0, EvalStatus::budget_exhausted};
  try {
    auto xs = x.leftCols(n);
    auto fs = out.head(n);
    problem_.evaluate(xs, fs, problem_rng_);
    has_graph_ = problem_.neighbourhood(graph_);
    check_finite(fs, "problem");
    if (!noise_.empty()) noise_.apply(xs, fs, noise_rng_);
  } catch (const std::exception& e) {
    failed_ = true;
    failure_ = e.what();
    has_graph_ = false;
    out.setConstant(std::numeric_limits<double>::quiet_NaN());
    return {0, EvalStatus::failed};
  }
  used_ += n;
  ++batches_;
  return {static_cast<Eigen::Index>(n), n == x.cols() ? EvalStatus::ok : EvalStatus::budget_exhausted};
}

}  // namespace noisebench
