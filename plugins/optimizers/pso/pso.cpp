// The PSO family of Pugh, Zhang & Martinoli, "Particle swarm optimization for
// unsupervised robotic learning" (IEEE SIS 2005). Per particle i, dimension j,
// with r1, r2 ~ U[0, 1] drawn per particle and per dimension:
//   v_ij <- w * (v_ij + pw r1 (p_ij - x_ij) + nw r2 (p_n(i)j - x_ij)),  x_ij <- x_ij + v_ij
// pso.hpp says more; docs/pso.md gives the choices where the paper is silent
// (boundary rule, v_init, initial iteration) and the departures from it.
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
#include <limits>
#include <utility>
#include <vector>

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

/// Moves every particle once. The boundary rule and whether the problem is
/// bounded are template arguments, so that the inner loop carries no switch.
/// The generator is copied into a local for the loop: its state then lives
/// in registers instead of being written back to memory after every draw.
template <Boundary Rule, bool Bounded>
void move_swarm(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Eigen::MatrixXd& p, const std::vector<int>& nbest,
                const Settings& s, const Box* bounds, Rng& rng) noexcept {
  const Eigen::Index d = x.rows();
  const Eigen::Index n = x.cols();
  const double w = s.w, pw = s.pw, nw = s.nw;
  const double* lo = Bounded ? bounds->lower.data() : nullptr;
  const double* hi = Bounded ? bounds->upper.data() : nullptr;
  Rng local = rng;
  for (Eigen::Index i = 0; i < n; ++i) {
    double* xi = x.col(i).data();
    double* vi = v.col(i).data();
    const double* pi = p.col(i).data();
    const double* gi = p.col(nbest[static_cast<std::size_t>(i)]).data();
    for (Eigen::Index j = 0; j < d; ++j) {
      const double r1 = local.uniform();
      const double r2 = local.uniform();
      double vj = w * (vi[j] + pw * r1 * (pi[j] - xi[j]) + nw * r2 * (gi[j] - xi[j]));
      double xj = xi[j] + vj;
      if constexpr (Bounded) {
        if (!(xj >= lo[j] && xj <= hi[j])) keep_inside<Rule>(xj, vj, lo[j], hi[j]);
      }
      vi[j] = vj;
      xi[j] = xj;
    }
  }
  rng = local;
}

template <Boundary Rule>
void move_with(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Eigen::MatrixXd& p, const std::vector<int>& nbest,
               const Settings& s, const Box* bounds, Rng& rng) noexcept {
  if (bounds != nullptr) {
    move_swarm<Rule, true>(x, v, p, nbest, s, bounds, rng);
  } else {
    move_swarm<Rule, false>(x, v, p, nbest, s, bounds, rng);
  }
}

void move(Eigen::MatrixXd& x, Eigen::MatrixXd& v, const Eigen::MatrixXd& p, const std::vector<int>& nbest,
          const Settings& s, const Box* bounds, Rng& rng) noexcept {
  switch (s.boundary) {
    case Boundary::clamp:
      move_with<Boundary::clamp>(x, v, p, nbest, s, bounds, rng);
      break;
    case Boundary::reflect:
      move_with<Boundary::reflect>(x, v, p, nbest, s, bounds, rng);
      break;
    case Boundary::clamp_zero_velocity:
      move_with<Boundary::clamp_zero_velocity>(x, v, p, nbest, s, bounds, rng);
      break;
  }
}

/// Index of the best believed value (ties: lowest index) among the first m.
Eigen::Index best_index(const Eigen::VectorXd& believed, Eigen::Index m, Sense sense) noexcept {
  Eigen::Index b = 0;
  for (Eigen::Index i = 1; i < m; ++i) {
    if (noisebench::better(sense, believed[i], believed[b])) b = i;
  }
  return b;
}

}  // namespace

Boundary parse_boundary(const std::string& s) {
  if (s == "clamp") return Boundary::clamp;
  if (s == "reflect") return Boundary::reflect;
  if (s == "clamp_zero_velocity") return Boundary::clamp_zero_velocity;
  throw ParameterError("pso: boundary must be one of clamp, reflect, clamp_zero_velocity, got \"" + s + "\"");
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
  return s;
}

Pso::Pso(std::string name, const nlohmann::json& params) : name_(std::move(name)), s_(Settings::from_json(params)) {}

