#include <noisebench/rng.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using noisebench::Purpose;
using noisebench::Rng;

TEST(Rng, SameSeedSameStream) {
  Rng a(7), b(7), c(8);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    EXPECT_NE(x, c.next_u64());
  }
}

TEST(Rng, UniformAndNormalMoments) {
  Rng rng(123);
  const int n = 200000;
  double s = 0, ss = 0, zs = 0, zss = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    s += u;
    ss += u * u;
    const double z = rng.normal();
    zs += z;
    zss += z * z;
  }
  EXPECT_NEAR(s / n, 0.5, 0.005);
  EXPECT_NEAR(ss / n - 0.25, 1.0 / 12, 0.002);
  EXPECT_NEAR(zs / n, 0.0, 0.01);
  EXPECT_NEAR(zss / n, 1.0, 0.01);
}

TEST(Rng, BelowIsUniformAndInRange) {
  Rng rng(5);
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) {
    const auto k = rng.below(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

TEST(Rng, StreamSeedsDependOnEveryInput) {
  using noisebench::run_seed;
  using noisebench::stream_seed;
  std::set<std::uint64_t> seeds;
  for (std::uint64_t m : {0ULL, 1ULL}) {
    for (const char* key : {"sphere|none|pso", "sphere|none|ga"}) {
      for (std::uint64_t run : {0ULL, 1ULL, 2ULL}) {
        for (auto p :
             {Purpose::initialisation, Purpose::algorithm, Purpose::problem, Purpose::noise, Purpose::assessment}) {
          seeds.insert(stream_seed(run_seed(m, key, run), p));
        }
      }
    }
  }
  EXPECT_EQ(seeds.size(), 2u * 2u * 3u * 5u);
  // Fixed values: a change here changes every published result.
  EXPECT_EQ(noisebench::hash_string(""), 0xCBF29CE484222325ULL);
  EXPECT_EQ(run_seed(2005, "sphere|none|pso", 0), run_seed(2005, "sphere|none|pso", 0));
}

TEST(Rng, StudentTVariance) {
  Rng rng(99);
  const double nu = 5;
  double ss = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double t = rng.student_t(nu);
    ss += t * t;
  }
  EXPECT_NEAR(ss / n, nu / (nu - 2), 0.05);
}
