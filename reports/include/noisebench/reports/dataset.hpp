/// @file dataset.hpp
/// A results directory read back for reporting and export.
///
/// `load_results` reads cells.json, runs.jsonl and (on demand) the per-run
/// traces of a store written by `noisebench run` (layout in results.hpp), and
/// finds the extra material a report folds in: Google Benchmark JSON files and
/// robot trajectory files. It never modifies the directory.
///
/// Example:
///   auto data = noisebench::reports::load_results("results/quickstart", &registry);
///   for (const auto& cell : data.cells) { ... data.runs_of(cell.index) ... }
#pragma once

#include <noisebench/loader.hpp>
#include <noisebench/results.hpp>
#include <noisebench/types.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace noisebench::reports {

/// One cell of cells.json, with the problem's optimisation sense.
struct CellInfo {
  std::size_t index = 0;
  std::string problem, noise, optimizer;  ///< labels
  std::string problem_plugin, optimizer_plugin;
  nlohmann::json problem_params, optimizer_params;
  /// Swept values, each keyed "<role>.<parameter>" (e.g. "noise.sigma").
  std::map<std::string, nlohmann::json> swept;
  std::int64_t budget = 0;
  int dimension = 0;  ///< from the problem (or its params), 0 if unknown
  Sense sense = Sense::minimize;
  bool sense_known = false;       ///< false: the problem could not be instantiated
  std::optional<double> optimum;  ///< the problem's known optimal value (ProblemInfo::optimum)
  bool has_true_value = true;     ///< false: traces hold no noise-free value (robot task)
};

/// One row of a trace CSV.
struct TracePoint {
  std::int64_t iteration = 0;
  std::int64_t evaluations = 0;
  double true_value = 0, believed = 0, population_mean = 0, positions_mean = 0;  ///< NaN when empty
};

/// What one robot of a trajectory did: how far it went and, when the file
/// has them, which way it drove and how much it turned.
struct Motion {
  double path = 0;  ///< length of the path, in the file's units
  /// Steps whose two wheel speeds (`wheel_speeds`) sum to more than 0 and
  /// to less than 0, and the changes of that sign from one such step to the
  /// next: -1 when the file has no wheel speeds.
  int forward_steps = -1, backward_steps = -1, reversals = -1;
  double turn = -1;  ///< sum of |heading change| per step, radians; -1 without `heading`
};

/// A robot trajectory file: the arena outline and one path per robot.
struct Trajectory {
  std::filesystem::path file;                    ///< relative to the results directory
  std::vector<std::pair<double, double>> arena;  ///< closed polygon (may be empty)
  std::vector<std::vector<std::pair<double, double>>> obstacles;
  std::vector<std::vector<std::pair<double, double>>> robots;
  std::vector<std::string> roles;  ///< per robot ("candidate", "obstacle", ...; may be empty)
  std::vector<Motion> motion;      ///< per robot
  bool metres = false;             ///< the Khepera plugin's format: positions in metres
};

/// A robot's motion from its path, and from `wheel_speeds` ([[left, right]
/// per step]) and `heading` (radians per pose) when `robot` has them.
Motion motion_of(const nlohmann::json& robot, const std::vector<std::pair<double, double>>& path);

/// A Google Benchmark JSON output file found in the results directory.
struct BenchmarkFile {
  std::filesystem::path file;  ///< relative to the results directory
  nlohmann::json doc;
};

/// Everything a report needs from one results directory.
struct ResultsData {
  std::filesystem::path dir;
  nlohmann::json matrix;           ///< matrix.json (null if absent)
  nlohmann::json manifest;         ///< manifest.json (null if absent)
  int runs_expected = 0;           ///< runs per cell
  std::vector<CellInfo> cells;     ///< by cell index
  std::vector<RunRecord> runs;     ///< by (cell, run)
  std::vector<std::string> notes;  ///< caveats found while loading
  std::vector<BenchmarkFile> benchmarks;
  std::vector<Trajectory> trajectories;

  /// Runs of one cell (any status), in run order.
  std::vector<const RunRecord*> runs_of(std::size_t cell) const;

  /// Reads the trace of `run`; empty when it has none or it cannot be read.
  std::vector<TracePoint> trace(const RunRecord& run) const;
};

/// Reads a results directory. `registry` (may be null) is used to instantiate
/// each problem once to learn its sense and dimension; without it, or when a
/// plugin is missing, the problem is taken as minimised and a note says so.
/// Throws ConfigError when `dir` holds no cells.json.
/// `skip_bad`: read a store whose runs.jsonl has bad lines without them (a
/// note says how many) instead of refusing it (ResultsStore::read_runs).
ResultsData load_results(const std::filesystem::path& dir, const Registry* registry, bool skip_bad = false);

/// Parses a trace CSV (header line first). Unknown columns are ignored.
std::vector<TracePoint> parse_trace(const std::string& csv);

/// Parses a trajectory file: the Khepera plugin's format (docs/khepera.md:
/// "arena": {"walls": [[ax, ay, bx, by], ...]}, robots with "x", "y", "role")
/// or the simple format {"arena": {"polygon": [[x, y], ...]}, "obstacles":
/// [[[x, y], ...] | {"x", "y", "radius"}, ...], "robots": [{"x": [...], "y": [...]}, ...]}.
/// Throws on malformed input.
Trajectory parse_trajectory(const nlohmann::json& doc);

}  // namespace noisebench::reports
