// The GA family's generation loop (see ga.hpp for the algorithm, the order
// within a generation and the departures from Pugh, Zhang & Martinoli 2005).
//
// Memory: the parents and children live side by side in one pool matrix
// (parents in columns [0, P), children in [P, 2P)), so that survival ranks one
// vector of believed values. Everything is allocated before the first
// evaluation; a generation allocates nothing (survival ranks a preallocated
// index array and swaps Accumulators, which moves their storage).
#include "ga.hpp"
#include "selection.hpp"

#include <noisebench/error.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace noisebench::ga {

namespace {

// A median keeps every evaluation of a parent; reserve that many up front
// (one per generation survived), up to this many, beyond which the history
// grows geometrically as usual.
constexpr std::int64_t kMaxReservedHistory = 4096;

std::int64_t history_capacity(std::int64_t budget, std::int64_t p) {
  if (budget <= p) return 1;
  return std::min<std::int64_t>(kMaxReservedHistory, (budget - p) / (2 * p) + 2);
}

}  // namespace

OptimizerResult Ga::run(Objective& objective, RunContext& ctx) {
  const ProblemInfo& info = objective.info();
  check(info);
  const Box& init = *info.initialisation_box();
  const Box* bounds = info.bounds ? &*info.bounds : nullptr;
  const Sense sense = info.sense;
  const int d = info.dimension;
  const Eigen::Index p = s_.population_size;
  const bool reevaluate = s_.reevaluate;
  const Aggregation& agg = s_.aggregate;
  Rng& rng = ctx.algorithm;

  // ---- everything the loop touches, allocated once ----
  Eigen::MatrixXd pool(d, 2 * p);   // parents | children
  Eigen::VectorXd believed(2 * p);  // believed value of each pool member
  Eigen::MatrixXd next(d, p);       // survival target
  Eigen::VectorXd next_believed(p);
  Eigen::VectorXd again(p);  // the parents' new evaluations
  Eigen::VectorXd spare(d);  // second child of the last pair when P is odd
  std::vector<Accumulator> history(reevaluate ? 2 * p : 0);
  std::vector<Accumulator> next_history(reevaluate ? p : 0);
  for (auto& h : history) h.reserve(agg, static_cast<std::size_t>(history_capacity(objective.budget(), p)));
  for (auto& h : next_history) h.reserve(agg, static_cast<std::size_t>(history_capacity(objective.budget(), p)));
  std::vector<Eigen::Index> order(static_cast<std::size_t>(2 * p));
  RouletteWheel wheel(p);
  Eigen::Index parents = 0;  // valid parents (P once the initial population is evaluated)

  // A fresh history holding one evaluation (children, the initial population).
  const auto first_evaluation = [&](Eigen::Index j) {
    if (!reevaluate) return;
    history[j].reset();
    history[j].add(agg, believed[j]);
    believed[j] = history[j].value(agg, sense);
  };

  // Keeps the best of the first n pool members in columns [0, min(P, n)), best first.
  const auto survive = [&](Eigen::Index n) {
    const Eigen::Index keep = std::min(p, n);
    rank_best(believed.head(n), sense, keep, order);
    for (Eigen::Index s = 0; s < keep; ++s) {
      const Eigen::Index from = order[static_cast<std::size_t>(s)];
      next.col(s) = pool.col(from);
      next_believed[s] = believed[from];
      if (reevaluate) std::swap(next_history[s], history[from]);
    }
    pool.leftCols(keep) = next.leftCols(keep);
    believed.head(keep) = next_believed.head(keep);
    if (reevaluate) {
      for (Eigen::Index s = 0; s < keep; ++s) std::swap(history[s], next_history[s]);
    }
    parents = keep;
  };

  const auto report = [&](std::int64_t iteration, double positions_mean) {
    const IterationReport r{iteration,     objective.used(), pool.col(0), believed[0], believed.head(parents).mean(),
                            positions_mean};
    ctx.observer.on_iteration(r);
  };

  const auto select = [&]() -> Eigen::Index {
    if (s_.selection == Selection::roulette) return wheel.spin(rng);
    return tournament(believed.head(p), sense, s_.tournament_size, rng);
  };

  const Mutation mutation(s_.mutation_probability, s_.mutation_range, s_.mutation);
  const auto finish_child = [&](VectorRef child) {
    mutate(child, mutation, rng);
    if (bounds != nullptr) clamp_to(child, *bounds);
  };

  // Fills columns [P, 2P) with P children of the current parents.
  const auto breed = [&]() {
    if (s_.selection == Selection::roulette)
      wheel.set(believed.head(p), sense, s_.roulette_epsilon, s_.roulette_transform);
    for (Eigen::Index j = 0; j < p; j += 2) {
      const Eigen::Index a = select();
      const Eigen::Index b = select();
      const bool pair = j + 1 < p;
      VectorRef c1 = pool.col(p + j);
      VectorRef c2 = pair ? VectorRef(pool.col(p + j + 1)) : VectorRef(spare);
      if (rng.uniform() < s_.crossover_probability) {
        crossover(s_.crossover, pool.col(a), pool.col(b), c1, c2, rng);
      } else {
        c1 = pool.col(a);
        c2 = pool.col(b);
      }
      finish_child(c1);
      if (pair) finish_child(c2);
    }
  };

  OptimizerResult result;
  const auto finish = [&](std::int64_t generations, std::string message) {
    result.recommendation = pool.col(0);
    result.believed = parents > 0 ? believed[0] : std::numeric_limits<double>::quiet_NaN();
    result.population = pool.leftCols(parents);
    result.population_believed = believed.head(parents);
    result.iterations = generations;
    result.message = std::move(message);
    return result;
  };

  // ---- generation 0: the initial population ----
  for (Eigen::Index j = 0; j < p; ++j) {
    for (int i = 0; i < d; ++i) pool(i, j) = ctx.init.uniform(init.lower[i], init.upper[i]);
    if (bounds != nullptr) clamp_to(pool.col(j), *bounds);
  }
  const EvalResult first = objective.evaluate(pool.leftCols(p), believed.head(p));
  const Eigen::Index n0 = first.evaluated;
  if (n0 == 0) {
    return finish(0, first.status == EvalStatus::failed ? "an evaluation failed"
                                                        : "budget exhausted before the first evaluation");
  }
  const double initial_mean = believed.head(n0).mean();
  for (Eigen::Index j = 0; j < n0; ++j) first_evaluation(j);
  survive(n0);
  report(0, initial_mean);
  if (first.status == EvalStatus::failed) return finish(0, "an evaluation failed");
  if (n0 < p) return finish(0, "budget exhausted");

  // ---- generations 1, 2, ... ----
  std::int64_t generation = 0;
  while (!objective.stopped()) {
    breed();
    const EvalResult born = objective.evaluate(pool.middleCols(p, p), believed.segment(p, p));
    const Eigen::Index k = born.evaluated;
    bool failed = born.status == EvalStatus::failed;
    if (k == 0) return finish(generation, failed ? "an evaluation failed" : "budget exhausted");
    const double children_mean = believed.segment(p, k).mean();
    for (Eigen::Index j = 0; j < k; ++j) first_evaluation(p + j);

    if (reevaluate && born.ok() && !objective.stopped()) {
      const EvalResult seen = objective.evaluate(pool.leftCols(p), again);
      for (Eigen::Index j = 0; j < seen.evaluated; ++j) {
        history[j].add(agg, again[j]);
        believed[j] = history[j].value(agg, sense);
      }
      failed = failed || seen.status == EvalStatus::failed;
    }

    survive(p + k);
    ++generation;
    report(generation, children_mean);
    if (failed) return finish(generation, "an evaluation failed");
  }
  return finish(generation, objective.stopped() ? "budget exhausted" : "stopped");
}

}  // namespace noisebench::ga
