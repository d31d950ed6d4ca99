// The PSO family of Pugh, Zhang & Martinoli, "Particle swarm optimization for
// unsupervised robotic learning" (IEEE SIS 2005). Per particle i, dimension j,
// with r1, r2 ~ U[0, 1] drawn per particle and per dimension:
//   v_ij <- w * (v_ij + pw r1 (p_ij - x_ij) + nw r2 (p_n(i)j - x_ij)),  x_ij <- x_ij + v_ij
// r1 and r2 are the high and low 32 bits of one 64-bit draw, over 2^32.
// pso.hpp says more; docs/pso.md gives the choices where the paper is silent
// (boundary rule, v_init, initial iteration, the random coefficients) and the
// departures from it.
//
// Everything the iteration loop touches is allocated before it starts:
// positions, velocities and personal bests are D x N matrices (one particle
// per column, so that the swarm is evaluated as one batch without copying),
// the believed values and the per-particle evaluation histories are sized N,
// and the median's value lists are reserved for the longest possible history.
#include "pso.hpp"

#include <noisebench/error.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace noisebench::pso {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Folds x back into [lo, hi] as a light ray between two mirrors would.
inline double fold(double x, double lo, double hi) noexcept {
  const double width = hi - lo;
  if (!(width > 0.0)) return lo;
  double t = std::fmod(x - lo, 2.0 * width);
  if (t < 0.0) t += 2.0 * width;
  return lo + (t <= width ? t : 2.0 * width - t);
}

/// Puts coordinate j back into [lo, hi] by the boundary rule.
template <Boundary Rule>
inline void keep_inside(double& x, double& v, double lo, double hi) noexcept {
  if constexpr (Rule == Boundary::clamp) {
    x = std::clamp(x, lo, hi);
  } else if constexpr (Rule == Boundary::clamp_zero_velocity) {
    x = std::clamp(x, lo, hi);
    v = 0.0;
  } else {
    x = fold(x, lo, hi);
    v = -v;
  }
}

/// The random coefficients of one particle and dimension come from one 64-bit
/// draw u: r1 = k1 / 2^32 with k1 the high 32 bits of u, r2 = k2 / 2^32 with k2
/// the low 32 bits, each uniform in [0, 1) on a grid of 2^-32. pw * r1 is
/// computed as c1 * k1 with c1 = pw * 2^-32: scaling by a power of two is
/// exact, so this is the same double as pw * (k1 * 2^-32) (for pw >= 2^-990;
/// likewise nw * r2).
struct Weights {
  double w, c1, c2;  ///< w, pw * 2^-32, nw * 2^-32
};

inline double high_half(std::uint64_t u) noexcept { return static_cast<double>(static_cast<std::int64_t>(u >> 32)); }
inline double low_half(std::uint64_t u) noexcept {
  return static_cast<double>(static_cast<std::int64_t>(u & 0xFFFFFFFFu));
}

/// One coordinate: the update rule, then the boundary rule.
template <Boundary Rule, bool Bounded>
inline void move_one(double& x, double& v, double p, double g, std::uint64_t u, const Weights& k, double lo,
                     double hi) noexcept {
  const double a1 = k.c1 * high_half(u);
  const double a2 = k.c2 * low_half(u);
  double vj = k.w * (v + a1 * (p - x) + a2 * (g - x));
  double xj = x + vj;
  if constexpr (Bounded) {
    if (!(xj >= lo && xj <= hi)) keep_inside<Rule>(xj, vj, lo, hi);
  }
  v = vj;
  x = xj;
}

