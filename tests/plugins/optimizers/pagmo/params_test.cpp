// Every invalid option, an unknown algorithm and an algorithm that refuses
// the problem give one-line errors before any evaluation.
#include "pagmo_harness.hpp"

#include <gmock/gmock.h>

namespace pgtest {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

std::string option_error(const std::string& algorithm, const json& options) {
  return make_error({{"algorithm", algorithm}, {"options", options}});
}

void expect_one_line(const std::string& m) { EXPECT_EQ(m.find('\n'), std::string::npos) << m; }

TEST(PagmoParams, DefaultsAndPresetsAreCreated) {
  for (const char* name : {"pagmo", "cmaes", "xnes", "de", "sade", "de1220", "pagmo_pso", "pagmo_pso_gen"}) {
    EXPECT_NO_THROW(make(nullptr, name)) << name;
  }
  // Presets take every parameter of the generic component.
  EXPECT_NO_THROW(make({{"population_size", 10}, {"options", {{"sigma0", 0.3}}}}, "cmaes"));
  EXPECT_NO_THROW(make({{"options", {{"variant", 5}, {"neighb_type", 2}}}}, "pagmo_pso"));
}

TEST(PagmoParams, UnknownAlgorithmSuggestsTheClosest) {
  const std::string m = make_error({{"algorithm", "cmaess"}});
  EXPECT_THAT(m, HasSubstr("pagmo: algorithm must be one of bee_colony, cmaes"));
  EXPECT_THAT(m, HasSubstr("got \"cmaess\"; did you mean 'cmaes'?"));
  expect_one_line(m);
  EXPECT_THAT(make_error({{"algorithm", "simulated_anealing"}}), HasSubstr("did you mean 'simulated_annealing'?"));
  // pagmo2 algorithms that exist but do not fit say why.
  EXPECT_THAT(make_error({{"algorithm", "nsga2"}}), HasSubstr("(pagmo2's nsga2 is multi-objective)"));
  EXPECT_THAT(make_error({{"algorithm", "ipopt"}}), HasSubstr("needs gradients"));
}

TEST(PagmoParams, UnknownOptionSuggestsTheClosest) {
  const std::string m = option_error("cmaes", {{"sigma", 0.3}});
  EXPECT_EQ(m,
            "pagmo: options.sigma must be an option of cmaes (cc, cs, c1, cmu, sigma0, ftol, xtol, memory, "
            "force_bounds), got 0.3; did you mean 'sigma0'?");
  EXPECT_THAT(option_error("gwo", {{"a", 1}}), HasSubstr("must be an option of gwo (it has none)"));
  EXPECT_THAT(make_error({{"algorithm", "de"}, {"options", json::array()}}),
              HasSubstr("pagmo: options must be an object of de's option -> value, got []"));
}

// Every option with a range, just outside it (and with the wrong type).
TEST(PagmoParams, EveryOptionIsCheckedAgainstItsRange) {
  struct Case {
    const char* algorithm;
    json options;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"bee_colony", {{"limit", 0}}, "pagmo: options.limit must be an integer >= 1, got 0"},
      {"cmaes", {{"cc", 1.5}}, "pagmo: options.cc must be a number in [0, 1] or -1, got 1.5"},
      {"cmaes", {{"cs", -0.5}}, "pagmo: options.cs must be a number in [0, 1] or -1, got -0.5"},
      {"cmaes", {{"c1", 2}}, "pagmo: options.c1 must be a number in [0, 1] or -1, got 2"},
      {"cmaes", {{"cmu", -2}}, "pagmo: options.cmu must be a number in [0, 1] or -1, got -2"},
      {"cmaes", {{"sigma0", 0}}, "pagmo: options.sigma0 must be a number > 0, got 0"},
      {"cmaes", {{"ftol", -1}}, "pagmo: options.ftol must be a number >= 0, got -1"},
      {"cmaes", {{"xtol", "small"}}, "pagmo: options.xtol must be a number >= 0, got \"small\""},
      {"cmaes", {{"memory", 1}}, "pagmo: options.memory must be true or false, got 1"},
      {"cmaes", {{"force_bounds", "yes"}}, "pagmo: options.force_bounds must be true or false, got \"yes\""},
      {"compass_search", {{"start_range", 0}}, "pagmo: options.start_range must be a number in (0, 1], got 0"},
      {"compass_search", {{"stop_range", 1.5}}, "pagmo: options.stop_range must be a number <= 1, got 1.5"},
      {"compass_search", {{"stop_range", 0.2}}, "pagmo: options.stop_range must be < start_range (0.1), got 0.2"},
      {"compass_search", {{"reduction_coeff", 1}}, "pagmo: options.reduction_coeff must be a number in (0, 1), got 1"},
      {"de", {{"F", 1.2}}, "pagmo: options.F must be a number in [0, 1], got 1.2"},
      {"de", {{"CR", -0.1}}, "pagmo: options.CR must be a number in [0, 1], got -0.1"},
      {"de", {{"variant", 11}}, "pagmo: options.variant must be an integer in [1, 10], got 11"},
      {"de", {{"variant", 2.5}}, "pagmo: options.variant must be an integer in [1, 10], got 2.5"},
      {"de1220",
       {{"allowed_variants", json::array()}},
       "pagmo: options.allowed_variants must be a non-empty list of integers, each in [1, 18], got []"},
      {"de1220",
       {{"allowed_variants", {2, 19}}},
       "pagmo: options.allowed_variants must be a non-empty list of integers, each in [1, 18], got [2,19]"},
      {"de1220", {{"variant_adptv", 3}}, "pagmo: options.variant_adptv must be an integer in [1, 2], got 3"},
      {"gaco", {{"ker", 0}}, "pagmo: options.ker must be an integer >= 1, got 0"},
      {"gaco", {{"q", -1}}, "pagmo: options.q must be a number >= 0, got -1"},
      {"gaco", {{"acc", -1}}, "pagmo: options.acc must be a number >= 0, got -1"},
      {"gaco", {{"threshold", 0}}, "pagmo: options.threshold must be an integer >= 1, got 0"},
      {"gaco", {{"focus", -1}}, "pagmo: options.focus must be a number >= 0, got -1"},
      {"gaco", {{"impstop", -1}}, "pagmo: options.impstop must be an integer >= 0, got -1"},
      {"ihs", {{"phmcr", 1.1}}, "pagmo: options.phmcr must be a number in [0, 1], got 1.1"},
      {"ihs", {{"ppar_min", 0.995}}, "pagmo: options.ppar_min must be <= ppar_max (0.99), got 0.995"},
      {"ihs", {{"ppar_max", -1}}, "pagmo: options.ppar_max must be a number in [0, 1], got -1"},
      {"ihs", {{"bw_min", 0}}, "pagmo: options.bw_min must be a number > 0, got 0"},
      {"ihs", {{"bw_max", 1e-6}}, "pagmo: options.bw_max must be >= bw_min (1e-05), got 1e-06"},
      {"pso", {{"omega", 1.5}}, "pagmo: options.omega must be a number in [0, 1], got 1.5"},
      {"pso", {{"eta1", 4.5}}, "pagmo: options.eta1 must be a number in [0, 4], got 4.5"},
      {"pso", {{"eta2", -1}}, "pagmo: options.eta2 must be a number in [0, 4], got -1"},
      {"pso", {{"max_vel", 0}}, "pagmo: options.max_vel must be a number in (0, 1], got 0"},
      {"pso", {{"variant", 7}}, "pagmo: options.variant must be an integer in [1, 6], got 7"},
      {"pso", {{"neighb_type", 0}}, "pagmo: options.neighb_type must be an integer in [1, 4], got 0"},
      {"pso_gen", {{"neighb_param", 0}}, "pagmo: options.neighb_param must be an integer >= 1, got 0"},
      {"sade", {{"variant", 19}}, "pagmo: options.variant must be an integer in [1, 18], got 19"},
      {"sade", {{"variant_adptv", 0}}, "pagmo: options.variant_adptv must be an integer in [1, 2], got 0"},
      {"sga", {{"cr", 2}}, "pagmo: options.cr must be a number in [0, 1], got 2"},
      {"sga", {{"eta_c", 0.5}}, "pagmo: options.eta_c must be a number in [1, 100], got 0.5"},
      {"sga", {{"m", 1.5}}, "pagmo: options.m must be a number in [0, 1], got 1.5"},
      {"sga", {{"param_m", 0.5}}, "pagmo: options.param_m must be in [1, 100] for polynomial mutation, got 0.5"},
      {"sga",
       {{"mutation", "uniform"}, {"param_m", 2}},
       "pagmo: options.param_m must be in [0, 1] for uniform mutation, got 2"},
      {"sga", {{"param_s", 0}}, "pagmo: options.param_s must be an integer >= 1, got 0"},
      {"sga",
       {{"crossover", "sbxx"}},
       "pagmo: options.crossover must be one of exponential, binomial, sbx, single, got \"sbxx\"; did you mean "
       "'sbx'?"},
      {"sga",
       {{"mutation", "gausian"}},
       "pagmo: options.mutation must be one of gaussian, uniform, polynomial, got \"gausian\"; did you mean "
       "'gaussian'?"},
      {"sga",
       {{"selection", "roulette"}},
       "pagmo: options.selection must be one of truncated, tournament, got \"roulette\""},
      {"simulated_annealing", {{"Ts", 0}}, "pagmo: options.Ts must be a number > 0, got 0"},
      {"simulated_annealing", {{"Tf", 20}}, "pagmo: options.Tf must be <= Ts (10), got 20"},
      {"simulated_annealing", {{"n_T_adj", 0}}, "pagmo: options.n_T_adj must be an integer >= 1, got 0"},
      {"simulated_annealing", {{"n_range_adj", 0}}, "pagmo: options.n_range_adj must be an integer >= 1, got 0"},
      {"simulated_annealing", {{"bin_size", 0}}, "pagmo: options.bin_size must be an integer >= 1, got 0"},
      {"simulated_annealing", {{"start_range", 1.5}}, "pagmo: options.start_range must be a number in (0, 1], got 1.5"},
      {"xnes", {{"eta_mu", 0}}, "pagmo: options.eta_mu must be a number in (0, 1] or -1, got 0"},
      {"xnes", {{"eta_sigma", 2}}, "pagmo: options.eta_sigma must be a number in (0, 1] or -1, got 2"},
      {"xnes", {{"eta_b", -0.5}}, "pagmo: options.eta_b must be a number in (0, 1] or -1, got -0.5"},
      {"xnes", {{"sigma0", 1.5}}, "pagmo: options.sigma0 must be a number in (0, 1] or -1, got 1.5"},
  };
  for (const auto& c : cases) {
    const std::string m = option_error(c.algorithm, c.options);
    EXPECT_EQ(m, c.message) << c.algorithm << " " << c.options.dump();
    expect_one_line(m);
  }
  // The values just inside the ranges are accepted.
  EXPECT_NO_THROW(make({{"algorithm", "cmaes"}, {"options", {{"cc", -1}, {"cs", 1}, {"c1", 0}}}}));
  EXPECT_NO_THROW(make({{"algorithm", "de"}, {"options", {{"F", 1}, {"CR", 0}, {"variant", 10}}}}));
}

