// A batch evaluation of bbob / bbob_noisy allocates nothing: malloc is
// interposed (glibc) and counted around evaluate and evaluate_true of every
// function through the loader. Separate binary, because interposing malloc
// concerns the whole process.
#include "test_support.hpp"

#include <noisebench/problem.hpp>

#include <gtest/gtest.h>

#include <cstddef>

#include "count_allocations.hpp"

namespace {

TEST(BbobAllocations, ABatchAllocatesNothing) {
#ifndef NOISEBENCH_COUNT_ALLOCATIONS
  GTEST_SKIP() << "allocation counting needs glibc without sanitizers";
#else
  std::vector<int> ids;
  for (int id = 1; id <= 24; ++id) ids.push_back(id);
  for (int id = 101; id <= 130; ++id) ids.push_back(id);
  for (int d : {2, 10, 40}) {
    Eigen::MatrixXd x = Eigen::MatrixXd::Random(d, 20) * 6.0;
    Eigen::VectorXd out(20);
    for (int id : ids) {
      auto p = noisebench::test::bundled().make_problem(id > 100 ? "bbob_noisy" : "bbob",
                                                        {{"function", id}, {"dimension", d}});
      noisebench::Rng rng(3);
      noisebench::test::g_allocations = 0;
      noisebench::test::g_counting = true;
      p->evaluate(x, out, rng);
      p->evaluate_true(x, out);
      noisebench::test::g_counting = false;
      EXPECT_EQ(noisebench::test::g_allocations, 0) << "f" << id << " d" << d;
      EXPECT_TRUE(out.allFinite()) << "f" << id << " d" << d;
    }
  }
#endif
}

}  // namespace
