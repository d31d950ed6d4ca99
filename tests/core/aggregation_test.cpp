#include <noisebench/aggregation.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using noisebench::Accumulator;
using noisebench::Aggregation;
using noisebench::ParameterError;
using noisebench::Sense;

namespace {

double agg_of(const Aggregation& a, std::initializer_list<double> vs, Sense sense = Sense::minimize) {
  Accumulator acc(a);
  for (double v : vs) acc.add(v);
  return acc.value(sense);
}

}  // namespace

TEST(Aggregation, WorstAndBestFollowTheSense) {
  EXPECT_EQ(agg_of(Aggregation::worst(), {3, 5, 1}, Sense::minimize), 5);
  EXPECT_EQ(agg_of(Aggregation::worst(), {3, 5, 1}, Sense::maximize), 1);
  EXPECT_EQ(agg_of(Aggregation::best(), {3, 5, 1}, Sense::minimize), 1);
  EXPECT_EQ(agg_of(Aggregation::best(), {3, 5, 1}, Sense::maximize), 5);
}

TEST(Aggregation, MeanAndMedian) {
  EXPECT_DOUBLE_EQ(agg_of(Aggregation::mean(), {1, 2, 6}), 3.0);
  EXPECT_DOUBLE_EQ(agg_of(Aggregation::median(), {5, 1, 9}), 5.0);
  EXPECT_DOUBLE_EQ(agg_of(Aggregation::median(), {4, 1, 9, 2}), 3.0);
  EXPECT_DOUBLE_EQ(agg_of(Aggregation::median(), {-7}), -7.0);
}

TEST(Aggregation, PowerMeans) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(agg_of(Aggregation::power(1.0), {1, 2, 6}), 3.0);
  EXPECT_NEAR(agg_of(Aggregation::power(0.0), {1, 4, 16}), 4.0, 1e-12);         // geometric
  EXPECT_NEAR(agg_of(Aggregation::power(-1.0), {1, 2, 4}), 3.0 / 1.75, 1e-12);  // harmonic
  EXPECT_NEAR(agg_of(Aggregation::power(2.0), {1, 7}), 5.0, 1e-12);             // quadratic
  EXPECT_EQ(agg_of(Aggregation::power(-inf), {3, 2, 8}), 2.0);
  EXPECT_EQ(agg_of(Aggregation::power(inf), {3, 2, 8}), 8.0);
}

TEST(Aggregation, PowerMeanRefusesNonPositiveValues) {
  Accumulator acc(Aggregation::power(2.0));
  try {
    acc.add(-1.5);
    FAIL() << "expected ParameterError";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("defined for positive values only, got -1.5"), std::string::npos) << e.what();
  }
  Accumulator geometric(Aggregation::power(0.0));
  EXPECT_THROW(geometric.add(0.0), ParameterError);
}

TEST(Aggregation, ResetStartsAFreshHistory) {
  Accumulator acc(Aggregation::worst());
  acc.add(10);
  acc.add(20);
  acc.reset();
  acc.add(1);
  EXPECT_EQ(acc.count(), 1);
  EXPECT_EQ(acc.value(Sense::minimize), 1);
  EXPECT_EQ(acc.aggregation().kind(), Aggregation::Kind::worst);
  EXPECT_TRUE(std::isnan(Accumulator(Aggregation::worst()).value(Sense::minimize)));
}

// The median read between additions (as the optimizers do after every
// re-evaluation) is the median of what was added so far, and reading it
// changes nothing: a const Accumulator gives the same value twice.
TEST(Aggregation, MedianReadsBetweenAdditions) {
  Accumulator acc(Aggregation::median());
  acc.reserve(8);
  const double values[] = {7, -2, 7, 3, 11, 0.5, -9, 4};
  const double medians[] = {7, 2.5, 7, 5, 7, 5, 3, 3.5};
  for (std::size_t i = 0; i < std::size(values); ++i) {
    acc.add(values[i]);
    const Accumulator& read = acc;
    EXPECT_EQ(read.value(Sense::minimize), medians[i]) << "after " << i + 1 << " values";
    EXPECT_EQ(read.value(Sense::maximize), medians[i]);
  }
}

TEST(Aggregation, ParseAndName) {
  EXPECT_EQ(Aggregation::parse("worst").kind(), Aggregation::Kind::worst);
  EXPECT_EQ(Aggregation::parse("median").kind(), Aggregation::Kind::median);
  EXPECT_EQ(Aggregation::parse(nlohmann::json{{"power", -2}}).exponent(), -2.0);
  EXPECT_EQ(Aggregation::parse(nlohmann::json{{"power", "-inf"}}).name(), "power(-inf)");
  EXPECT_EQ(Aggregation::parse(Aggregation::power(0.5).to_json()).exponent(), 0.5);
  try {
    Aggregation::parse("wrost");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'worst'?"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Aggregation::parse(nlohmann::json{{"power", "x"}}), ParameterError);
  EXPECT_THROW(Aggregation::parse(3), ParameterError);
}

TEST(Aggregation, CombineEqualsRunningState) {
  Eigen::VectorXd v(5);
  v << 3, 1, 4, 1, 5;
  EXPECT_DOUBLE_EQ(Aggregation::mean().combine(v, Sense::minimize), 2.8);
  EXPECT_DOUBLE_EQ(Aggregation::median().combine(v, Sense::minimize), 3.0);
  EXPECT_DOUBLE_EQ(Aggregation::worst().combine(v, Sense::maximize), 1.0);
}
