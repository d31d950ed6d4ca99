// The table of accepted pagmo2 algorithms: options with pagmo2's defaults and
// ranges (from each class's constructor checks in pagmo2 2.18), evaluations per
// generation, and the constructor call.
#include "algorithms.hpp"

#include <noisebench/error.hpp>
#include <noisebench/params.hpp>
#include <noisebench/suggest.hpp>

#include <pagmo/algorithms/bee_colony.hpp>
#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/compass_search.hpp>
#include <pagmo/algorithms/de.hpp>
#include <pagmo/algorithms/de1220.hpp>
#include <pagmo/algorithms/gaco.hpp>
#include <pagmo/algorithms/gwo.hpp>
#include <pagmo/algorithms/ihs.hpp>
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/algorithms/sade.hpp>
#include <pagmo/algorithms/sea.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/algorithms/simulated_annealing.hpp>
#include <pagmo/algorithms/xnes.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <sstream>

namespace noisebench::pagmo_plugin {

namespace {

using nlohmann::json;

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Option builders: unsigned integers are >= 0 and fit pagmo2's `unsigned`.
OptionSpec integer(std::string name, long long def, std::string doc, double min = 0) {
  OptionSpec o;
  o.name = std::move(name);
  o.type = OptionType::integer;
  o.pagmo_default = def;
  o.doc = std::move(doc);
  o.min = min;
  o.max = static_cast<double>(UINT_MAX);
  return o;
}
OptionSpec number(std::string name, double def, std::string doc) {
  OptionSpec o;
  o.name = std::move(name);
  o.type = OptionType::number;
  o.pagmo_default = def;
  o.doc = std::move(doc);
  return o;
}
OptionSpec boolean(std::string name, json def, std::string doc) {
  OptionSpec o;
  o.name = std::move(name);
  o.type = OptionType::boolean;
  o.pagmo_default = std::move(def);
  o.doc = std::move(doc);
  return o;
}
OptionSpec choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc) {
  OptionSpec o;
  o.name = std::move(name);
  o.type = OptionType::choice;
  o.pagmo_default = std::move(def);
  o.choices = std::move(choices);
  o.doc = std::move(doc);
  return o;
}
OptionSpec range(OptionSpec o, double lo, double hi, bool lo_open = false, bool hi_open = false) {
  o.min = lo;
  o.max = hi;
  o.min_open = lo_open;
  o.max_open = hi_open;
  return o;
}
OptionSpec at_least(OptionSpec o, double lo, bool open = false) {
  o.min = lo;
  o.min_open = open;
  return o;
}
OptionSpec or_auto(OptionSpec o) {
  o.sentinel = -1;
  return o;
}

double num(const json& o, const char* name) { return o.at(name).get<double>(); }
unsigned uns(const json& o, const char* name) { return o.at(name).get<unsigned>(); }
bool flag(const json& o, const char* name) { return o.at(name).get<bool>(); }
std::string str(const json& o, const char* name) { return o.at(name).get<std::string>(); }

unsigned gen_of(std::uint64_t amount) { return static_cast<unsigned>(std::min<std::uint64_t>(amount, UINT_MAX)); }

// force_bounds: pagmo2's default is false; on a bounded problem noisebench
// turns it on so that no candidate leaves the bounds (see docs/pagmo.md).
bool force_bounds(const json& o, const Setup& s) {
  return o.contains("force_bounds") ? o.at("force_bounds").get<bool>() : s.bounded;
}

std::function<std::int64_t(const Setup&, const json&)> times_population(std::int64_t k, std::int64_t k_stochastic) {
  return [k, k_stochastic](const Setup& s, const json&) { return (s.stochastic ? k_stochastic : k) * s.population; };
}

ParameterError option_error(const std::string& subject, const std::string& name, const std::string& rule,
                            const json& got) {
  return ParameterError(subject + ": options." + name + " must " + rule + ", got " + show_value(got));
}

std::vector<OptionSpec> pso_options() {
  return {
      range(number("omega", 0.7298, "inertia weight (variants 1-4) or constriction factor (5, 6)"), 0, 1),
      range(number("eta1", 2.05, "social (personal best) component"), 0, 4),
      range(number("eta2", 2.05, "social (neighbourhood best) component"), 0, 4),
      range(number("max_vel", 0.5, "maximum velocity, a fraction of the box width"), 0, 1, true),
      range(integer("variant", 5, "velocity update: 1-4 inertia weight, 5 constriction (canonical), 6 FIPS"), 1, 6),
      range(integer("neighb_type", 2, "topology: 1 gbest, 2 lbest (ring), 3 von Neumann, 4 adaptive random"), 1, 4),
      at_least(integer("neighb_param", 4, "neighbourhood parameter (lbest: neighbours; adaptive: links)"), 1),
      boolean("memory", false, "keep velocities between evolve calls"),
  };
}

std::vector<AlgorithmSpec> make_table() {
  std::vector<AlgorithmSpec> t;
  {
    AlgorithmSpec a;
    a.name = "bee_colony";
    a.title = "artificial bee colony";
    a.reference = "Karaboga & Basturk, J. Global Optimization 39 (2007)";
    a.options = {at_least(integer("limit", 20, "trials before a food source is abandoned"), 1)};
    a.min_population = 2;
    a.per_generation = times_population(2, 2);
    a.make = [](const json& o, const Setup&, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{pagmo::bee_colony(gen_of(gen), uns(o, "limit"), seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "cmaes";
    a.title = "covariance matrix adaptation evolution strategy";
    a.reference = "Hansen, The CMA evolution strategy: a tutorial (2016)";
    a.options = {
        or_auto(range(number("cc", -1, "backward time horizon of the evolution path (-1: automatic)"), 0, 1)),
        or_auto(range(number("cs", -1, "makes partly up for the small variance loss of the step size (-1: automatic)"),
                      0, 1)),
        or_auto(range(number("c1", -1, "learning rate of the rank-one update (-1: automatic)"), 0, 1)),
        or_auto(range(number("cmu", -1, "learning rate of the rank-mu update (-1: automatic)"), 0, 1)),
        at_least(number("sigma0", 0.5, "initial step size, a fraction of the box width"), 0, true),
        at_least(number("ftol", 1e-6, "stop when the population's fitness spread falls below"), 0),
        at_least(number("xtol", 1e-6, "stop when the step falls below"), 0),
        boolean("memory", false, "keep the adapted state between evolve calls"),
        boolean("force_bounds", nullptr,
                "clip samples into the bounds (noisebench: true on bounded problems, false on the initialisation box)"),
    };
    a.min_population = 5;
    a.accepts_stochastic = true;
    a.per_generation = times_population(1, 1);
    a.make = [](const json& o, const Setup& s, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{pagmo::cmaes(gen_of(gen), num(o, "cc"), num(o, "cs"), num(o, "c1"), num(o, "cmu"),
                                           num(o, "sigma0"), num(o, "ftol"), num(o, "xtol"), flag(o, "memory"),
                                           force_bounds(o, s), seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "compass_search";
    a.title = "compass search (pattern search from the best individual)";
    a.reference = "Kolda, Lewis & Torczon, SIAM Review 45 (2003)";
    a.options = {
        range(number("start_range", 0.1, "initial step, a fraction of the box width"), 0, 1, true),
        range(number("stop_range", 0.01, "stop when the step falls below (must be < start_range)"), -HUGE_VAL, 1),
        range(number("reduction_coeff", 0.5, "step reduction factor"), 0, 1, true, true),
    };
    a.budget = BudgetKind::fevals;
    a.per_generation = [](const Setup& s, const json&) { return std::int64_t{2} * s.dimension; };
    a.cross_check = [](const json& o, const std::string& subject) {
      if (!(num(o, "stop_range") < num(o, "start_range"))) {
        throw option_error(subject, "stop_range", "be < start_range (" + number_text(num(o, "start_range")) + ")",
                           o.at("stop_range"));
      }
    };
    a.make = [](const json& o, const Setup&, std::uint64_t fevals, unsigned) {
      return pagmo::algorithm{pagmo::compass_search(gen_of(fevals), num(o, "start_range"), num(o, "stop_range"),
                                                    num(o, "reduction_coeff"))};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "de";
    a.title = "differential evolution";
    a.reference = "Storn & Price, J. Global Optimization 11 (1997)";
    a.options = {
        range(number("F", 0.8, "weight coefficient"), 0, 1),
        range(number("CR", 0.9, "crossover probability"), 0, 1),
        range(integer("variant", 2, "mutation variant: 1 best/1/exp ... 10 rand-to-best/1/bin (pagmo2's list)"), 1, 10),
        at_least(number("ftol", 1e-6, "stop when the population's fitness spread falls below"), 0),
        at_least(number("xtol", 1e-6, "stop when the population's spread in x falls below"), 0),
    };
    a.min_population = 5;
    a.per_generation = times_population(1, 1);
    a.make = [](const json& o, const Setup&, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{
          pagmo::de(gen_of(gen), num(o, "F"), num(o, "CR"), uns(o, "variant"), num(o, "ftol"), num(o, "xtol"), seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "de1220";
    a.title = "self-adaptive differential evolution, pygmo flavour (variant adapted too)";
    a.reference = "Elsayed, Sarker & Essam, IEEE CEC 2011; Brest et al., IEEE TEC 10 (2006)";
    OptionSpec variants;
    variants.name = "allowed_variants";
    variants.type = OptionType::integer_list;
    variants.pagmo_default = json::array({2, 3, 7, 10, 13, 14, 15, 16});
    variants.doc = "the mutation variants to adapt between, each in [1, 18]";
    variants.min = 1;
    variants.max = 18;
    a.options = {
        variants,
        range(integer("variant_adptv", 1, "parameter adaptation: 1 jDE, 2 iDE"), 1, 2),
        at_least(number("ftol", 1e-6, "stop when the population's fitness spread falls below"), 0),
        at_least(number("xtol", 1e-6, "stop when the population's spread in x falls below"), 0),
        boolean("memory", false, "keep the adapted parameters between evolve calls"),
    };
    a.min_population = 7;
    a.per_generation = times_population(1, 1);
    a.make = [](const json& o, const Setup&, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{pagmo::de1220(gen_of(gen), o.at("allowed_variants").get<std::vector<unsigned>>(),
                                            uns(o, "variant_adptv"), num(o, "ftol"), num(o, "xtol"), flag(o, "memory"),
                                            seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "gaco";
    a.title = "extended ant colony optimization";
    a.reference = "Schlueter, Egea & Banga, Computers & Operations Research 36 (2009)";
    a.options = {
        at_least(integer("ker", 63, "solution archive size (must be <= population_size)"), 1),
        at_least(number("q", 1.0, "convergence speed (locality of the search)"), 0),
        number("oracle", 0.0, "oracle parameter of the penalty method"),
        at_least(number("acc", 0.01, "accuracy of the penalty method"), 0),
        at_least(integer("threshold", 1, "generation from which q is reduced (<= the generations run)"), 1),
        integer("n_gen_mark", 7, "how fast the standard deviations converge"),
        integer("impstop", 100000, "stop after this many generations without improvement"),
        integer("evalstop", 100000, "stop after this many evaluations without improvement"),
        at_least(number("focus", 0.0, "focus on the best solution (0: none)"), 0),
        boolean("memory", false, "keep the archive between evolve calls"),
    };
    a.min_population = 1;
    a.batch = true;
    a.per_generation = times_population(1, 1);
    a.make = [](const json& o, const Setup&, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{pagmo::gaco(gen_of(gen), uns(o, "ker"), num(o, "q"), num(o, "oracle"), num(o, "acc"),
                                          uns(o, "threshold"), uns(o, "n_gen_mark"), uns(o, "impstop"),
                                          uns(o, "evalstop"), num(o, "focus"), flag(o, "memory"), seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "gwo";
    a.title = "grey wolf optimizer";
    a.reference = "Mirjalili, Mirjalili & Lewis, Advances in Engineering Software 69 (2014)";
    a.min_population = 3;
    a.per_generation = times_population(1, 1);
    a.make = [](const json&, const Setup&, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{pagmo::gwo(gen_of(gen), seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "ihs";
    a.title = "improved harmony search (one improvisation per generation)";
    a.reference = "Mahdavi, Fesanghary & Damangir, Applied Mathematics and Computation 188 (2007)";
    a.options = {
        range(number("phmcr", 0.85, "probability of choosing from memory"), 0, 1),
        range(number("ppar_min", 0.35, "minimum pitch adjustment rate (<= ppar_max)"), 0, 1),
        range(number("ppar_max", 0.99, "maximum pitch adjustment rate"), 0, 1),
        at_least(number("bw_min", 1e-5, "minimum distance bandwidth"), 0, true),
        at_least(number("bw_max", 1.0, "maximum distance bandwidth (>= bw_min)"), 0, true),
    };
    a.per_generation = [](const Setup&, const json&) { return std::int64_t{1}; };
    a.cross_check = [](const json& o, const std::string& subject) {
      if (num(o, "ppar_min") > num(o, "ppar_max")) {
        throw option_error(subject, "ppar_min", "be <= ppar_max (" + number_text(num(o, "ppar_max")) + ")",
                           o.at("ppar_min"));
      }
      if (num(o, "bw_max") < num(o, "bw_min")) {
        throw option_error(subject, "bw_max", "be >= bw_min (" + number_text(num(o, "bw_min")) + ")", o.at("bw_max"));
      }
    };
    a.make = [](const json& o, const Setup&, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{pagmo::ihs(gen_of(gen), num(o, "phmcr"), num(o, "ppar_min"), num(o, "ppar_max"),
                                         num(o, "bw_min"), num(o, "bw_max"), seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "pso";
    a.title = "particle swarm optimization";
    a.reference = "Poli, Kennedy & Blackwell, Swarm Intelligence 1 (2007)";
    a.options = pso_options();
    a.per_generation = times_population(1, 1);
    a.make = [](const json& o, const Setup&, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{pagmo::pso(gen_of(gen), num(o, "omega"), num(o, "eta1"), num(o, "eta2"),
                                         num(o, "max_vel"), uns(o, "variant"), uns(o, "neighb_type"),
                                         uns(o, "neighb_param"), flag(o, "memory"), seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "pso_gen";
    a.title = "generational particle swarm optimization (re-evaluates the memory on stochastic problems)";
    a.reference = "Poli, Kennedy & Blackwell, Swarm Intelligence 1 (2007)";
    a.options = pso_options();
    a.accepts_stochastic = true;
    a.batch = true;
    a.per_generation = times_population(1, 2);
    a.make = [](const json& o, const Setup&, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{pagmo::pso_gen(gen_of(gen), num(o, "omega"), num(o, "eta1"), num(o, "eta2"),
                                             num(o, "max_vel"), uns(o, "variant"), uns(o, "neighb_type"),
                                             uns(o, "neighb_param"), flag(o, "memory"), seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "sade";
    a.title = "self-adaptive differential evolution (jDE, iDE)";
    a.reference = "Brest et al., IEEE TEC 10 (2006); Elsayed, Sarker & Essam, IEEE CEC 2011";
    a.options = {
        range(integer("variant", 2, "mutation variant, 1-18 (pagmo2's list)"), 1, 18),
        range(integer("variant_adptv", 1, "parameter adaptation: 1 jDE, 2 iDE"), 1, 2),
        at_least(number("ftol", 1e-6, "stop when the population's fitness spread falls below"), 0),
        at_least(number("xtol", 1e-6, "stop when the population's spread in x falls below"), 0),
        boolean("memory", false, "keep the adapted parameters between evolve calls"),
    };
    a.min_population = 7;
    a.per_generation = times_population(1, 1);
    a.make = [](const json& o, const Setup&, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{pagmo::sade(gen_of(gen), uns(o, "variant"), uns(o, "variant_adptv"), num(o, "ftol"),
                                          num(o, "xtol"), flag(o, "memory"), seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "sea";
    a.title = "(N+1)-ES simple evolutionary algorithm (one offspring per generation)";
    a.reference = "Oliveto, He & Yao, Int. J. Automation and Computing 4 (2007)";
    a.accepts_stochastic = true;
    a.per_generation = [](const Setup& s, const json&) { return 1 + (s.stochastic ? s.population : 0); };
    a.make = [](const json&, const Setup&, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{pagmo::sea(gen_of(gen), seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "sga";
    a.title = "simple genetic algorithm";
    a.reference = "Oliveto, He & Yao, Int. J. Automation and Computing 4 (2007)";
    a.options = {
        range(number("cr", 0.9, "crossover probability"), 0, 1),
        range(number("eta_c", 1.0, "distribution index of sbx crossover"), 1, 100),
        range(number("m", 0.02, "mutation probability"), 0, 1),
        at_least(number("param_m", 1.0, "mutation parameter: in [1, 100] for polynomial, else in [0, 1]"), 0),
        at_least(integer("param_s", 2, "selection parameter (tournament size, or truncation count)"), 1),
        choice("crossover", "exponential", {"exponential", "binomial", "sbx", "single"}, "crossover operator"),
        choice("mutation", "polynomial", {"gaussian", "uniform", "polynomial"}, "mutation operator"),
        choice("selection", "tournament", {"truncated", "tournament"}, "selection operator"),
    };
    a.min_population = 2;
    a.accepts_stochastic = true;
    a.per_generation = times_population(1, 2);
    a.cross_check = [](const json& o, const std::string& subject) {
      const double pm = num(o, "param_m");
      if (str(o, "mutation") == "polynomial" && (pm < 1 || pm > 100)) {
        throw option_error(subject, "param_m", "be in [1, 100] for polynomial mutation", o.at("param_m"));
      }
      if (str(o, "mutation") != "polynomial" && pm > 1) {
        throw option_error(subject, "param_m", "be in [0, 1] for " + str(o, "mutation") + " mutation", o.at("param_m"));
      }
    };
    a.make = [](const json& o, const Setup&, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{pagmo::sga(gen_of(gen), num(o, "cr"), num(o, "eta_c"), num(o, "m"), num(o, "param_m"),
                                         uns(o, "param_s"), str(o, "crossover"), str(o, "mutation"),
                                         str(o, "selection"), seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "simulated_annealing";
    a.title = "simulated annealing with adaptive neighbourhood (Corana's), from the best individual";
    a.reference = "Corana et al., ACM Trans. Mathematical Software 13 (1987)";
    a.options = {
        at_least(number("Ts", 10.0, "starting temperature"), 0, true),
        at_least(number("Tf", 0.1, "final temperature (<= Ts)"), 0, true),
        at_least(integer("n_T_adj", 10, "temperature adjustments in one annealing schedule"), 1),
        at_least(integer("n_range_adj", 1, "range adjustments per temperature"), 1),
        at_least(integer("bin_size", 20, "mutations per range adjustment and dimension"), 1),
        range(number("start_range", 1.0, "initial neighbourhood, a fraction of the box width"), 0, 1, true),
    };
    a.budget = BudgetKind::schedule;
    a.per_generation = [](const Setup& s, const json& o) {
      return static_cast<std::int64_t>(uns(o, "bin_size")) * s.dimension;
    };
    a.per_evolve = [](const Setup& s, const json& o) {
      return static_cast<std::int64_t>(uns(o, "n_T_adj")) * uns(o, "n_range_adj") * uns(o, "bin_size") * s.dimension;
    };
    a.cross_check = [](const json& o, const std::string& subject) {
      if (num(o, "Tf") > num(o, "Ts")) {
        throw option_error(subject, "Tf", "be <= Ts (" + number_text(num(o, "Ts")) + ")", o.at("Tf"));
      }
    };
    a.make = [](const json& o, const Setup&, std::uint64_t, unsigned seed) {
      return pagmo::algorithm{pagmo::simulated_annealing(num(o, "Ts"), num(o, "Tf"), uns(o, "n_T_adj"),
                                                         uns(o, "n_range_adj"), uns(o, "bin_size"),
                                                         num(o, "start_range"), seed)};
    };
    t.push_back(std::move(a));
  }
  {
    AlgorithmSpec a;
    a.name = "xnes";
    a.title = "exponential natural evolution strategies";
    a.reference = "Glasmachers et al., GECCO 2010";
    a.options = {
        or_auto(range(number("eta_mu", -1, "learning rate of the mean (-1: automatic)"), 0, 1, true)),
        or_auto(range(number("eta_sigma", -1, "learning rate of the step size (-1: automatic)"), 0, 1, true)),
        or_auto(range(number("eta_b", -1, "learning rate of the covariance (-1: automatic)"), 0, 1, true)),
        or_auto(
            range(number("sigma0", -1, "initial step size, a fraction of the box width (-1: automatic)"), 0, 1, true)),
        at_least(number("ftol", 1e-6, "stop when the population's fitness spread falls below"), 0),
        at_least(number("xtol", 1e-6, "stop when the step falls below"), 0),
        boolean("memory", false, "keep the adapted state between evolve calls"),
        boolean("force_bounds", nullptr,
                "clip samples into the bounds (noisebench: true on bounded problems, false on the initialisation box)"),
    };
    a.min_population = 5;
    a.accepts_stochastic = true;
    a.per_generation = times_population(1, 1);
    a.make = [](const json& o, const Setup& s, std::uint64_t gen, unsigned seed) {
      return pagmo::algorithm{pagmo::xnes(gen_of(gen), num(o, "eta_mu"), num(o, "eta_sigma"), num(o, "eta_b"),
                                          num(o, "sigma0"), num(o, "ftol"), num(o, "xtol"), flag(o, "memory"),
                                          force_bounds(o, s), seed)};
    };
    t.push_back(std::move(a));
  }
  return t;
}

// pagmo2 algorithms that exist but are not accepted, and why.
const char* refused_reason(const std::string& name) {
  if (name == "nsga2" || name == "moead" || name == "moead_gen" || name == "maco" || name == "nspso") {
    return "is multi-objective";
  }
  if (name == "cstrs_self_adaptive") return "is a meta-algorithm for constrained problems";
  if (name == "mbh") return "is a meta-algorithm around another one";
  if (name == "ipopt") return "needs gradients";
  if (name == "nlopt") return "is pagmo2's NLopt wrapper; use the nlopt component";
  if (name == "null_algorithm") return "does nothing";
  return nullptr;
}

}  // namespace

std::string OptionSpec::rule() const {
  if (type == OptionType::boolean) return "be true or false";
  if (type == OptionType::choice) {
    std::string s = "be one of ";
    for (std::size_t i = 0; i < choices.size(); ++i) s += (i ? ", " : "") + choices[i];
    return s;
  }
  std::string kind = type == OptionType::integer ? "an integer" : "a number";
  if (type == OptionType::integer_list) kind = "a non-empty list of integers";
  std::string r;
  const bool has_min = min && std::isfinite(*min), has_max = max && std::isfinite(*max) && *max < UINT_MAX;
  if (has_min && has_max) {
    r = std::string(" in ") + (min_open ? "(" : "[") + number_text(*min) + ", " + number_text(*max) +
        (max_open ? ")" : "]");
  } else if (has_min) {
    r = std::string(min_open ? " > " : " >= ") + number_text(*min);
  } else if (has_max) {
    r = std::string(max_open ? " < " : " <= ") + number_text(*max);
  }
  if (type == OptionType::integer_list && !r.empty()) r = ", each" + r;
  if (sentinel) r += " or " + number_text(*sentinel);
  return "be " + kind + r;
}

bool OptionSpec::accepts(double v) const {
  if (sentinel && v == *sentinel) return true;
  if (!std::isfinite(v)) return false;
  if (min && (min_open ? !(v > *min) : !(v >= *min))) return false;
  if (max && (max_open ? !(v < *max) : !(v <= *max))) return false;
  return true;
}

const OptionSpec* AlgorithmSpec::find(const std::string& option) const noexcept {
  for (const auto& o : options) {
    if (o.name == option) return &o;
  }
  return nullptr;
}

const std::vector<AlgorithmSpec>& algorithms() {
  static const std::vector<AlgorithmSpec> table = make_table();
  return table;
}

std::vector<std::string> algorithm_names() {
  std::vector<std::string> names;
  for (const auto& a : algorithms()) names.push_back(a.name);
  return names;
}

const AlgorithmSpec& find_algorithm(const std::string& name, const std::string& subject) {
  for (const auto& a : algorithms()) {
    if (a.name == name) return a;
  }
  std::string list;
  for (const auto& n : algorithm_names()) list += (list.empty() ? "" : ", ") + n;
  const std::string head = subject + ": algorithm must be one of " + list + ", got " + show_value(name);
  if (const char* why = refused_reason(name)) throw ParameterError(head + " (pagmo2's " + name + " " + why + ")");
  throw ParameterError(head + did_you_mean(name, algorithm_names()));
}

nlohmann::json resolve_options(const AlgorithmSpec& a, const nlohmann::json& given, const std::string& subject) {
  if (!given.is_object()) {
    throw ParameterError(subject + ": options must be an object of " + a.name + "'s option -> value, got " +
                         show_value(given));
  }
  json out = json::object();
  std::vector<std::string> names;
  for (const auto& o : a.options) names.push_back(o.name);
  for (auto it = given.begin(); it != given.end(); ++it) {
    const OptionSpec* o = a.find(it.key());
    if (o == nullptr) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw ParameterError(subject + ": options." + it.key() + " must be an option of " + a.name +
                           (list.empty() ? " (it has none)" : " (" + list + ")") + ", got " + show_value(it.value()) +
                           did_you_mean(it.key(), names));
    }
    const json& v = it.value();
    const std::string rule = o->rule();
    switch (o->type) {
      case OptionType::boolean:
        if (!v.is_boolean()) throw option_error(subject, o->name, rule, v);
        out[o->name] = v;
        break;
      case OptionType::choice:
        if (!v.is_string() ||
            std::find(o->choices.begin(), o->choices.end(), v.get<std::string>()) == o->choices.end()) {
          throw ParameterError(subject + ": options." + o->name + " must " + rule + ", got " + show_value(v) +
                               (v.is_string() ? did_you_mean(v.get<std::string>(), o->choices) : ""));
        }
        out[o->name] = v;
        break;
      case OptionType::number:
        if (!v.is_number() || !o->accepts(v.get<double>())) throw option_error(subject, o->name, rule, v);
        out[o->name] = v;  // as given (get<double> reads integers too), for messages
        break;
      case OptionType::integer: {
        if (!v.is_number() || !o->accepts(v.get<double>()) || std::floor(v.get<double>()) != v.get<double>()) {
          throw option_error(subject, o->name, rule, v);
        }
        out[o->name] = static_cast<long long>(v.get<double>());
        break;
      }
      case OptionType::integer_list: {
        if (!v.is_array() || v.empty()) throw option_error(subject, o->name, rule, v);
        json list = json::array();
        for (const auto& e : v) {
          if (!e.is_number() || !o->accepts(e.get<double>()) || std::floor(e.get<double>()) != e.get<double>()) {
            throw option_error(subject, o->name, rule, v);
          }
          list.push_back(static_cast<long long>(e.get<double>()));
        }
        out[o->name] = list;
        break;
      }
    }
  }
  for (const auto& o : a.options) {
    if (!out.contains(o.name) && !o.pagmo_default.is_null()) out[o.name] = o.pagmo_default;
  }
  if (a.cross_check) a.cross_check(out, subject);
  return out;
}

std::string algorithm_table(const std::string& indent) {
  std::string s;
  for (const auto& a : algorithms()) {
    s += "\n" + indent + a.name + ": " + a.title;
    if (!a.options.empty()) {
      s += " [";
      for (std::size_t i = 0; i < a.options.size(); ++i) {
        const auto& o = a.options[i];
        s +=
            (i ? ", " : "") + o.name + "=" + (o.pagmo_default.is_null() ? std::string("auto") : o.pagmo_default.dump());
      }
      s += "]";
    }
  }
  return s;
}

}  // namespace noisebench::pagmo_plugin
