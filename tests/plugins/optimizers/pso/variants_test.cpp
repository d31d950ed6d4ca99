// The implementation details a 2005 PSO may have had (docs/pso.md, "Variants
// of the implementation"): velocity clamp, boundary `none`, the particle in
// its own neighbourhood or not, asynchronous updates, the neighbourhood best
// from positions, per-particle coefficients. Each is checked against a step
// computed here from the run's own random streams: a small swarm on the
// noise-free sphere, every evaluated point compared with the point the rule
// gives. Each case is also checked to differ from the default, so that an
// option that did nothing would fail.
#include "pso_harness.hpp"
#include "topology.hpp"

#include <noisebench/error.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
using pso_test::registry;

/// Forwards to the budgeted objective and keeps every evaluated point, in order.
class PointRecorder final : public noisebench::Objective {
 public:
  explicit PointRecorder(noisebench::Objective& inner) : inner_(inner) {}
  const noisebench::ProblemInfo& info() const noexcept override { return inner_.info(); }
  std::int64_t budget() const noexcept override { return inner_.budget(); }
  std::int64_t used() const noexcept override { return inner_.used(); }
  bool stopped() const noexcept override { return inner_.stopped(); }
  noisebench::EvalResult evaluate(const noisebench::CandidatesRef& x, noisebench::ValuesRef out) noexcept override {
    const auto r = inner_.evaluate(x, out);
    for (Eigen::Index c = 0; c < r.evaluated; ++c) points.push_back(x.col(c));
    batch_sizes.push_back(x.cols());
    return r;
  }
  std::vector<Eigen::VectorXd> points;
  std::vector<Eigen::Index> batch_sizes;

 private:
  noisebench::Objective& inner_;
};

struct Trace {
  std::vector<Eigen::VectorXd> points;
  std::vector<Eigen::Index> batch_sizes;
};

constexpr double kLo = -5.12, kHi = 5.12;

json sphere(int d) { return {{"dimension", d}, {"lower", kLo}, {"upper", kHi}}; }

/// Runs the real plugin on the noise-free sphere with the harness's seeding.
Trace run_plugin(const json& params, int d, std::int64_t budget, std::uint64_t seed) {
  using namespace noisebench;
  auto problem = registry().make_problem("sphere", sphere(d));
  const ProblemInfo info = problem->info();
  NoiseStack noise;
  auto optimizer = registry().make_optimizer("pso", params);
  const std::uint64_t rs = run_seed(seed, "pso-test", 0);
  Rng init(stream_seed(rs, Purpose::initialisation)), algorithm(stream_seed(rs, Purpose::algorithm));
  Rng problem_rng(stream_seed(rs, Purpose::problem)), noise_rng(stream_seed(rs, Purpose::noise));
  BudgetedObjective objective(*problem, info, noise, budget, problem_rng, noise_rng);
  PointRecorder rec(objective);
  pso_test::RecordingObserver observer;
  RunContext ctx{init, algorithm, observer};
  optimizer->run(rec, ctx);
  return {rec.points, rec.batch_sizes};
}

/// The rule written out plainly, for a swarm on the noise-free sphere in the
/// box [kLo, kHi]^d (w = 0.6, pw = nw = 2). Returns every evaluated point in
/// order.
struct Reference {
  int n = 2, d = 1;
  double v_init = 0.5, v_max = 0.0;          // v_max: fraction of the width, 0 = none
  bool bounded = true;                       // false: boundary none
  std::string rule = "clamp_zero_velocity";  // or clamp, reflect (bounded only)
  bool self = true, async = false, positions = false, per_particle = false;
  noisebench::pso::Topology topology = noisebench::pso::Topology::global;

