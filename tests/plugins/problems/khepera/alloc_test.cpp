// An evaluation of the khepera problem allocates nothing once the problem has
// seen a batch of that size, on either engine and in every scenario (the
// documented "allocation-free" of docs/khepera.md, "Problem"): malloc is
// interposed (glibc) and counted around evaluate. Separate binary, because
// interposing malloc concerns the whole process.
#include <noisebench/khepera/problem.hpp>

#include <gtest/gtest.h>

#include <cstddef>
#include <string>

#include "count_allocations.hpp"

namespace {

TEST(KheperaAllocations, AnEvaluationAllocatesNothingOnEitherEngine) {
#ifndef NOISEBENCH_COUNT_ALLOCATIONS
  GTEST_SKIP() << "allocation counting needs glibc without sanitizers";
#else
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(22, 60) * 20.0;
  Eigen::VectorXd out(60);
  for (const char* engine : {"exact", "lanes"}) {
    for (const int scenario : {1, 2, 3}) {
      noisebench::khepera::Khepera problem({{"scenario", scenario}, {"engine", engine}, {"steps", 40}});
      noisebench::Rng rng(3);
      problem.evaluate(x, out, rng);  // sizes the batch buffers
      noisebench::test::g_allocations = 0;
      noisebench::test::g_counting = true;
      problem.evaluate(x, out, rng);
      problem.evaluate(x.leftCols(7), out.head(7), rng);  // a smaller batch reuses them
      noisebench::test::g_counting = false;
      EXPECT_EQ(noisebench::test::g_allocations, 0) << engine << ", scenario " << scenario;
      EXPECT_TRUE(out.allFinite()) << engine << ", scenario " << scenario;
    }
  }
#endif
}

}  // namespace
