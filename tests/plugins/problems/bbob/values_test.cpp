// Values of every bbob and bbob-noisy (noise-free) function against COCO's own
// C code (coco_reference.txt says which file and revision), directly and
// through the plugin loader.
#include "bbob.hpp"
#include "test_support.hpp"

#include <noisebench/problem.hpp>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Case {
  int function, instance, dimension;
  double f_opt;
  double values[5];
};

std::vector<Case> reference() {
  std::vector<Case> out;
  std::ifstream in(BBOB_REFERENCE_FILE);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    Case c{};
    s >> c.function >> c.instance >> c.dimension >> c.f_opt;
    for (double& v : c.values) s >> v;
    if (s.fail()) ADD_FAILURE() << "bad reference line: " << line;
    out.push_back(c);
  }
  return out;
}

/// The five points of coco_reference.txt, as columns.
Eigen::MatrixXd points(const Case& c, const Eigen::VectorXd& x_opt) {
  Eigen::MatrixXd x(c.dimension, 5);
  for (int j = 0; j < c.dimension; ++j) {
    const double jj = j;
    x(j, 0) = x_opt[j];
    x(j, 1) = x_opt[j] + 0.01 * std::sin(1.3 * jj + 0.7);
    for (int k = 2; k <= 3; ++k) x(j, k) = 4.5 * std::sin(2.1 * jj + 1.7 * k + 0.37 * c.function + 0.11 * c.instance);
    x(j, 4) = 6.5 * std::sin(1.1 * jj + 0.5 + 0.07 * c.function);
  }
  return x;
}

std::string name_of(const Case& c) { return fmt::format("f{} i{} d{}", c.function, c.instance, c.dimension); }

void expect_coco(double got, double want, const std::string& what) {
  const double err = std::abs(got - want);
  EXPECT_TRUE(err <= 1e-10 * std::abs(want) || err <= 1e-12) << what << ": got " << got << ", COCO " << want;
}

TEST(BbobValues, ReferenceCoversEveryFunctionThreeInstancesAndDimensions2_10_40) {
  const auto cases = reference();
  EXPECT_EQ(cases.size(), 54u * 3u * 3u);
  std::set<int> functions, instances, dims;
  for (const auto& c : cases) {
    functions.insert(c.function);
    instances.insert(c.instance);
    dims.insert(c.dimension);
  }
  EXPECT_EQ(functions.size(), 54u);
  EXPECT_EQ(*functions.begin(), 1);
  EXPECT_EQ(*functions.rbegin(), 130);
  EXPECT_EQ(instances.size(), 3u);
  EXPECT_EQ(dims, (std::set<int>{2, 10, 40}));
}

TEST(BbobValues, EqualCocosAtFivePointsIncludingXopt) {
  for (const auto& c : reference()) {
    const noisebench::bbob::Function f(c.function, c.instance, c.dimension);
    EXPECT_EQ(f.f_opt(), c.f_opt) << name_of(c);
    const Eigen::MatrixXd x = points(c, f.x_opt());
    for (int k = 0; k < 5; ++k)
      expect_coco(f.value(x.col(k).data()), c.values[k], name_of(c) + " point " + std::to_string(k));
    // x_opt gives f_opt.
    EXPECT_NEAR(f.value(x.col(0).data()), c.f_opt, 1e-12 * std::max(1.0, std::abs(c.f_opt))) << name_of(c);
  }
}

TEST(BbobValues, ThePluginGivesTheSameValuesThroughTheLoader) {
  const auto& reg = noisebench::test::bundled();
  noisebench::Rng rng(1);
  for (const auto& c : reference()) {
    const bool noisy = c.function > 100;
    auto p = reg.make_problem(noisy ? "bbob_noisy" : "bbob",
                              {{"function", c.function}, {"instance", c.instance}, {"dimension", c.dimension}});
    const noisebench::ProblemInfo info = p->info();
    ASSERT_EQ(info.dimension, c.dimension);
    EXPECT_EQ(info.sense, noisebench::Sense::minimize);
    EXPECT_FALSE(info.bounds.has_value());
    ASSERT_TRUE(info.init_box.has_value());
    EXPECT_EQ(info.init_box->lower.minCoeff(), -5.0);
    EXPECT_EQ(info.init_box->upper.maxCoeff(), 5.0);
    EXPECT_EQ(info.optimum, c.f_opt);
    EXPECT_TRUE(info.has_true_value);
    EXPECT_EQ(info.stochastic, noisy);
    const noisebench::bbob::Function f(c.function, c.instance, c.dimension);
    const Eigen::MatrixXd x = points(c, f.x_opt());
    Eigen::VectorXd v(5);
    p->evaluate_true(x, v);
    for (int k = 0; k < 5; ++k) expect_coco(v[k], c.values[k], name_of(c) + " via plugin, point " + std::to_string(k));
    if (!noisy) {
      Eigen::VectorXd w(5);
      p->evaluate(x, w, rng);
      EXPECT_EQ(v, w) << name_of(c) << ": bbob is noise-free";
    }
  }
}

TEST(BbobValues, XoptGivesFoptBeyondCocosDimensions) {
  // D = 70: past COCO's own limit of 44 for rotated functions, and past 64,
  // where f9's and f19's scale max(1, sqrt(D)/8) exceeds 1.
  for (int id = 1; id <= 130; id = id == 24 ? 101 : id + 1) {
    const noisebench::bbob::Function f(id, 2, 70);
    EXPECT_NEAR(f.value(f.x_opt().data()), f.f_opt(), 1e-9 * std::max(1.0, std::abs(f.f_opt()))) << "f" << id;
  }
}

TEST(BbobValues, NoisyCoresShareTheirBbobInstance) {
  // f101 is f1's instance (same x_opt and f_opt); f116 is f10 with conditioning 1e4.
  const noisebench::bbob::Function f1(1, 3, 10), f101(101, 3, 10), f10(10, 3, 10), f116(116, 3, 10);
  EXPECT_EQ(f1.x_opt(), f101.x_opt());
  EXPECT_EQ(f1.f_opt(), f101.f_opt());
  EXPECT_EQ(f10.x_opt(), f116.x_opt());
  const Eigen::VectorXd x = Eigen::VectorXd::Constant(10, 1.5);
  EXPECT_EQ(f1.value(x.data()), f101.value(x.data()));
  EXPECT_NE(f10.value(x.data()), f116.value(x.data()));
}

}  // namespace
