/// @file export.hpp
/// Exporting a results directory for other tools (`noisebench export`).
///
/// csv          runs.csv: one tidy row per run (cell, problem, noise, optimizer,
///              one column per swept parameter "<role>.<parameter>", run, seed,
///              status, evaluations, budget, iterations, value, believed,
///              population_mean, assessment, wall_s, error), and traces.csv:
///              one row per trace line (cell, run, iteration, evaluations,
///              true_value, believed, population_mean, positions_mean).
/// iohprofiler  the JSON + .dat layout that IOHexperimenter's Analyzer logger
///              writes and IOHanalyzer reads (format described in docs/reports.md):
///              one folder per algorithm, in it one IOHprofiler_f<id>_<name>.json
///              per function (a problem label under one noise label) with its
///              "scenarios" (one per dimension), and data_f<id>_<name>/
///              IOHprofiler_f<id>_DIM<d>.dat files holding, per run, the
///              header line "evaluations raw_y" and the rows.
///
/// Example:
///   auto files = export_results(data, ExportFormat::csv, "out");
#pragma once

#include <noisebench/reports/dataset.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace noisebench::reports {

/// Output formats of `noisebench export`.
enum class ExportFormat { csv, iohprofiler };

/// Parses "csv" or "iohprofiler"; throws ConfigError otherwise.
ExportFormat parse_export_format(const std::string& s);

/// Writes `data` in `format` under `out` (created) and returns the files
/// written, relative to `out`. Throws Error when a file cannot be written.
std::vector<std::filesystem::path> export_results(const ResultsData& data, ExportFormat format,
                                                  const std::filesystem::path& out);

/// The two formats, callable on their own.
std::vector<std::filesystem::path> export_csv(const ResultsData& data, const std::filesystem::path& out);
std::vector<std::filesystem::path> export_iohprofiler(const ResultsData& data, const std::filesystem::path& out);

}  // namespace noisebench::reports