/// Moves every particle once. One 64-bit draw per particle and dimension, in
/// the order i = 0..N-1, j = 0..D-1, gives its r1 and r2 (see Weights): one
/// draw per pair halves the generator's work, which is most of the cost of a
/// move.
///
/// The generator is a serial chain (each step needs the previous state), so
/// the draws and the update share one loop, and the update of a coordinate
/// runs while the generator's next step is in flight. With SSE2 two
/// coordinates are updated per step in one register pair: the same operations
/// in the same order as move_one, so the same doubles. The boundary rule and
/// whether the problem is bounded are template arguments, so that the loop
/// carries no switch; the generator is copied into a local so that its state
/// can stay in registers.
template <Boundary Rule, bool Bounded>
void move_swarm(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Eigen::MatrixXd& p, const Eigen::MatrixXd& g,
                const std::vector<int>& nbest, const Settings& s, const Box* bounds, Rng& rng, Eigen::Index first,
                Eigen::Index last) noexcept {
  const Eigen::Index d = x.rows();
  const Weights k{s.w, s.pw * 0x1.0p-32, s.nw * 0x1.0p-32};
  const double* lo = Bounded ? bounds->lower.data() : nullptr;
  const double* hi = Bounded ? bounds->upper.data() : nullptr;
#if defined(__SSE2__)
  // A 32-bit integer k as a double without a conversion instruction: the
  // bits of 2^52 with k in the low mantissa are the double 2^52 + k.
  const __m128i two52_bits = _mm_set1_epi64x(0x4330000000000000LL);
  const __m128d two52 = _mm_set1_pd(0x1.0p52);
  const __m128i low_mask = _mm_set1_epi64x(0xFFFFFFFFLL);
  const __m128d wv = _mm_set1_pd(k.w), c1v = _mm_set1_pd(k.c1), c2v = _mm_set1_pd(k.c2);
#endif
  Rng local = rng;
  for (Eigen::Index i = first; i < last; ++i) {
    double* xi = x.col(i).data();
    double* vi = v.col(i).data();
    const double* pi = p.col(i).data();
    const double* gi = g.col(nbest[static_cast<std::size_t>(i)]).data();
    Eigen::Index j = 0;
#if defined(__SSE2__)
    for (; j + 2 <= d; j += 2) {
      const std::uint64_t u0 = local.next_u64();
      const std::uint64_t u1 = local.next_u64();
      const __m128i uu = _mm_set_epi64x(static_cast<long long>(u1), static_cast<long long>(u0));
      const __m128d h = _mm_sub_pd(_mm_castsi128_pd(_mm_or_si128(_mm_srli_epi64(uu, 32), two52_bits)), two52);
      const __m128d l = _mm_sub_pd(_mm_castsi128_pd(_mm_or_si128(_mm_and_si128(uu, low_mask), two52_bits)), two52);
      const __m128d a1 = _mm_mul_pd(c1v, h);
      const __m128d a2 = _mm_mul_pd(c2v, l);
      const __m128d xj = _mm_loadu_pd(xi + j);
      const __m128d bracket =
          _mm_add_pd(_mm_add_pd(_mm_loadu_pd(vi + j), _mm_mul_pd(a1, _mm_sub_pd(_mm_loadu_pd(pi + j), xj))),
                     _mm_mul_pd(a2, _mm_sub_pd(_mm_loadu_pd(gi + j), xj)));
      const __m128d vn = _mm_mul_pd(wv, bracket);
      const __m128d xn = _mm_add_pd(xj, vn);
      _mm_storeu_pd(vi + j, vn);
      _mm_storeu_pd(xi + j, xn);
      if constexpr (Bounded) {
        const __m128d inside =
            _mm_and_pd(_mm_cmpge_pd(xn, _mm_loadu_pd(lo + j)), _mm_cmple_pd(xn, _mm_loadu_pd(hi + j)));
        if (_mm_movemask_pd(inside) != 3) {
          for (Eigen::Index e = j; e < j + 2; ++e) {
            if (!(xi[e] >= lo[e] && xi[e] <= hi[e])) keep_inside<Rule>(xi[e], vi[e], lo[e], hi[e]);
          }
        }
      }
    }
#endif
    for (; j < d; ++j) {
      move_one<Rule, Bounded>(xi[j], vi[j], pi[j], gi[j], local.next_u64(), k, Bounded ? lo[j] : 0.0,
                              Bounded ? hi[j] : 0.0);
    }
  }
  rng = local;
}

