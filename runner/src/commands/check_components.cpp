// The per-kind conformance checks of `noisebench check-plugin`: problems,
// noise models and optimizers exercised through the real host wrappers with
// fixed seeds. Optimizers run on a host-side reference problem (a bounded
// 3-d sphere) that counts what it is asked to evaluate, so that the budget,
// the bounds and the reaction to a failing problem can be checked without
// trusting the optimizer's own report.
#include "commands/check_components.hpp"

#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>

namespace noisebench::cli {

namespace {

/// The create check's detail: which parameters the instance was made with.
std::string created_with(const ComponentInfo& c, const nlohmann::json& params) {
  const bool defaults =
      !has_mandatory(c.schema) && params == c.schema.resolve(nlohmann::json::object(), c.name, "", "");
  return defaults ? "created with the default parameters and destroyed"
                  : "created with the parameters given and destroyed";
}

// Fixed seeds: the checks must give the same verdict every time.
constexpr std::uint64_t kCandidateSeed = 20240601;
constexpr std::uint64_t kInitSeed = 11, kAlgorithmSeed = 12, kProblemSeed = 13, kNoiseSeed = 14;
constexpr int kReferenceDimension = 3;
constexpr Eigen::Index kBatch = 5;
// Calls to evaluate() after the objective stopped that still count as
// winding down rather than ignoring stopped().
constexpr std::int64_t kMaxCallsAfterStop = 10;

bool same_bits(double a, double b) noexcept {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

template <class A, class B>
bool same_bits(const Eigen::DenseBase<A>& a, const Eigen::DenseBase<B>& b) noexcept {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index j = 0; j < a.cols(); ++j) {
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      if (!same_bits(static_cast<double>(a(i, j)), static_cast<double>(b(i, j)))) return false;
    }
  }
  return true;
}

/// Index of the first non-finite entry, or -1.
Eigen::Index first_non_finite(const Eigen::VectorXd& v) noexcept {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return i;
  }
  return -1;
}

/// A bounded 3-d sphere that counts evaluations and out-of-bounds candidates,
/// and fails on purpose once `fail_after` evaluations are exceeded (if >= 0).
class ReferenceSphere final : public Problem {
 public:
  explicit ReferenceSphere(std::int64_t fail_after = -1) : fail_after_(fail_after) {}

  ProblemInfo info() const override {
    ProblemInfo i;
    i.dimension = kReferenceDimension;
    i.bounds = Box::uniform(kReferenceDimension, -5.0, 5.0);
    i.init_box = i.bounds;
    i.optimum = 0.0;
    return i;
  }
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng& /*rng*/) override {
    if (fail_after_ >= 0 && evaluated_ + x.cols() > fail_after_) {
      throw EvaluationError("reference problem: failing on purpose to test the optimizer's reaction");
    }
    evaluate_true(x, out);
    evaluated_ += x.cols();
    const Box box = *info().bounds;
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      if (!box.contains(x.col(j))) ++outside_;
    }
  }
  void evaluate_true(const CandidatesRef& x, ValuesRef out) override {
    for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = x.col(j).squaredNorm();
  }

  std::int64_t evaluated() const noexcept { return evaluated_; }
  std::int64_t outside() const noexcept { return outside_; }

 private:
  std::int64_t fail_after_;
  std::int64_t evaluated_ = 0;
  std::int64_t outside_ = 0;
};

/// Delegates to the host's BudgetedObjective and counts calls made after it stopped.
class WatchedObjective final : public Objective {
 public:
  explicit WatchedObjective(BudgetedObjective& inner) : inner_(inner) {}
  const ProblemInfo& info() const noexcept override { return inner_.info(); }
  std::int64_t budget() const noexcept override { return inner_.budget(); }
  std::int64_t used() const noexcept override { return inner_.used(); }
  bool stopped() const noexcept override { return inner_.stopped(); }
  EvalResult evaluate(const CandidatesRef& x, ValuesRef out) noexcept override {
    if (inner_.stopped()) ++calls_after_stop_;
    return inner_.evaluate(x, out);
  }
  std::int64_t calls_after_stop() const noexcept { return calls_after_stop_; }

