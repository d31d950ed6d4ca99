// Seeds: a fixed seed gives bit-identical runs, also when runs execute at
// the same time in two threads (NLopt's random state is thread-local); a
// different seed changes the stochastic algorithms and nothing else.
#include "nlopt_harness.hpp"

#include <nlopt.hpp>

#include <atomic>
#include <thread>

namespace {

using nbtest::Sphere;

struct Fingerprint {
  Eigen::VectorXd recommendation;
  double believed = 0;
  std::vector<double> observed;
  std::int64_t used = 0;
};

bool operator==(const Fingerprint& a, const Fingerprint& b) {
  if (!nbtest::same_bits(a.recommendation, b.recommendation) || a.used != b.used) return false;
  if (std::memcmp(&a.believed, &b.believed, sizeof(double)) != 0) return false;
  return a.observed.size() == b.observed.size() &&
         std::memcmp(a.observed.data(), b.observed.data(), a.observed.size() * sizeof(double)) == 0;
}

// A noisy run (sigma 0.1), so that the noise stream is exercised as well.
Fingerprint fingerprint(noisebench::Optimizer& opt, std::uint64_t run, std::int64_t budget = 700) {
  Sphere sphere(6);
  const auto out = nbtest::run(opt, sphere, budget, run, 0.1);
  return {out.result.recommendation, out.result.believed, out.observed, out.used};
}

const char* const kStochastic[] = {"GN_CRS2_LM", "GN_ISRES", "GN_ESCH", "GN_MLSL", "LN_PRAXIS", "GN_DIRECT_L_RAND"};
const char* const kDeterministic[] = {"LN_SBPLX",  "LN_NELDERMEAD", "LN_BOBYQA",
                                      "LN_COBYLA", "GN_DIRECT_L",   "GN_MLSL_LDS"};

TEST(NloptDeterminism, FixedSeedBitIdentical) {
  for (const char* a : kStochastic) {
    const auto opt = nbtest::make({{"algorithm", a}, {"start", "random"}});
    EXPECT_TRUE(fingerprint(*opt, 4) == fingerprint(*opt, 4)) << a;
  }
}

// The seed reaches NLopt: noise-free, another algorithm stream changes the
// points a stochastic algorithm evaluates.
TEST(NloptDeterminism, AlgorithmSeedChangesStochasticAlgorithms) {
  for (const char* a : {"GN_CRS2_LM", "GN_ISRES", "GN_ESCH", "GN_MLSL"}) {
    // Short local searches, so that MLSL reaches its random sample points.
    const auto opt = nbtest::make({{"algorithm", a}, {"local_xtol_rel", 1e-2}, {"local_ftol_rel", 1e-3}});
    Sphere s1(6), s2(6);
    const auto o1 = nbtest::run(*opt, s1, 3000, 0);
    const auto o2 = nbtest::run(*opt, s2, 3000, 1);
    ASSERT_EQ(o1.observed.size(), o2.observed.size()) << a;
    EXPECT_NE(0, std::memcmp(o1.observed.data(), o2.observed.data(), o1.observed.size() * sizeof(double))) << a;
  }
}

// Deterministic algorithms do not depend on the seed at all (noise-free,
// start at the centre): the table's "random" marks are not missing any.
TEST(NloptDeterminism, DeterministicAlgorithmsIgnoreTheSeed) {
  for (const char* a : kDeterministic) {
    const auto opt = nbtest::make({{"algorithm", a}});
    Sphere s1(6), s2(6);
    const auto o1 = nbtest::run(*opt, s1, 500, 0);
    const auto o2 = nbtest::run(*opt, s2, 500, 1);
    EXPECT_TRUE(nbtest::same_bits(o1.result.recommendation, o2.result.recommendation)) << a;
  }
}

// Two runs at once in two threads, each repeated, against the same runs one
// after the other: NLopt's thread-local stream keeps them apart. Each thread
// owns its optimizer instance, as the runner's runs do.
TEST(NloptDeterminism, ConcurrentRunsMatchSerialRuns) {
  for (const char* a : kStochastic) {
    const auto serial_opt = nbtest::make({{"algorithm", a}});
    const Fingerprint want0 = fingerprint(*serial_opt, 10);
    const Fingerprint want1 = fingerprint(*serial_opt, 11);
    const auto opt0 = nbtest::make({{"algorithm", a}});
    const auto opt1 = nbtest::make({{"algorithm", a}});
    constexpr int kRepeats = 4;
    std::vector<Fingerprint> got0(kRepeats), got1(kRepeats), same(kRepeats);
    std::thread t0([&] {
      for (int k = 0; k < kRepeats; ++k) got0[k] = fingerprint(*opt0, 10);
    });
    std::thread t1([&] {
      for (int k = 0; k < kRepeats; ++k) got1[k] = fingerprint(*opt1, k % 2 == 0 ? 11 : 10);
    });
    t0.join();
    t1.join();
    for (int k = 0; k < kRepeats; ++k) {
      EXPECT_TRUE(got0[k] == want0) << a << " thread 0 repeat " << k;
      EXPECT_TRUE(got1[k] == (k % 2 == 0 ? want1 : want0)) << a << " thread 1 repeat " << k;
    }
  }
}

// Seeding one thread leaves another thread's stream alone even when a run in
// that thread is already under way: the second thread reseeds repeatedly
// while the first runs a long stochastic optimisation.
TEST(NloptDeterminism, ReseedingAnotherThreadDoesNotDisturbARun) {
  const auto opt = nbtest::make({{"algorithm", "GN_CRS2_LM"}});
  const Fingerprint want = fingerprint(*opt, 21, 4000);
  std::atomic<bool> done{false};
  std::thread noisy([&] {
    while (!done.load()) nlopt::srand(12345);
  });
  const Fingerprint got = fingerprint(*opt, 21, 4000);
  done = true;
  noisy.join();
  EXPECT_TRUE(got == want);
}

}  // namespace
