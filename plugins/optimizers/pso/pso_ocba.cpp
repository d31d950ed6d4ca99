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
#include <noisebench/initialisation.hpp>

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

PsoOcba::PsoOcba(const nlohmann::json& params, const std::string& name)
    : name_(name), s_(Settings::from_json(params)), o_(OcbaSettings::from_json(params)) {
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

namespace {

/// One run of PSO-OCBA: the swarm, the samples' statistics, OCBA's
/// buffers (all allocated by the constructor) and the phases of an iteration.
class OcbaRun {
 public:
  OcbaRun(const Settings& s, const OcbaSettings& o, Objective& objective, RunContext& ctx)
      : s_(s),
        o_(o),
        objective_(objective),
        ctx_(ctx),
        init_(require_initialisation_box(objective.info())),
        bounds_(objective.info().bounds ? &*objective.info().bounds : nullptr),
        sense_(objective.info().sense),
        d_(objective.info().dimension),
        n_(s.swarm_size),
        n0_(o.initial_samples),
        by_neighbourhood_(o.scope == OcbaScope::neighbourhood && s.topology != Topology::global),
        hood_(s.topology, static_cast<int>(n_), s.neighbours, s.neighbourhood_self),
        vmax_(velocity_limit(init_, s)),
        x_(d_, n_),
        v_(d_, n_),
        p_(d_, n_),
        believed_(n_),
        fx_(n_),
        nbest_(static_cast<std::size_t>(n_), 0),
        pos_(static_cast<std::size_t>(n_)),
        best_(static_cast<std::size_t>(n_)),
        first_batch_(d_, n_ * n0_),
        first_values_(n_ * n0_),
        extra_batch_(d_, std::max<std::int64_t>(1, std::min(o.increment, o.extra_samples))),
        extra_values_(extra_batch_.cols()),
        cmean_(2 * static_cast<std::size_t>(n_)),
        cvar_(cmean_.size()),
        ccount_(cmean_.size()),
        cextra_(cmean_.size()),
        ocba_(cmean_.size()) {
    if (by_neighbourhood_) {
      lists_.reserve(static_cast<std::size_t>(n_));
      for (int i = 0; i < n_; ++i) {
        lists_.push_back(neighbours(s.topology, i, static_cast<int>(n_), s.neighbours, s.neighbourhood_self));
      }
    }
    cand_.reserve(cmean_.size());
  }

  OptimizerResult run() {
    initialise(x_, v_, init_, bounds_, s_, ctx_.init, ctx_.algorithm);
    // Iteration 0: OCBA among the initial positions, which become the personal bests.
    EvalResult first;
    const Eigen::Index m0 = sample_positions(first);
    if (m0 == 0) return finish(0, first.status == EvalStatus::failed ? "evaluation failed" : "budget exhausted");
    if (first.ok() && o_.ocba_at_start) spend_extra(m0, false);
    p_ = x_;
    for (Eigen::Index i = 0; i < n_; ++i) {
      best_[static_cast<std::size_t>(i)] = i < m0 ? pos_[static_cast<std::size_t>(i)] : Stats{};
      believed_[i] = i < m0 ? best_[static_cast<std::size_t>(i)].mean : worst_value(sense_);
    }
    result_.iterations = 0;
    report(m0, m0);
    if (m0 < n_) return finish(m0, stop_reason());
    while (!objective_.stopped() && iteration()) {
    }
    return finish(n_, stop_reason());
  }

 private:
  /// Move, sample, allocate, compare. Returns false when the run is over.
  bool iteration() {
    hood_.best(believed_, sense_, nbest_);
    move_particles(x_, v_, p_, p_, nbest_, s_, bounds_, vmax_, ctx_.algorithm, 0, n_);
    EvalResult moved;
    const Eigen::Index m = sample_positions(moved);
    if (m == 0) return false;
    if (moved.ok()) spend_extra(m, true);
    for (Eigen::Index i = 0; i < m; ++i) {
      const Stats& st = pos_[static_cast<std::size_t>(i)];
      if (!noisebench::better(sense_, st.mean, believed_[i])) continue;
      p_.col(i) = x_.col(i);
      best_[static_cast<std::size_t>(i)] = st;
      believed_[i] = st.mean;
    }
    ++result_.iterations;
    report(n_, m);
    return moved.ok();
  }

  /// n0 samples of every position in one particle-major batch; returns the
  /// number of particles with all n0 samples (the first ones).
  Eigen::Index sample_positions(EvalResult& r) {
    for (Eigen::Index i = 0; i < n_; ++i) {
      for (Eigen::Index s = 0; s < n0_; ++s) first_batch_.col(i * n0_ + s) = x_.col(i);
    }
    r = objective_.evaluate(first_batch_, first_values_);
    const Eigen::Index full = r.evaluated / n0_;
    for (Eigen::Index i = 0; i < n_; ++i) {
      Stats& st = pos_[static_cast<std::size_t>(i)];
      st = Stats{};
      if (i < full) {
        for (Eigen::Index s = 0; s < n0_; ++s) st.add(first_values_[i * n0_ + s]);
      }
      fx_[i] = i < full ? st.mean : kNaN;
    }
    return full;
  }

  /// The iteration's extra samples, increment by increment. `complete`: the
  /// positions that compete; `with_bests`: personal bests are candidates too.
  void spend_extra(Eigen::Index complete, bool with_bests) {
    std::int64_t left = o_.extra_samples;
    Eigen::Index idle = 0;  // neighbourhoods in a row that had nothing uncertain
    while (left > 0 && !objective_.stopped()) {
      const std::int64_t delta = std::min(o_.increment, left);
      gather_candidates(complete, with_bests);
      const std::size_t k = cand_.size();
      const std::int64_t got = ocba_.allocate({cmean_.data(), k}, {cvar_.data(), k}, {ccount_.data(), k}, delta, sense_,
                                              {cextra_.data(), k});
      if (got == 0) {
        // Nothing uncertain: with one allocation over the swarm, nothing left to do
        // this iteration; by neighbourhood, only once every neighbourhood said so.
        if (!by_neighbourhood_ || ++idle >= n_) break;
        continue;
      }
      idle = 0;
      const bool ok = sample_extra(k, delta);
      left -= delta;
      if (!ok) break;
    }
    for (Eigen::Index i = 0; i < complete; ++i) fx_[i] = pos_[static_cast<std::size_t>(i)].mean;
  }

  /// The candidates of the next increment (the swarm, or the next
  /// neighbourhood in turn) and their means, variances and counts.
  void gather_candidates(Eigen::Index complete, bool with_bests) {
    cand_.clear();
    auto push = [&](int i) {
      if (i < complete) cand_.push_back(i);
      if (with_bests) cand_.push_back(static_cast<int>(n_) + i);
    };
    if (by_neighbourhood_) {
      for (int i : lists_[static_cast<std::size_t>(turn_ % n_)]) push(i);
      ++turn_;
    } else {
      for (int i = 0; i < n_; ++i) push(i);
    }
    for (std::size_t j = 0; j < cand_.size(); ++j) {
      const Stats& st = stats_of(cand_[j]);
      cmean_[j] = st.mean;
      cvar_[j] = std::max(st.variance(), o_.variance_floor);
      ccount_[j] = st.n;
    }
  }

  /// Evaluates the samples OCBA allotted to the k candidates (delta in all)
  /// as one batch. Returns false when an evaluation did not happen.
  bool sample_extra(std::size_t k, std::int64_t delta) {
    Eigen::Index col = 0;
    for (std::size_t j = 0; j < k; ++j) {
      for (std::int64_t e = 0; e < cextra_[j]; ++e) extra_batch_.col(col++) = point_of(cand_[j]);
    }
    const EvalResult r = objective_.evaluate(extra_batch_.leftCols(delta), extra_values_.head(delta));
    col = 0;
    for (std::size_t j = 0; j < k; ++j) {
      Stats& st = stats_of(cand_[j]);
      for (std::int64_t e = 0; e < cextra_[j]; ++e, ++col) {
        if (col < r.evaluated) st.add(extra_values_[col]);
      }
    }
    return r.ok();
  }

  /// Candidate c < N is position c; c >= N is personal best c - N.
  Stats& stats_of(int c) {
    return c < n_ ? pos_[static_cast<std::size_t>(c)] : best_[static_cast<std::size_t>(c - n_)];
  }
  Eigen::MatrixXd::ColXpr point_of(int c) { return c < n_ ? x_.col(c) : p_.col(c - n_); }

  void report(Eigen::Index members, Eigen::Index positions) {
    const Eigen::Index b = best_index(believed_, members, sense_);
    ctx_.observer.on_iteration({result_.iterations, objective_.used(), p_.col(b), believed_[b],
                                believed_.head(members).mean(), fx_.head(positions).mean()});
  }

  const char* stop_reason() const {
    return objective_.stopped() && objective_.remaining() > 0 ? "evaluation failed" : "budget exhausted";
  }

  OptimizerResult finish(Eigen::Index m, const char* why) {
    return finish_run(std::move(result_), p_, believed_, m, init_, sense_, why);
  }

  const Settings& s_;
  const OcbaSettings& o_;
  Objective& objective_;
  RunContext& ctx_;
  const Box& init_;
  const Box* bounds_;
  Sense sense_;
  Eigen::Index d_, n_, n0_;
  bool by_neighbourhood_;
  const Neighbourhood hood_;
  const Eigen::VectorXd vmax_;
  std::vector<std::vector<int>> lists_;  // neighbourhood scope: each particle's neighbours
  Eigen::MatrixXd x_, v_, p_;
  Eigen::VectorXd believed_, fx_;  // personal bests' and positions' sample means
  std::vector<int> nbest_;
  std::vector<Stats> pos_, best_;
  Eigen::MatrixXd first_batch_;
  Eigen::VectorXd first_values_;
  Eigen::MatrixXd extra_batch_;
  Eigen::VectorXd extra_values_;
  std::vector<int> cand_;  // candidate c < n: position c; c >= n: personal best c - n
  std::vector<double> cmean_, cvar_;
  std::vector<std::int64_t> ccount_, cextra_;
  Ocba ocba_;
  std::int64_t turn_ = 0;  // neighbourhood scope: whose neighbourhood the next increment serves
  OptimizerResult result_;
};

}  // namespace

OptimizerResult PsoOcba::run(Objective& objective, RunContext& ctx) {
  check(objective.info());
  return OcbaRun(s_, o_, objective, ctx).run();
}

}  // namespace noisebench::pso
