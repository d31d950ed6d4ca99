// The plugin against pagmo2 called directly: with the same seeds and a
// budget of whole generations, the same final point and value (pagmo2's
// champion), bit for bit, and the same final population.
#include "pagmo_harness.hpp"

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/bee_colony.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/compass_search.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/gwo.hpp>
#include <pagmo/algorithms/ihs.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sea.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/algorithms/simulated_annealing.hpp>
#include <pagmo/algorithms/xnes.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>

#include <functional>

namespace pgtest {
namespace {

using nlohmann::json;

constexpr int kDim = 5;
constexpr unsigned kPop = 20;

struct Case {
  const char* algorithm;
  json options;
  unsigned population;
  unsigned generations;  // compass_search: max_fevals; simulated_annealing: unused
  std::int64_t per_generation;
  std::function<pagmo::algorithm(unsigned gen, unsigned seed)> direct;
};

std::vector<Case> cases() {
  return {
      {"de", json::object(), kPop, 30, kPop,
       [](unsigned g, unsigned s) { return pagmo::algorithm{pagmo::de(g, 0.8, 0.9, 2, 1e-6, 1e-6, s)}; }},
      {"de",
       {{"variant", 7}, {"F", 0.5}},
       kPop,
       30,
       kPop,
       [](unsigned g, unsigned s) { return pagmo::algorithm{pagmo::de(g, 0.5, 0.9, 7, 1e-6, 1e-6, s)}; }},
      {"cmaes",
       {{"sigma0", 0.3}},
       kPop,
       25,
       kPop,
       [](unsigned g, unsigned s) {
         return pagmo::algorithm{pagmo::cmaes(g, -1, -1, -1, -1, 0.3, 1e-6, 1e-6, false, true, s)};
       }},
      {"xnes", json::object(), kPop, 25, kPop,
       [](unsigned g, unsigned s) {
         return pagmo::algorithm{pagmo::xnes(g, -1, -1, -1, -1, 1e-6, 1e-6, false, true, s)};
       }},
      {"sade", json::object(), kPop, 30, kPop,
       [](unsigned g, unsigned s) { return pagmo::algorithm{pagmo::sade(g, 2, 1, 1e-6, 1e-6, false, s)}; }},
      {"de1220", json::object(), kPop, 30, kPop,
       [](unsigned g, unsigned s) {
         return pagmo::algorithm{pagmo::de1220(g, {2u, 3u, 7u, 10u, 13u, 14u, 15u, 16u}, 1, 1e-6, 1e-6, false, s)};
       }},
      {"pso",
       {{"variant", 5}, {"neighb_type", 2}},
       kPop,
       30,
       kPop,
       [](unsigned g, unsigned s) {
         return pagmo::algorithm{pagmo::pso(g, 0.7298, 2.05, 2.05, 0.5, 5, 2, 4, false, s)};
       }},
      {"pso_gen", json::object(), kPop, 30, kPop,
       [](unsigned g, unsigned s) {
         return pagmo::algorithm{pagmo::pso_gen(g, 0.7298, 2.05, 2.05, 0.5, 5, 2, 4, false, s)};
       }},
      {"bee_colony", json::object(), kPop, 15, 2 * kPop,
       [](unsigned g, unsigned s) { return pagmo::algorithm{pagmo::bee_colony(g, 20, s)}; }},
      {"gwo", json::object(), kPop, 30, kPop,
       [](unsigned g, unsigned s) { return pagmo::algorithm{pagmo::gwo(g, s)}; }},
      {"sea", json::object(), kPop, 300, 1, [](unsigned g, unsigned s) { return pagmo::algorithm{pagmo::sea(g, s)}; }},
      {"sga", json::object(), kPop, 30, kPop,
       [](unsigned g, unsigned s) {
         return pagmo::algorithm{pagmo::sga(g, 0.9, 1, 0.02, 1, 2, "exponential", "polynomial", "tournament", s)};
       }},
      {"ihs", json::object(), kPop, 300, 1,
       [](unsigned g, unsigned s) { return pagmo::algorithm{pagmo::ihs(g, 0.85, 0.35, 0.99, 1e-5, 1, s)}; }},
      {"gaco",
       {{"ker", 10}},
       kPop,
       30,
       kPop,
       [](unsigned g, unsigned s) {
         return pagmo::algorithm{pagmo::gaco(g, 10, 1.0, 0., 0.01, 1, 7, 100000, 100000, 0., false, s)};
       }},
      {"compass_search", json::object(), kPop, 200, 1,
       [](unsigned fevals, unsigned) { return pagmo::algorithm{pagmo::compass_search(fevals, 0.1, 0.01, 0.5)}; }},
      {"simulated_annealing",
       {{"n_T_adj", 5}, {"bin_size", 8}},
       kPop,
       1,
       5 * 8 * kDim,
       [](unsigned, unsigned s) { return pagmo::algorithm{pagmo::simulated_annealing(10., .1, 5, 1, 8, 1., s)}; }},
  };
}

TEST(PagmoReference, SameChampionAsPagmoCalledDirectly) {
  int compared = 0;
  for (const Case& c : cases()) {
    for (std::uint64_t run_index : {0u, 1u}) {
      SCOPED_TRACE(std::string(c.algorithm) + " " + c.options.dump() + " run " + std::to_string(run_index));
      const Seeds seeds(run_index);
      // pagmo2 on its own.
      pagmo::population pop(pagmo::problem{PagmoSphere{kDim}}, c.population, seeds.population_seed());
      const std::uint64_t before = pop.get_problem().get_fevals();
      pop = c.direct(c.generations, seeds.algorithm_seed()).evolve(pop);
      const std::int64_t evaluations = static_cast<std::int64_t>(pop.get_problem().get_fevals());
      if (std::string(c.algorithm) != "compass_search") {
        ASSERT_EQ(evaluations - static_cast<std::int64_t>(before), std::string(c.algorithm) == "simulated_annealing"
                                                                       ? c.per_generation
                                                                       : c.per_generation * c.generations);
      }
      // The plugin with that budget.
      const Outcome o = run({{"algorithm", c.algorithm},
                             {"options", c.options},
                             {"population_size", c.population},
                             {"tolerances", "pagmo"}},
                            evaluations, run_index, kDim);
      EXPECT_EQ(o.used, evaluations);
      EXPECT_TRUE(same_bits(o.result.recommendation, pop.champion_x()));
      EXPECT_EQ(o.result.believed, pop.champion_f()[0]);
      ASSERT_EQ(o.result.population.cols(), static_cast<Eigen::Index>(pop.size()));
      for (std::size_t j = 0; j < pop.size(); ++j) {
        EXPECT_TRUE(same_bits(o.result.population.col(static_cast<Eigen::Index>(j)), pop.get_x()[j])) << j;
        EXPECT_EQ(o.result.population_believed[static_cast<Eigen::Index>(j)], pop.get_f()[j][0]);
      }
      ++compared;
    }
  }
  EXPECT_GE(compared, 12);
}

// Maximisation: pagmo2 minimises the negated value; the plugin reports the
// problem's own sign.
TEST(PagmoReference, MaximisationIsNegatedForPagmo) {
  const Seeds seeds(0);
  pagmo::population pop(pagmo::problem{PagmoSphere{kDim}}, kPop, seeds.population_seed());
  pop = pagmo::algorithm{pagmo::de(10, 0.8, 0.9, 2, 1e-6, 1e-6, seeds.algorithm_seed())}.evolve(pop);
  const Outcome o =
      run({{"algorithm", "de"}, {"tolerances", "pagmo"}}, kPop * 11, 0, kDim, 0.0, Sphere::Kind::maximise);
  EXPECT_TRUE(same_bits(o.result.recommendation, pop.champion_x()));
  EXPECT_EQ(o.result.believed, -pop.champion_f()[0]);
}

// tolerances "off" (the default) is pagmo2 with ftol = xtol = 0.
TEST(PagmoReference, TolerancesOffMeansZeroFtolAndXtol) {
  const Seeds seeds(1);
  pagmo::population pop(pagmo::problem{PagmoSphere{kDim}}, kPop, seeds.population_seed());
  pop = pagmo::algorithm{pagmo::cmaes(60, -1, -1, -1, -1, 0.5, 0, 0, false, true, seeds.algorithm_seed())}.evolve(pop);
  const Outcome o = run({{"algorithm", "cmaes"}}, kPop * 61, 1, kDim);
  EXPECT_TRUE(same_bits(o.result.recommendation, pop.champion_x()));
  EXPECT_EQ(o.result.believed, pop.champion_f()[0]);
}

}  // namespace
}  // namespace pgtest
