#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>

#include <gtest/gtest.h>

#include <limits>

using namespace noisebench;

namespace {

/// f(x) = x_0, counting calls; returns NaN for x_0 == 13.
class Linear final : public Problem {
 public:
  ProblemInfo info() const override {
    ProblemInfo i;
    i.dimension = 1;
    return i;
  }
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng&) override { evaluate_true(x, out); }
  void evaluate_true(const CandidatesRef& x, ValuesRef out) override {
    ++calls;
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      out[j] = x(0, j) == 13 ? std::numeric_limits<double>::quiet_NaN() : x(0, j);
    }
  }
  int calls = 0;
};

/// Multiplies by a factor, then records the order of application.
class Scale final : public NoiseModel {
 public:
  Scale(double k, std::vector<double>* log) : k_(k), log_(log) {}
  void apply(const CandidatesRef&, ValuesRef values, Rng&) override {
    values *= k_;
    log_->push_back(k_);
  }

 private:
  double k_;
  std::vector<double>* log_;
};

class Add final : public NoiseModel {
 public:
  explicit Add(double a) : a_(a) {}
  void apply(const CandidatesRef&, ValuesRef values, Rng&) override { values.array() += a_; }

 private:
  double a_;
};

}  // namespace

TEST(Objective, NeverExceedsTheBudget) {
  Linear p;
  NoiseStack none;
  Rng r1(1), r2(2);
  BudgetedObjective obj(p, p.info(), none, 5, r1, r2);
  Eigen::MatrixXd x(1, 3);
  x << 1, 2, 3;
  Eigen::VectorXd f(3);
  auto r = obj.evaluate(x, f);
  EXPECT_EQ(r.evaluated, 3);
  EXPECT_TRUE(r.ok());
  r = obj.evaluate(x, f);
  EXPECT_EQ(r.evaluated, 2);
  EXPECT_EQ(r.status, EvalStatus::budget_exhausted);
  EXPECT_EQ(f[1], 2.0);
  EXPECT_TRUE(std::isnan(f[2]));
  EXPECT_TRUE(obj.stopped());
  r = obj.evaluate(x, f);
  EXPECT_EQ(r.evaluated, 0);
  EXPECT_EQ(obj.used(), 5);
  EXPECT_EQ(p.calls, 2);
}

TEST(Objective, NonFiniteValuesFailTheRunWithAMessage) {
  Linear p;
  NoiseStack none;
  Rng r1(1), r2(2);
  BudgetedObjective obj(p, p.info(), none, 100, r1, r2);
  Eigen::MatrixXd x(1, 2);
  x << 1, 13;
  Eigen::VectorXd f(2);
  const auto r = obj.evaluate(x, f);
  EXPECT_EQ(r.status, EvalStatus::failed);
  EXPECT_TRUE(obj.failed());
  EXPECT_TRUE(obj.stopped());
  EXPECT_EQ(obj.failure(), "problem returned nan for candidate 1 of the batch");
  EXPECT_EQ(obj.evaluate(x, f).status, EvalStatus::failed);
}

TEST(Objective, WrongBatchShapeFails) {
  Linear p;
  NoiseStack none;
  Rng r1(1), r2(2);
  BudgetedObjective obj(p, p.info(), none, 100, r1, r2);
  Eigen::MatrixXd x(2, 2);
  Eigen::VectorXd f(2);
  EXPECT_EQ(obj.evaluate(x, f).status, EvalStatus::failed);
  EXPECT_NE(obj.failure().find("the problem has dimension 1"), std::string::npos);
}

TEST(NoiseStack, AppliesLayersInOrderAndLeavesTheTrueValueAlone) {
  Linear p;
  std::vector<double> log;
  NoiseStack stack;
  stack.push(std::make_unique<Scale>(2.0, &log), "x2", p.info());
  stack.push(std::make_unique<Add>(1.0), "+1", p.info());
  stack.push(std::make_unique<Scale>(3.0, &log), "x3", p.info());
  Rng r1(1), r2(2);
  BudgetedObjective obj(p, p.info(), stack, 100, r1, r2);
  Eigen::MatrixXd x(1, 1);
  x << 5;
  Eigen::VectorXd f(1);
  obj.evaluate(x, f);
  EXPECT_EQ(f[0], (5 * 2 + 1) * 3);
  EXPECT_EQ(log, (std::vector<double>{2.0, 3.0}));
  Eigen::VectorXd t(1);
  p.evaluate_true(x, t);
  EXPECT_EQ(t[0], 5);
}
