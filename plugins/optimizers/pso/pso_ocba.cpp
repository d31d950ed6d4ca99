// PSO with OCBA after Bartz-Beielstein, Blum & Branke (2007): per iteration,
// n0 samples of every new position, then a fixed number of extra samples in
// increments allocated by OCBA (ocba.hpp) over the positions and personal
// bests, then the comparison by sample means and the standard PSO move.
// pso_ocba.hpp gives the algorithm; docs/pso.md the choices where the papers
// are silent.
//
// Buffers (the batches, the candidate lists, OCBA's scratch, the neighbour
// lists of the neighbourhood scope) are allocated before the iteration loop.
#include "pso_ocba.hpp"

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

/// Count, mean and sum of squared deviations of one candidate's samples
/// (Welford's update: stable for long histories of nearly equal values).
struct Stats {
  std::int64_t n = 0;
  double mean = 0.0;
  double m2 = 0.0;

  void add(double v) noexcept {
    ++n;
    const double d = v - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (v - mean);
  }
  /// The sample variance (n - 1 in the denominator); 0 below two samples.
  double variance() const noexcept { return n > 1 ? m2 / static_cast<double>(n - 1) : 0.0; }
};

OcbaScope parse_scope(const std::string& s) {
  if (s == "swarm") return OcbaScope::swarm;
  if (s == "neighbourhood") return OcbaScope::neighbourhood;
  throw ParameterError("pso_ocba: ocba_scope must be one of swarm, neighbourhood, got \"" + s + "\"");
}

}  // namespace

OcbaSettings OcbaSettings::from_json(const nlohmann::json& p) {
  OcbaSettings o;
  o.initial_samples = p.at("initial_samples").get<int>();
  o.extra_samples = p.at("extra_samples").get<std::int64_t>();
  o.increment = p.at("increment").get<std::int64_t>();
  o.scope = parse_scope(p.at("ocba_scope").get<std::string>());
  o.variance_floor = p.at("variance_floor").get<double>();
  o.ocba_at_start = p.at("ocba_at_start").get<bool>();
  return o;
}

Schema ocba_schema() {
  Schema s = schema();
  s.add(Param::integer("initial_samples", 2,
                       "n0: samples of every new position each iteration, before OCBA (two give a variance)")
            .at_least(2)
            .at_most(1000000));
  s.add(
      Param::integer("extra_samples", 60,
                     "samples per iteration that OCBA allocates after the n0 samples (an iteration costs n0 N + this)")
          .at_least(0)
          .at_most(1000000000));
  s.add(Param::integer("increment", 5, "delta: samples per OCBA allocation; the extra samples are spent in such steps")
            .at_least(1)
            .at_most(1000000));
  s.add(Param::choice("ocba_scope", "swarm", {"swarm", "neighbourhood"},
                      "which best OCBA identifies: the swarm's (all 2N candidates) or each neighbourhood's in turn"));
  s.add(Param::number("variance_floor", 0.0,
                      "sample variances below this count as it in OCBA (0: a zero-variance candidate gets no samples)")
            .at_least(0.0)
            .at_most(1e300));
  s.add(Param::boolean("ocba_at_start", true,
                       "iteration 0 spends the extra samples by OCBA among the initial positions (false: n0 N only)"));
  return s;
}

PsoOcba::PsoOcba(std::string name, const nlohmann::json& params)
    : name_(std::move(name)), s_(Settings::from_json(params)), o_(OcbaSettings::from_json(params)) {
  if (s_.topology == Topology::proximity) {
    throw ParameterError(name_ +
                         ": topology must be ring, global or von_neumann (proximity is for pso, pso_min, "
                         "pso_avg and pso_er), got \"proximity\"");
  }
  if (s_.reevaluate) {
    throw ParameterError(name_ +
                         ": reevaluate must be false (OCBA decides which candidates are sampled again), got true");
  }
  if (s_.update != Update::synchronous) {
    throw ParameterError(name_ +
                         ": update must be \"synchronous\" (OCBA allocates samples over the whole swarm's "
                         "candidates), got \"asynchronous\"");
  }
  if (s_.neighbourhood_best != Attractor::personal_best) {
    throw ParameterError(name_ +
                         ": neighbourhood_best must be \"personal_best\" (OCBA ranks personal bests), got "
                         "\"position\"");
  }
  if (s_.aggregate.kind() != Aggregation::Kind::mean) {
    throw ParameterError(name_ + ": aggregate must be \"mean\" (OCBA compares sample means), got " +
                         show_value(params.at("aggregate")));
  }
}

