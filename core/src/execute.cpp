#include <noisebench/assessment.hpp>
#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>
#include <noisebench/execute.hpp>

#include <fmt/format.h>

#include <chrono>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <string>

namespace noisebench {

namespace {

/// The trace's fields, appended to its text. A double is written as
/// printf's `%.17g` writes it (17 significant digits: it reads back as the
/// same double), NaN and infinities as an empty field. std::to_chars writes
/// into a buffer on the stack: no string is made per number or per line, and
/// it writes the same text as `%.17g` about twice as fast as fmt does.
void append_field(std::string& csv, std::int64_t v) {
  char buf[24];
  csv.append(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

void append_field(std::string& csv, double v) {
  if (!std::isfinite(v)) return;
  char buf[32];  // the longest, such as -2.2250738585072014e-308, is 24
  csv.append(buf, std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 17).ptr);
}

/// Turns iteration reports into the run's trace, with the recommendation's
/// noise-free value where the problem has one.
class TraceObserver final : public Observer {
 public:
  TraceObserver(Problem& problem, const ProblemInfo& info, const BudgetedObjective& objective)
      : problem_(problem), info_(info), objective_(objective), f_(1) {
    csv_ = "iteration,evaluations,true_value,believed,population_mean,positions_mean\n";
  }

  void on_iteration(const IterationReport& r) noexcept override {
    ++iterations_;
    double truth = std::numeric_limits<double>::quiet_NaN();
    if (info_.has_true_value && r.recommendation.size() == info_.dimension) {
      try {
        // The latest batch's graph first: this evaluation may change it.
        objective_.settle();
        problem_.evaluate_true(r.recommendation, f_);
        truth = f_[0];
      } catch (const std::exception& e) {
        if (error_.empty()) error_ = e.what();
      }
    }
    try {
      append_field(csv_, r.iteration);
      csv_ += ',';
      append_field(csv_, r.evaluations);
      for (const double v : {truth, r.believed, r.population_mean, r.positions_mean}) {
        csv_ += ',';
        append_field(csv_, v);
      }
      csv_ += '\n';
    } catch (...) {
      // Out of memory while tracing: the run itself goes on.
    }
  }

  std::string take() { return std::move(csv_); }
  /// Iteration reports received so far.
  std::int64_t iterations() const noexcept { return iterations_; }
  const std::string& error() const noexcept { return error_; }

 private:
  Problem& problem_;
  const ProblemInfo& info_;
  const BudgetedObjective& objective_;
  Eigen::VectorXd f_;
  std::string csv_;
  std::string error_;
  std::int64_t iterations_ = 0;
};

/// The optimizer's recommendation must be a point of the problem: the
/// right size and finite (a NaN would otherwise be blamed on the problem
/// that assesses it).
void check_recommendation(const Eigen::VectorXd& x, const ProblemInfo& info, const std::string& optimizer) {
  if (x.size() != info.dimension) {
    throw EvaluationError(
        fmt::format("optimizer '{}' returned a recommendation of size {}, the problem has dimension {}", optimizer,
                    x.size(), info.dimension));
  }
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw EvaluationError(
          fmt::format("optimizer '{}' returned a recommendation whose coordinate {} is {}", optimizer, i, x[i]));
    }
  }
}

}  // namespace

RunRecord start_record(const Matrix& matrix, const Cell& cell, int run) {
  RunRecord rec;
  rec.cell = cell.index;
  rec.problem = cell.problem.label;
  rec.noise = cell.noise.label;
  rec.optimizer = cell.optimizer.label;
  rec.run = run;
  rec.seed = matrix.seed_of(cell, run);
  rec.budget = cell.budget;
  rec.value = std::numeric_limits<double>::quiet_NaN();
  rec.believed = std::numeric_limits<double>::quiet_NaN();
  return rec;
}

RunOutput execute_run(const Matrix& matrix, const Cell& cell, int run, const Registry& registry) {
  RunOutput out;
  out.record = start_record(matrix, cell, run);
  RunRecord& rec = out.record;

  Rng init(stream_seed(rec.seed, Purpose::initialisation));
  Rng algorithm(stream_seed(rec.seed, Purpose::algorithm));
  Rng problem_rng(stream_seed(rec.seed, Purpose::problem));
  Rng noise_rng(stream_seed(rec.seed, Purpose::noise));
  Rng assessment_rng(stream_seed(rec.seed, Purpose::assessment));

  const auto start = std::chrono::steady_clock::now();
  try {
    auto problem = registry.create_problem(cell.problem.plugin, cell.problem.params);
    const ProblemInfo info = problem->info();
    NoiseStack noise;
    for (const auto& layer : cell.noise.layers) {
      noise.push(registry.create_noise(layer.plugin, layer.params), layer.label, info);
    }
    auto optimizer = registry.create_optimizer(cell.optimizer.plugin, cell.optimizer.params);
    BudgetedObjective objective(*problem, info, noise, cell.budget, problem_rng, noise_rng);
    TraceObserver trace(*problem, info, objective);
    RunContext context{init, algorithm, trace};

    OptimizerResult result;
    try {
      result = optimizer->run(objective, context);
    } catch (...) {
      // The run fails, but it used evaluations and may have reported
      // iterations: record them and the trace so far, so that the anytime
      // measures count the failed run at the evaluations it spent.
      rec.evaluations = objective.used();
      rec.iterations = trace.iterations();
      out.trace_csv = trace.take();
      throw;
    }
    rec.evaluations = objective.used();
    rec.iterations = result.iterations;
    rec.message = result.message;
    out.trace_csv = trace.take();
    if (objective.failed()) throw EvaluationError(objective.failure());
    if (objective.used() > objective.budget()) {
      throw EvaluationError(
          fmt::format("used {} evaluations, over the budget of {}", objective.used(), objective.budget()));
    }
    if (!trace.error().empty()) throw EvaluationError("noise-free value of a recommendation: " + trace.error());

    check_recommendation(result.recommendation, info, cell.optimizer.label);
    rec.believed = result.believed;
    if (result.population_believed.size() > 0) rec.population_mean = result.population_believed.mean();
    const AssessmentResult a = assess(*problem, info, result, matrix.assessment, assessment_rng);
    rec.value = a.value;
    rec.assessment = a.method;
    rec.recommendation.assign(result.recommendation.data(),
                              result.recommendation.data() + result.recommendation.size());
    if (a.method == "reevaluate") rec.selected.assign(a.selected.data(), a.selected.data() + a.selected.size());
  } catch (const std::exception& e) {
    rec.status = "failed";
    rec.error = e.what();
  }
  rec.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace noisebench