template <Boundary Rule>
void move_with(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Eigen::MatrixXd& p, const Eigen::MatrixXd& g,
               const std::vector<int>& nbest, const Settings& s, const Box* bounds, Rng& rng, Eigen::Index first,
               Eigen::Index last) noexcept {
  if (bounds != nullptr) {
    move_swarm<Rule, true>(x, v, p, g, nbest, s, bounds, rng, first, last);
  } else {
    move_swarm<Rule, false>(x, v, p, g, nbest, s, bounds, rng, first, last);
  }
}

/// The boundary rule chosen at run time (the general path below).
inline void keep_inside(Boundary rule, double& x, double& v, double lo, double hi) noexcept {
  switch (rule) {
    case Boundary::clamp:
      keep_inside<Boundary::clamp>(x, v, lo, hi);
      break;
    case Boundary::reflect:
      keep_inside<Boundary::reflect>(x, v, lo, hi);
      break;
    case Boundary::clamp_zero_velocity:
    case Boundary::none:  // never reached: `none` moves without bounds
      keep_inside<Boundary::clamp_zero_velocity>(x, v, lo, hi);
      break;
  }
}

/// The general move, for the options the fast path above does not cover: a
/// velocity clamp and per-particle coefficients. Scalar, the same draw order
/// (particle by particle; per dimension: one 64-bit draw per coordinate, per
/// particle: one per particle) and, for each coordinate, the same operations
/// as move_one followed by the clamp of the new velocity to [-vmax_j, vmax_j]
/// before the position moves.
void move_general(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Eigen::MatrixXd& p, const Eigen::MatrixXd& g,
                  const std::vector<int>& nbest, const Settings& s, const Box* bounds, const Eigen::VectorXd& vmax,
                  Rng& rng, Eigen::Index first, Eigen::Index last) noexcept {
  const Eigen::Index d = x.rows();
  const Weights k{s.w, s.pw * 0x1.0p-32, s.nw * 0x1.0p-32};
  const bool per_particle = s.coefficients == Coefficients::per_particle;
  const bool limited = vmax.size() == d;
  for (Eigen::Index i = first; i < last; ++i) {
    const Eigen::Index n = nbest[static_cast<std::size_t>(i)];
    std::uint64_t u = per_particle ? rng.next_u64() : 0;
    for (Eigen::Index j = 0; j < d; ++j) {
      if (!per_particle) u = rng.next_u64();
      const double a1 = k.c1 * high_half(u);
      const double a2 = k.c2 * low_half(u);
      const double xj0 = x(j, i);
      double vj = k.w * (v(j, i) + a1 * (p(j, i) - xj0) + a2 * (g(j, n) - xj0));
      if (limited) vj = std::clamp(vj, -vmax[j], vmax[j]);
      double xj = xj0 + vj;
      if (bounds != nullptr && !(xj >= bounds->lower[j] && xj <= bounds->upper[j])) {
        keep_inside(s.boundary, xj, vj, bounds->lower[j], bounds->upper[j]);
      }
      v(j, i) = vj;
      x(j, i) = xj;
    }
  }
}

/// Equal resampling: each column of `pts` is evaluated k times in one batch,
/// particle-major (particle i's samples at columns i k .. i k + k - 1, so that
/// a budget running out mid-batch leaves at most one particle incomplete), and
/// its observed value is the mean of its k samples, summed in sample order.
/// With k = 1 the points are evaluated directly, as the standard PSO does.
class Sampler {
 public:
  Sampler(Eigen::Index d, Eigen::Index n, int k) : k_(k) {
    if (k_ > 1) xs_.resize(d, n * k_);
  }

