// The plugin against a direct nlopt::opt call with the same algorithm, seed
// and budget: on a noise-free problem the results must agree to the last bit.
//
// The direct call mirrors the documented mapping: bounds = the problem's box,
// start = the box's centre, maxeval = the budget, tolerances off, the local
// optimizer (MLSL) with local_xtol_rel 1e-4 and local_ftol_rel 1e-6, and
// nlopt::srand(upper 32 bits of the first draw of the algorithm stream).
#include "nlopt_harness.hpp"

#include <nlopt.hpp>

#include <algorithm>

namespace {

using nbtest::Sphere;

struct Direct {
  std::vector<double> x;
  double f = HUGE_VAL;
  int evaluations = 0;
  std::vector<double> values;  // every value NLopt saw, in order
  Eigen::VectorXd best_x;      // its best evaluation
  double best = HUGE_VAL;
};

double sphere_callback(unsigned n, const double* x, double*, void* data) {
  auto& d = *static_cast<Direct*>(data);
  ++d.evaluations;
  double s = 0;
  for (unsigned i = 0; i < n; ++i) {
    const double t = x[i] - nbtest::shift(static_cast<int>(i));
    s += t * t;
  }
  d.values.push_back(s);
  if (s < d.best) {
    d.best = s;
    d.best_x = Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  return s;
}

Direct direct(nlopt::algorithm a, int d, int budget, std::uint64_t algorithm_seed, bool with_local) {
  nlopt::opt opt(a, static_cast<unsigned>(d));
  opt.set_lower_bounds(-5.12);
  opt.set_upper_bounds(5.12);
  opt.set_maxeval(budget);
  if (with_local) {
    nlopt::opt local(nlopt::LN_COBYLA, static_cast<unsigned>(d));
    local.set_xtol_rel(1e-4);
    local.set_ftol_rel(1e-6);
    opt.set_local_optimizer(local);
  }
  Direct out;
  opt.set_min_objective(&sphere_callback, &out);
  noisebench::Rng rng(algorithm_seed);
  nlopt::srand(static_cast<unsigned long>(rng.next_u64() >> 32));
  out.x.assign(static_cast<std::size_t>(d), 0.0);
  try {
    opt.optimize(out.x, out.f);
  } catch (const nlopt::roundoff_limited&) {
    // x and f still hold NLopt's best point.
  }
  return out;
}

struct Case {
  const char* name;
  nlopt::algorithm id;
  bool with_local;
};

class SameAsDirectCall : public ::testing::TestWithParam<Case> {};

TEST_P(SameAsDirectCall, BitIdentical) {
  const Case c = GetParam();
  constexpr int kD = 10;
  for (const int budget : {333, 2000}) {
    for (const std::uint64_t run : {0u, 1u}) {
      Sphere sphere(kD);
      const auto opt = nbtest::make({{"algorithm", c.name}});
      const auto mine = nbtest::run(*opt, sphere, budget, run);
      const Direct ref = direct(c.id, kD, budget, nbtest::Seeds(run).algorithm, c.with_local);
      const Eigen::VectorXd ref_x = Eigen::Map<const Eigen::VectorXd>(ref.x.data(), kD);
      // The same evaluations in the same order, as far as the budget goes.
      const std::size_t k = std::min(mine.observed.size(), ref.values.size());
      ASSERT_GT(k, 0u);
      EXPECT_EQ(0, std::memcmp(mine.observed.data(), ref.values.data(), k * sizeof(double))) << c.name;
      // The recommendation is NLopt's best evaluation; NLopt returns that
      // point itself except MLSL, which returns the start of a local search.
      EXPECT_TRUE(nbtest::same_bits(mine.result.recommendation, ref.best_x)) << c.name;
      EXPECT_EQ(mine.result.believed, ref.best) << c.name;
      if (c.id == nlopt::GN_MLSL) continue;
      EXPECT_TRUE(nbtest::same_bits(mine.result.recommendation, ref_x))
          << c.name << " budget " << budget << " run " << run << "\nplugin " << mine.result.recommendation.transpose()
          << "\nnlopt  " << ref_x.transpose() << "\nevaluations " << mine.used << " vs " << ref.evaluations;
      EXPECT_EQ(mine.result.believed, ref.f) << c.name;
      // Where NLopt itself stays within maxeval, the plugin evaluates as often.
      if (ref.evaluations <= budget) {
        EXPECT_EQ(mine.used, ref.evaluations) << c.name;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Nlopt, SameAsDirectCall,
    ::testing::Values(Case{"LN_SBPLX", nlopt::LN_SBPLX, false}, Case{"LN_NELDERMEAD", nlopt::LN_NELDERMEAD, false},
                      Case{"LN_BOBYQA", nlopt::LN_BOBYQA, false}, Case{"GN_CRS2_LM", nlopt::GN_CRS2_LM, false},
                      Case{"GN_ISRES", nlopt::GN_ISRES, false}, Case{"GN_ESCH", nlopt::GN_ESCH, false},
                      Case{"LN_PRAXIS", nlopt::LN_PRAXIS, false}, Case{"GN_MLSL", nlopt::GN_MLSL, true},
                      Case{"GN_DIRECT_L", nlopt::GN_DIRECT_L, false}),
    [](const auto& info) { return std::string(info.param.name); });

}  // namespace