 private:
  BudgetedObjective& inner_;
  std::int64_t calls_after_stop_ = 0;
};

/// Keeps every iteration report (the trace the runner would write).
class RecordingObserver final : public Observer {
 public:
  void on_iteration(const IterationReport& r) noexcept override {
    iterations.push_back(r.iteration);
    evaluations.push_back(r.evaluations);
    believed.push_back(r.believed);
    if (r.recommendation.size() != kReferenceDimension) wrong_size = true;
  }
  std::vector<std::int64_t> iterations, evaluations;
  std::vector<double> believed;
  bool wrong_size = false;
};

/// One optimizer run on the reference problem and everything seen of it.
struct RunRecord {
  OptimizerResult result;
  RecordingObserver trace;
  std::int64_t used = 0, evaluated = 0, outside = 0, calls_after_stop = 0;
  bool failed = false;
  std::string failure;
};

RunRecord run_on_reference(const Registry& registry, const ComponentInfo& c, const nlohmann::json& params,
                           std::int64_t budget, std::int64_t fail_after) {
  auto optimizer = registry.create_optimizer(c.name, params);
  ReferenceSphere problem(fail_after);
  const ProblemInfo info = problem.info();
  optimizer->check(info);
  NoiseStack noise;
  Rng init(kInitSeed), algorithm(kAlgorithmSeed), problem_rng(kProblemSeed), noise_rng(kNoiseSeed);
  BudgetedObjective objective(problem, info, noise, budget, problem_rng, noise_rng);
  WatchedObjective watched(objective);
  RunRecord rec;
  RunContext ctx{init, algorithm, rec.trace};
  rec.result = optimizer->run(watched, ctx);
  rec.used = objective.used();
  rec.evaluated = problem.evaluated();
  rec.outside = problem.outside();
  rec.calls_after_stop = watched.calls_after_stop();
  rec.failed = objective.failed();
  rec.failure = objective.failure();
  return rec;
}

/// `n` candidates drawn uniformly in the problem's initialisation box
/// ([-1, 1] per coordinate for an unbounded problem without one).
Eigen::MatrixXd candidates(const ProblemInfo& info, Eigen::Index n) {
  Rng rng(kCandidateSeed);
  const Box box =
      info.initialisation_box() != nullptr ? *info.initialisation_box() : Box::uniform(info.dimension, -1.0, 1.0);
  Eigen::MatrixXd x(info.dimension, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (int i = 0; i < info.dimension; ++i) x(i, j) = rng.uniform(box.lower[i], box.upper[i]);
  }
  return x;
}

std::string check_box(const Box& box, int dimension, const char* what) {
  if (box.lower.size() != dimension || box.upper.size() != dimension) {
    return fmt::format("{} must have {} coordinates like the dimension, got {} and {}", what, dimension,
                       box.lower.size(), box.upper.size());
  }
  for (int i = 0; i < dimension; ++i) {
    if (!std::isfinite(box.lower[i]) || !std::isfinite(box.upper[i]) || !(box.lower[i] < box.upper[i])) {
      return fmt::format("{} must have finite lower < upper, got [{}, {}] in coordinate {}", what, box.lower[i],
                         box.upper[i], i);
    }
  }
  return "";
}

std::string check_info(const ProblemInfo& info) {
  if (info.dimension <= 0) return fmt::format("dimension must be > 0, got {}", info.dimension);
  if (info.bounds) {
    if (auto e = check_box(*info.bounds, info.dimension, "bounds"); !e.empty()) return e;
  }
  if (info.init_box) {
    if (auto e = check_box(*info.init_box, info.dimension, "init box"); !e.empty()) return e;
    if (info.bounds && (!info.bounds->contains(info.init_box->lower) || !info.bounds->contains(info.init_box->upper))) {
      return "init box must lie inside the bounds";
    }
  }
  if (info.optimum && !std::isfinite(*info.optimum))
    return fmt::format("optimum must be finite, got {}", *info.optimum);
  return "";
}