  /// Observes `pts` into `mean` (NaN for incomplete particles); `samples`
  /// (size n k when k > 1) receives every sample. `evaluated` counts the
  /// particles whose k samples were all taken.
  EvalResult observe(Objective& objective, const Eigen::MatrixXd& pts, Eigen::VectorXd& mean,
                     Eigen::VectorXd& samples) {
    if (k_ == 1) return objective.evaluate(pts, mean);
    const Eigen::Index n = pts.cols();
    for (Eigen::Index i = 0; i < n; ++i) {
      for (int s = 0; s < k_; ++s) xs_.col(i * k_ + s) = pts.col(i);
    }
    EvalResult r = objective.evaluate(xs_, samples);
    const Eigen::Index full = r.evaluated / k_;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (i >= full) {
        mean[i] = kNaN;
        continue;
      }
      double sum = 0.0;
      for (int s = 0; s < k_; ++s) sum += samples[i * k_ + s];
      mean[i] = sum / k_;
    }
    r.evaluated = full;
    return r;
  }

  /// Adds particle i's samples of the last `observe` into a history.
  void add(Accumulator& h, const Aggregation& agg, const Eigen::VectorXd& mean, const Eigen::VectorXd& samples,
           Eigen::Index i) const {
    if (k_ == 1) {
      h.add(agg, mean[i]);
      return;
    }
    for (int s = 0; s < k_; ++s) h.add(agg, samples[i * k_ + s]);
  }

  int k() const noexcept { return k_; }

 private:
  int k_;
  Eigen::MatrixXd xs_;
};

}  // namespace

void move_particles(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Eigen::MatrixXd& p, const std::vector<int>& nbest,
                    const Settings& s, const Box* bounds, Rng& rng) noexcept {
  move_particles(x, v, p, p, nbest, s, bounds, Eigen::VectorXd(), rng, 0, x.cols());
}

void move_particles(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Eigen::MatrixXd& p, const Eigen::MatrixXd& g,
                    const std::vector<int>& nbest, const Settings& s, const Box* bounds, const Eigen::VectorXd& vmax,
                    Rng& rng, Eigen::Index first, Eigen::Index last) noexcept {
  if (s.boundary == Boundary::none) bounds = nullptr;
  if (s.coefficients != Coefficients::per_dimension || vmax.size() > 0) {
    move_general(x, v, p, g, nbest, s, bounds, vmax, rng, first, last);
    return;
  }
  switch (s.boundary) {
    case Boundary::clamp:
      move_with<Boundary::clamp>(x, v, p, g, nbest, s, bounds, rng, first, last);
      break;
    case Boundary::reflect:
      move_with<Boundary::reflect>(x, v, p, g, nbest, s, bounds, rng, first, last);
      break;
    case Boundary::clamp_zero_velocity:
    case Boundary::none:  // bounds is null: no rule applies
      move_with<Boundary::clamp_zero_velocity>(x, v, p, g, nbest, s, bounds, rng, first, last);
      break;
  }
}

Eigen::VectorXd velocity_limit(const Box& init, const Settings& s) {
  if (!(s.v_max > 0.0)) return {};
  return (init.upper - init.lower) * s.v_max;
}

Eigen::Index best_index(const Eigen::VectorXd& believed, Eigen::Index m, Sense sense) noexcept {
  Eigen::Index b = 0;
  for (Eigen::Index i = 1; i < m; ++i) {
    if (noisebench::better(sense, believed[i], believed[b])) b = i;
  }
  return b;
}

OptimizerResult finish_run(OptimizerResult result, const Eigen::MatrixXd& p, const Eigen::VectorXd& believed,
                           Eigen::Index m, const Box& init, Sense sense, const char* why) {
  result.message = why;
  if (m == 0) {
    result.recommendation = 0.5 * (init.lower + init.upper);
    result.believed = kNaN;
    result.population.resize(p.rows(), 0);
    result.population_believed.resize(0);
    return result;
  }
  const Eigen::Index b = best_index(believed, m, sense);
  result.recommendation = p.col(b);
  result.believed = believed[b];
  result.population = p.leftCols(m);
  result.population_believed = believed.head(m);
  return result;
}

Boundary parse_boundary(const std::string& s) {
  if (s == "clamp") return Boundary::clamp;
  if (s == "reflect") return Boundary::reflect;
  if (s == "clamp_zero_velocity") return Boundary::clamp_zero_velocity;
  if (s == "none") return Boundary::none;
  throw ParameterError("pso: boundary must be one of clamp, reflect, clamp_zero_velocity, none, got \"" + s + "\"");
}

