// Parameters of the PSO family through the real loader: every invalid value
// rejected with its rule and the value seen, the presets' defaults, and an
// unsuitable problem refused before any evaluation.
#include "pso_harness.hpp"

#include <noisebench/error.hpp>

#include <gtest/gtest.h>

#include <ostream>
#include <string>
#include <utility>

namespace {

using nlohmann::json;
using pso_test::registry;

std::string rejection(const std::string& component, const json& params) {
  try {
    registry().make_optimizer(component, params);
  } catch (const noisebench::ParameterError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("wrong exception type: ") + e.what();
  }
  return "accepted";
}

struct BadParam {
  json params;
  std::string message;  // after "<component>: ", before " (at /<name>)"
};

void PrintTo(const BadParam& b, std::ostream* os) { *os << b.params.dump(); }

class PsoInvalidParam : public ::testing::TestWithParam<BadParam> {};

TEST_P(PsoInvalidParam, RejectedWithRuleAndValueByEveryPreset) {
  for (const std::string component : {"pso", "pso_min", "pso_avg"}) {
    const std::string field = GetParam().params.begin().key();
    EXPECT_EQ(rejection(component, GetParam().params), component + ": " + GetParam().message + " (at /" + field + ")")
        << GetParam().params;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Pso, PsoInvalidParam,
    ::testing::Values(
        BadParam{{{"swarm_size", 0}}, "swarm_size must be an integer in [1, 1000000], got 0"},
        BadParam{{{"swarm_size", 2.5}}, "swarm_size must be an integer in [1, 1000000], got 2.5"},
        BadParam{{{"swarm_size", "20"}}, "swarm_size must be an integer in [1, 1000000], got \"20\""},
        BadParam{{{"w", -0.1}}, "w must be a number in [0, 1], got -0.1"},
        BadParam{{{"w", 1.5}}, "w must be a number in [0, 1], got 1.5"},
        BadParam{{{"pw", -1}}, "pw must be a number in [0, 100], got -1"},
        BadParam{{{"nw", 101}}, "nw must be a number in [0, 100], got 101"},
        BadParam{{{"nw", true}}, "nw must be a number in [0, 100], got true"},
        BadParam{{{"topology", "rng"}},
                 "topology must be one of ring, global, von_neumann, proximity, got \"rng\"; did you mean 'ring'?"},
        BadParam{{{"topology", 1}}, "topology must be one of ring, global, von_neumann, proximity, got 1"},
        BadParam{{{"neighbours", 0}}, "neighbours must be an integer in [1, 1000000], got 0"},
        BadParam{{{"v_init", 1.5}}, "v_init must be a number in [0, 1], got 1.5"},
        BadParam{{{"v_init", -0.5}}, "v_init must be a number in [0, 1], got -0.5"},
        BadParam{{{"boundary", "wrap"}},
                 "boundary must be one of clamp, reflect, clamp_zero_velocity, none, got \"wrap\""},
        BadParam{{{"v_max", -0.5}}, "v_max must be a number in [0, 100], got -0.5"},
        BadParam{{{"v_max", "x_max"}}, "v_max must be a number in [0, 100], got \"x_max\""},
        BadParam{{{"neighbourhood_self", "no"}}, "neighbourhood_self must be true or false, got \"no\""},
        BadParam{{{"update", "async"}},
                 "update must be one of synchronous, asynchronous, got \"async\"; did you mean 'asynchronous'?"},
        BadParam{{{"update", "asynchronus"}},
                 "update must be one of synchronous, asynchronous, got \"asynchronus\"; did you mean 'asynchronous'?"},
        BadParam{{{"neighbourhood_best", "positions"}},
                 "neighbourhood_best must be one of personal_best, position, got \"positions\"; did you mean "
                 "'position'?"},
        BadParam{{{"coefficients", "per_swarm"}},
                 "coefficients must be one of per_dimension, per_particle, got \"per_swarm\""},
        BadParam{{{"coefficients", "per_partcle"}},
                 "coefficients must be one of per_dimension, per_particle, got \"per_partcle\"; did you mean "
                 "'per_particle'?"},
        BadParam{{{"reevaluate", "yes"}}, "reevaluate must be true or false, got \"yes\""},
        BadParam{{{"reevaluate", 1}}, "reevaluate must be true or false, got 1"},
        BadParam{{{"aggregate", "avg"}},
                 "aggregate must be one of worst, best, mean, median or {\"power\": s}, got \"avg\""},
        BadParam{{{"aggregate", {{"power", "big"}}}},
                 "aggregate must be one of worst, best, mean, median or {\"power\": s}, got {\"power\":\"big\"}"},
        BadParam{{{"aggregate", {{"mean", 1}}}},
                 "aggregate must be one of worst, best, mean, median or {\"power\": s}, got {\"mean\":1}"}));

TEST(PsoParams, UnknownParameterSuggestsTheClosestName) {
  EXPECT_EQ(rejection("pso", {{"swarm_sise", 10}}),
            "pso: unknown parameter 'swarm_sise'; did you mean 'swarm_size'? (at /swarm_sise)");
  EXPECT_NE(rejection("pso_avg", {{"inertia", 0.5}}).find("pso_avg: unknown parameter 'inertia'"), std::string::npos);
}

TEST(PsoParams, ParamsMustBeAnObject) {
  EXPECT_EQ(rejection("pso", json::array({1})), "pso: params must be an object, got [1]");
}

TEST(PsoParams, PresetsDifferOnlyInTheirDefaults) {
  const auto& pso = registry().get("pso", noisebench::ComponentKind::optimizer).schema;
  const auto& pso_min = registry().get("pso_min", noisebench::ComponentKind::optimizer).schema;
  const auto& pso_avg = registry().get("pso_avg", noisebench::ComponentKind::optimizer).schema;
  const json d = pso.resolve(nullptr, "pso", "", "");
  EXPECT_EQ(d, (json{{"swarm_size", 20},
                     {"w", 0.6},
                     {"pw", 2.0},
                     {"nw", 2.0},
                     {"topology", "ring"},
                     {"neighbours", 1},
                     {"v_init", 0.5},
                     {"boundary", "clamp_zero_velocity"},
                     {"reevaluate", false},
                     {"aggregate", "mean"},
                     {"v_max", 0.0},
                     {"neighbourhood_self", true},
                     {"update", "synchronous"},
                     {"neighbourhood_best", "personal_best"},
                     {"coefficients", "per_dimension"}}));
  json min_expected = d;
  min_expected["reevaluate"] = true;
  min_expected["aggregate"] = "worst";
  EXPECT_EQ(pso_min.resolve(nullptr, "pso_min", "", ""), min_expected);
  json avg_expected = d;
  avg_expected["reevaluate"] = true;
  EXPECT_EQ(pso_avg.resolve(nullptr, "pso_avg", "", ""), avg_expected);
}

TEST(PsoParams, ReproductionPresetsChangeOnlyTheirTwoDefaults) {
  // pso_2005, pso_min_2005, pso_avg_2005: pso, pso_min, pso_avg with the
  // neighbours i-1, i+1 only and |v| <= x_max (docs/reproduction.md, "Ablation").
  for (const auto& [preset, base] : {std::pair<std::string, std::string>{"pso_2005", "pso"},
                                     {"pso_min_2005", "pso_min"},
                                     {"pso_avg_2005", "pso_avg"}}) {
    const auto& a = registry().get(preset, noisebench::ComponentKind::optimizer).schema;
    const auto& b = registry().get(base, noisebench::ComponentKind::optimizer).schema;
    json expected = b.resolve(nullptr, base, "", "");
    expected["neighbourhood_self"] = false;
    expected["v_max"] = 0.5;
    EXPECT_EQ(a.resolve(nullptr, preset, "", ""), expected) << preset;
  }
}

TEST(PsoParams, EveryParameterOverridableInEveryPreset) {
  const json all = {{"swarm_size", 7},
                    {"w", 0.7},
                    {"pw", 1.5},
                    {"nw", 1.0},
                    {"topology", "von_neumann"},
                    {"neighbours", 3},
                    {"v_init", 0.0},
                    {"boundary", "reflect"},
                    {"reevaluate", false},
                    {"aggregate", {{"power", "-inf"}}},
                    {"v_max", 0.5},
                    {"neighbourhood_self", false},
                    {"update", "asynchronous"},
                    {"neighbourhood_best", "position"},
                    {"coefficients", "per_particle"}};
  for (const std::string component : {"pso", "pso_min", "pso_avg"}) {
    EXPECT_NO_THROW(registry().make_optimizer(component, all)) << component;
    EXPECT_NO_THROW(registry().make_optimizer(component, {{"aggregate", "median"}, {"topology", "global"}}));
  }
}

/// A problem with neither bounds nor an initialisation box.
class Nowhere final : public noisebench::Problem {
 public:
  noisebench::ProblemInfo info() const override {
    noisebench::ProblemInfo i;
    i.dimension = 3;
    return i;
  }
  void evaluate(const noisebench::CandidatesRef& x, noisebench::ValuesRef out, noisebench::Rng&) override {
    for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = x.col(j).squaredNorm();
  }
};

TEST(PsoParams, ProblemWithoutBoundsOrInitBoxIsRefused) {
  Nowhere problem;
  for (const std::string component : {"pso", "pso_min", "pso_avg"}) {
    auto opt = registry().make_optimizer(component);
    try {
      opt->check(problem.info());
      ADD_FAILURE() << component << " accepted a problem with no box";
    } catch (const noisebench::ConfigError& e) {
      EXPECT_EQ(std::string(e.what()),
                "optimizer '" + component +
                    "': needs a bounded problem or an initialisation box, and this problem has neither (bounds and "
                    "init_box are empty)");
    }
  }
}

TEST(PsoParams, RunOnAProblemWithoutABoxFailsBeforeEvaluating) {
  Nowhere problem;
  const auto info = problem.info();
  noisebench::NoiseStack noise;
  noisebench::Rng a(1), b(2), c(3), e(4);
  noisebench::BudgetedObjective objective(problem, info, noise, 100, a, b);
  noisebench::NullObserver observer;
  noisebench::RunContext ctx{c, e, observer};
  auto opt = registry().make_optimizer("pso");
  EXPECT_THROW(opt->run(objective, ctx), noisebench::Error);
  EXPECT_EQ(objective.used(), 0);
}

TEST(PsoParams, InfiniteInitialisationBoxIsRefused) {
  noisebench::ProblemInfo info;
  info.dimension = 2;
  info.init_box = noisebench::Box::uniform(2, -std::numeric_limits<double>::infinity(), 1.0);
  auto opt = registry().make_optimizer("pso");
  try {
    opt->check(info);
    ADD_FAILURE() << "accepted an infinite box";
  } catch (const noisebench::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "optimizer 'pso': needs a finite initialisation box with lower <= upper, got [-inf, 1] in dimension 0");
  }
}

}  // namespace
