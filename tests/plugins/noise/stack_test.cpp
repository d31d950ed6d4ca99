// Noise stacks (core's NoiseStack and BudgetedObjective) with these models:
// layers apply in order, and the problem's noise-free value is never touched.
#include <noisebench/evaluation.hpp>

#include "noise_support.hpp"

using namespace noise_test;
using nlohmann::json;

namespace {

noisebench::NoiseStack stack_of(const std::vector<std::pair<std::string, json>>& layers,
                                const noisebench::ProblemInfo& problem) {
  noisebench::NoiseStack s;
  for (const auto& [name, params] : layers) s.push(registry().make_noise(name, params), name, problem);
  return s;
}

TEST(NoiseStack, AppliesLayersInOrder) {
  // Two deterministic layers that do not commute: "replace by 100" and "+ 10".
  const auto problem = info(2, 0.0);
  const json replace{{"p", 1.0}, {"value", 100.0}};
  const json shift{{"level", "custom"}, {"alpha", 0.01}, {"p", 0.0}};  // + 1000 * 0.01 + 1.01e-8
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(2, 3);
  noisebench::Rng rng(1);

  auto outlier_then_shift = stack_of({{"outlier", replace}, {"coco_cauchy", shift}}, problem);
  Eigen::VectorXd a = Eigen::VectorXd::Constant(3, 5.0);
  outlier_then_shift.apply(x, a, rng);
  EXPECT_TRUE((a.array() == 100.0 + 10.0 + 1.01e-8).all()) << a.transpose();

  auto shift_then_outlier = stack_of({{"coco_cauchy", shift}, {"outlier", replace}}, problem);
  Eigen::VectorXd b = Eigen::VectorXd::Constant(3, 5.0);
  shift_then_outlier.apply(x, b, rng);
  EXPECT_TRUE((b.array() == 100.0).all()) << b.transpose();
}

TEST(NoiseStack, RandomLayersShareTheStreamInOrder) {
  // gaussian then outlier equals applying the two models one after the other
  // with the same stream.
  const auto problem = info(2, 0.0);
  auto stack = stack_of({{"gaussian", {{"sigma", 1.0}}}, {"outlier", {{"p", 0.1}}}}, problem);
  auto g = make("gaussian", {{"sigma", 1.0}}, problem);
  auto o = make("outlier", {{"p", 0.1}}, problem);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(2, 500);
  Eigen::VectorXd s = Eigen::VectorXd::Constant(500, 3.0), m = s;
  noisebench::Rng r1(99), r2(99);
  stack.apply(x, s, r1);
  g->apply(x, m, r2);
  o->apply(x, m, r2);
  EXPECT_EQ(s, m);
  EXPECT_NEAR(fraction(s, [](double y) { return y == 1e6; }), 0.1, 0.05);
}

TEST(BudgetedObjective, NoiseNeverAltersTheNoiseFreeValue) {
  auto sphere = registry().make_problem("sphere", {{"dimension", 3}, {"lower", -5.0}, {"upper", 5.0}});
  const auto problem = sphere->info();
  auto stack = stack_of({{"gaussian", {{"sigma", 1.0}}}, {"outlier", {{"p", 0.5}}}}, problem);
  noisebench::Rng problem_rng(1), noise_rng(2);
  noisebench::BudgetedObjective objective(*sphere, problem, stack, 100, problem_rng, noise_rng);

  Eigen::MatrixXd x(3, 4);
  x << 1, 0, -2, 0.5,  //
      0, 1, 1, 0.5,    //
      0, 0, 3, 0.5;
  const Eigen::MatrixXd x_before = x;
  Eigen::VectorXd truth(4);
  sphere->evaluate_true(x, truth);
  const Eigen::VectorXd truth_before = truth;

  Eigen::VectorXd observed(4);
  for (int round = 0; round < 5; ++round) {
    ASSERT_TRUE(objective.evaluate(x, observed).ok());
    EXPECT_NE(observed, truth) << "noise must reach the optimizer";
  }
  EXPECT_EQ(objective.used(), 20);
  EXPECT_EQ(x, x_before);
  sphere->evaluate_true(x, truth);
  EXPECT_EQ(truth, truth_before);
  EXPECT_DOUBLE_EQ(truth_before[0], 1.0);
}

TEST(BudgetedObjective, ANonFiniteNoisyValueFailsTheEvaluationNamingTheLayer) {
  // Multiplicative noise of sigma 1e300 on a value of 1e300 overflows.
  auto sphere = registry().make_problem("sphere", {{"dimension", 1}, {"lower", -1e300}, {"upper", 1e300}});
  const auto problem = sphere->info();
  auto stack = stack_of({{"multiplicative", {{"sigma", 1e300}}}}, problem);
  noisebench::Rng problem_rng(1), noise_rng(2);
  noisebench::BudgetedObjective objective(*sphere, problem, stack, 10, problem_rng, noise_rng);
  Eigen::MatrixXd x = Eigen::MatrixXd::Constant(1, 1, 1e150);
  Eigen::VectorXd out(1);
  const auto r = objective.evaluate(x, out);
  EXPECT_EQ(r.status, noisebench::EvalStatus::failed);
  EXPECT_NE(objective.failure().find("noise 'multiplicative'"), std::string::npos) << objective.failure();
}

}  // namespace