  std::vector<Eigen::VectorXd> run(std::int64_t budget, std::uint64_t seed) const {
    using namespace noisebench;
    const std::uint64_t rs = run_seed(seed, "pso-test", 0);
    Rng init(stream_seed(rs, Purpose::initialisation)), alg(stream_seed(rs, Purpose::algorithm));
    const double w = 0.6, c = 2.0 * 0x1.0p-32, width = kHi - kLo;
    Eigen::MatrixXd x(d, n), v(d, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < d; ++j) x(j, i) = init.uniform(kLo, kHi);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < d; ++j) v(j, i) = alg.uniform(-width * v_init, width * v_init);
    auto f = [](const Eigen::VectorXd& y) { return y.squaredNorm(); };
    std::vector<Eigen::VectorXd> out;
    Eigen::VectorXd fx(n);
    for (int i = 0; i < n; ++i) {
      out.push_back(x.col(i));
      fx[i] = f(x.col(i));
    }
    Eigen::MatrixXd p = x;
    Eigen::VectorXd fp = fx;
    auto best_of = [&](int i, const Eigen::VectorXd& values) {
      const auto nb = pso::neighbours(topology, i, n, 1, self);
      int b = nb[0];
      for (int j : nb)
        if (values[j] < values[b]) b = j;
      return b;
    };
    auto move = [&](int i, const Eigen::MatrixXd& g, int b) {
      std::uint64_t u = per_particle ? alg.next_u64() : 0;
      for (int j = 0; j < d; ++j) {
        if (!per_particle) u = alg.next_u64();
        const double a1 = c * static_cast<double>(u >> 32), a2 = c * static_cast<double>(u & 0xFFFFFFFFu);
        double vj = w * (v(j, i) + a1 * (p(j, i) - x(j, i)) + a2 * (g(j, b) - x(j, i)));
        if (v_max > 0) vj = std::clamp(vj, -v_max * width, v_max * width);
        double xj = x(j, i) + vj;
        if (bounded && (xj < kLo || xj > kHi)) {
          if (rule == "reflect") {  // fold into the box, as between two mirrors
            double t = std::fmod(xj - kLo, 2.0 * width);
            if (t < 0.0) t += 2.0 * width;
            xj = kLo + (t <= width ? t : 2.0 * width - t);
            vj = -vj;
          } else {
            xj = std::clamp(xj, kLo, kHi);
            if (rule == "clamp_zero_velocity") vj = 0.0;
          }
        }
        v(j, i) = vj;
        x(j, i) = xj;
      }
    };
    auto evaluate = [&](int i) {
      out.push_back(x.col(i));
      fx[i] = f(x.col(i));
      if (fx[i] < fp[i]) {
        p.col(i) = x.col(i);
        fp[i] = fx[i];
      }
    };
    while (static_cast<std::int64_t>(out.size()) + n <= budget) {
      if (async) {
        for (int i = 0; i < n; ++i) {
          move(i, positions ? x : p, best_of(i, positions ? fx : fp));
          evaluate(i);
        }
      } else {
        std::vector<int> b(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) b[static_cast<std::size_t>(i)] = best_of(i, positions ? fx : fp);
        const Eigen::MatrixXd g = positions ? Eigen::MatrixXd(x) : Eigen::MatrixXd(p);
        for (int i = 0; i < n; ++i) move(i, g, b[static_cast<std::size_t>(i)]);
        for (int i = 0; i < n; ++i) evaluate(i);
      }
    }
    return out;
  }
};

void expect_same_points(const std::vector<Eigen::VectorXd>& got, const std::vector<Eigen::VectorXd>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    ASSERT_EQ(got[k].size(), want[k].size());
    for (Eigen::Index j = 0; j < got[k].size(); ++j) {
      EXPECT_NEAR(got[k][j], want[k][j], 1e-12 * (1.0 + std::abs(want[k][j]))) << "point " << k << ", coordinate " << j;
    }
  }
}

bool any_differs(const std::vector<Eigen::VectorXd>& a, const std::vector<Eigen::VectorXd>& b) {
  if (a.size() != b.size()) return true;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if ((a[k] - b[k]).cwiseAbs().maxCoeff() > 1e-9) return true;
  }
  return false;
}

json base(int n) { return {{"swarm_size", n}, {"topology", "global"}}; }

TEST(PsoVariants, ReferenceReproducesTheDefaultRule) {
  // The reference's default path is the plugin's default path, coordinate for coordinate.
  Reference ref;
  ref.n = 3;
  ref.d = 2;
  expect_same_points(run_plugin(base(3), 2, 30, 7).points, ref.run(30, 7));
}

