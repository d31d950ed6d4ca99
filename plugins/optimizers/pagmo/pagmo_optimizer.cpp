// The `pagmo` optimizer: parameters, the bridge from pagmo2's problem to the
// Objective, the refusal probe, and one run. See pagmo_optimizer.hpp for how a
// run maps onto pagmo2.
#include "pagmo_optimizer.hpp"

#include <noisebench/error.hpp>
#include <noisebench/params.hpp>

#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

namespace noisebench::pagmo_plugin {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr std::int64_t kDefaultPopulation = 20;

using pagmo::vector_double;

// Thrown by the fitness bridge when the budget is spent or an evaluation
// failed: unwinds out of pagmo2's evolve (C++ frames only) back to run().
struct Stop {};
// Thrown by the probe at the first evaluation inside evolve: pagmo2 accepted
// the problem.
struct Accepted {};

// Everything the pagmo2 problem and batch evaluator need; lives on run()'s
// stack. pagmo2 copies its problem freely, so the copies hold a pointer.
struct Bridge {
  Objective* objective = nullptr;
  Observer* observer = nullptr;
  double sign = 1.0;  // pagmo2 minimises sign * observed value
  int dim = 0;
  Eigen::VectorXd f1, fb;  // values of a one-point and of a whole batch
  Eigen::VectorXd best_x;  // best point observed so far, and its sign * value
  double best = HUGE_VAL;
  bool any = false;
  std::int64_t count = 0;        // evaluations of this run
  std::int64_t initial = 0;      // the initial population: iteration 0
  std::int64_t per_gen = 1;      // evaluations per generation
  std::int64_t period = 1;       // evaluations per report
  std::int64_t next_report = 0;  // count of the next report
  std::int64_t reported = -1;    // count at the last report
  std::int64_t iteration = -1;   // last iteration reported
  std::int64_t used0 = 0;        // objective.used() when run() started
  double window_sum = 0;
  std::int64_t window_n = 0;
  bool stopped = false, failed = false;
  // The probe (check()): no Objective; values are 0 until `armed`, then the
  // first evaluation means pagmo2 accepted the problem.
  bool probe = false, armed = false;

  void report() noexcept {
    if (!any || count == reported) return;
    iteration = count <= initial ? 0 : (count - initial + per_gen - 1) / per_gen;
    IterationReport r{iteration, used0 + count, best_x, sign * best, kNaN, kNaN};
    if (window_n > 0) r.population_mean = r.positions_mean = window_sum / static_cast<double>(window_n);
    observer->on_iteration(r);
    reported = count;
    window_sum = 0;
    window_n = 0;
  }

  void take(const double* x, double f) {
    const double v = sign * f;
    if (!any || v < best) {
      best = v;
      best_x = Eigen::Map<const Eigen::VectorXd>(x, dim);
      any = true;
    }
    window_sum += f;
    ++window_n;
    if (++count == next_report) {
      report();
      next_report += period;
    }
  }

  [[noreturn]] void stop(const EvalResult& r) {
    stopped = true;
    failed = r.status == EvalStatus::failed || objective->remaining() > 0;
    throw Stop{};
  }

  double one(const vector_double& x) {
    if (probe) {
      if (armed) throw Accepted{};
      return 0.0;
    }
    if (stopped) stop(EvalResult{0, EvalStatus::budget_exhausted});
    // A spent or failed Objective evaluates nothing and says why: no
    // separate stopped() call per evaluation.
    const EvalResult r = objective->evaluate(Eigen::Map<const Eigen::MatrixXd>(x.data(), dim, 1), f1);
    if (r.evaluated == 0) stop(r);
    take(x.data(), f1[0]);
    return sign * f1[0];
  }

