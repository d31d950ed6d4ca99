#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>

#include <gtest/gtest.h>

#include <iterator>
#include <limits>

using namespace noisebench;

namespace {

/// The facts of the one-dimensional problems below.
ProblemInfo one_dimensional() {
  ProblemInfo i;
  i.dimension = 1;
  return i;
}

/// f(x) = x_0, counting calls; returns NaN for x_0 == 13.
class Linear final : public Problem {
 public:
  ProblemInfo info() const override { return one_dimensional(); }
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

namespace {

/// Writes only the first value of each batch: breaks the Problem contract.
class WritesFirstOnly final : public Problem {
 public:
  ProblemInfo info() const override { return one_dimensional(); }
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng&) override {
    if (x.cols() > 0) out[0] = x(0, 0);
  }
};

/// Adds infinity to the last value.
class LastInfinite final : public NoiseModel {
 public:
  void apply(const CandidatesRef&, ValuesRef values, Rng&) override {
    values[values.size() - 1] += std::numeric_limits<double>::infinity();
  }
};

}  // namespace

TEST(Objective, AnEntryTheProblemLeavesUnwrittenFailsTheRun) {
  WritesFirstOnly p;
  NoiseStack none;
  Rng r1(1), r2(2);
  BudgetedObjective obj(p, p.info(), none, 100, r1, r2);
  Eigen::MatrixXd x(1, 3);
  x << 1, 2, 3;
  Eigen::VectorXd f = Eigen::VectorXd::Constant(3, 7.0);  // stale values the optimizer's buffer held
  const auto r = obj.evaluate(x, f);
  EXPECT_EQ(r.status, EvalStatus::failed);
  EXPECT_EQ(obj.failure(), "problem returned nan for candidate 1 of the batch");
  EXPECT_TRUE(f.array().isNaN().all());
  EXPECT_EQ(obj.used(), 0);
}

TEST(Objective, ABatchWithinTheBudgetIsEvaluatedInPlaceAndCounted) {
  Linear p;
  NoiseStack none;
  Rng r1(1), r2(2);
  BudgetedObjective obj(p, p.info(), none, 4, r1, r2);
  // A view into a larger matrix (an optimizer's population, one column per call).
  Eigen::MatrixXd pop(1, 4);
  pop << 4, 3, 2, 1;
  Eigen::VectorXd f(4);
  for (Eigen::Index j = 0; j < 4; ++j) {
    const auto r = obj.evaluate(pop.col(j), f.segment(j, 1));
    EXPECT_EQ(r.evaluated, 1);
    EXPECT_TRUE(r.ok());
  }
  EXPECT_EQ(f, (Eigen::VectorXd(4) << 4, 3, 2, 1).finished());
  EXPECT_EQ(obj.used(), 4);
  EXPECT_EQ(obj.batches(), 4);
  Eigen::VectorXd g(1);
  EXPECT_EQ(obj.evaluate(pop.col(0), g).status, EvalStatus::budget_exhausted);
  EXPECT_TRUE(std::isnan(g[0]));
  EXPECT_EQ(p.calls, 4);
}

TEST(Objective, ANonFiniteNoiseValueNamesTheLayer) {
  Linear p;
  NoiseStack stack;
  stack.push(std::make_unique<Add>(1.0), "plus_one", p.info());
  stack.push(std::make_unique<LastInfinite>(), "spike", p.info());
  Rng r1(1), r2(2);
  BudgetedObjective obj(p, p.info(), stack, 100, r1, r2);
  Eigen::MatrixXd x(1, 2);
  x << 1, 2;
  Eigen::VectorXd f(2);
  EXPECT_EQ(obj.evaluate(x, f).status, EvalStatus::failed);
  EXPECT_EQ(obj.failure(), "noise 'spike' returned inf for candidate 1 of the batch");
  EXPECT_TRUE(f.array().isNaN().all());
}

TEST(CheckFinite, PassesFiniteValuesAndNamesTheFirstBadOne) {
  Eigen::VectorXd v(3);
  v << 1, 2, 3;
  EXPECT_NO_THROW(check_finite(v, "who"));
  v[1] = -std::numeric_limits<double>::infinity();
  v[2] = std::numeric_limits<double>::quiet_NaN();
  try {
    check_finite(v, std::string("problem (assessment)"));
    FAIL() << "no exception";
  } catch (const EvaluationError& e) {
    EXPECT_STREQ(e.what(), "problem (assessment) returned -inf for candidate 1 of the batch");
  }
}

// The check tests the exponent bits of every value: the extremes of the
// finite doubles pass, and one NaN or infinity of either sign fails it
// wherever it sits, in batches of every length around the vector widths.
TEST(CheckFinite, AllFiniteOnTheBitsAtEveryPositionAndLength) {
  using limits = std::numeric_limits<double>;
  const double finite[] = {
      0.0, -0.0, 1.0, -1.0, limits::max(), -limits::max(), limits::min(), limits::denorm_min(), -limits::denorm_min()};
  const double bad[] = {limits::quiet_NaN(), -limits::quiet_NaN(), limits::signaling_NaN(), limits::infinity(),
                        -limits::infinity()};
  for (Eigen::Index n = 0; n <= 19; ++n) {
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = finite[i % std::size(finite)];
    EXPECT_TRUE(all_finite(v)) << "n " << n;
    for (Eigen::Index at = 0; at < n; ++at) {
      for (const double b : bad) {
        Eigen::VectorXd w = v;
        w[at] = b;
        EXPECT_FALSE(all_finite(w)) << "n " << n << ", " << b << " at " << at;
      }
    }
  }
}

namespace {

/// Publishes a graph over each batch (column 0 linked to the last), or
/// throws, counting the times it is asked; its noise-free evaluation
/// changes what it would publish next, as a simulator's may.
class Graphing final : public Problem {
 public:
  ProblemInfo info() const override { return one_dimensional(); }
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng&) override {
    for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = x(0, j);
    nodes = static_cast<std::size_t>(x.cols());
  }
  void evaluate_true(const CandidatesRef& x, ValuesRef out) override {
    for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = x(0, j);
    nodes = 1;
  }
  bool neighbourhood(NeighbourhoodGraph& out) const override {
    ++asked;
    if (fail) throw EvaluationError("no graph today");
    out.reset(nodes);
    if (nodes > 1) out.connect(0, nodes - 1);
    return true;
  }
  std::size_t nodes = 0;
  mutable int asked = 0;
  bool fail = false;
};

}  // namespace

