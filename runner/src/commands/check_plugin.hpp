/// @file check_plugin.hpp
/// The plugin conformance checker behind `noisebench check-plugin LIB.so`.
///
/// Loads nothing itself: the caller loads one library through the real
/// loader (Registry::load_library), so that a broken library fails exactly
/// as it would in a run. The checker then exercises each component through
/// the host wrappers, as the runner does, and reports one result per check:
///
///   descriptor  name lower_snake, version "X.Y.Z", one-line description
///   schema      parameter names lower_snake and unique, docs present, every
///               default satisfies its own rule, Schema::resolve(null) works
///   create      an instance with the default (or given) parameters, destroyed
///   info        problems: dimension > 0, bounds / init box of that size,
///               finite, lower < upper, init box inside the bounds
///   evaluate    problems and noise: a small batch gives finite values
///   batch       deterministic problems: a batch equals its columns one by one
///   determinism the same seeds give bit-identical values (optimizers: two
///               runs on a 3-d sphere give the same result and trace)
///   check       optimizers accept a bounded 3-d sphere
///   run         optimizers: finite recommendation of the right size, sane
///               iteration reports, candidates inside the bounds
///   budget      the objective's budget is respected and honoured: no
///               evaluations past it, no spinning once the objective stopped
///   failure     optimizers: when the problem fails mid-run, run() returns
///               (or fails with a typed error) instead of hanging or crashing
///
/// Every failure of plugin code reaches the checker as a noisebench::Error
/// (the shims catch, the host rethrows); anything else is itself reported as
/// a failed check.
///
/// Example:
///   noisebench::Registry reg;
///   reg.load_library("libmy_plugin.so");
///   for (const auto& r : noisebench::cli::check_components(reg, {}))
///     std::cout << noisebench::cli::format_check(r) << "\n";
#pragma once

#include <noisebench/loader.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace noisebench::cli {

/// The outcome of one check of one component.
struct CheckResult {
  bool passed = false;
  std::string component;  ///< component name ("library" for library-wide checks)
  std::string check;      ///< descriptor, schema, create, ...
  std::string detail;     ///< what was seen; the reason when failed
};

/// What to check and how hard.
struct CheckOptions {
  /// Only the component of this name (empty: every component).
  std::string component;
  /// Parameters given to each checked component (resolved against its schema).
  nlohmann::json params = nullptr;
  /// Evaluation budget of each optimizer run.
  std::int64_t budget = 300;
};

/// Checks every component of `registry` (normally one library's). Never
/// throws for a plugin's failure: that is a failed check.
std::vector<CheckResult> check_components(const Registry& registry, const CheckOptions& options);

/// "PASS sphere: schema: 1 parameter" / "FAIL x: create: <message>".
std::string format_check(const CheckResult& result);

/// True when every result passed (and there is at least one).
bool all_passed(const std::vector<CheckResult>& results) noexcept;

/// The options of `noisebench check-plugin`.
struct CheckPluginOptions {
  std::string library;    ///< the plugin library (.so) to check
  std::string component;  ///< only this component (empty: every one)
  std::string params;     ///< parameters as a JSON object (empty: the defaults)
  std::int64_t budget = 300;
};

/// Loads the library alone, prints one line per check and a summary on
/// stdout. Returns 0 when every check passed, 1 otherwise; a library that
/// does not load is a PluginLoadError. Besides the contract checks, each
/// component's name is checked against the other libraries on the plugin
/// path (`plugin_dirs` first, as the runner searches it): the runner refuses
/// two libraries that provide one name.
int check_plugin_command(const CheckPluginOptions& options, const std::vector<std::string>& plugin_dirs = {});

}  // namespace noisebench::cli
