// The ga / ga_min components through the real loader: parameter checks,
// presets, refusal of unsuitable problems and fixed-seed determinism.
#include "ga_support.hpp"

#include <noisebench/error.hpp>

#include <gtest/gtest.h>

#include <string>

namespace {

using ga_test::registry;
using nlohmann::json;

std::string refusal(const std::string& component, const json& params) {
  try {
    registry().make_optimizer(component, params);
  } catch (const noisebench::ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(GaParams, InvalidParametersAreRejectedWithTheirRule) {
  const struct {
    json params;
    std::string message;
  } cases[] = {
      {{{"population_size", 1}}, "ga: population_size must be an integer in [2, 1000000], got 1"},
      {{{"population_size", 2.5}}, "ga: population_size must be an integer in [2, 1000000], got 2.5"},
      {{{"crossover_probability", 1.5}}, "ga: crossover_probability must be a number in [0, 1], got 1.5"},
      {{{"crossover_probability", -0.1}}, "ga: crossover_probability must be a number in [0, 1], got -0.1"},
      {{{"mutation_probability", 2}}, "ga: mutation_probability must be a number in [0, 1], got 2"},
      {{{"mutation_range", -0.5}}, "ga: mutation_range must be a number >= 0, got -0.5"},
      {{{"crossover", "two_point"}}, "ga: crossover must be one of one_point, uniform, arithmetic, got \"two_point\""},
      {{{"selection", "rank"}}, "ga: selection must be one of roulette, tournament, got \"rank\""},
      {{{"tournament_size", 1}}, "ga: tournament_size must be an integer in [2, 1000000], got 1"},
      {{{"roulette_epsilon", 0}}, "ga: roulette_epsilon must be a number in (0, 1000000], got 0"},
      {{{"reevaluate", "yes"}}, "ga: reevaluate must be true or false, got \"yes\""},
      {{{"aggregate", "worstt"}}, "ga: aggregate must be one of worst, best, mean, median or {\"power\": s}"},
      {{{"populationsize", 20}}, "ga: unknown parameter 'populationsize'"},
      {{{"mutation", "per_chromosome"}},
       "ga: mutation must be one of per_gene, per_individual, one_gene, got \"per_chromosome\""},
      {{{"mutation", 1}}, "ga: mutation must be one of per_gene, per_individual, one_gene, got 1"},
      {{{"roulette_transform", "invers"}},
       "ga: roulette_transform must be one of scaled, inverse, rank, got \"invers\"; did you mean 'inverse'?"},
      {{{"selection", "tournament"}, {"tournament_size", 30}},
       "ga: tournament_size must be <= population_size (20), got 30"},
  };
  for (const auto& c : cases) {
    const std::string msg = refusal("ga", c.params);
    EXPECT_NE(msg.find(c.message), std::string::npos) << "params " << c.params.dump() << "\n got: " << msg;
  }
  // The cross-field rule names the preset that was asked for.
  EXPECT_NE(refusal("ga_min", {{"selection", "tournament"}, {"tournament_size", 21}})
                .find("ga_min: tournament_size must be <= population_size (20), got 21"),
            std::string::npos);
  // A tournament size above P is fine when tournaments are not used.
  EXPECT_EQ(refusal("ga", {{"tournament_size", 30}}), "(accepted)");
}

TEST(GaParams, PresetsDifferOnlyInReevaluationAndAggregation) {
  const auto& ga = registry().get("ga", noisebench::ComponentKind::optimizer).schema;
  const auto& ga_min = registry().get("ga_min", noisebench::ComponentKind::optimizer).schema;
  EXPECT_EQ(ga.find("population_size")->default_value, 20);
  EXPECT_EQ(ga.find("crossover_probability")->default_value, 0.6);
  EXPECT_EQ(ga.find("crossover")->default_value, "one_point");
  EXPECT_EQ(ga.find("mutation_probability")->default_value, 0.05);
  EXPECT_EQ(ga.find("mutation_range")->default_value, 0.5);
  EXPECT_EQ(ga.find("selection")->default_value, "roulette");
  EXPECT_EQ(ga.find("mutation")->default_value, "per_gene");
  EXPECT_EQ(ga.find("roulette_transform")->default_value, "scaled");
  EXPECT_EQ(ga.find("reevaluate")->default_value, false);
  EXPECT_EQ(ga_min.find("reevaluate")->default_value, true);
  EXPECT_EQ(ga_min.find("aggregate")->default_value, "worst");
  ASSERT_EQ(ga.params().size(), ga_min.params().size());
  for (const auto& p : ga.params()) {
    if (p.name == "reevaluate" || p.name == "aggregate") continue;
    EXPECT_EQ(ga_min.find(p.name)->default_value, p.default_value) << p.name;
  }
  // Overridable like any parameter, including the robot-task settings.
  EXPECT_EQ(refusal("ga_min", {{"aggregate", "mean"}, {"population_size", 60}}), "(accepted)");
  EXPECT_EQ(refusal("ga", {{"population_size", 60},
                           {"crossover_probability", 0.2},
                           {"mutation_probability", 0.15},
                           {"mutation_range", 5.0}}),
            "(accepted)");
}

TEST(GaCheck, RefusesAProblemWithNoBoundsAndNoInitialisationBox) {
  auto opt = registry().make_optimizer("ga");
  noisebench::ProblemInfo info;
  info.dimension = 4;
  try {
    opt->check(info);
    FAIL() << "accepted a problem with no box";
  } catch (const noisebench::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("needs a bounded problem or an initialisation box"), std::string::npos)
        << e.what();
  }
  info.init_box = noisebench::Box::uniform(4, -1.0, 1.0);
  EXPECT_NO_THROW(opt->check(info));
  info.init_box.reset();
  info.bounds = noisebench::Box::uniform(4, -1.0, 1.0);
  EXPECT_NO_THROW(opt->check(info));
}

void expect_identical(const ga_test::Outcome& a, const ga_test::Outcome& b) {
  EXPECT_EQ(a.result.recommendation, b.result.recommendation);
  EXPECT_EQ(a.result.believed, b.result.believed);
  EXPECT_EQ(a.result.population, b.result.population);
  EXPECT_EQ(a.result.population_believed, b.result.population_believed);
  EXPECT_EQ(a.result.iterations, b.result.iterations);
  ASSERT_EQ(a.reports.size(), b.reports.size());
  for (std::size_t i = 0; i < a.reports.size(); ++i) {
    EXPECT_EQ(a.reports[i].recommendation, b.reports[i].recommendation);
    EXPECT_EQ(a.reports[i].believed, b.reports[i].believed);
    EXPECT_EQ(a.reports[i].population_mean, b.reports[i].population_mean);
    EXPECT_EQ(a.reports[i].positions_mean, b.reports[i].positions_mean);
  }
}

ga_test::Outcome noisy_run(const std::string& component, const json& params, std::uint64_t seed) {
  auto opt = registry().make_optimizer(component, params);
  auto problem = registry().make_problem("rastrigin", {{"dimension", 8}});
  noisebench::NoiseStack noise;
  noise.push(registry().make_noise("gaussian", {{"sigma", 1.0}}), "gaussian", problem->info());
  return ga_test::run(*opt, *problem, noise, 1500, seed);
}

TEST(GaDeterminism, FixedSeedsGiveBitIdenticalRunsForEveryVariant) {
  const struct {
    const char* component;
    json params;
  } variants[] = {
      {"ga", json::object()},
      {"ga_min", json::object()},
      {"ga", {{"crossover", "uniform"}, {"population_size", 13}}},
      {"ga", {{"crossover", "arithmetic"}, {"selection", "tournament"}, {"tournament_size", 3}}},
      {"ga_min", {{"aggregate", "mean"}, {"population_size", 7}}},
      {"ga_min", {{"aggregate", "median"}, {"selection", "tournament"}}},
      {"ga", {{"mutation", "per_individual"}, {"roulette_transform", "rank"}}},
      {"ga_min", {{"mutation", "one_gene"}, {"roulette_transform", "inverse"}}},
  };
  for (const auto& v : variants) {
    SCOPED_TRACE(std::string(v.component) + " " + v.params.dump());
    const auto a = noisy_run(v.component, v.params, 42);
    const auto b = noisy_run(v.component, v.params, 42);
    expect_identical(a, b);
    const auto c = noisy_run(v.component, v.params, 43);
    EXPECT_NE(a.result.population, c.result.population);
    EXPECT_EQ(a.used, 1500);
  }
}

}  // namespace
