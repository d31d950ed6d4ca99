/// @file algorithms.hpp
/// The NLopt algorithms the `nlopt` component accepts, as data.
///
/// The table is built at run time from the NLopt library the plugin is linked
/// against: every value of NLopt's algorithm enum, named by
/// nlopt_algorithm_to_string ("LN_SBPLX") and described by
/// nlopt_algorithm_name ("Sbplx variant of Nelder-Mead ..."). An algorithm is
/// accepted when it is derivative-free (GN_* or LN_*) and compiled into the
/// installed library (NLopt marks the others "NOT COMPILED": GN_AGS needs the
/// C++ build, libnlopt_cxx). Gradient-based algorithms (GD_*, LD_*) and NLopt's
/// generic wrappers (G_MLSL, AUGLAG, ...) are refused with a message that says
/// why and what to use instead.
///
/// Example:
///   const Algorithm& a = find_algorithm("LN_SBPLX", "nlopt", "algorithm");
///   nlopt::opt opt(a.id, 10);
#pragma once

#include <nlopt.hpp>

#include <string>
#include <vector>

namespace noisebench::nlopt_plugin {

/// One derivative-free NLopt algorithm.
struct Algorithm {
  nlopt::algorithm id;       ///< NLopt's enum value
  std::string name;          ///< NLopt's short name, e.g. "GN_CRS2_LM"
  std::string title;         ///< NLopt's one-line description
  bool global = false;       ///< GN_*: needs finite bounds (the initialisation box on unbounded problems)
  bool needs_local = false;  ///< takes a local optimizer (GN_MLSL, GN_MLSL_LDS, LN_AUGLAG, LN_AUGLAG_EQ)
  bool stochastic = false;   ///< draws from NLopt's random stream (seeded per run)
};

/// Every accepted algorithm of the linked NLopt, in NLopt's enum order.
const std::vector<Algorithm>& algorithms();

/// The names of `algorithms()`.
std::vector<std::string> algorithm_names();

/// The accepted algorithm called `name`. Throws ParameterError
/// "<subject>: <field> must ..., got "<name>"" with the reason: unknown (with
/// "did you mean"), gradient-based, not compiled, or a generic wrapper.
const Algorithm& find_algorithm(const std::string& name, const std::string& subject, const std::string& field);

/// The local optimizer called `name` for a global method: an accepted local
/// algorithm that needs no local optimizer itself. Throws ParameterError.
const Algorithm& find_local_algorithm(const std::string& name, const std::string& subject);

/// "NAME: NLopt's description" for every accepted algorithm, one per line,
/// each line starting with `indent` (for `noisebench describe`).
std::string algorithm_table(const std::string& indent);

/// The installed NLopt version, "2.7.1".
std::string nlopt_version_text();

}  // namespace noisebench::nlopt_plugin