TEST(PagmoParams, PopulationSizeIsCheckedPerAlgorithm) {
  EXPECT_EQ(make_error({{"algorithm", "cmaes"}, {"population_size", 4}}),
            "pagmo: population_size must be >= 5 for cmaes (or 0: automatic), got 4");
  EXPECT_EQ(make_error({{"algorithm", "sade"}, {"population_size", 6}}),
            "pagmo: population_size must be >= 7 for sade (or 0: automatic), got 6");
  EXPECT_EQ(make_error({{"algorithm", "gwo"}, {"population_size", 2}}),
            "pagmo: population_size must be >= 3 for gwo (or 0: automatic), got 2");
  EXPECT_EQ(make_error({{"algorithm", "gaco"}, {"population_size", 30}}),
            "pagmo: options.ker must be <= population_size (30) for gaco, got 63");
  // pagmo2's lbest ring (pso and pso_gen's default topology) reads past its
  // arrays with no neighbour on a side or more than the swarm: refused.
  for (const char* pso : {"pso", "pso_gen"}) {
    EXPECT_EQ(make_error({{"algorithm", pso}, {"population_size", 1}}),
              std::string("pagmo: options.neighb_param must be <= 2 x population_size (1) for ") + pso +
                  "'s lbest ring (neighb_type 2), got 4");
    EXPECT_EQ(make_error({{"algorithm", pso}, {"options", {{"neighb_param", 1}}}}),
              std::string("pagmo: options.neighb_param must be >= 2 for ") + pso +
                  "'s lbest ring (neighb_type 2: neighb_param / 2 neighbours on each side), got 1");
    EXPECT_EQ(make_error({{"algorithm", pso}, {"population_size", 5}, {"options", {{"neighb_param", 12}}}}),
              std::string("pagmo: options.neighb_param must be <= 2 x population_size (5) for ") + pso +
                  "'s lbest ring (neighb_type 2), got 12");
    // The other topologies take any swarm, and the ring its edge cases.
    EXPECT_EQ(make_error({{"algorithm", pso}, {"population_size", 1}, {"options", {{"neighb_type", 4}}}}),
              "(no error)");
    EXPECT_EQ(make_error({{"algorithm", pso}, {"population_size", 5}, {"options", {{"neighb_param", 11}}}}),
              "(no error)");
    EXPECT_EQ(make_error({{"algorithm", pso}, {"population_size", 1}, {"options", {{"neighb_param", 2}}}}),
              "(no error)");
  }
  EXPECT_THAT(make_error({{"algorithm", "de"}, {"population_size", -1}}), HasSubstr("population_size must be"));
  EXPECT_EQ(make_error({{"algorithm", "de"}, {"stochastic", "yes"}}),
            "pagmo: stochastic must be \"auto\" or \"no\" for de, which refuses stochastic problems, got \"yes\"");
}