/// What the problem checks share: the component, its parameters, and what
/// the earlier checks saw (the info, the candidates and their first values).
struct ProblemCase {
  const Registry& registry;
  const ComponentInfo& c;
  const nlohmann::json& params;
  ProblemInfo info;
  Eigen::MatrixXd x;
  Eigen::VectorXd first, first_true;
};

/// create: an instance with the parameters, its info kept, destroyed.
CheckResult problem_create(ProblemCase& p) {
  auto problem = p.registry.create_problem(p.c.name, p.params);
  p.info = problem->info();
  problem.reset();
  return CheckResult{true, p.c.name, "create", created_with(p.c, p.params)};
}

/// info: dimension, bounds, init box and optimum make sense.
CheckResult problem_info(const ProblemCase& p) {
  const ProblemInfo& info = p.info;
  const std::string e = check_info(info);
  if (!e.empty()) return CheckResult{false, p.c.name, "info", e};
  return CheckResult{true, p.c.name, "info",
                     fmt::format("dimension {}, {}, {}{}", info.dimension, to_string(info.sense),
                                 info.bounds ? "bounded" : (info.init_box ? "init box" : "unbounded, no init box"),
                                 info.stochastic ? ", stochastic" : "")};
}

/// evaluate: a batch gives finite values (and noise-free ones equal to them
/// for a deterministic problem); the values are kept for the later checks.
CheckResult problem_evaluate(ProblemCase& p) {
  const std::string& name = p.c.name;
  auto problem = p.registry.create_problem(name, p.params);
  Rng rng(kProblemSeed);
  problem->evaluate(p.x, p.first, rng);
  if (auto i = first_non_finite(p.first); i >= 0) {
    return CheckResult{false, name, "evaluate", fmt::format("value {} of a batch of {} is {}", i, kBatch, p.first[i])};
  }
  if (p.info.has_true_value) {
    try {
      problem->evaluate_true(p.x, p.first_true);
    } catch (const EvaluationError& e) {
      // Problem::evaluate_true's default, not overridden.
      const std::string what = e.what();
      if (what.ends_with(": this problem has no noise-free value")) {
        return CheckResult{false, name, "evaluate",
                           what +
                               " (its info has has_true_value, the default: implement evaluate_true, or set "
                               "has_true_value = false for a problem without one)"};
      }
      throw;
    }
    if (auto i = first_non_finite(p.first_true); i >= 0) {
      return CheckResult{false, name, "evaluate",
                         fmt::format("noise-free value {} of a batch of {} is {}", i, kBatch, p.first_true[i])};
    }
    if (!p.info.stochastic && p.first != p.first_true) {
      return CheckResult{false, name, "evaluate",
                         "a deterministic problem's evaluate must equal its evaluate_true (noise comes from the "
                         "noise stack)"};
    }
  }
  return CheckResult{true, name, "evaluate", fmt::format("{} finite values", kBatch)};
}

/// batch: a deterministic problem's batch equals its candidates one by one.
CheckResult problem_batch(const ProblemCase& p) {
  const std::string& name = p.c.name;
  if (p.info.stochastic) return CheckResult{true, name, "batch", "not applicable: stochastic problem"};
  auto problem = p.registry.create_problem(name, p.params);
  Rng rng(kProblemSeed);
  Eigen::VectorXd one(1);
  for (Eigen::Index j = 0; j < kBatch; ++j) {
    problem->evaluate(p.x.col(j), one, rng);
    if (one[0] != p.first[j]) {
      return CheckResult{false, name, "batch",
                         fmt::format("candidate {} alone gives {}, in the batch {}", j, one[0], p.first[j])};
    }
  }
  return CheckResult{true, name, "batch", "a batch equals its candidates evaluated one by one"};
}