OptimizerResult PsoOcba::run(Objective& objective, RunContext& ctx) {
  const ProblemInfo& info = objective.info();
  check_problem(info);
  const Box& init = *info.initialisation_box();
  const Box* bounds = info.bounds ? &*info.bounds : nullptr;
  const Sense sense = info.sense;
  const Eigen::Index d = info.dimension;
  const Eigen::Index n = s_.swarm_size;
  const Eigen::Index n0 = o_.initial_samples;
  const bool by_neighbourhood = o_.scope == OcbaScope::neighbourhood && s_.topology != Topology::global;

  // --- everything the loop uses, allocated once -----------------------------
  const Neighbourhood hood(s_.topology, static_cast<int>(n), s_.neighbours, s_.neighbourhood_self);
  const Eigen::VectorXd vmax = velocity_limit(init, s_);
  std::vector<std::vector<int>> lists;
  if (by_neighbourhood) {
    lists.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      lists.push_back(neighbours(s_.topology, i, static_cast<int>(n), s_.neighbours, s_.neighbourhood_self));
    }
  }
  Eigen::MatrixXd x(d, n), v(d, n), p(d, n);
  Eigen::VectorXd believed(n), fx(n);  // personal bests' and positions' sample means
  std::vector<int> nbest(static_cast<std::size_t>(n), 0);
  std::vector<Stats> pos(static_cast<std::size_t>(n)), best(static_cast<std::size_t>(n));
  Eigen::MatrixXd first_batch(d, n * n0);
  Eigen::VectorXd first_values(n * n0);
  const std::int64_t widest = std::max<std::int64_t>(1, std::min(o_.increment, o_.extra_samples));
  Eigen::MatrixXd extra_batch(d, widest);
  Eigen::VectorXd extra_values(widest);
  const std::size_t most = 2 * static_cast<std::size_t>(n);
  std::vector<int> cand;  // candidate c < n: position c; c >= n: personal best c - n
  cand.reserve(most);
  std::vector<double> cmean(most), cvar(most);
  std::vector<std::int64_t> ccount(most), cextra(most);
  Ocba ocba(most);
  std::int64_t turn = 0;  // neighbourhood scope: whose neighbourhood the next increment serves

  initialise(x, v, init, bounds, s_, ctx.init, ctx.algorithm);

  auto stats_of = [&](int c) -> Stats& {
    return c < n ? pos[static_cast<std::size_t>(c)] : best[static_cast<std::size_t>(c - n)];
  };
  auto point_of = [&](int c) { return c < n ? x.col(c) : p.col(c - n); };

  // n0 samples of every position in one particle-major batch; returns the
  // number of particles with all n0 samples (the first ones).
  auto sample_positions = [&](EvalResult& r) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index s = 0; s < n0; ++s) first_batch.col(i * n0 + s) = x.col(i);
    }
    r = objective.evaluate(first_batch, first_values);
    const Eigen::Index full = r.evaluated / n0;
    for (Eigen::Index i = 0; i < n; ++i) {
      Stats& st = pos[static_cast<std::size_t>(i)];
      st = Stats{};
      if (i < full) {
        for (Eigen::Index s = 0; s < n0; ++s) st.add(first_values[i * n0 + s]);
      }
      fx[i] = i < full ? st.mean : kNaN;
    }
    return full;
  };

  // The iteration's extra samples, increment by increment. `complete`: the
  // positions that compete; `with_bests`: personal bests are candidates too.
  auto spend_extra = [&](Eigen::Index complete, bool with_bests) {
    std::int64_t left = o_.extra_samples;
    Eigen::Index idle = 0;  // neighbourhoods in a row that had nothing uncertain
    while (left > 0 && !objective.stopped()) {
      const std::int64_t delta = std::min(o_.increment, left);
      cand.clear();
      auto push = [&](int i) {
        if (i < complete) cand.push_back(i);
        if (with_bests) cand.push_back(static_cast<int>(n) + i);
      };
      if (by_neighbourhood) {
        for (int i : lists[static_cast<std::size_t>(turn % n)]) push(i);
        ++turn;
      } else {
        for (int i = 0; i < n; ++i) push(i);
      }
      const std::size_t k = cand.size();
      for (std::size_t j = 0; j < k; ++j) {
        const Stats& st = stats_of(cand[j]);
        cmean[j] = st.mean;
        cvar[j] = std::max(st.variance(), o_.variance_floor);
        ccount[j] = st.n;
      }
      const std::int64_t got =
          ocba.allocate({cmean.data(), k}, {cvar.data(), k}, {ccount.data(), k}, delta, sense, {cextra.data(), k});
      if (got == 0) {
        // Nothing uncertain: with one allocation over the swarm, nothing left to do
        // this iteration; by neighbourhood, only once every neighbourhood said so.
        if (!by_neighbourhood || ++idle >= n) break;
        continue;
      }
      idle = 0;
      Eigen::Index col = 0;
      for (std::size_t j = 0; j < k; ++j) {
        for (std::int64_t e = 0; e < cextra[j]; ++e) extra_batch.col(col++) = point_of(cand[j]);
      }
      const EvalResult r = objective.evaluate(extra_batch.leftCols(delta), extra_values.head(delta));
      col = 0;
      for (std::size_t j = 0; j < k; ++j) {
        Stats& st = stats_of(cand[j]);
        for (std::int64_t e = 0; e < cextra[j]; ++e, ++col) {
          if (col < r.evaluated) st.add(extra_values[col]);
        }
      }
      left -= delta;
      if (!r.ok()) break;
    }
    for (Eigen::Index i = 0; i < complete; ++i) fx[i] = pos[static_cast<std::size_t>(i)].mean;
  };

  OptimizerResult result;
  auto finish = [&](Eigen::Index m, const char* why) {
    return finish_run(std::move(result), p, believed, m, init, sense, why);
  };
  auto report = [&](Eigen::Index members, Eigen::Index positions) {
    const Eigen::Index b = best_index(believed, members, sense);
    ctx.observer.on_iteration({result.iterations, objective.used(), p.col(b), believed[b],
                               believed.head(members).mean(), fx.head(positions).mean()});
  };
  auto stop_reason = [&]() {
    return objective.stopped() && objective.remaining() > 0 ? "evaluation failed" : "budget exhausted";
  };

  // --- iteration 0: OCBA among the initial positions, which become the personal bests
  EvalResult first;
  const Eigen::Index m0 = sample_positions(first);
  if (m0 == 0) return finish(0, first.status == EvalStatus::failed ? "evaluation failed" : "budget exhausted");
  if (first.ok() && o_.ocba_at_start) spend_extra(m0, false);
  p = x;
  for (Eigen::Index i = 0; i < n; ++i) {
    best[static_cast<std::size_t>(i)] = i < m0 ? pos[static_cast<std::size_t>(i)] : Stats{};
    believed[i] = i < m0 ? best[static_cast<std::size_t>(i)].mean : worst_value(sense);
  }
  result.iterations = 0;
  report(m0, m0);
  if (m0 < n) return finish(m0, stop_reason());

  // --- iterations 1, 2, ...: move, sample, allocate, compare ----------------
  while (!objective.stopped()) {
    hood.best(believed, sense, nbest);
    move_particles(x, v, p, p, nbest, s_, bounds, vmax, ctx.algorithm, 0, n);

    EvalResult moved;
    const Eigen::Index m = sample_positions(moved);
    if (m == 0) break;
    if (moved.ok()) spend_extra(m, true);

    for (Eigen::Index i = 0; i < m; ++i) {
      const Stats& st = pos[static_cast<std::size_t>(i)];
      if (!noisebench::better(sense, st.mean, believed[i])) continue;
      p.col(i) = x.col(i);
      best[static_cast<std::size_t>(i)] = st;
      believed[i] = st.mean;
    }
    ++result.iterations;
    report(n, m);
    if (!moved.ok()) break;
  }
  return finish(n, stop_reason());
}

}  // namespace noisebench::pso