Settings Settings::from_json(const nlohmann::json& p) {
  Settings s;
  s.swarm_size = p.at("swarm_size").get<int>();
  s.w = p.at("w").get<double>();
  s.pw = p.at("pw").get<double>();
  s.nw = p.at("nw").get<double>();
  s.topology = parse_topology(p.at("topology").get<std::string>());
  s.neighbours = p.at("neighbours").get<int>();
  s.v_init = p.at("v_init").get<double>();
  s.boundary = parse_boundary(p.at("boundary").get<std::string>());
  s.reevaluate = p.at("reevaluate").get<bool>();
  s.aggregate = Aggregation::parse(p.at("aggregate"));
  s.samples = p.contains("samples") ? p.at("samples").get<int>() : 1;
  s.v_max = p.at("v_max").get<double>();
  s.neighbourhood_self = p.at("neighbourhood_self").get<bool>();
  s.update = p.at("update").get<std::string>() == "asynchronous" ? Update::asynchronous : Update::synchronous;
  s.neighbourhood_best =
      p.at("neighbourhood_best").get<std::string>() == "position" ? Attractor::position : Attractor::personal_best;
  s.coefficients = p.at("coefficients").get<std::string>() == "per_particle" ? Coefficients::per_particle
                                                                             : Coefficients::per_dimension;
  // A proximity graph comes with a batch of the whole swarm; asynchronous
  // updates evaluate one particle at a time, so there is no graph to follow.
  if (s.topology == Topology::proximity && s.update == Update::asynchronous) {
    throw ParameterError(
        "pso: update must be \"synchronous\" with topology \"proximity\" (its graph comes with a whole swarm's "
        "batch), got \"asynchronous\"");
  }
  return s;
}

Pso::Pso(std::string name, const nlohmann::json& params) : name_(std::move(name)), s_(Settings::from_json(params)) {}

void Pso::check(const ProblemInfo& info) const { check_problem(info); }

void check_problem(const ProblemInfo& info) {
  const Box* box = info.initialisation_box();
  if (box == nullptr) {
    throw ConfigError(
        "needs a bounded problem or an initialisation box, and this problem has neither (bounds and init_box are "
        "empty)");
  }
  if (info.dimension < 1 || box->size() != info.dimension) {
    throw ConfigError(fmt::format("needs an initialisation box of the problem's dimension {}, got one of size {}",
                                  info.dimension, box->size()));
  }
  for (Eigen::Index j = 0; j < box->size(); ++j) {
    if (!std::isfinite(box->lower[j]) || !std::isfinite(box->upper[j]) || box->lower[j] > box->upper[j]) {
      throw ConfigError(
          fmt::format("needs a finite initialisation box with lower <= upper, got [{}, {}] in dimension {}",
                      box->lower[j], box->upper[j], j));
    }
  }
}

void initialise(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Box& init, const Box* bounds, const Settings& s,
                Rng& init_rng, Rng& algorithm) {
  const Eigen::Index d = x.rows();
  const Eigen::Index n = x.cols();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < d; ++j) x(j, i) = init_rng.uniform(init.lower[j], init.upper[j]);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < d; ++j) {
      const double reach = (init.upper[j] - init.lower[j]) * s.v_init;
      v(j, i) = algorithm.uniform(-reach, reach);
    }
  }
  if (bounds != nullptr) {
    // An initialisation box wider than the bounds must not start particles outside.
    x = x.cwiseMax(bounds->lower.replicate(1, n)).cwiseMin(bounds->upper.replicate(1, n));
  }
}

