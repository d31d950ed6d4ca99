// The `nlopt` optimizer: parameters, the callback bridge to the Objective, and
// one run. See nlopt_optimizer.hpp for how a run maps onto NLopt.
#include "nlopt_optimizer.hpp"

#include <noisebench/error.hpp>
#include <noisebench/initialisation.hpp>
#include <noisebench/params.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <exception>
#include <limits>
#include <stdexcept>

namespace noisebench::nlopt_plugin {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Why the callback stopped NLopt.
enum class StopReason { none, budget, failed, error };

// Everything the callback needs; lives on run()'s stack for one optimize().
struct Bridge {
  Objective* objective = nullptr;
  nlopt::opt* opt = nullptr;
  Observer* observer = nullptr;
  double sign = 1.0;       // NLopt minimises sign * observed value
  Eigen::MatrixXd x;       // the one-column batch
  Eigen::VectorXd f;       // its observed value
  Eigen::VectorXd best_x;  // best point observed so far
  double best = HUGE_VAL;  // its value, times sign
  bool any = false;
  std::int64_t report_every = 1;
  std::int64_t reported_at = 0;  // evaluations at the last report
  double window_sum = 0.0;       // observed values since the last report
  std::int64_t window_count = 0;
  std::int64_t calls = 0;              // callbacks, evaluated or not
  std::int64_t unevaluated = 0;        // callbacks after the stop, answered with +HUGE_VAL
  std::int64_t outside = 0;            // candidates outside the bounds, answered with +HUGE_VAL
  const Box* bounds = nullptr;         // the bounds NLopt was given, if any
  bool no_stop_in_first_call = false;  // see bridge_callback
  StopReason stop = StopReason::none;
  std::exception_ptr error;

  void report() noexcept {
    if (!any) return;
    const std::int64_t used = objective->used();
    IterationReport r{used,        used, best_x,
                      sign * best, kNaN, window_count > 0 ? window_sum / static_cast<double>(window_count) : kNaN};
    observer->on_iteration(r);
    reported_at = used;
    window_sum = 0.0;
    window_count = 0;
  }

  void halt(StopReason why) noexcept {
    if (stop == StopReason::none) stop = why;
    try {
      opt->force_stop();
    } catch (...) {
      // nlopt_set_force_stop only fails on a null object, which opt is not.
    }
  }
};

StopReason reason_of(const Objective& objective) {
  return objective.remaining() <= 0 ? StopReason::budget : StopReason::failed;
}

// The nlopt::func NLopt calls. Never lets an exception escape: NLopt's C
// frames sit between this function and opt::optimize.
double bridge_callback(unsigned n, const double* x, double* /*grad: null, derivative-free*/, void* data) {
  auto& b = *static_cast<Bridge*>(data);
  try {
    ++b.calls;
    if (b.stop != StopReason::none || b.objective->stopped()) {
      ++b.unevaluated;
      b.halt(b.stop != StopReason::none ? b.stop : reason_of(*b.objective));
      return HUGE_VAL;
    }
    for (unsigned i = 0; i < n; ++i) b.x(i, 0) = x[i];
    // LN_NEWUOA ignores bounds; like NLopt's own wrapper for Praxis, answer
    // a candidate outside them with +inf instead of evaluating it.
    if (b.bounds != nullptr && !b.bounds->contains(b.x.col(0))) {
      ++b.outside;
      return HUGE_VAL;
    }
    const EvalResult r = b.objective->evaluate(b.x, b.f);
    if (r.evaluated == 0) {
      ++b.unevaluated;
      b.halt(reason_of(*b.objective));
      return HUGE_VAL;
    }
    const double v = b.sign * b.f[0];
    if (!b.any || v < b.best) {
      b.best = v;
      b.best_x = b.x.col(0);
      b.any = true;
    }
    b.window_sum += b.f[0];
    ++b.window_count;
    if (b.objective->used() - b.reported_at >= b.report_every) b.report();
    // Stop right after the last evaluation the budget allows, so that
    // algorithms which check maxeval only between iterations stop too.
    // Not inside the first call of NLopt's original DIRECT (GN_ORIG_DIRECT,
    // GN_ORIG_DIRECT_L): stopped there, it goes on to read memory it never
    // initialised (found by scripts/sanitize address with a budget of one
    // evaluation). It is stopped at its next call instead, which evaluates
    // nothing: the same evaluations, the same best point.
    if (b.objective->stopped() && !(b.calls == 1 && b.no_stop_in_first_call)) b.halt(reason_of(*b.objective));
    return v;
  } catch (...) {
    b.error = std::current_exception();
    b.halt(StopReason::error);
    return HUGE_VAL;
  }
}

std::vector<double> to_std(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

double get_tolerance(const nlohmann::json& p, const char* name) { return p.at(name).get<double>(); }

std::string result_text(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stopval reached";
    case nlopt::FTOL_REACHED:
      return "ftol reached";
    case nlopt::XTOL_REACHED:
      return "xtol reached";
    case nlopt::MAXEVAL_REACHED:
      return "budget exhausted (maxeval reached)";
    case nlopt::MAXTIME_REACHED:
      return "maxtime reached";
    default:
      return nlopt_result_to_string(static_cast<nlopt_result>(r));
  }
}

}  // namespace

