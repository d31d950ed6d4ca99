// list, describe and validate: commands that read plugins and matrices
// without running anything.
#pragma once

#include "commands/commands.hpp"

#include <noisebench/matrix.hpp>

#include <string>

namespace noisebench::cli {

/// The options of `noisebench list`.
struct ListOptions {
  std::string kind;    ///< problems, noise, optimizers, all or empty (all)
  bool brief = false;  ///< one line per component, no parameters
  bool json = false;   ///< machine-readable output
};

/// The options of `noisebench describe`.
struct DescribeOptions {
  std::string name;  ///< the component
  bool json = false;
};

/// The options of `noisebench validate`.
struct ValidateOptions {
  std::string matrix;  ///< the matrix file
  MatrixLimits limits;
};

/// Prints the components with their descriptions and parameters. Returns 0.
int list_command(const ListOptions& options, const Globals& g);

/// Prints one component's parameters. Returns 0; ConfigError for an unknown name.
int describe_command(const DescribeOptions& options, const Globals& g);

/// Loads the matrix and prints its cells without running it. Returns 0.
int validate_command(const ValidateOptions& options, const Globals& g);

}  // namespace noisebench::cli