  vector_double batch(const vector_double& dvs) {
    const auto n = static_cast<Eigen::Index>(dvs.size() / static_cast<std::size_t>(dim));
    if (probe) {
      if (armed) throw Accepted{};
      return vector_double(static_cast<std::size_t>(n), 0.0);
    }
    if (stopped || objective->stopped()) stop(EvalResult{0, EvalStatus::budget_exhausted});
    const Eigen::Map<const Eigen::MatrixXd> x(dvs.data(), dim, n);
    fb.resize(n);
    const EvalResult r = objective->evaluate(x, fb);
    for (Eigen::Index j = 0; j < r.evaluated; ++j) take(dvs.data() + j * dim, fb[j]);
    if (r.evaluated < n) stop(r);
    vector_double out(static_cast<std::size_t>(n));
    for (Eigen::Index j = 0; j < n; ++j) out[static_cast<std::size_t>(j)] = sign * fb[j];
    return out;
  }
};

// The problem pagmo2 sees. Default-constructible and copyable as pagmo2
// requires; every copy points at the same Bridge.
struct Udp {
  Bridge* bridge = nullptr;
  vector_double lower, upper;
  vector_double fitness(const vector_double& x) const { return {bridge->one(x)}; }
  std::pair<vector_double, vector_double> get_bounds() const { return {lower, upper}; }
  std::string get_name() const { return "noisebench objective"; }
};

// The same, declared stochastic: pagmo2 detects a set_seed member. Noise is
// drawn from the run's noise stream either way, so the seed is not used.
struct StochasticUdp : Udp {
  void set_seed(unsigned) {}
};

// The batch evaluator: a whole population through one Objective call.
struct Batch {
  Bridge* bridge = nullptr;
  vector_double operator()(const pagmo::problem&, const vector_double& dvs) const { return bridge->batch(dvs); }
  std::string get_name() const { return "noisebench batch"; }
};

// pagmo2's batch evaluator (pagmo::bfe) checks the decision and fitness
// vectors of every batch in a TBB parallel loop. Left alone, that starts TBB
// worker threads, which then spin on the cores the runs need (a run is
// single-threaded by design). While one of these lives, TBB runs every
// parallel loop on the calling thread: the same checks, the same results.
// A TBB limit is process-wide and the smallest live one wins, so concurrent
// runs in other threads only ever ask for the same.
struct SerialTbb {
  tbb::global_control limit{tbb::global_control::max_allowed_parallelism, 1};
};

// pagmo_throw decorates messages with the function, file and line; keep the
// "what" only, on one line.
std::string reason(const std::exception& e) {
  std::string s = e.what();
  const auto at = s.find("\nwhat: ");
  if (at != std::string::npos) s = s.substr(at + 7);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '.')) s.pop_back();
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

pagmo::problem make_problem(Bridge& b, const Box& box, bool stochastic) {
  Udp u;
  u.bridge = &b;
  u.lower.assign(box.lower.data(), box.lower.data() + box.lower.size());
  u.upper.assign(box.upper.data(), box.upper.data() + box.upper.size());
  if (stochastic) {
    StochasticUdp s;
    static_cast<Udp&>(s) = u;
    return pagmo::problem{s};
  }
  return pagmo::problem{u};
}

// pso_gen and gaco evaluate a generation through a batch evaluator when they
// have one; without noise the results are the same as without it.
void attach_batch(pagmo::algorithm& algo, Bridge& b) {
  if (auto* p = algo.extract<pagmo::pso_gen>()) p->set_bfe(pagmo::bfe{Batch{&b}});
  if (auto* g = algo.extract<pagmo::gaco>()) g->set_bfe(pagmo::bfe{Batch{&b}});
}

}  // namespace

unsigned pagmo_seed(Rng& rng) { return static_cast<unsigned>(rng.next_u64() >> 32); }

Settings Settings::from_json(const nlohmann::json& p, const std::string& subject) {
  Settings s;
  s.algorithm = &find_algorithm(p.at("algorithm").get<std::string>(), subject);
  s.options = resolve_options(*s.algorithm, p.at("options"), subject);
  // tolerances "off": the budget is the stopping rule; ftol and xtol given
  // in options still win.
  s.pagmo_tolerances = p.at("tolerances").get<std::string>() == "pagmo";
  if (!s.pagmo_tolerances) {
    for (const char* t : {"ftol", "xtol"}) {
      if (s.algorithm->find(t) != nullptr && !p.at("options").contains(t)) s.options[t] = 0.0;
    }
  }
  s.population = p.at("population_size").get<std::int64_t>();
  const std::string st = p.at("stochastic").get<std::string>();
  s.stochastic = st == "yes" ? Stochastic::yes : st == "no" ? Stochastic::no : Stochastic::automatic;
  s.report_every = p.at("report_every").get<std::int64_t>();
  const AlgorithmSpec& a = *s.algorithm;
  if (s.population != 0 && s.population < a.min_population) {
    throw ParameterError(subject + ": population_size must be >= " + std::to_string(a.min_population) + " for " +
                         a.name + " (or 0: automatic), got " + std::to_string(s.population));
  }
  if (a.name == "gaco" && s.population != 0 && s.options.at("ker").get<std::int64_t>() > s.population) {
    throw ParameterError(subject + ": options.ker must be <= population_size (" + std::to_string(s.population) +
                         ") for gaco, got " + s.options.at("ker").dump());
  }
  if ((a.name == "pso" || a.name == "pso_gen") && s.options.at("neighb_type").get<std::int64_t>() == 2) {
    // pagmo2's lbest ring links each particle to neighb_param / 2 others on
    // each side and reads past its arrays (the process dies) when that is 0
    // or more than the swarm.
    const nlohmann::json& k = s.options.at("neighb_param");
    if (k.get<std::int64_t>() < 2) {
      throw ParameterError(subject + ": options.neighb_param must be >= 2 for " + a.name +
                           "'s lbest ring (neighb_type 2: neighb_param / 2 neighbours on each side), got " + k.dump());
    }
    if (k.get<std::int64_t>() / 2 > s.population_size()) {
      throw ParameterError(subject + ": options.neighb_param must be <= 2 x population_size (" +
                           std::to_string(s.population_size()) + ") for " + a.name +
                           "'s lbest ring (neighb_type 2), got " + k.dump());
    }
  }
  if (s.stochastic == Stochastic::yes && !a.accepts_stochastic) {
    throw ParameterError(subject + ": stochastic must be \"auto\" or \"no\" for " + a.name +
                         ", which refuses stochastic problems, got \"yes\"");
  }
  return s;
}