/// determinism: a fresh instance with the same seed gives the same bits.
CheckResult problem_determinism(const ProblemCase& p) {
  const std::string& name = p.c.name;
  auto problem = p.registry.create_problem(name, p.params);
  Rng rng(kProblemSeed);
  Eigen::VectorXd again(kBatch);
  problem->evaluate(p.x, again, rng);
  if (!same_bits(p.first, again)) {
    return CheckResult{false, name, "determinism",
                       "a fresh instance with the same seed gave different values (draw only from the Rng "
                       "handed in; keep no global state)"};
  }
  if (p.info.has_true_value) {
    problem->evaluate_true(p.x, again);
    if (!same_bits(p.first_true, again)) {
      return CheckResult{false, name, "determinism", "evaluate_true gave different values on a fresh instance"};
    }
  }
  return CheckResult{true, name, "determinism", "same seed, bit-identical values"};
}

/// What the optimizer checks share: the component, its parameters, the budget.
struct OptimizerCase {
  const Registry& registry;
  const ComponentInfo& c;
  const nlohmann::json& params;
  std::int64_t budget;

  RunRecord run(std::int64_t fail_after) const { return run_on_reference(registry, c, params, budget, fail_after); }
};

/// run: the first run's result and iteration reports are sane.
CheckResult judge_run(const std::string& name, const RunRecord& first) {
  const auto& r = first.result;
  auto fail = [&](std::string why) { return CheckResult{false, name, "run", std::move(why)}; };
  if (first.failed) return fail(fmt::format("the objective failed: {}", first.failure));
  if (r.recommendation.size() != kReferenceDimension) {
    return fail(
        fmt::format("recommendation must have {} coordinates, got {}", kReferenceDimension, r.recommendation.size()));
  }
  if (auto i = first_non_finite(r.recommendation); i >= 0) {
    return fail(fmt::format("recommendation coordinate {} is {}", i, r.recommendation[i]));
  }
  if (r.population.cols() != r.population_believed.size() ||
      (r.population.cols() > 0 && r.population.rows() != kReferenceDimension)) {
    return fail(fmt::format("population is {}x{} with {} believed values", r.population.rows(), r.population.cols(),
                            r.population_believed.size()));
  }
  const auto& t = first.trace;
  if (t.iterations.empty()) return fail("no iteration was reported to the observer");
  if (t.wrong_size) return fail("an iteration report's recommendation has the wrong size");
  for (std::size_t i = 1; i < t.iterations.size(); ++i) {
    if (t.iterations[i] <= t.iterations[i - 1]) return fail("iteration numbers must increase");
    if (t.evaluations[i] < t.evaluations[i - 1]) return fail("reported evaluations must not decrease");
  }
  if (t.evaluations.back() > first.used) {
    return fail(fmt::format("reported {} evaluations, the objective counted {}", t.evaluations.back(), first.used));
  }
  return CheckResult{true, name, "run",
                     fmt::format("{} iteration reports, {} evaluations, f(recommendation) = {:.3g}",
                                 t.iterations.size(), first.used, r.recommendation.squaredNorm())};
}

/// bounds: every candidate of the first run inside the problem's bounds.
CheckResult judge_bounds(const std::string& name, const RunRecord& first) {
  if (first.outside == 0) return CheckResult{true, name, "bounds", "every candidate inside the bounds"};
  return CheckResult{false, name, "bounds",
                     fmt::format("{} of {} candidates outside the problem's bounds", first.outside, first.evaluated)};
}

