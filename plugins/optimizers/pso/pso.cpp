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
#include <noisebench/initialisation.hpp>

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

/// One coordinate: the update rule, the velocity limit (Limited: to
/// [-vmax, vmax]), then the boundary rule.
template <Boundary Rule, bool Bounded, bool Limited>
inline void move_one(double& x, double& v, double p, double g, std::uint64_t u, const Weights& k, double lo, double hi,
                     double vmax) noexcept {
  const double a1 = k.c1 * high_half(u);
  const double a2 = k.c2 * low_half(u);
  double vj = k.w * (v + a1 * (p - x) + a2 * (g - x));
  if constexpr (Limited) vj = std::clamp(vj, -vmax, vmax);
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
/// can stay in registers. The pair of draws comes from Rng::next_u64_pair,
/// which computes both states from the previous one.
///
/// Limited: the new velocity is clamped to [-vmax_j, vmax_j] before the
/// position moves, as std::clamp does it: max(-vmax, v) then min(vmax, .),
/// with the operands in the order that keeps a NaN velocity NaN (SSE2's
/// max and min return their second operand when a comparison fails).
template <Boundary Rule, bool Bounded, bool Limited>
void move_swarm(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Eigen::MatrixXd& p, const Eigen::MatrixXd& g,
                const std::vector<int>& nbest, const Settings& s, const Box* bounds, const Eigen::VectorXd& vmax,
                Rng& rng, Eigen::Index first, Eigen::Index last) noexcept {
  const Eigen::Index d = x.rows();
  const Weights k{s.w, s.pw * 0x1.0p-32, s.nw * 0x1.0p-32};
  const double* lo = Bounded ? bounds->lower.data() : nullptr;
  const double* hi = Bounded ? bounds->upper.data() : nullptr;
  const double* vm = Limited ? vmax.data() : nullptr;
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
      std::uint64_t u0, u1;
      local.next_u64_pair(u0, u1);
      const __m128i uu = _mm_set_epi64x(static_cast<long long>(u1), static_cast<long long>(u0));
      const __m128d h = _mm_sub_pd(_mm_castsi128_pd(_mm_or_si128(_mm_srli_epi64(uu, 32), two52_bits)), two52);
      const __m128d l = _mm_sub_pd(_mm_castsi128_pd(_mm_or_si128(_mm_and_si128(uu, low_mask), two52_bits)), two52);
      const __m128d a1 = _mm_mul_pd(c1v, h);
      const __m128d a2 = _mm_mul_pd(c2v, l);
      const __m128d xj = _mm_loadu_pd(xi + j);
      const __m128d bracket =
          _mm_add_pd(_mm_add_pd(_mm_loadu_pd(vi + j), _mm_mul_pd(a1, _mm_sub_pd(_mm_loadu_pd(pi + j), xj))),
                     _mm_mul_pd(a2, _mm_sub_pd(_mm_loadu_pd(gi + j), xj)));
      __m128d vn = _mm_mul_pd(wv, bracket);
      if constexpr (Limited) {
        const __m128d limit = _mm_loadu_pd(vm + j);
        // std::clamp(v, -l, l) = v < -l ? -l : (l < v ? l : v)
        // (-l by flipping the sign bit, exactly as the scalar -l, zero included)
        vn = _mm_min_pd(limit, _mm_max_pd(_mm_xor_pd(limit, _mm_set1_pd(-0.0)), vn));
      }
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
      move_one<Rule, Bounded, Limited>(xi[j], vi[j], pi[j], gi[j], local.next_u64(), k, Bounded ? lo[j] : 0.0,
                                       Bounded ? hi[j] : 0.0, Limited ? vm[j] : 0.0);
    }
  }
  rng = local;
}

