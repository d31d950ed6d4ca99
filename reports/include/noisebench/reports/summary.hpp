/// @file summary.hpp
/// Per-cell statistics of a results store and the compact table that
/// `noisebench run` prints when it finishes.
#pragma once

#include <noisebench/results.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace noisebench::reports {

/// Statistics of one cell's assessed values over its successful runs.
struct CellSummary {
  std::size_t cell = 0;
  std::string problem, noise, optimizer;
  int expected = 0;                                        ///< runs the matrix asks for
  int ok = 0;                                              ///< successful runs
  int failed = 0;                                          ///< failed or crashed runs
  double mean = 0, std = 0, median = 0, min = 0, max = 0;  ///< NaN when ok == 0
  std::vector<double> values;                              ///< assessed values of the successful runs, by run index
};

/// Sample mean and standard deviation (n - 1 denominator; 0 for one value).
void mean_std(const std::vector<double>& v, double& mean, double& std);

/// Summaries of every cell of `cells_json` (a store's cells.json) from `runs`.
std::vector<CellSummary> summarize(const nlohmann::json& cells_json, const std::vector<RunRecord>& runs);

/// The compact text table: problem, noise, optimizer, runs, mean, std.
std::string summary_table(const std::vector<CellSummary>& cells);

}  // namespace noisebench::reports