TEST(PsoVariants, VelocityClampNeverExceedsVmax) {
  // v_max = 0.05 of the width 10.24: |v| <= 0.512. With boundary none the
  // step between a particle's successive positions is its velocity.
  json params = base(4);
  params["v_max"] = 0.05;
  params["v_init"] = 1.0;
  params["boundary"] = "none";
  const int n = 4, d = 3;
  const auto points = run_plugin(params, d, 4 * 60, 3).points;
  double largest = 0;
  for (std::size_t k = n; k < points.size(); ++k) {
    largest = std::max(largest, (points[k] - points[k - n]).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(largest, 0.05 * 10.24 * (1 + 1e-12));
  EXPECT_GT(largest, 0.05 * 10.24 * 0.99);  // the clamp is reached: the initial velocities are up to 10.24

  Reference ref;
  ref.n = n;
  ref.d = d;
  ref.v_init = 1.0;
  ref.v_max = 0.05;
  ref.bounded = false;
  expect_same_points(points, ref.run(4 * 60, 3));

  // Without the clamp the first steps are far longer.
  params.erase("v_max");
  const auto free = run_plugin(params, d, 4 * 60, 3).points;
  double free_largest = 0;
  for (std::size_t k = n; k < free.size(); ++k) {
    free_largest = std::max(free_largest, (free[k] - free[k - n]).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(free_largest, 1.0);
}

// The clamped velocity takes the same paired, two-coordinates-at-a-time path
// as the default move: every evaluated point must be the scalar rule's to
// the bit, for every boundary rule, an odd dimension (the last coordinate
// moves alone) and a limit the velocities reach often.
TEST(PsoVariants, VelocityClampedMovesAreTheScalarRuleToTheBit) {
  for (const char* rule : {"clamp_zero_velocity", "clamp", "reflect", "none"}) {
    for (const double v_max : {0.02, 0.1}) {
      SCOPED_TRACE(std::string(rule) + ", v_max " + std::to_string(v_max));
      const int n = 4, d = 5;
      json params = base(n);
      params["v_max"] = v_max;
      params["v_init"] = 1.0;
      params["boundary"] = rule;
      Reference ref;
      ref.n = n;
      ref.d = d;
      ref.v_init = 1.0;
      ref.v_max = v_max;
      ref.bounded = std::string(rule) != "none";
      if (ref.bounded) ref.rule = rule;
      const auto got = run_plugin(params, d, 40 * n, 11).points;
      const auto want = ref.run(40 * n, 11);
      ASSERT_EQ(got.size(), want.size());
      int clamped = 0;
      for (std::size_t k = 0; k < got.size(); ++k) {
        for (int j = 0; j < d; ++j) {
          ASSERT_EQ(got[k][j], want[k][j]) << "point " << k << ", coordinate " << j;
          if (k >= static_cast<std::size_t>(n) &&
              std::abs(got[k][j] - got[k - n][j]) >= v_max * (kHi - kLo) * (1 - 1e-12)) {
            ++clamped;
          }
        }
      }
      EXPECT_GT(clamped, 10);  // the limit is reached, so the clamp is exercised
    }
  }
}

TEST(PsoVariants, FirstClampedStepComputedByHand) {
  // One particle, one dimension: its own best is where it stands, so the
  // first move is x1 = x0 + clamp(0.6 v0, -v_max w, v_max w) whatever r1, r2.
  using namespace noisebench;
  const double limit = 0.1 * 10.24;
  double x0 = 0, v0 = 0;
  std::uint64_t seed = 0;
  for (std::uint64_t s = 1; s < 100 && seed == 0; ++s) {  // a seed where the clamp bites
    const std::uint64_t rs = run_seed(s, "pso-test", 0);
    Rng init(stream_seed(rs, Purpose::initialisation)), alg(stream_seed(rs, Purpose::algorithm));
    x0 = init.uniform(kLo, kHi);
    v0 = alg.uniform(-10.24, 10.24);  // v_init = 1
    if (std::abs(0.6 * v0) > 2 * limit) seed = s;
  }
  ASSERT_NE(seed, 0u);
  json params = {{"swarm_size", 1}, {"v_init", 1.0}, {"v_max", 0.1}, {"boundary", "none"}};
  const auto points = run_plugin(params, 1, 2, seed).points;
  ASSERT_EQ(points.size(), 2u);
  EXPECT_DOUBLE_EQ(points[0][0], x0);
  EXPECT_DOUBLE_EQ(points[1][0], x0 + std::clamp(0.6 * v0, -limit, limit));
}

TEST(PsoVariants, BoundaryNoneEvaluatesPointsOutsideTheBounds) {
  // Find a seed whose single particle leaves the box on its first move:
  // x1 = x0 + 0.6 v0 (own best = own position), with v0 up to 10.24.
  using namespace noisebench;
  std::uint64_t seed = 0;
  double x1 = 0;
  for (std::uint64_t s = 1; s < 100 && seed == 0; ++s) {
    const std::uint64_t rs = run_seed(s, "pso-test", 0);
    Rng init(stream_seed(rs, Purpose::initialisation)), alg(stream_seed(rs, Purpose::algorithm));
    const double x0 = init.uniform(kLo, kHi);
    const double step = 0.6 * alg.uniform(-10.24, 10.24);
    if (std::abs(x0 + step) > kHi + 1.0) {
      seed = s;
      x1 = x0 + step;
    }
  }
  ASSERT_NE(seed, 0u);
  const json params = {{"swarm_size", 1}, {"v_init", 1.0}, {"boundary", "none"}};
  const auto points = run_plugin(params, 1, 2, seed).points;
  ASSERT_EQ(points.size(), 2u);
  EXPECT_DOUBLE_EQ(points[1][0], x1);  // evaluated where it flew, outside [-5.12, 5.12]
  EXPECT_GT(std::abs(points[1][0]), kHi);

  // The default rule puts it on the wall instead.
  const auto walled = run_plugin({{"swarm_size", 1}, {"v_init", 1.0}}, 1, 2, seed).points;
  EXPECT_DOUBLE_EQ(std::abs(walled[1][0]), kHi);
}

TEST(PsoVariants, AsynchronousUsesANeighboursNewPersonalBestWithinTheIteration) {
  // Two particles, global neighbourhood. Choose a seed where particle 0's
  // first move lands better than both initial bests: asynchronously,
  // particle 1 then follows that new point in the same iteration; synchronously
  // it follows the old best.
  using namespace noisebench;
  Reference sync_ref, async_ref;
  async_ref.async = true;
  std::uint64_t seed = 0;
  for (std::uint64_t s = 1; s < 500 && seed == 0; ++s) {
    const auto a = async_ref.run(4, s), b = sync_ref.run(4, s);
    const double f0 = a[0].squaredNorm(), f1 = a[1].squaredNorm(), f2 = a[2].squaredNorm();
    if (f2 < std::min(f0, f1) && std::abs(a[3][0] - b[3][0]) > 1e-6) seed = s;
  }
  ASSERT_NE(seed, 0u);
  json params = base(2);
  params["update"] = "asynchronous";
  const Trace async_run = run_plugin(params, 1, 4, seed);
  expect_same_points(async_run.points, async_ref.run(4, seed));
  // Particle 1's step by hand: x1' = x1 + 0.6 (v1 + 2 r1 (p1 - x1) + 2 r2 (x0' - x1)), x0' its attractor.
  {
    const std::uint64_t rs = run_seed(seed, "pso-test", 0);
    Rng alg(stream_seed(rs, Purpose::algorithm));
    (void)alg.uniform();                         // v0
    const double v1 = alg.uniform(-5.12, 5.12);  // v_init 0.5 of the width 10.24
    (void)alg.next_u64();                        // particle 0's r1, r2
    const std::uint64_t u = alg.next_u64();
    const double r1 = static_cast<double>(u >> 32) * 0x1.0p-32, r2 = static_cast<double>(u & 0xFFFFFFFFu) * 0x1.0p-32;
    const double x1 = async_run.points[1][0], x0_new = async_run.points[2][0];
    EXPECT_NEAR(async_run.points[3][0], x1 + 0.6 * (v1 + 2 * r1 * (x1 - x1) + 2 * r2 * (x0_new - x1)), 1e-12);
  }
  // Iteration 0 is one batch; then one particle per batch.
  ASSERT_EQ(async_run.batch_sizes.size(), 3u);
  EXPECT_EQ(async_run.batch_sizes[0], 2);
  EXPECT_EQ(async_run.batch_sizes[1], 1);
  EXPECT_EQ(async_run.batch_sizes[2], 1);

  const Trace sync_run = run_plugin(base(2), 1, 4, seed);
  expect_same_points(sync_run.points, sync_ref.run(4, seed));
  EXPECT_TRUE(any_differs(async_run.points, sync_run.points));
}

TEST(PsoVariants, AsynchronousRingMatchesTheReferenceOverManyIterations) {
  Reference ref;
  ref.n = 5;
  ref.d = 3;
  ref.async = true;
  ref.topology = noisebench::pso::Topology::ring;
  json params = {{"swarm_size", 5}, {"update", "asynchronous"}};
  expect_same_points(run_plugin(params, 3, 5 * 40, 5).points, ref.run(5 * 40, 5));
}

TEST(PsoVariants, PerParticleCoefficientsShareR1AndR2AcrossDimensions) {
  // Particle 0 of two in 3-D: with one pair (r1, r2) for all dimensions,
  // x'_j - x_j - 0.6 v_j = 0.6 (2 r1 (p_j - x_j) + 2 r2 (g_j - x_j)) for every j.
  // Its own best is where it stands, so the bracket is 2 r2 (g_j - x_j): the
  // ratio (x'_j - x_j - 0.6 v_j) / (1.2 (g_j - x_j)) is the same r2 in every
  // dimension, and is the low half of the first draw after the velocities.
  using namespace noisebench;
  json params = base(2);
  params["coefficients"] = "per_particle";
  std::uint64_t seed = 1;
  auto points = run_plugin(params, 3, 4, seed).points;
  while (points[0].squaredNorm() <= points[1].squaredNorm()) points = run_plugin(params, 3, 4, ++seed).points;
  ASSERT_EQ(points.size(), 4u);
  const std::uint64_t rs = run_seed(seed, "pso-test", 0);
  Rng alg(stream_seed(rs, Purpose::algorithm));
  Eigen::MatrixXd v(3, 2);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j) v(j, i) = alg.uniform(-5.12, 5.12);
  const std::uint64_t u = alg.next_u64();
  const double r2 = static_cast<double>(u & 0xFFFFFFFFu) * 0x1.0p-32;
  for (int j = 0; j < 3; ++j) {
    const double x = points[0][j], g = points[1][j];
    const double xn = std::clamp(x + 0.6 * (v(j, 0) + 2 * r2 * (g - x)), kLo, kHi);
    EXPECT_NEAR(points[2][j], xn, 1e-12) << "dimension " << j;
  }
  Reference ref;
  ref.d = 3;
  ref.per_particle = true;
  expect_same_points(run_plugin(params, 3, 40, seed).points, ref.run(40, seed));
  EXPECT_TRUE(any_differs(run_plugin(base(2), 3, 40, seed).points, ref.run(40, seed)));
}

TEST(PsoVariants, NeighbourhoodBestFromPositions) {
  Reference ref;
  ref.n = 4;
  ref.d = 2;
  ref.positions = true;
  ref.topology = noisebench::pso::Topology::ring;
  json params = {{"swarm_size", 4}, {"neighbourhood_best", "position"}};
  const auto got = run_plugin(params, 2, 4 * 30, 9).points;
  expect_same_points(got, ref.run(4 * 30, 9));
  EXPECT_TRUE(any_differs(got, run_plugin({{"swarm_size", 4}}, 2, 4 * 30, 9).points));
  // Asynchronously too: particle i follows its neighbours' positions as they are now.
  ref.async = true;
  params["update"] = "asynchronous";
  expect_same_points(run_plugin(params, 2, 4 * 30, 9).points, ref.run(4 * 30, 9));
}

TEST(PsoVariants, NeighbourhoodWithoutSelf) {
  Reference ref;
  ref.n = 5;
  ref.d = 2;
  ref.self = false;
  ref.topology = noisebench::pso::Topology::ring;
  json params = {{"swarm_size", 5}, {"neighbourhood_self", false}};
  const auto got = run_plugin(params, 2, 5 * 30, 4).points;
  expect_same_points(got, ref.run(5 * 30, 4));
  EXPECT_TRUE(any_differs(got, run_plugin({{"swarm_size", 5}}, 2, 5 * 30, 4).points));
  // Global without self: everyone follows the best of the others.
  ref.topology = noisebench::pso::Topology::global;
  params["topology"] = "global";
  expect_same_points(run_plugin(params, 2, 5 * 30, 4).points, ref.run(5 * 30, 4));
}

TEST(PsoVariants, AsynchronousReevaluationKeepsTheBudgetAndOrder) {
  // pso_min asynchronously: each particle's move is evaluated, then its
  // personal best, as batches of one; 8000 evaluations are spent exactly.
  json params = {{"update", "asynchronous"}};
  pso_test::Setup setup;
  setup.optimizer = "pso_min";
  setup.optimizer_params = params;
  setup.problem_params = sphere(30);
  setup.gaussian_sigma = 1.0;
  const auto out = pso_test::run(std::move(setup));
  EXPECT_EQ(out.used, 8000);
  EXPECT_EQ(out.calls.front().asked, 20);  // iteration 0 is one batch
  for (std::size_t k = 1; k < out.calls.size(); ++k) EXPECT_EQ(out.calls[k].asked, 1);
  EXPECT_LT(out.true_value, 20.0);  // it optimises
}

TEST(PsoVariants, OcbaRefusesWhatItCannotDo) {
  auto rejection = [](const json& p) {
    try {
      registry().make_optimizer("pso_ocba", p);
    } catch (const std::exception& e) {  // the loader reports a plugin's refusal as its own error type
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(rejection({{"update", "asynchronous"}}),
            "pso_ocba: update must be \"synchronous\" (OCBA allocates samples over the whole swarm's candidates), "
            "got \"asynchronous\"");
  EXPECT_EQ(rejection({{"neighbourhood_best", "position"}}),
            "pso_ocba: neighbourhood_best must be \"personal_best\" (OCBA ranks personal bests), got \"position\"");
  EXPECT_EQ(rejection({{"v_max", 0.5}, {"coefficients", "per_particle"}, {"boundary", "none"}}), "accepted");
}

}  // namespace