template <Boundary Rule>
void move_with(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Eigen::MatrixXd& p, const Eigen::MatrixXd& g,
               const std::vector<int>& nbest, const Settings& s, const Box* bounds, const Eigen::VectorXd& vmax,
               Rng& rng, Eigen::Index first, Eigen::Index last) noexcept {
  const bool limited = vmax.size() == x.rows();
  if (bounds != nullptr) {
    if (limited) {
      move_swarm<Rule, true, true>(x, v, p, g, nbest, s, bounds, vmax, rng, first, last);
    } else {
      move_swarm<Rule, true, false>(x, v, p, g, nbest, s, bounds, vmax, rng, first, last);
    }
  } else if (limited) {
    move_swarm<Rule, false, true>(x, v, p, g, nbest, s, bounds, vmax, rng, first, last);
  } else {
    move_swarm<Rule, false, false>(x, v, p, g, nbest, s, bounds, vmax, rng, first, last);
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

/// The general move, for the option the fast path above does not cover:
/// per-particle coefficients. Scalar, the same draw order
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
  void add(Accumulator& h, const Eigen::VectorXd& mean, const Eigen::VectorXd& samples, Eigen::Index i) const {
    if (k_ == 1) {
      h.add(mean[i]);
      return;
    }
    for (int s = 0; s < k_; ++s) h.add(samples[i * k_ + s]);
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
  if (s.coefficients != Coefficients::per_dimension) {
    move_general(x, v, p, g, nbest, s, bounds, vmax, rng, first, last);
    return;
  }
  switch (s.boundary) {
    case Boundary::clamp:
      move_with<Boundary::clamp>(x, v, p, g, nbest, s, bounds, vmax, rng, first, last);
      break;
    case Boundary::reflect:
      move_with<Boundary::reflect>(x, v, p, g, nbest, s, bounds, vmax, rng, first, last);
      break;
    case Boundary::clamp_zero_velocity:
    case Boundary::none:  // bounds is null: no rule applies
      move_with<Boundary::clamp_zero_velocity>(x, v, p, g, nbest, s, bounds, vmax, rng, first, last);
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

Pso::Pso(const nlohmann::json& params, const std::string& name) : name_(name), s_(Settings::from_json(params)) {}

void Pso::check(const ProblemInfo& info) const { require_initialisation_box(info); }

void initialise(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Box& init, const Box* bounds, const Settings& s,
                Rng& init_rng, Rng& algorithm) {
  const Eigen::Index d = x.rows();
  const Eigen::Index n = x.cols();
  sample_uniform(x, init, init_rng);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < d; ++j) {
      const double reach = (init.upper[j] - init.lower[j]) * s.v_init;
      v(j, i) = algorithm.uniform(-reach, reach);
    }
  }
  // An initialisation box wider than the bounds must not start particles outside.
  if (bounds != nullptr) clamp_into(x, *bounds);
}

namespace {

/// One run of the swarm: its state, allocated once, and the phases of an
/// iteration. Order within an iteration (pso.hpp): move, evaluate positions,
/// re-evaluate personal bests, compare and replace.
class SwarmRun {
 public:
  SwarmRun(const Settings& s, Objective& objective, RunContext& ctx)
      : s_(s),
        objective_(objective),
        ctx_(ctx),
        init_(require_initialisation_box(objective.info())),
        bounds_(objective.info().bounds ? &*objective.info().bounds : nullptr),
        sense_(objective.info().sense),
        d_(objective.info().dimension),
        n_(s.swarm_size),
        asynchronous_(s.update == Update::asynchronous),
        follow_positions_(s.neighbourhood_best == Attractor::position),
        hood_(s.topology, static_cast<int>(n_), s.neighbours, s.neighbourhood_self),
        x_(d_, n_),
        v_(d_, n_),
        p_(d_, n_),
        fx_(n_),
        fp_(n_),
        believed_(n_),
        sampler_(d_, n_, s.samples),
        vmax_(velocity_limit(init_, s)),
        // Synchronous moves towards positions need the positions before the move.
        before_(follow_positions_ && !asynchronous_ ? d_ : 0, follow_positions_ && !asynchronous_ ? n_ : 0),
        // Asynchronous updates evaluate one particle at a time.
        single_(d_, 1, s.samples),
        one_(asynchronous_ ? d_ : 0, asynchronous_ ? 1 : 0),
        f1_(1),
        s1_(s.samples > 1 ? s.samples : 0),
        f2_(1),
        s2_(s.samples > 1 ? s.samples : 0),
        sx_(s.samples > 1 ? n_ * s.samples : 0),
        sp_(s.reevaluate && s.samples > 1 ? n_ * s.samples : 0),
        nbest_(static_cast<std::size_t>(n_), 0),
        history_(s.reevaluate ? static_cast<std::size_t>(n_) : 0, Accumulator(s.aggregate)) {
    if (s.reevaluate && s.aggregate.needs_history()) {
      // A personal best is re-evaluated at most once per iteration; beyond this
      // cap (millions of evaluations) the lists grow amortised instead.
      const std::int64_t longest = objective.budget() / std::max<std::int64_t>(1, 2 * n_) + 2;
      for (auto& h : history_) h.reserve(static_cast<std::size_t>(std::min<std::int64_t>(longest, 1 << 16)));
    }
  }

  OptimizerResult run() {
    // Positions from the init stream, the rest from the algorithm stream.
    initialise(x_, v_, init_, bounds_, s_, ctx_.init, ctx_.algorithm);
    const EvalResult first = initial_iteration();
    if (first.evaluated == 0 && first.status == EvalStatus::failed) return finish(0, "evaluation failed");
    // No budget at all: nothing was asked, nothing is claimed (the box's centre).
    if (first.evaluated == 0 && objective_.used() == 0) return finish(0, "budget exhausted");
    if (first.evaluated == 0) {
      // Evaluations were spent, yet not one particle has all its samples:
      // any recommendation would be a point never evaluated, scored as if
      // the swarm had found it.
      throw EvaluationError(
          fmt::format("the budget ended before any particle had all its {} samples ({} evaluations "
                      "used): raise the budget or lower samples",
                      s_.samples, objective_.used()));
    }
    if (!first.ok()) {
      // Partial swarm: the unevaluated particles have no personal best to report.
      const Eigen::Index m0 = first.evaluated;
      const Eigen::Index b = best_index(believed_, m0, sense_);
      ctx_.observer.on_iteration({result_.iterations, objective_.used(), p_.col(b), believed_[b],
                                  believed_.head(m0).mean(), fx_.head(m0).mean()});
      return finish(m0, first.status == EvalStatus::failed ? "evaluation failed" : "budget exhausted");
    }
    report(n_);
    if (asynchronous_) {
      while (!objective_.stopped() && asynchronous_iteration()) {
      }
    } else {
      while (!objective_.stopped() && synchronous_iteration()) {
      }
    }
    return finish(n_, objective_.stopped() && objective_.remaining() > 0 ? "evaluation failed" : "budget exhausted");
  }

 private:
  /// Iteration 0: evaluates the initial positions, which become the personal bests.
  EvalResult initial_iteration() {
    const EvalResult first = sampler_.observe(objective_, x_, fx_, sx_);
    hood_.observe(objective_, s_.samples, Neighbourhood::Update::replace);
    const Eigen::Index m0 = first.evaluated;
    if (m0 == 0) return first;
    p_ = x_;
    believed_.head(m0) = fx_.head(m0);
    believed_.tail(n_ - m0).setConstant(worst_value(sense_));
    for (Eigen::Index i = 0; i < m0 && s_.reevaluate; ++i) {
      auto& h = history_[static_cast<std::size_t>(i)];
      h.reset();
      sampler_.add(h, fx_, sx_, i);
      believed_[i] = h.value(sense_);
    }
    result_.iterations = 0;  // reported as iteration 0; `iterations` counts the moves after it
    return first;
  }

  /// Particle by particle: choose its neighbourhood best from the bests as
  /// they are after particles 0 .. i-1, move, evaluate, re-evaluate, compare.
  /// Returns false when the run is over.
  bool asynchronous_iteration() {
    Eigen::Index m = 0;
    bool more = true;
    for (Eigen::Index i = 0; i < n_ && more; ++i) {
      nbest_[static_cast<std::size_t>(i)] = follow_positions_ ? hood_.best_of(static_cast<int>(i), fx_, sense_)
                                                              : hood_.best_of(static_cast<int>(i), believed_, sense_);
      move_particles(x_, v_, p_, follow_positions_ ? x_ : p_, nbest_, s_, bounds_, vmax_, ctx_.algorithm, i, i + 1);
      one_.col(0) = x_.col(i);
      const EvalResult moved = single_.observe(objective_, one_, f1_, s1_);
      if (moved.evaluated == 0) {
        more = false;
        break;
      }
      fx_[i] = f1_[0];
      ++m;
      more = moved.ok();
      if (s_.reevaluate && more && !objective_.stopped()) more = reevaluate_one(i);
      compare(i, f1_, s1_, 0, single_);
      if (objective_.stopped()) more = false;
    }
    if (m == 0) return false;
    ++result_.iterations;
    report(m);
    return more;
  }

  /// Re-evaluates particle i's personal best alone. Returns false when the run is over.
  bool reevaluate_one(Eigen::Index i) {
    one_.col(0) = p_.col(i);
    const EvalResult again = single_.observe(objective_, one_, f2_, s2_);
    if (again.evaluated == 1) {
      auto& h = history_[static_cast<std::size_t>(i)];
      single_.add(h, f2_, s2_, 0);
      believed_[i] = h.value(sense_);
    }
    return again.ok();
  }

  /// The whole swarm: move, evaluate, re-evaluate, compare. Returns false when the run is over.
  bool synchronous_iteration() {
    move_swarm();
    const EvalResult moved = sampler_.observe(objective_, x_, fx_, sx_);
    hood_.observe(objective_, s_.samples, Neighbourhood::Update::replace);
    const Eigen::Index m = moved.evaluated;
    if (m == 0) return false;
    bool more = moved.ok();
    if (s_.reevaluate && more && !objective_.stopped()) more = reevaluate_all();
    for (Eigen::Index i = 0; i < m; ++i) compare(i, fx_, sx_, i, sampler_);
    ++result_.iterations;
    report(m);
    return more;
  }

  void move_swarm() {
    if (follow_positions_) {
      hood_.best(fx_, sense_, nbest_);
      before_ = x_;
      move_particles(x_, v_, p_, before_, nbest_, s_, bounds_, vmax_, ctx_.algorithm, 0, n_);
    } else {
      hood_.best(believed_, sense_, nbest_);
      move_particles(x_, v_, p_, p_, nbest_, s_, bounds_, vmax_, ctx_.algorithm, 0, n_);
    }
  }

  /// Re-evaluates every personal best as one batch. Returns false when the run is over.
  bool reevaluate_all() {
    const EvalResult again = sampler_.observe(objective_, p_, fp_, sp_);
    hood_.observe(objective_, s_.samples, Neighbourhood::Update::unite);
    for (Eigen::Index i = 0; i < again.evaluated; ++i) {
      auto& h = history_[static_cast<std::size_t>(i)];
      sampler_.add(h, fp_, sp_, i);
      believed_[i] = h.value(sense_);
    }
    return again.ok();
  }

  /// A better observation replaces particle i's personal best.
  void compare(Eigen::Index i, const Eigen::VectorXd& f, const Eigen::VectorXd& samples, Eigen::Index at,
               const Sampler& from) {
    if (!noisebench::better(sense_, f[at], believed_[i])) return;
    p_.col(i) = x_.col(i);
    if (s_.reevaluate) {
      auto& h = history_[static_cast<std::size_t>(i)];
      h.reset();
      from.add(h, f, samples, at);
      believed_[i] = h.value(sense_);
    } else {
      believed_[i] = f[at];
    }
  }

  void report(Eigen::Index positions) {
    const Eigen::Index b = best_index(believed_, n_, sense_);
    ctx_.observer.on_iteration(
        {result_.iterations, objective_.used(), p_.col(b), believed_[b], believed_.mean(), fx_.head(positions).mean()});
  }

  OptimizerResult finish(Eigen::Index m, const char* why) {
    OptimizerResult done = finish_run(std::move(result_), p_, believed_, m, init_, sense_, why);
    hood_.annotate(done.message);
    return done;
  }

  const Settings& s_;
  Objective& objective_;
  RunContext& ctx_;
  const Box& init_;
  const Box* bounds_;
  Sense sense_;
  Eigen::Index d_, n_;
  bool asynchronous_, follow_positions_;
  Neighbourhood hood_;
  Eigen::MatrixXd x_, v_, p_;           // positions, velocities, personal bests
  Eigen::VectorXd fx_, fp_, believed_;  // observed values of x and p, believed values of p
  Sampler sampler_;
  Eigen::VectorXd vmax_;
  Eigen::MatrixXd before_;
  Sampler single_;
  Eigen::MatrixXd one_;
  // The position's observation (f1, its samples s1) and the personal best's (f2, s2).
  Eigen::VectorXd f1_, s1_, f2_, s2_;
  // Every sample of the positions' and the personal bests' last batches (k > 1 only).
  Eigen::VectorXd sx_, sp_;
  std::vector<int> nbest_;
  std::vector<Accumulator> history_;
  OptimizerResult result_;
};

}  // namespace

OptimizerResult Pso::run(Objective& objective, RunContext& ctx) {
  check(objective.info());
  return SwarmRun(s_, objective, ctx).run();
}

}  // namespace noisebench::pso
