// The GA family's generation loop (see ga.hpp for the algorithm, the order
// within a generation and the departures from Pugh, Zhang & Martinoli 2005).
//
// Memory: the parents and children live side by side in one pool matrix
// (parents in columns [0, P), children in [P, 2P)), so that survival ranks one
// vector of believed values. Everything is allocated before the first
// evaluation; a generation allocates nothing (survival ranks a preallocated
// index array, copies the survivors into a second matrix the size of the pool
// and swaps the two, and swaps Accumulators, which moves their storage).
#include "ga.hpp"
#include "selection.hpp"

#include <noisebench/error.hpp>
#include <noisebench/initialisation.hpp>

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

/// One run's population and the phases of a generation. Everything the loop
/// touches is allocated by the constructor.
class GaRun {
 public:
  GaRun(const GaSettings& s, Objective& objective, RunContext& ctx)
      : s_(s),
        objective_(objective),
        ctx_(ctx),
        rng_(ctx.algorithm),
        init_(require_initialisation_box(objective.info())),
        bounds_(objective.info().bounds ? &*objective.info().bounds : nullptr),
        sense_(objective.info().sense),
        p_(s.population_size),
        pool_(objective.info().dimension, 2 * p_),
        believed_(2 * p_),
        next_(objective.info().dimension, 2 * p_),
        next_believed_(2 * p_),
        again_(p_),
        spare_(objective.info().dimension),
        history_(s.reevaluate ? 2 * p_ : 0, Accumulator(s.aggregate)),
        next_history_(s.reevaluate ? p_ : 0, Accumulator(s.aggregate)),
        order_(static_cast<std::size_t>(2 * p_)),
        wheel_(p_),
        mutation_(s.mutation_probability, s.mutation_range, s.mutation) {
    const auto capacity = static_cast<std::size_t>(history_capacity(objective.budget(), p_));
    for (auto& h : history_) h.reserve(capacity);
    for (auto& h : next_history_) h.reserve(capacity);
  }

  /// Generation 0 then generations 1, 2, ... until the budget is spent or an evaluation fails.
  OptimizerResult run() {
    if (const char* why = initial_generation()) return finish(0, why);
    std::int64_t generation = 0;
    while (!objective_.stopped()) {
      const char* why = next_generation(generation);
      if (why != nullptr) return finish(generation, why);
    }
    return finish(generation, objective_.stopped() ? "budget exhausted" : "stopped");
  }

 private:
  /// Draws, evaluates and ranks the initial population; reports iteration 0.
  /// Returns why the run ends there, or null.
  const char* initial_generation() {
    sample_uniform(pool_.leftCols(p_), init_, ctx_.init);
    if (bounds_ != nullptr) clamp_into(pool_.leftCols(p_), *bounds_);
    const EvalResult first = objective_.evaluate(pool_.leftCols(p_), believed_.head(p_));
    const Eigen::Index n0 = first.evaluated;
    if (n0 == 0) {
      return first.status == EvalStatus::failed ? "an evaluation failed"
                                                : "budget exhausted before the first evaluation";
    }
    const double initial_mean = believed_.head(n0).mean();
    for (Eigen::Index j = 0; j < n0; ++j) first_evaluation(j);
    survive(n0);
    report(0, initial_mean);
    if (first.status == EvalStatus::failed) return "an evaluation failed";
    if (n0 < p_) return "budget exhausted";
    return nullptr;
  }

  /// Breeds and evaluates P children, re-evaluates the parents (GAmin),
  /// keeps the best P and reports. Returns why the run ends, or null.
  const char* next_generation(std::int64_t& generation) {
    breed();
    const EvalResult born = objective_.evaluate(pool_.middleCols(p_, p_), believed_.segment(p_, p_));
    const Eigen::Index k = born.evaluated;
    bool failed = born.status == EvalStatus::failed;
    if (k == 0) return failed ? "an evaluation failed" : "budget exhausted";
    const double children_mean = believed_.segment(p_, k).mean();
    for (Eigen::Index j = 0; j < k; ++j) first_evaluation(p_ + j);
    if (s_.reevaluate && born.ok() && !objective_.stopped()) failed = !reevaluate_parents() || failed;
    survive(p_ + k);
    ++generation;
    report(generation, children_mean);
    return failed ? "an evaluation failed" : nullptr;
  }

  /// Evaluates the P parents again, adding each value to its history.
  /// Returns false when an evaluation failed.
  bool reevaluate_parents() {
    const EvalResult seen = objective_.evaluate(pool_.leftCols(p_), again_);
    for (Eigen::Index j = 0; j < seen.evaluated; ++j) {
      history_[j].add(again_[j]);
      believed_[j] = history_[j].value(sense_);
    }
    return seen.status != EvalStatus::failed;
  }

