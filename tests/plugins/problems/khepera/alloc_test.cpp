// An evaluation of the khepera problem allocates nothing once the problem has
// seen a batch of that size, on either engine and in every scenario (the
// documented "allocation-free" of docs/khepera.md, "Problem"): malloc is
// interposed (glibc) and counted around evaluate. Separate binary, because
// interposing malloc concerns the whole process.
#include <noisebench/khepera/problem.hpp>

#include <gtest/gtest.h>

#include <cstddef>
#include <string>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define KHEPERA_COUNT_ALLOCATIONS 1
namespace {
bool g_counting = false;
long g_allocations = 0;
}  // namespace
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(p, n);
}
#endif

namespace {

TEST(KheperaAllocations, AnEvaluationAllocatesNothingOnEitherEngine) {
#ifndef KHEPERA_COUNT_ALLOCATIONS
  GTEST_SKIP() << "allocation counting needs glibc without sanitizers";
#else
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(22, 60) * 20.0;
  Eigen::VectorXd out(60);
  for (const char* engine : {"exact", "lanes"}) {
    for (const int scenario : {1, 2, 3}) {
      noisebench::khepera::Khepera problem({{"scenario", scenario}, {"engine", engine}, {"steps", 40}});
      noisebench::Rng rng(3);
      problem.evaluate(x, out, rng);  // sizes the batch buffers
      g_allocations = 0;
      g_counting = true;
      problem.evaluate(x, out, rng);
      problem.evaluate(x.leftCols(7), out.head(7), rng);  // a smaller batch reuses them
      g_counting = false;
      EXPECT_EQ(g_allocations, 0) << engine << ", scenario " << scenario;
      EXPECT_TRUE(out.allFinite()) << engine << ", scenario " << scenario;
    }
  }
#endif
}

}  // namespace
