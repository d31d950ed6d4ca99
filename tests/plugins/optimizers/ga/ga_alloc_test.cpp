// A generation of ga / ga_min allocates nothing: malloc is interposed (glibc)
// and counted between the reports of generations 1 and 100 of real runs
// through the loader, with a real noise model and every operator variant.
// Separate binary, because interposing malloc concerns the whole process.
#include "ga_support.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <string>

#include "count_allocations.hpp"

namespace {

using nlohmann::json;

#ifdef NOISEBENCH_COUNT_ALLOCATIONS
class CountingObserver final : public noisebench::Observer {
 public:
  void on_iteration(const noisebench::IterationReport& r) noexcept override {
    if (r.iteration == 1) {
      noisebench::test::g_allocations = 0;
      noisebench::test::g_counting = true;
    } else if (r.iteration == 100) {
      noisebench::test::g_counting = false;
      reached = true;
    }
  }
  bool reached = false;
};
#endif

TEST(GaAllocation, GenerationsAllocateNothing) {
#ifndef NOISEBENCH_COUNT_ALLOCATIONS
  GTEST_SKIP() << "malloc interposition needs glibc without sanitizers";
#else
  const auto& reg = ga_test::registry();
  for (const char* component : {"ga", "ga_min"}) {
    for (const char* aggregate : {"worst", "median"}) {
      for (const char* crossover : {"one_point", "uniform", "arithmetic"}) {
        for (const char* selection : {"roulette", "tournament"}) {
          const json params = {
              {"aggregate", aggregate}, {"crossover", crossover}, {"selection", selection}, {"population_size", 21}};
          SCOPED_TRACE(std::string(component) + " " + params.dump());
          auto opt = reg.make_optimizer(component, params);
          auto problem = reg.make_problem("sphere", {{"dimension", 30}});
          const noisebench::ProblemInfo info = problem->info();
          noisebench::NoiseStack noise;
          // A one-letter label: core's NoiseStack::apply builds "noise '<label>'"
          // for every batch, which allocates once the text outgrows the
          // small-string buffer; that cost is the host's, not the GA's.
          noise.push(reg.make_noise("gaussian", {{"sigma", 1.0}}), "g", info);
          noisebench::Rng init(1), algorithm(2), problem_rng(3), noise_rng(4);
          noisebench::BudgetedObjective objective(*problem, info, noise, 21 + 42 * 120, problem_rng, noise_rng);
          CountingObserver observer;
          noisebench::RunContext ctx{init, algorithm, observer};
          opt->run(objective, ctx);
          noisebench::test::g_counting = false;
          ASSERT_TRUE(observer.reached);
          EXPECT_EQ(noisebench::test::g_allocations, 0);
        }
      }
    }
  }
#endif
}

}  // namespace