  /// A fresh history holding one evaluation (children, the initial population).
  void first_evaluation(Eigen::Index j) {
    if (!s_.reevaluate) return;
    history_[j].reset();
    history_[j].add(believed_[j]);
    believed_[j] = history_[j].value(sense_);
  }

  /// Keeps the best of the first n pool members in columns [0, min(P, n)), best first.
  void survive(Eigen::Index n) {
    const Eigen::Index keep = std::min(p_, n);
    rank_best(believed_.head(n), sense_, keep, order_);
    for (Eigen::Index s = 0; s < keep; ++s) {
      const Eigen::Index from = order_[static_cast<std::size_t>(s)];
      next_.col(s) = pool_.col(from);
      next_believed_[s] = believed_[from];
      if (s_.reevaluate) std::swap(next_history_[s], history_[from]);
    }
    // The survivors are now in next_'s first columns: it becomes the pool
    // (the rest of its columns are the children's, which breed() and the
    // evaluation overwrite before they are read). keep < P happens only when
    // the run ends after its initial population, with parents_ = keep.
    pool_.swap(next_);
    believed_.swap(next_believed_);
    if (s_.reevaluate) {
      for (Eigen::Index s = 0; s < keep; ++s) std::swap(history_[s], next_history_[s]);
    }
    parents_ = keep;
  }

  /// Fills columns [P, 2P) with P children of the current parents.
  void breed() {
    if (s_.selection == Selection::roulette) {
      wheel_.set(believed_.head(p_), sense_, s_.roulette_epsilon, s_.roulette_transform);
    }
    for (Eigen::Index j = 0; j < p_; j += 2) {
      const Eigen::Index a = select();
      const Eigen::Index b = select();
      const bool pair = j + 1 < p_;
      VectorRef c1 = pool_.col(p_ + j);
      VectorRef c2 = pair ? VectorRef(pool_.col(p_ + j + 1)) : VectorRef(spare_);
      if (rng_.uniform() < s_.crossover_probability) {
        crossover(s_.crossover, pool_.col(a), pool_.col(b), c1, c2, rng_);
      } else {
        c1 = pool_.col(a);
        c2 = pool_.col(b);
      }
      finish_child(c1);
      if (pair) finish_child(c2);
    }
  }

  Eigen::Index select() {
    if (s_.selection == Selection::roulette) return wheel_.spin(rng_);
    return tournament(believed_.head(p_), sense_, s_.tournament_size, rng_);
  }

  void finish_child(VectorRef child) {
    mutate(child, mutation_, rng_);
    if (bounds_ != nullptr) clamp_to(child, *bounds_);
  }

  void report(std::int64_t iteration, double positions_mean) {
    const IterationReport r{
        iteration, objective_.used(), pool_.col(0), believed_[0], believed_.head(parents_).mean(), positions_mean};
    ctx_.observer.on_iteration(r);
  }

  OptimizerResult finish(std::int64_t generations, std::string message) {
    OptimizerResult result;
    result.recommendation = pool_.col(0);
    result.believed = parents_ > 0 ? believed_[0] : std::numeric_limits<double>::quiet_NaN();
    result.population = pool_.leftCols(parents_);
    result.population_believed = believed_.head(parents_);
    result.iterations = generations;
    result.message = std::move(message);
    return result;
  }

  const GaSettings& s_;
  Objective& objective_;
  RunContext& ctx_;
  Rng& rng_;
  const Box& init_;
  const Box* bounds_;
  Sense sense_;
  Eigen::Index p_;
  Eigen::MatrixXd pool_;      // parents | children
  Eigen::VectorXd believed_;  // believed value of each pool member
  Eigen::MatrixXd next_;      // survival target, as large as the pool (they swap)
  Eigen::VectorXd next_believed_;
  Eigen::VectorXd again_;  // the parents' new evaluations
  Eigen::VectorXd spare_;  // second child of the last pair when P is odd
  std::vector<Accumulator> history_;
  std::vector<Accumulator> next_history_;
  std::vector<Eigen::Index> order_;
  RouletteWheel wheel_;
  Mutation mutation_;
  Eigen::Index parents_ = 0;  // valid parents (P once the initial population is evaluated)
};

}  // namespace

OptimizerResult Ga::run(Objective& objective, RunContext& ctx) {
  check(objective.info());
  return GaRun(s_, objective, ctx).run();
}

}  // namespace noisebench::ga
