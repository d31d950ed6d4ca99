// The objective over plugin components calls their ports straight
// (BudgetedObjective::calls_ports). These tests run each case twice: once over
// the Registry's components as they are, and once with each component behind
// a forwarder built in the test, which makes the objective take the path
// through the components' interfaces. Both must give the same values, counts,
// statuses and failure messages.
#include <noisebench/evaluation.hpp>
#include <noisebench/loader.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "test_support.hpp"

using namespace noisebench;
namespace fs = std::filesystem;

namespace {

/// The bundled plugins and the error_kinds and faulty fixtures.
const Registry& registry() {
  static const std::unique_ptr<Registry> reg = [] {
    auto r = std::make_unique<Registry>();
    r->load_directory(NOISEBENCH_TEST_PLUGIN_DIR);
    for (const char* name : {"error_kinds", "faulty"}) {
      r->load_library(fs::path(NOISEBENCH_TEST_FIXTURE_DIR) / name / ("lib" + std::string(name) + ".so"));
    }
    return r;
  }();
  return *reg;
}

/// A problem that is not the Registry's wrapper: passes every call on.
class ForwardProblem final : public Problem {
 public:
  explicit ForwardProblem(std::unique_ptr<Problem> inner) : inner_(std::move(inner)) {}
  ProblemInfo info() const override { return inner_->info(); }
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng& rng) override { inner_->evaluate(x, out, rng); }
  void evaluate_true(const CandidatesRef& x, ValuesRef out) override { inner_->evaluate_true(x, out); }

 private:
  std::unique_ptr<Problem> inner_;
};

/// A noise model that is not the Registry's wrapper: passes every call on.
class ForwardNoise final : public NoiseModel {
 public:
  explicit ForwardNoise(std::unique_ptr<NoiseModel> inner) : inner_(std::move(inner)) {}
  void bind(const ProblemInfo& info) override { inner_->bind(info); }
  void apply(const CandidatesRef& x, ValuesRef values, Rng& rng) override { inner_->apply(x, values, rng); }

 private:
  std::unique_ptr<NoiseModel> inner_;
};

struct Component {
  std::string name;
  nlohmann::json params;
};

/// One problem and its noise layers behind a BudgetedObjective, either as
/// the Registry made them (ports) or each behind a forwarder (interfaces).
class Setup {
 public:
  Setup(const Component& problem, const std::vector<Component>& layers, std::int64_t budget, bool ports)
      : problem_(registry().make_problem(problem.name, problem.params)),
        info_(problem_->info()),
        problem_rng_(11),
        noise_rng_(12) {
    if (!ports) problem_ = std::make_unique<ForwardProblem>(std::move(problem_));
    for (const auto& layer : layers) {
      std::unique_ptr<NoiseModel> model = registry().make_noise(layer.name, layer.params);
      if (!ports) model = std::make_unique<ForwardNoise>(std::move(model));
      noise_.push(std::move(model), layer.name + "#" + std::to_string(noise_.size()), info_);
    }
    objective_ = std::make_unique<BudgetedObjective>(*problem_, info_, noise_, budget, problem_rng_, noise_rng_);
  }
  BudgetedObjective& objective() { return *objective_; }
  int dimension() const { return info_.dimension; }

 private:
  std::unique_ptr<Problem> problem_;
  ProblemInfo info_;
  NoiseStack noise_;
  Rng problem_rng_, noise_rng_;
  std::unique_ptr<BudgetedObjective> objective_;
};

/// What a sequence of batches gave: every status, count and value.
struct Outcome {
  std::vector<EvalResult> results;
  std::vector<std::vector<double>> values;
  std::int64_t used = 0;
  std::int64_t batches = 0;
  bool failed = false;
  std::string failure;
  bool calls_ports = false;
};

/// Batches of `batch` points (the same points for both paths) until the
/// objective stops, plus one more call after that.
Outcome run(const Component& problem, const std::vector<Component>& layers, std::int64_t budget, Eigen::Index batch,
            bool ports) {
  Setup setup(problem, layers, budget, ports);
  BudgetedObjective& objective = setup.objective();
  Outcome o;
  o.calls_ports = objective.calls_ports();
  Rng points(7);
  for (int call = 0; call < 8; ++call) {
    const bool last = objective.stopped();
    Eigen::MatrixXd x(setup.dimension(), batch);
    for (Eigen::Index j = 0; j < x.size(); ++j) x.data()[j] = points.uniform(-1.0, 1.0);
    Eigen::VectorXd out = Eigen::VectorXd::Constant(batch, 42.0);
    o.results.push_back(objective.evaluate(x, out));
    o.values.emplace_back(out.data(), out.data() + out.size());
    if (last) break;
  }
  o.used = objective.used();
  o.batches = objective.batches();
  o.failed = objective.failed();
  o.failure = objective.failure();
  return o;
}

/// Same bits, NaN equal to NaN.
bool same(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  }
  return true;
}