std::uint32_t nlopt_seed(Rng& algorithm_rng) { return static_cast<std::uint32_t>(algorithm_rng.next_u64() >> 32); }

Settings Settings::from_json(const nlohmann::json& p, const std::string& subject) {
  Settings s;
  s.algorithm = &find_algorithm(p.at("algorithm").get<std::string>(), subject, "algorithm");
  const std::string local = p.at("local_algorithm").get<std::string>();
  if (s.algorithm->needs_local) {
    // NLopt's own default local optimizer for GN_MLSL and LN_AUGLAG is COBYLA.
    s.local = &find_local_algorithm(local.empty() ? "LN_COBYLA" : local, subject);
  } else if (!local.empty()) {
    throw ParameterError(
        subject + ": local_algorithm must be empty for " + s.algorithm->name +
        ", which takes no local optimizer (only GN_MLSL, GN_MLSL_LDS, LN_AUGLAG and LN_AUGLAG_EQ do), got \"" + local +
        "\"");
  }
  s.start = p.at("start").get<std::string>() == "random" ? Start::random : Start::center;
  s.population = p.at("population").get<int>();
  s.initial_step = p.at("initial_step").get<double>();
  s.xtol_rel = get_tolerance(p, "xtol_rel");
  s.xtol_abs = get_tolerance(p, "xtol_abs");
  s.ftol_rel = get_tolerance(p, "ftol_rel");
  s.ftol_abs = get_tolerance(p, "ftol_abs");
  s.local_xtol_rel = get_tolerance(p, "local_xtol_rel");
  s.local_ftol_rel = get_tolerance(p, "local_ftol_rel");
  s.report_every = p.at("report_every").get<std::int64_t>();
  const nlohmann::json& np = p.at("nlopt_params");
  if (!np.is_object()) {
    throw ParameterError(subject + ": nlopt_params must be an object of name -> number, got " + show_value(np));
  }
  for (auto it = np.begin(); it != np.end(); ++it) {
    if (it.key().empty()) throw ParameterError(subject + ": nlopt_params names must be non-empty, got \"\"");
    if (!it.value().is_number() || !std::isfinite(it.value().get<double>())) {
      throw ParameterError(subject + ": nlopt_params." + it.key() + " must be a finite number, got " +
                           show_value(it.value()));
    }
    s.params.emplace_back(it.key(), it.value().get<double>());
  }
  return s;
}

NloptOptimizer::NloptOptimizer(const nlohmann::json& params, const std::string& name)
    : settings_(Settings::from_json(params, name)) {}

void NloptOptimizer::check(const ProblemInfo& info) const { require_initialisation_box(info); }

namespace {

/// Where NLopt searches: the problem's bounds, or for global algorithms on an
/// unbounded problem the initialisation box; null for a local algorithm on
/// an unbounded problem.
const Box* search_box(const Settings& s, const ProblemInfo& info, const Box& init) {
  if (info.bounds) return &*info.bounds;
  return s.algorithm->global ? &init : nullptr;
}

/// The starting point: the centre of the initialisation box, or uniform in it.
std::vector<double> start_point(const Settings& s, const Box& init, Rng& init_rng) {
  const auto n = static_cast<std::size_t>(init.size());
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto j = static_cast<Eigen::Index>(i);
    x[i] = s.start == Start::random ? init_rng.uniform(init.lower[j], init.upper[j])
                                    : 0.5 * (init.lower[j] + init.upper[j]);
  }
  return x;
}

/// The NLopt object of one run: algorithm, bounds, budget, tolerances, and
/// the local optimizer of the algorithms that take one.
nlopt::opt configure(const Settings& s, unsigned n, const Box* box, const Box& init, std::int64_t remaining) {
  nlopt::opt opt(s.algorithm->id, n);
  if (box != nullptr) {
    opt.set_lower_bounds(to_std(box->lower));
    opt.set_upper_bounds(to_std(box->upper));
  }
  // maxeval is an int; a larger budget is enforced by the forced stop alone.
  opt.set_maxeval(remaining > INT_MAX ? 0 : static_cast<int>(std::max<std::int64_t>(remaining, 0)));
  opt.set_xtol_rel(s.xtol_rel);
  opt.set_xtol_abs(s.xtol_abs);
  opt.set_ftol_rel(s.ftol_rel);
  opt.set_ftol_abs(s.ftol_abs);
  if (s.population > 0) opt.set_population(static_cast<unsigned>(s.population));
  if (s.initial_step > 0) {
    opt.set_initial_step(s.initial_step);
  } else if (box == nullptr) {
    opt.set_initial_step(to_std(0.25 * init.width()));
  }
  for (const auto& [name, value] : s.params) opt.set_param(name.c_str(), value);
  if (s.local != nullptr) {
    nlopt::opt local(s.local->id, n);
    local.set_xtol_rel(s.local_xtol_rel);
    local.set_ftol_rel(s.local_ftol_rel);
    opt.set_local_optimizer(local);
  }
  return opt;
}

