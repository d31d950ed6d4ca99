// noisebench evaluate: given points evaluated with any problem component,
// one value per line at full precision.
#pragma once

#include "commands/commands.hpp"

#include <cstdint>
#include <string>

namespace noisebench::cli {

/// The options of `noisebench evaluate`.
struct EvaluateOptions {
  std::string component;      ///< a problem component
  std::string params = "{}";  ///< its parameters, a JSON object
  std::string points = "-";   ///< a file of points, one per line; - for stdin
  bool true_value = false;    ///< evaluate_true instead of evaluate
  std::uint64_t seed = 0;     ///< seed of the problem's Rng for evaluate
};

/// Prints one value per point on stdout. Returns the exit code (0).
int evaluate_command(const EvaluateOptions& options, const Globals& g);

}  // namespace noisebench::cli