/// budget: the first run stayed within it and stopped when the objective did.
CheckResult judge_budget(const std::string& name, const RunRecord& first, std::int64_t budget) {
  if (first.evaluated != first.used || first.used > budget) {
    return {false, name, "budget",
            fmt::format("the problem evaluated {} candidates, the objective counted {} of {}", first.evaluated,
                        first.used, budget)};
  }
  if (first.calls_after_stop > kMaxCallsAfterStop) {
    return {false, name, "budget",
            fmt::format("called evaluate {} times after the objective stopped (check objective.stopped())",
                        first.calls_after_stop)};
  }
  return {true, name, "budget", fmt::format("used {} of {} evaluations", first.used, budget)};
}

/// determinism: a second run with the same seeds gives the same bits.
CheckResult optimizer_determinism(const OptimizerCase& o, const RunRecord& first) {
  const RunRecord again = o.run(-1);
  auto differs = [&](const char* what) {
    return CheckResult{false, o.c.name, "determinism",
                       fmt::format("two runs with the same seeds differ in {} (draw only from the Rng streams of "
                                   "the RunContext; keep no global state)",
                                   what)};
  };
  if (!same_bits(first.result.recommendation, again.result.recommendation)) return differs("the recommendation");
  if (!same_bits(first.result.believed, again.result.believed)) return differs("the believed value");
  if (!same_bits(first.result.population, again.result.population)) return differs("the final population");
  if (first.result.iterations != again.result.iterations || first.used != again.used) {
    return differs("iterations or evaluations");
  }
  if (first.trace.evaluations != again.trace.evaluations ||
      !same_bits(Eigen::Map<const Eigen::VectorXd>(first.trace.believed.data(),
                                                   static_cast<Eigen::Index>(first.trace.believed.size())),
                 Eigen::Map<const Eigen::VectorXd>(again.trace.believed.data(),
                                                   static_cast<Eigen::Index>(again.trace.believed.size())))) {
    return differs("the iteration reports");
  }
  return CheckResult{true, o.c.name, "determinism", "same seeds, bit-identical result and trace"};
}

/// failure: a problem failing half-way through ends the run (returned, or a
/// typed error) without the optimizer evaluating on.
CheckResult optimizer_failure(const OptimizerCase& o, const RunRecord& first) {
  const std::string& name = o.c.name;
  // Half-way through the first run: a deterministic optimizer gets there.
  const std::int64_t fail_after = first.used / 2;
  if (fail_after == 0) return CheckResult{true, name, "failure", "not applicable: the run used under 2 evaluations"};
  RunRecord rec;
  try {
    rec = o.run(fail_after);
  } catch (const EvaluationError& e) {
    return CheckResult{true, name, "failure", fmt::format("run failed with a typed error: {}", e.what())};
  }
  if (!rec.failed) {
    return CheckResult{false, name, "failure",
                       fmt::format("the problem was set to fail after {} evaluations but the run never reached it "
                                   "(used {})",
                                   fail_after, rec.used)};
  }
  if (rec.calls_after_stop > kMaxCallsAfterStop) {
    return CheckResult{false, name, "failure",
                       fmt::format("called evaluate {} times after the problem failed (check the EvalStatus or "
                                   "objective.stopped())",
                                   rec.calls_after_stop)};
  }
  return CheckResult{true, name, "failure",
                     fmt::format("returned after the problem failed at {} evaluations", rec.used)};
}

}  // namespace

bool has_mandatory(const Schema& schema) {
  const auto& ps = schema.params();
  return std::any_of(ps.begin(), ps.end(), [](const Param& p) { return p.required; });
}

CheckResult guarded_check(const std::string& component, const std::string& check,
                          const std::function<CheckResult()>& body) {
  try {
    return body();
  } catch (const Error& e) {
    // A plugin failure, rethrown by the host as a typed error: a failed check.
    return {false, component, check, e.what()};
  } catch (const std::exception& e) {
    return {false, component, check, fmt::format("untyped exception reached the host: {}", e.what())};
  } catch (...) {
    return {false, component, check, "unknown exception reached the host"};
  }
}