void Pso::check(const ProblemInfo& info) const {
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
      throw ConfigError(fmt::format(
          "needs a finite initialisation box with lower <= upper, got [{}, {}] in dimension {}", box->lower[j],
          box->upper[j], j));
    }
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
  const Neighbourhood hood(s_.topology, static_cast<int>(n), s_.neighbours);
  Eigen::MatrixXd x(d, n), v(d, n), p(d, n);
  Eigen::VectorXd fx(n), fp(n), believed(n);
  std::vector<int> nbest(static_cast<std::size_t>(n), 0);
  std::vector<Accumulator> history(s_.reevaluate ? static_cast<std::size_t>(n) : 0);
  if (s_.reevaluate && agg.needs_history()) {
    // A personal best is re-evaluated at most once per iteration; beyond this
    // cap (millions of evaluations) the lists grow amortised instead.
    const std::int64_t longest = objective.budget() / std::max<std::int64_t>(1, 2 * n) + 2;
    for (auto& h : history) h.reserve(agg, static_cast<std::size_t>(std::min<std::int64_t>(longest, 1 << 16)));
  }

  // --- initial swarm: positions from the init stream, the rest from algorithm
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < d; ++j) x(j, i) = ctx.init.uniform(init.lower[j], init.upper[j]);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < d; ++j) {
      const double reach = (init.upper[j] - init.lower[j]) * s_.v_init;
      v(j, i) = ctx.algorithm.uniform(-reach, reach);
    }
  }
  if (bounds != nullptr) {
    // An initialisation box wider than the bounds must not start particles outside.
    x = x.cwiseMax(bounds->lower.replicate(1, n)).cwiseMin(bounds->upper.replicate(1, n));
  }

  OptimizerResult result;
  auto finish = [&](Eigen::Index m, const char* why) {
    result.message = why;
    if (m == 0) {
      result.recommendation = 0.5 * (init.lower + init.upper);
      result.believed = kNaN;
      result.population.resize(d, 0);
      result.population_believed.resize(0);
      return std::move(result);
    }
    const Eigen::Index b = best_index(believed, m, sense);
    result.recommendation = p.col(b);
    result.believed = believed[b];
    result.population = p.leftCols(m);
    result.population_believed = believed.head(m);
    return std::move(result);
  };
  auto report = [&](Eigen::Index positions) {
    const Eigen::Index b = best_index(believed, n, sense);
    ctx.observer.on_iteration({result.iterations, objective.used(), p.col(b), believed[b], believed.mean(),
                               fx.head(positions).mean()});
  };
  auto stop_reason = [&]() { return objective.stopped() && objective.remaining() > 0 ? "evaluation failed"
                                                                                     : "budget exhausted"; };

  // --- iteration 1: the initial positions become the personal bests ---------
  const EvalResult first = objective.evaluate(x, fx);
  const Eigen::Index m0 = first.evaluated;
  if (m0 == 0) return finish(0, first.status == EvalStatus::failed ? "evaluation failed" : "budget exhausted");
  p = x;
  believed.head(m0) = fx.head(m0);
  believed.tail(n - m0).setConstant(worst_value(sense));
  for (Eigen::Index i = 0; i < m0 && s_.reevaluate; ++i) {
    auto& h = history[static_cast<std::size_t>(i)];
    h.reset();
    h.add(agg, fx[i]);
    believed[i] = h.value(agg, sense);
  }
  result.iterations = 1;
  if (!first.ok()) {
    // Partial swarm: the unevaluated particles have no personal best to report.
    const Eigen::Index b = best_index(believed, m0, sense);
    ctx.observer.on_iteration({result.iterations, objective.used(), p.col(b), believed[b],
                               believed.head(m0).mean(), fx.head(m0).mean()});
    return finish(m0, first.status == EvalStatus::failed ? "evaluation failed" : "budget exhausted");
  }
  report(n);

  // --- iterations 2, 3, ...: move, evaluate, re-evaluate, compare -----------
  while (!objective.stopped()) {
    hood.best(believed, sense, nbest);
    move(x, v, p, nbest, s_, bounds, ctx.algorithm);

    const EvalResult moved = objective.evaluate(x, fx);
    const Eigen::Index m = moved.evaluated;
    if (m == 0) break;
    bool more = moved.ok();

    if (s_.reevaluate && more && !objective.stopped()) {
      const EvalResult again = objective.evaluate(p, fp);
      for (Eigen::Index i = 0; i < again.evaluated; ++i) {
        auto& h = history[static_cast<std::size_t>(i)];
        h.add(agg, fp[i]);
        believed[i] = h.value(agg, sense);
      }
      more = again.ok();
    }

    for (Eigen::Index i = 0; i < m; ++i) {
      if (!noisebench::better(sense, fx[i], believed[i])) continue;
      p.col(i) = x.col(i);
      if (s_.reevaluate) {
        auto& h = history[static_cast<std::size_t>(i)];
        h.reset();
        h.add(agg, fx[i]);
        believed[i] = h.value(agg, sense);
      } else {
        believed[i] = fx[i];
      }
    }
    ++result.iterations;
    report(m);
    if (!more) break;
  }
  return finish(n, stop_reason());
}

}  // namespace noisebench::pso