// A stochastic problem: the algorithms that refuse it do so in check(), with
// pagmo2's reason, and nothing is evaluated.
TEST(PagmoParams, RefusingAlgorithmsSayWhyBeforeAnyEvaluation) {
  Sphere stochastic(4, Sphere::Kind::stochastic);
  for (const char* a :
       {"de", "sade", "de1220", "pso", "bee_colony", "gwo", "compass_search", "simulated_annealing", "gaco", "ihs"}) {
    auto opt = make({{"algorithm", a}});
    std::string m;
    try {
      opt->check(stochastic.info());
    } catch (const noisebench::ConfigError& e) {
      m = e.what();
    }
    EXPECT_THAT(m, HasSubstr(std::string("optimizer 'pagmo': pagmo2's ") + a +
                             " refuses the problem: The problem appears to be "
                             "stochastic"))
        << m;
    EXPECT_THAT(m, HasSubstr("stochastic: \"no\" runs it as if it were not"));
    expect_one_line(m);
    // run() refuses too, before the first evaluation.
    EXPECT_THROW(run(*opt, stochastic, 100), noisebench::ConfigError);
    EXPECT_EQ(stochastic.calls, 0) << a;
  }
  // The ones that accept it run; with stochastic "no" every algorithm runs.
  for (const char* a : {"cmaes", "xnes", "sea", "sga", "pso_gen"}) {
    EXPECT_NO_THROW(make({{"algorithm", a}})->check(stochastic.info())) << a;
  }
  EXPECT_NO_THROW(make({{"algorithm", "de"}, {"stochastic", "no"}})->check(stochastic.info()));
}

TEST(PagmoParams, ProblemsWithoutABoxAreRefused) {
  ProblemInfo info;
  info.dimension = 3;
  try {
    make({{"algorithm", "de"}})->check(info);
    FAIL() << "accepted a problem without bounds";
  } catch (const noisebench::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("optimizer 'pagmo': needs a bounded problem or an initialisation box (pagmo2 "
                                    "searches inside bounds)"));
  }
}

// A pagmo2 rule that only evolve checks (sga's tournament must fit in the
// population) comes out of the probe as a one-line refusal.
TEST(PagmoParams, RulesOnlyPagmoKnowsAreRefusedByTheProbe) {
  Sphere s(3);
  auto opt = make({{"algorithm", "sga"}, {"population_size", 4}, {"options", {{"param_s", 9}}}});
  std::string m;
  try {
    opt->check(s.info());
  } catch (const noisebench::ConfigError& e) {
    m = e.what();
  }
  EXPECT_THAT(m, HasSubstr("optimizer 'pagmo': pagmo2's sga refuses the problem: "));
  expect_one_line(m);
  EXPECT_EQ(s.calls, 0);
}

}  // namespace
}  // namespace pgtest
