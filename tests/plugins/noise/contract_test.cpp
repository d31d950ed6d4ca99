// The NoiseModel contract for every model of the library: disabled models
// return f exactly and draw nothing, results depend only on the seed, and
// every invalid parameter is refused with its message.
#include <noisebench/error.hpp>

#include "noise_support.hpp"

using namespace noise_test;
using nlohmann::json;

namespace {

struct Disabled {
  const char* name;
  json params;
};

std::vector<Disabled> disabled_models() {
  return {
      {"gaussian", {{"sigma", 0.0}}},
      {"multiplicative", {{"sigma", 0.0}}},
      {"coco_gaussian", {{"level", "custom"}, {"beta", 0.0}}},
      {"coco_uniform", {{"level", "custom"}, {"alpha", 0.0}, {"beta", 0.0}}},
      {"coco_cauchy", {{"level", "custom"}, {"alpha", 0.0}, {"p", 0.5}}},
      {"student_t", {{"nu", 3.0}, {"scale", 0.0}}},
      {"outlier", {{"p", 0.0}}},
      {"outlier", {{"p", 0.0}, {"mode", "shift"}, {"weight", 0.5}}},
  };
}

TEST(Disabled, ReturnsFExactlyAndDrawsNothing) {
  for (const auto& d : disabled_models()) {
    auto m = make(d.name, d.params, info(5, 0.0));
    noisebench::Rng rng(77), fresh(77);
    Eigen::MatrixXd x = Eigen::MatrixXd::Random(5, 6);
    Eigen::VectorXd v(6);
    v << 0.0, 1.0, -2.5, 3e-9, 1e12, 0.125;
    const Eigen::VectorXd before = v;
    m->apply(x, v, rng);
    EXPECT_EQ(v, before) << d.name << " " << d.params.dump();
    // normal() first: a cached spare deviate would show here; then the raw stream.
    EXPECT_EQ(rng.normal(), fresh.normal()) << d.name << " " << d.params.dump();
    EXPECT_EQ(rng.next_u64(), fresh.next_u64()) << d.name << " " << d.params.dump();
  }
}

TEST(Disabled, CocoUniformDrawsOnlyTheFactorsInUse) {
  // beta = 0: U1^0 = 1 needs no draw, so one uniform per value (for U2).
  auto m = make("coco_uniform", {{"level", "custom"}, {"alpha", 0.3}, {"beta", 0.0}}, info(5, 0.0));
  noisebench::Rng rng(5), fresh(5);
  Eigen::MatrixXd x(1, 3);
  Eigen::VectorXd v = Eigen::VectorXd::Constant(3, 2.0);
  m->apply(x, v, rng);
  for (int i = 0; i < 3; ++i) {
    const double u = fresh.uniform();
    EXPECT_DOUBLE_EQ(v[i], 2.0 * std::max(1.0, std::pow(1e9 / (2.0 + 1e-99), 0.3 * u)) + 1.01e-8);
  }
  EXPECT_EQ(rng.next_u64(), fresh.next_u64());
}

std::vector<std::pair<std::string, json>> enabled_models() {
  return {
      {"gaussian", {{"sigma", 1.0}}},
      {"multiplicative", {{"sigma", 0.2}}},
      {"coco_gaussian", {{"level", "severe"}}},
      {"coco_uniform", {{"level", "severe"}}},
      {"coco_cauchy", {{"level", "severe"}}},
      {"student_t", {{"nu", 2.5}}},
      {"outlier", {{"p", 0.3}}},
  };
}

TEST(Determinism, SameSeedGivesBitIdenticalValues) {
  for (const auto& [name, params] : enabled_models()) {
    auto a = make(name, params);
    auto b = make(name, params);
    const Eigen::VectorXd va = observe(*a, 3.0, 2000, 42);
    const Eigen::VectorXd vb = observe(*b, 3.0, 2000, 42);
    const Eigen::VectorXd vc = observe(*a, 3.0, 2000, 43);
    EXPECT_EQ(std::memcmp(va.data(), vb.data(), sizeof(double) * 2000), 0) << name;
    EXPECT_NE(va, vc) << name << ": another seed must give other values";
    EXPECT_TRUE(va.allFinite()) << name;
  }
}

TEST(Determinism, OneBatchEqualsTheSameValuesInPieces) {
  // Each value's draws are taken in order, so batching does not change results.
  for (const auto& [name, params] : enabled_models()) {
    auto m = make(name, params);
    const Eigen::VectorXd whole = observe(*m, 3.0, 100, 8);
    noisebench::Rng rng(8);
    Eigen::VectorXd pieces = Eigen::VectorXd::Constant(100, 3.0);
    Eigen::MatrixXd x = Eigen::MatrixXd::Zero(1, 100);
    for (Eigen::Index start : {0, 1, 30, 77}) {
      const Eigen::Index end = start == 0 ? 1 : (start == 1 ? 30 : (start == 30 ? 77 : 100));
      auto seg = pieces.segment(start, end - start);
      m->apply(x.middleCols(start, end - start), seg, rng);
    }
    EXPECT_EQ(whole, pieces) << name;
  }
}

struct Invalid {
  const char* name;
  json params;
  const char* message;
};

TEST(InvalidParameters, AreRejectedWithTheirRule) {
  const std::vector<Invalid> cases = {
      {"gaussian", {{"sigma", -1.0}}, "gaussian: sigma must be a number >= 0, got -1.0 (at /sigma)"},
      {"multiplicative", {{"sigma", -0.5}}, "multiplicative: sigma must be a number >= 0, got -0.5 (at /sigma)"},
      {"multiplicative", {{"sigma", "big"}}, "multiplicative: sigma must be a number >= 0, got \"big\" (at /sigma)"},
      {"student_t", {{"nu", 0.0}}, "student_t: nu must be a number > 0, got 0.0 (at /nu)"},
      {"student_t", {{"nu", -3.0}}, "student_t: nu must be a number > 0, got -3.0 (at /nu)"},
      {"student_t", {{"scale", -1.0}}, "student_t: scale must be a number >= 0, got -1.0 (at /scale)"},
      {"student_t",
       {{"nu", 2.0}, {"unit_variance", true}},
       "student_t: nu must be > 2 when unit_variance is true, got 2"},
      {"outlier", {{"p", 1.5}}, "outlier: p must be a number in [0, 1], got 1.5 (at /p)"},
      {"outlier", {{"p", -0.1}}, "outlier: p must be a number in [0, 1], got -0.1 (at /p)"},
      {"outlier", {{"mode", "swap"}}, "outlier: mode must be one of replace, shift, got \"swap\" (at /mode)"},
      {"outlier",
       {{"mode", "shift"}, {"weight", 0.0}},
       "outlier: weight must be a number in (0, 1], got 0.0 (at /weight)"},
      {"outlier", {{"weight", 0.3}}, "outlier: weight must be left out unless mode is shift, got 0.3"},
      {"coco_gaussian",
       {{"level", "wild"}},
       "coco_gaussian: level must be one of moderate, severe, custom, got \"wild\" (at /level)"},
      {"coco_gaussian", {{"level", "custom"}}, "coco_gaussian: beta must be given when level is custom, got nothing"},
      {"coco_gaussian",
       {{"beta", 0.5}},
       "coco_gaussian: beta must be left out unless level is custom, got 0.5 (level is moderate)"},
      {"coco_gaussian",
       {{"level", "custom"}, {"beta", -1.0}},
       "coco_gaussian: beta must be a number >= 0, got -1.0 (at /beta)"},
      {"coco_uniform",
       {{"level", "custom"}, {"beta", 1.0}},
       "coco_uniform: alpha must be given when level is custom, got nothing"},
      {"coco_uniform",
       {{"level", "severe"}, {"alpha", 1.0}},
       "coco_uniform: alpha must be left out unless level is custom, got 1 (level is severe)"},
      {"coco_cauchy",
       {{"level", "custom"}, {"alpha", 1.0}, {"p", 2.0}},
       "coco_cauchy: p must be a number in [0, 1], got 2.0 (at /p)"},
      {"coco_cauchy",
       {{"level", "custom"}, {"alpha", 1.0}},
       "coco_cauchy: p must be given when level is custom, got nothing"},
  };
  for (const auto& c : cases) {
    try {
      make(c.name, c.params);
      ADD_FAILURE() << c.name << " " << c.params.dump() << " was accepted";
    } catch (const noisebench::ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), c.message) << c.params.dump();
    }
  }
}

TEST(InvalidParameters, CocoUniformPresetNeedsADimension) {
  auto m = registry().make_noise("coco_uniform", {{"level", "severe"}});
  try {
    m->bind(info(0));
    ADD_FAILURE() << "dimension 0 accepted";
  } catch (const noisebench::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "noise 'coco_uniform': the problem's dimension must be >= 1 for level severe, got 0");
  }
}

TEST(InvalidParameters, StudentTAcceptsEveryPositiveNu) {
  for (double nu : {0.5, 1.0, 2.0}) {
    auto m = make("student_t", {{"nu", nu}});
    EXPECT_TRUE(observe(*m, 0.0, 1000).allFinite()) << nu;
  }
}

}  // namespace