void check_problem(const Registry& registry, const ComponentInfo& c, const nlohmann::json& params,
                   std::vector<CheckResult>& out) {
  ProblemCase p{registry, c, params, {}, {}, {}, {}};
  out.push_back(guarded_check(c.name, "create", [&] { return problem_create(p); }));
  if (!out.back().passed) return;
  out.push_back(guarded_check(c.name, "info", [&] { return problem_info(p); }));
  if (!out.back().passed) return;

  p.x = candidates(p.info, kBatch);
  p.first.resize(kBatch);
  p.first_true.resize(kBatch);
  out.push_back(guarded_check(c.name, "evaluate", [&] { return problem_evaluate(p); }));
  if (!out.back().passed) return;
  out.push_back(guarded_check(c.name, "batch", [&] { return problem_batch(p); }));
  out.push_back(guarded_check(c.name, "determinism", [&] { return problem_determinism(p); }));
}

void check_noise(const Registry& registry, const ComponentInfo& c, const nlohmann::json& params,
                 std::vector<CheckResult>& out) {
  out.push_back(guarded_check(c.name, "create", [&] {
    registry.create_noise(c.name, params).reset();
    return CheckResult{true, c.name, "create", created_with(c, params)};
  }));
  if (!out.back().passed) return;

  ReferenceSphere reference;
  const ProblemInfo info = reference.info();
  const Eigen::MatrixXd x = candidates(info, 2 * kBatch);
  Eigen::VectorXd clean(x.cols());
  reference.evaluate_true(x, clean);
  // One model instance bound to the reference problem, as a run's stack does.
  auto apply_once = [&](Eigen::VectorXd& values) {
    auto model = registry.create_noise(c.name, params);
    model->bind(info);
    Rng rng(kNoiseSeed);
    values = clean;
    model->apply(x, values, rng);
  };
  Eigen::VectorXd first;
  out.push_back(guarded_check(c.name, "apply", [&] {
    apply_once(first);
    if (auto i = first_non_finite(first); i >= 0) {
      return CheckResult{false, c.name, "apply",
                         fmt::format("observed value {} of {} is {}", i, first.size(), first[i])};
    }
    return CheckResult{true, c.name, "apply",
                       fmt::format("bound to a {}-d sphere, {} finite observed values", info.dimension, first.size())};
  }));
  if (!out.back().passed) return;
  out.push_back(guarded_check(c.name, "determinism", [&] {
    Eigen::VectorXd again;
    apply_once(again);
    if (!same_bits(first, again)) {
      return CheckResult{
          false, c.name, "determinism",
          "a fresh instance with the same seed gave different values (draw only from the Rng handed in)"};
    }
    return CheckResult{true, c.name, "determinism", "same seed, bit-identical observed values"};
  }));
}

void check_optimizer(const Registry& registry, const ComponentInfo& c, const nlohmann::json& params,
                     std::int64_t budget, std::vector<CheckResult>& out) {
  const OptimizerCase o{registry, c, params, budget};
  out.push_back(guarded_check(c.name, "create", [&] {
    registry.create_optimizer(c.name, params).reset();
    return CheckResult{true, c.name, "create", created_with(c, params)};
  }));
  if (!out.back().passed) return;
  out.push_back(guarded_check(c.name, "check", [&] {
    registry.create_optimizer(c.name, params)->check(ReferenceSphere().info());
    return CheckResult{true, c.name, "check", fmt::format("accepts a bounded {}-d sphere", kReferenceDimension)};
  }));
  if (!out.back().passed) return;

  RunRecord first;
  out.push_back(guarded_check(c.name, "run", [&] {
    first = o.run(-1);
    return judge_run(c.name, first);
  }));
  if (!out.back().passed) return;
  out.push_back(judge_bounds(c.name, first));
  out.push_back(judge_budget(c.name, first, budget));
  out.push_back(guarded_check(c.name, "determinism", [&] { return optimizer_determinism(o, first); }));
  out.push_back(guarded_check(c.name, "failure", [&] { return optimizer_failure(o, first); }));
}

}  // namespace noisebench::cli