OptimizerResult Pso::run(Objective& objective, RunContext& ctx) {
  const ProblemInfo& info = objective.info();
  check(info);
  const Box& init = *info.initialisation_box();
  const Box* bounds = info.bounds ? &*info.bounds : nullptr;
  const Sense sense = info.sense;
  const Eigen::Index d = info.dimension;
  const Eigen::Index n = s_.swarm_size;
  const Aggregation& agg = s_.aggregate;

  // --- everything the loop uses, allocated once -----------------------------
  Neighbourhood hood(s_.topology, static_cast<int>(n), s_.neighbours, s_.neighbourhood_self);
  Eigen::MatrixXd x(d, n), v(d, n), p(d, n);
  Eigen::VectorXd fx(n), fp(n), believed(n);
  Sampler sampler(d, n, s_.samples);
  const bool asynchronous = s_.update == Update::asynchronous;
  const bool follow_positions = s_.neighbourhood_best == Attractor::position;
  const Eigen::VectorXd vmax = velocity_limit(init, s_);
  // Synchronous moves towards positions need the positions before the move.
  Eigen::MatrixXd before(follow_positions && !asynchronous ? d : 0, follow_positions && !asynchronous ? n : 0);
  // Asynchronous updates evaluate one particle at a time.
  Sampler single(d, 1, s_.samples);
  Eigen::MatrixXd one(asynchronous ? d : 0, asynchronous ? 1 : 0);
  // The position's observation (f1, its samples s1) and the personal best's (f2, s2).
  Eigen::VectorXd f1(1), s1(s_.samples > 1 ? s_.samples : 0), f2(1), s2(s_.samples > 1 ? s_.samples : 0);
  // Every sample of the positions' and the personal bests' last batches (k > 1 only).
  Eigen::VectorXd sx(s_.samples > 1 ? n * s_.samples : 0), sp(s_.reevaluate && s_.samples > 1 ? n * s_.samples : 0);
  std::vector<int> nbest(static_cast<std::size_t>(n), 0);
  std::vector<Accumulator> history(s_.reevaluate ? static_cast<std::size_t>(n) : 0);
  if (s_.reevaluate && agg.needs_history()) {
    // A personal best is re-evaluated at most once per iteration; beyond this
    // cap (millions of evaluations) the lists grow amortised instead.
    const std::int64_t longest = objective.budget() / std::max<std::int64_t>(1, 2 * n) + 2;
    for (auto& h : history) h.reserve(agg, static_cast<std::size_t>(std::min<std::int64_t>(longest, 1 << 16)));
  }

  // --- initial swarm: positions from the init stream, the rest from algorithm
  initialise(x, v, init, bounds, s_, ctx.init, ctx.algorithm);

  OptimizerResult result;
  auto finish = [&](Eigen::Index m, const char* why) {
    OptimizerResult done = finish_run(std::move(result), p, believed, m, init, sense, why);
    hood.annotate(done.message);
    return done;
  };
  auto report = [&](Eigen::Index positions) {
    const Eigen::Index b = best_index(believed, n, sense);
    ctx.observer.on_iteration(
        {result.iterations, objective.used(), p.col(b), believed[b], believed.mean(), fx.head(positions).mean()});
  };
  auto stop_reason = [&]() {
    return objective.stopped() && objective.remaining() > 0 ? "evaluation failed" : "budget exhausted";
  };

  // --- iteration 0: the initial positions become the personal bests ---------
  const EvalResult first = sampler.observe(objective, x, fx, sx);
  hood.observe(objective, s_.samples, Neighbourhood::Update::replace);
  const Eigen::Index m0 = first.evaluated;
  if (m0 == 0) return finish(0, first.status == EvalStatus::failed ? "evaluation failed" : "budget exhausted");
  p = x;
  believed.head(m0) = fx.head(m0);
  believed.tail(n - m0).setConstant(worst_value(sense));
  for (Eigen::Index i = 0; i < m0 && s_.reevaluate; ++i) {
    auto& h = history[static_cast<std::size_t>(i)];
    h.reset();
    sampler.add(h, agg, fx, sx, i);
    believed[i] = h.value(agg, sense);
  }
  result.iterations = 0;  // reported as iteration 0; `iterations` counts the moves after it
  if (!first.ok()) {
    // Partial swarm: the unevaluated particles have no personal best to report.
    const Eigen::Index b = best_index(believed, m0, sense);
    ctx.observer.on_iteration(
        {result.iterations, objective.used(), p.col(b), believed[b], believed.head(m0).mean(), fx.head(m0).mean()});
    return finish(m0, first.status == EvalStatus::failed ? "evaluation failed" : "budget exhausted");
  }
  report(n);

  // A better observation replaces particle i's personal best.
  auto compare = [&](Eigen::Index i, const Eigen::VectorXd& f, const Eigen::VectorXd& samples, Eigen::Index at,
                     const Sampler& from) {
    if (!noisebench::better(sense, f[at], believed[i])) return;
    p.col(i) = x.col(i);
    if (s_.reevaluate) {
      auto& h = history[static_cast<std::size_t>(i)];
      h.reset();
      from.add(h, agg, f, samples, at);
      believed[i] = h.value(agg, sense);
    } else {
      believed[i] = f[at];
    }
  };

  // --- asynchronous: particle by particle, move, evaluate, re-evaluate, compare
  // Particle i's neighbourhood best is chosen just before it moves, from the
  // bests as they are after particles 0 .. i-1 of this iteration.
  while (asynchronous && !objective.stopped()) {
    Eigen::Index m = 0;
    bool more = true;
    for (Eigen::Index i = 0; i < n && more; ++i) {
      nbest[static_cast<std::size_t>(i)] = follow_positions ? hood.best_of(static_cast<int>(i), fx, sense)
                                                            : hood.best_of(static_cast<int>(i), believed, sense);
      move_particles(x, v, p, follow_positions ? x : p, nbest, s_, bounds, vmax, ctx.algorithm, i, i + 1);
      one.col(0) = x.col(i);
      const EvalResult moved = single.observe(objective, one, f1, s1);
      if (moved.evaluated == 0) {
        more = false;
        break;
      }
      fx[i] = f1[0];
      ++m;
      more = moved.ok();
      if (s_.reevaluate && more && !objective.stopped()) {
        one.col(0) = p.col(i);
        const EvalResult again = single.observe(objective, one, f2, s2);
        if (again.evaluated == 1) {
          auto& h = history[static_cast<std::size_t>(i)];
          single.add(h, agg, f2, s2, 0);
          believed[i] = h.value(agg, sense);
        }
        more = again.ok();
      }
      compare(i, f1, s1, 0, single);
      if (objective.stopped()) more = false;
    }
    if (m == 0) break;
    ++result.iterations;
    report(m);
    if (!more) break;
  }

  // --- iterations 1, 2, ...: move, evaluate, re-evaluate, compare -----------
  while (!asynchronous && !objective.stopped()) {
    if (follow_positions) {
      hood.best(fx, sense, nbest);
      before = x;
      move_particles(x, v, p, before, nbest, s_, bounds, vmax, ctx.algorithm, 0, n);
    } else {
      hood.best(believed, sense, nbest);
      move_particles(x, v, p, p, nbest, s_, bounds, vmax, ctx.algorithm, 0, n);
    }

    const EvalResult moved = sampler.observe(objective, x, fx, sx);
    hood.observe(objective, s_.samples, Neighbourhood::Update::replace);
    const Eigen::Index m = moved.evaluated;
    if (m == 0) break;
    bool more = moved.ok();

    if (s_.reevaluate && more && !objective.stopped()) {
      const EvalResult again = sampler.observe(objective, p, fp, sp);
      hood.observe(objective, s_.samples, Neighbourhood::Update::unite);
      for (Eigen::Index i = 0; i < again.evaluated; ++i) {
        auto& h = history[static_cast<std::size_t>(i)];
        sampler.add(h, agg, fp, sp, i);
        believed[i] = h.value(agg, sense);
      }
      more = again.ok();
    }

    for (Eigen::Index i = 0; i < m; ++i) compare(i, fx, sx, i, sampler);
    ++result.iterations;
    report(m);
    if (!more) break;
  }
  return finish(n, stop_reason());
}

}  // namespace noisebench::pso
