// noisebench export: a results directory as tidy CSV or in the IOHprofiler
// (IOHanalyzer) layout.
#pragma once

#include "commands/commands.hpp"

#include <string>

namespace noisebench::cli {

/// The options of `noisebench export`.
struct ExportOptions {
  std::string results;         ///< the results directory
  std::string format = "csv";  ///< csv or iohprofiler
  std::string out;             ///< empty: RESULTS/export-FORMAT
  bool skip_bad = false;
};

/// Writes the export and says where on stderr. Returns the exit code (0).
int export_command(const ExportOptions& options, const Globals& g);

}  // namespace noisebench::cli