TEST(Objective, TheGraphIsAskedForOnlyWhenWantedAndIsTheLatestBatchs) {
  Graphing p;
  NoiseStack none;
  Rng r1(1), r2(2);
  BudgetedObjective obj(p, p.info(), none, 100, r1, r2);
  Eigen::MatrixXd x = Eigen::MatrixXd::Constant(1, 4, 1.0);
  Eigen::VectorXd f(4);
  // Batches nobody asks about cost the problem no call.
  ASSERT_TRUE(obj.evaluate(x, f).ok());
  ASSERT_TRUE(obj.evaluate(x, f).ok());
  EXPECT_EQ(p.asked, 0);
  const NeighbourhoodGraph* g = obj.neighbourhood();
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->size(), 4u);
  EXPECT_EQ(g->edge_count(), 1u);
  // Asked once per batch, however often the optimizer looks.
  EXPECT_EQ(obj.neighbourhood(), g);
  EXPECT_EQ(p.asked, 1);
  // The trace's noise-free evaluation comes after settle(): the graph stays
  // the batch's, not the one the problem would publish after it.
  ASSERT_TRUE(obj.evaluate(x.leftCols(3), f.head(3)).ok());
  obj.settle();
  EXPECT_EQ(p.asked, 2);
  Eigen::VectorXd t(1);
  p.evaluate_true(x.leftCols(1), t);
  ASSERT_NE(obj.neighbourhood(), nullptr);
  EXPECT_EQ(obj.neighbourhood()->size(), 3u);
  EXPECT_EQ(p.asked, 2);
}

TEST(Objective, AGraphThatThrowsFailsTheRunWithItsMessage) {
  Graphing p;
  p.fail = true;
  NoiseStack none;
  Rng r1(1), r2(2);
  BudgetedObjective obj(p, p.info(), none, 100, r1, r2);
  Eigen::MatrixXd x = Eigen::MatrixXd::Constant(1, 2, 1.0);
  Eigen::VectorXd f(2);
  ASSERT_TRUE(obj.evaluate(x, f).ok());
  EXPECT_EQ(obj.neighbourhood(), nullptr);
  EXPECT_TRUE(obj.failed());
  EXPECT_EQ(obj.failure(), "no graph today");
  EXPECT_TRUE(obj.stopped());
  const EvalResult r = obj.evaluate(x, f);
  EXPECT_EQ(r.status, EvalStatus::failed);
  EXPECT_EQ(r.evaluated, 0);
  EXPECT_EQ(obj.used(), 2);
}
