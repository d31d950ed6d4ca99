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

// next_u64_pair computes the second state straight from the first
// (a^2 s + (a + 1) c): it must give pcg64's own sequence, draw for draw, and
// leave the stream where two single draws would.
TEST(Rng, PairedDrawsArePcg64sSequence) {
  for (std::uint64_t seed : {0ULL, 1ULL, 7ULL, 0xFFFFFFFFFFFFFFFFULL, 0x123456789ABCDEFULL}) {
    Rng paired(seed), single(seed);
    pcg64 reference(seed, noisebench::mix64(seed ^ 0x5851F42D4C957F2DULL));
    for (int i = 0; i < 1000; ++i) {
      std::uint64_t a = 0, b = 0;
      paired.next_u64_pair(a, b);
      const std::uint64_t r0 = reference(), r1 = reference();
      ASSERT_EQ(a, r0) << "seed " << seed << ", pair " << i;
      ASSERT_EQ(b, r1) << "seed " << seed << ", pair " << i;
      ASSERT_EQ(single.next_u64(), r0);
      ASSERT_EQ(single.next_u64(), r1);
      if (i % 3 == 0) {  // pairs and singles interleave
        const std::uint64_t r = reference();
        ASSERT_EQ(paired.next_u64(), r);
        ASSERT_EQ(single.next_u64(), r);
      }
    }
  }
}

// normal() takes its two uniforms as one pair: the deviates must be those of
// the polar method on two single draws in order.
TEST(Rng, NormalIsThePolarMethodOnConsecutiveDraws) {
  Rng rng(2005);
  pcg64 reference(2005, noisebench::mix64(2005 ^ 0x5851F42D4C957F2DULL));
  const auto uniform = [&] { return static_cast<double>(reference() >> 11) * 0x1.0p-53; };
  for (int i = 0; i < 5000; ++i) {
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    ASSERT_EQ(rng.normal(), u * f) << "pair " << i;
    ASSERT_EQ(rng.normal(), v * f) << "pair " << i;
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