std::int64_t Settings::population_size() const {
  if (population > 0) return population;
  if (algorithm->name == "gaco")
    return std::max<std::int64_t>(kDefaultPopulation, options.at("ker").get<std::int64_t>());
  return kDefaultPopulation;
}

bool Settings::stochastic_for(const ProblemInfo& info) const {
  return stochastic == Stochastic::yes || (stochastic == Stochastic::automatic && info.stochastic);
}

PagmoOptimizer::PagmoOptimizer(const nlohmann::json& params, std::string subject)
    : settings_(Settings::from_json(params, subject)), subject_(std::move(subject)) {}

void PagmoOptimizer::check(const ProblemInfo& info) const {
  if (info.dimension < 1) {
    throw ConfigError("problem dimension must be >= 1, got " + std::to_string(info.dimension));
  }
  if (info.initialisation_box() == nullptr) {
    throw ConfigError("needs a bounded problem or an initialisation box (pagmo2 searches inside bounds)");
  }
  // Let pagmo2 judge the problem itself: build the population and the
  // algorithm on a stand-in problem with the same facts, and evolve until the
  // first evaluation. Nothing reaches the Objective.
  const Settings& s = settings_;
  const AlgorithmSpec& a = *s.algorithm;
  const bool stochastic = s.stochastic_for(info);
  const Setup setup{s.population_size(), info.dimension, info.bounds.has_value(), stochastic};
  Bridge b;
  b.probe = true;
  b.dim = info.dimension;
  try {
    pagmo::problem prob = make_problem(b, *info.initialisation_box(), stochastic);
    pagmo::population pop(prob, static_cast<pagmo::population::size_type>(setup.population), 0u);
    // Enough generations for every option rule that compares with them (gaco's threshold).
    pagmo::algorithm algo = a.make(s.options, setup, 1u << 30, 0u);
    b.armed = true;
    algo.evolve(pop);
  } catch (const Accepted&) {
    return;
  } catch (const std::exception& e) {
    const std::string why = reason(e);
    const bool refused_stochastic = stochastic && why.find("stochastic") != std::string::npos;
    throw ConfigError(
        "pagmo2's " + a.name + " refuses the problem: " + why +
        (refused_stochastic ? " (the problem is stochastic; stochastic: \"no\" runs it as if it were not)" : ""));
  }
}

