// A small real results store and its report, made once per test binary by
// running the real noisebench command (internal to the reports tests).
#pragma once

#include <filesystem>
#include <string>

namespace reports_test {

/// The store, its report and exports; `error` is set when making them failed.
struct Store {
  std::filesystem::path base;     ///< temporary directory holding everything (removed at exit)
  std::filesystem::path results;  ///< the results directory
  std::filesystem::path report;   ///< results/report
  std::filesystem::path csv;      ///< export --format csv
  std::filesystem::path ioh;      ///< export --format iohprofiler
  std::string error;
};

/// Makes the store on first use: a 2 x 2 x 2 matrix of 5 runs, one run then
/// marked failed and one removed, a Google Benchmark JSON and a trajectory
/// file added, then `report` and both exports run.
const Store& store();

/// Runs a shell command; returns its exit status, stdout+stderr in `output`.
int run(const std::string& command, std::string& output);

std::string read_file(const std::filesystem::path& file);

/// A minimal XML well-formedness check: balanced, properly nested tags, quoted
/// attributes, one root element (returned in `root`).
bool well_formed_xml(const std::string& text, std::string& root, std::string& why);

}  // namespace reports_test