/// Runs NLopt from x (which it overwrites with its result) and returns the
/// termination message. An exception of the callback is rethrown here, after
/// NLopt's C frames are gone; NLopt's own failures become EvaluationError.
std::string optimize(nlopt::opt& opt, const Settings& s, Bridge& b, std::vector<double>& x, double& fmin,
                     Rng& algorithm_rng) {
  // Thread-local in NLopt (see the header): seeds this thread's stream only.
  nlopt::srand(nlopt_seed(algorithm_rng));
  std::string message;
  try {
    message = result_text(opt.optimize(x, fmin));
  } catch (const nlopt::forced_stop&) {
    message = b.stop == StopReason::failed ? "stopped: an evaluation failed" : "budget exhausted (forced stop)";
  } catch (const nlopt::roundoff_limited&) {
    message = "roundoff limited";  // NLopt's x is still its best point
  } catch (const std::invalid_argument& e) {
    if (b.error) std::rethrow_exception(b.error);
    throw EvaluationError("NLopt refused the setup of " + s.algorithm->name + ": " + e.what());
  } catch (const std::bad_alloc&) {
    if (b.error) std::rethrow_exception(b.error);
    throw;
  } catch (const std::runtime_error& e) {
    if (b.error) std::rethrow_exception(b.error);
    throw EvaluationError(s.algorithm->name + " failed: " + e.what());
  }
  if (b.error) std::rethrow_exception(b.error);
  return message;
}

/// The recommendation. NLopt means to return its best evaluation, and most
/// algorithms return exactly that point. Not all: after a forced stop MLSL
/// and AUGLAG return the start of the interrupted local search, and the
/// original DIRECT maps its point back from the unit cube, off by rounding.
/// The best point the callback saw is NLopt's best evaluation in every case,
/// bit for bit.
void recommend(OptimizerResult& out, const Bridge& b, const std::vector<double>& x, double fmin) {
  const auto n = static_cast<Eigen::Index>(x.size());
  if (b.any) {
    out.recommendation = b.best_x;
    out.believed = b.sign * b.best;
  } else if (std::isfinite(fmin)) {
    out.recommendation = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
    out.believed = b.sign * fmin;
  } else {
    out.recommendation = b.best_x;  // the start point, never evaluated
    out.believed = kNaN;
  }
  out.population = out.recommendation;
  out.population_believed = Eigen::VectorXd::Constant(1, out.believed);
}

}  // namespace

OptimizerResult NloptOptimizer::run(Objective& objective, RunContext& ctx) {
  const ProblemInfo& info = objective.info();
  const Box& init = require_initialisation_box(info);
  const Settings& s = settings_;
  const unsigned n = static_cast<unsigned>(info.dimension);
  // Global algorithms need finite bounds: the initialisation box stands in.
  const Box* box = search_box(s, info, init);
  const std::int64_t remaining = objective.remaining();
  nlopt::opt opt = configure(s, n, box, init, remaining);
  std::vector<double> x = start_point(s, init, ctx.init);

  Bridge b;
  b.objective = &objective;
  b.opt = &opt;
  b.observer = &ctx.observer;
  b.sign = info.sense == Sense::maximize ? -1.0 : 1.0;
  b.x.resize(n, 1);
  b.f.resize(1);
  b.best_x = Eigen::Map<const Eigen::VectorXd>(x.data(), n);
  b.report_every = s.report_every;
  b.bounds = box;
  b.no_stop_in_first_call = s.algorithm->id == nlopt::GN_ORIG_DIRECT || s.algorithm->id == nlopt::GN_ORIG_DIRECT_L;
  opt.set_min_objective(&bridge_callback, &b);

  OptimizerResult out;
  double fmin = HUGE_VAL;
  out.message = remaining > 0 ? optimize(opt, s, b, x, fmin, ctx.algorithm) : "budget exhausted before the start";
  if (b.any && b.objective->used() != b.reported_at) b.report();
  if (b.outside > 0) out.message += "; " + std::to_string(b.outside) + " candidates outside the bounds not evaluated";
  recommend(out, b, x, fmin);
  out.iterations = objective.used();
  return out;
}

}  // namespace noisebench::nlopt_plugin