namespace {

/// The bridge between pagmo2's fitness calls and the Objective for one run.
void prepare_bridge(Bridge& b, Objective& objective, RunContext& ctx, const Box& box, const Setup& setup,
                    std::int64_t per_generation, std::int64_t report_every) {
  const ProblemInfo& info = objective.info();
  b.objective = &objective;
  b.observer = &ctx.observer;
  b.sign = info.sense == Sense::maximize ? -1.0 : 1.0;
  b.dim = info.dimension;
  b.f1.resize(1);
  b.best_x = 0.5 * (box.lower + box.upper);
  b.initial = setup.population;
  b.per_gen = per_generation;
  b.period = per_generation * report_every;
  b.next_report = b.initial;
  b.used0 = objective.used();
}

/// The recommendation (the best point evaluated) and the last population
/// pagmo2 returned (or the recommendation alone when there is none).
void fill_result(OptimizerResult& out, const Bridge& b, const std::optional<pagmo::population>& pop) {
  out.recommendation = b.best_x;  // without evaluations: the box's centre, never evaluated
  out.believed = b.any ? b.sign * b.best : kNaN;
  if (pop) {
    const auto& xs = pop->get_x();
    const auto& fs = pop->get_f();
    out.population.resize(b.dim, static_cast<Eigen::Index>(xs.size()));
    out.population_believed.resize(static_cast<Eigen::Index>(xs.size()));
    for (std::size_t j = 0; j < xs.size(); ++j) {
      out.population.col(static_cast<Eigen::Index>(j)) = Eigen::Map<const Eigen::VectorXd>(xs[j].data(), b.dim);
      out.population_believed[static_cast<Eigen::Index>(j)] = b.sign * fs[j][0];
    }
  } else {
    out.population = out.recommendation;
    out.population_believed = Eigen::VectorXd::Constant(1, out.believed);
  }
  out.iterations = std::max<std::int64_t>(0, b.iteration);
}

/// Calls pagmo2's evolve until the budget is spent or the algorithm's own
/// stopping rule ends the run (then `message` says so); returns the number
/// of completed evolve calls. `pop` holds the last population pagmo2 returned.
std::int64_t evolve_until_budget(const Settings& s, Objective& objective, RunContext& ctx, Bridge& b,
                                 std::optional<pagmo::population>& pop, const Setup& setup, std::int64_t per_generation,
                                 std::string& message) {
  const AlgorithmSpec& a = *s.algorithm;
  const Box& box = objective.info().bounds ? *objective.info().bounds : *objective.info().initialisation_box();
  std::int64_t evolves = 0;
  try {
    pagmo::problem prob = make_problem(b, box, setup.stochastic);
    pop.emplace(prob, Batch{&b}, static_cast<pagmo::population::size_type>(setup.population), pagmo_seed(ctx.init));
    while (!objective.stopped()) {
      const std::int64_t remaining = objective.remaining();
      // Whole generations first; the rest (less than one) by a last call
      // that the budget cuts.
      const std::uint64_t amount =
          a.budget == BudgetKind::fevals
              ? static_cast<std::uint64_t>(remaining)
              : static_cast<std::uint64_t>(std::max<std::int64_t>(1, remaining / per_generation));
      pagmo::algorithm algo;
      try {
        algo = a.make(s.options, setup, amount, pagmo_seed(ctx.algorithm));
      } catch (const std::invalid_argument& e) {
        throw EvaluationError("pagmo2 refused the settings of " + a.name + ": " + reason(e));
      }
      if (a.batch && !setup.stochastic) attach_batch(algo, b);
      const std::int64_t before = objective.used();
      pagmo::population next = algo.evolve(*pop);
      ++evolves;
      pop = std::move(next);
      if (objective.used() == before) {
        message = "pagmo2's stopping rule ended the run before the budget";
        break;
      }
    }
  } catch (const Stop&) {
    // The budget is spent (or an evaluation failed): pop holds the last
    // population pagmo2 returned.
  } catch (const std::invalid_argument& e) {
    throw EvaluationError("pagmo2's " + a.name + " failed: " + reason(e));
  }
  return evolves;
}

}  // namespace

OptimizerResult PagmoOptimizer::run(Objective& objective, RunContext& ctx) {
  const ProblemInfo& info = objective.info();
  check(info);
  const Settings& s = settings_;
  const bool stochastic = s.stochastic_for(info);
  const Setup setup{s.population_size(), info.dimension, info.bounds.has_value(), stochastic};
  const Box& box = info.bounds ? *info.bounds : *info.initialisation_box();
  const std::int64_t per_generation = std::max<std::int64_t>(1, s.algorithm->per_generation(setup, s.options));

  Bridge b;
  prepare_bridge(b, objective, ctx, box, setup, per_generation, s.report_every);
  OptimizerResult out;
  const SerialTbb serial;
  std::optional<pagmo::population> pop;
  const std::int64_t evolves = evolve_until_budget(s, objective, ctx, b, pop, setup, per_generation, out.message);
  if (b.count != b.reported) b.report();
  if (out.message.empty()) {
    out.message = b.failed ? "stopped: an evaluation failed" : "budget exhausted";
  }
  out.message += " (" + std::to_string(evolves) + " completed evolve calls)";
  fill_result(out, b, pop);
  return out;
}

}  // namespace noisebench::pagmo_plugin