/// Runs both paths, checks they took the paths they should and agree, and
/// returns the ports' outcome for the case's own expectations.
Outcome both(const Component& problem, const std::vector<Component>& layers, std::int64_t budget, Eigen::Index batch) {
  const Outcome ports = run(problem, layers, budget, batch, true);
  const Outcome interfaces = run(problem, layers, budget, batch, false);
  EXPECT_TRUE(ports.calls_ports);
  EXPECT_FALSE(interfaces.calls_ports);
  EXPECT_EQ(ports.results.size(), interfaces.results.size());
  for (std::size_t k = 0; k < std::min(ports.results.size(), interfaces.results.size()); ++k) {
    EXPECT_EQ(ports.results[k].evaluated, interfaces.results[k].evaluated) << "call " << k;
    EXPECT_EQ(ports.results[k].status, interfaces.results[k].status) << "call " << k;
    EXPECT_TRUE(same(ports.values[k], interfaces.values[k])) << "call " << k;
  }
  EXPECT_EQ(ports.used, interfaces.used);
  EXPECT_EQ(ports.batches, interfaces.batches);
  EXPECT_EQ(ports.failed, interfaces.failed);
  EXPECT_EQ(ports.failure, interfaces.failure);
  return ports;
}

nlohmann::json throwing(const char* kind, const char* where) { return {{"throw", kind}, {"where", where}}; }

bool all_nan(const std::vector<double>& v) {
  for (double d : v) {
    if (!std::isnan(d)) return false;
  }
  return !v.empty();
}

}  // namespace

TEST(ObjectivePorts, SameValuesAndCountsUpToAndPastTheBudget) {
  const Component sphere{"sphere", {{"dimension", 5}}};
  const std::vector<Component> layers = {{"gaussian", {{"sigma", 0.5}}}, {"multiplicative", {{"sigma", 0.1}}}};
  // 50 evaluations in batches of 20: two whole batches, one of 10 and 10
  // NaN, then nothing.
  const Outcome o = both(sphere, layers, 50, 20);
  ASSERT_EQ(o.results.size(), 4U);
  EXPECT_EQ(o.results[0].status, EvalStatus::ok);
  EXPECT_EQ(o.results[2].evaluated, 10);
  EXPECT_EQ(o.results[2].status, EvalStatus::budget_exhausted);
  EXPECT_TRUE(std::isfinite(o.values[2][9]));
  EXPECT_TRUE(std::isnan(o.values[2][10]));
  EXPECT_EQ(o.results[3].evaluated, 0);
  EXPECT_TRUE(all_nan(o.values[3]));
  EXPECT_EQ(o.used, 50);
  EXPECT_EQ(o.batches, 3);
  EXPECT_FALSE(o.failed);
  // Noise was applied: the values are not the noise-free sphere's.
  const Outcome plain = both(sphere, {}, 50, 20);
  EXPECT_FALSE(same(o.values[0], plain.values[0]));
  // One point per call takes the same path.
  both(sphere, layers, 3, 1);
}

TEST(ObjectivePorts, AProblemThatThrowsFailsTheRunWithTheWrappersMessage) {
  for (const char* kind : {"evaluation", "parameter", "other"}) {
    const Outcome o = both({"error_kinds_problem", throwing(kind, "evaluate")}, {}, 100, 4);
    EXPECT_EQ(o.failure, std::string("problem 'error_kinds_problem': evaluate failed: thrown in evaluate as ") + kind);
    ASSERT_EQ(o.results.size(), 2U);
    EXPECT_EQ(o.results[0].status, EvalStatus::failed);
    EXPECT_TRUE(all_nan(o.values[0]));
    EXPECT_EQ(o.results[1].status, EvalStatus::failed);
    EXPECT_EQ(o.used, 0);
  }
}

TEST(ObjectivePorts, ANotFiniteProblemValueNamesTheProblemAndTheCandidate) {
  // faulty in mode "nan" returns NaN for the first candidate after `after`
  // evaluations: the second batch of 4 here, also as the last, partial one.
  for (const std::int64_t budget : {100, 6}) {
    const Outcome o = both({"faulty", {{"mode", "nan"}, {"after", 4}}}, {{"gaussian", {{"sigma", 1.0}}}}, budget, 4);
    EXPECT_EQ(o.failure, "problem returned nan for candidate 0 of the batch") << budget;
    ASSERT_EQ(o.results.size(), 3U);
    EXPECT_EQ(o.results[0].status, EvalStatus::ok);
    EXPECT_EQ(o.results[1].status, EvalStatus::failed);
    EXPECT_TRUE(all_nan(o.values[1]));
    EXPECT_EQ(o.used, 4);
  }
}

TEST(ObjectivePorts, ANoiseLayerThatThrowsOrOverflowsIsTheOneNamed) {
  const Component sphere{"sphere", {{"dimension", 3}}};
  const Component quiet{"gaussian", {{"sigma", 0.0}}};
  // The second layer throws: the message is its wrapper's.
  {
    const Outcome o = both(sphere, {quiet, {"error_kinds_noise", throwing("other", "apply")}}, 100, 4);
    EXPECT_EQ(o.failure, "noise 'error_kinds_noise': apply failed: thrown in apply as other");
    EXPECT_EQ(o.results[0].status, EvalStatus::failed);
  }
  // The third layer's sigma makes a value infinite: the message names it by
  // its label (the plugin's name and its place in the stack).
  {
    const Outcome o = both(sphere, {quiet, quiet, {"gaussian", {{"sigma", 1e308}}}}, 1000, 20);
    EXPECT_EQ(o.failure.rfind("noise 'gaussian#2' returned ", 0), 0U) << o.failure;
    EXPECT_NE(o.failure.find("inf for candidate "), std::string::npos) << o.failure;
    EXPECT_TRUE(o.failed);
  }
}
