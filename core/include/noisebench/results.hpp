/// @file results.hpp
/// RunRecord and the ResultsStore: what a finished run leaves behind.
///
/// A results directory holds
///   matrix.json    the matrix as run (resume refuses a different one)
///   manifest.json  noisebench version, plugin versions, git commit, host, start time
///   cells.json     each cell's resolved components and parameters
///   runs.jsonl     one line per finished run (fields below: a contract)
///   traces/        one CSV per run: iteration, evaluations, true_value, believed,
///                  population_mean, positions_mean
/// A line of runs.jsonl is written whole and fsync'd before the run counts as
/// done. Reopening a store for resume drops a torn last line, and the set of
/// (cell, run) pairs already present is what `--resume` skips.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace noisebench {

class Matrix;

/// One finished run (a line of runs.jsonl).
struct RunRecord {
  std::size_t cell = 0;
  std::string problem, noise, optimizer;  ///< labels
  int run = 0;
  std::uint64_t seed = 0;
  std::string status = "ok";              ///< ok | failed | crashed
  std::int64_t evaluations = 0;
  std::int64_t budget = 0;
  std::int64_t iterations = 0;
  double value = 0.0;                     ///< assessed score
  double believed = 0.0;                  ///< the optimizer's own value for its recommendation
  std::optional<double> population_mean;  ///< mean believed value of the final population
  std::vector<double> recommendation;
  std::string assessment;                 ///< "true_value" | "reevaluate"
  std::string trace;                      ///< path of the trace, relative to the store
  double wall_s = 0.0;
  std::string error;                      ///< when not ok
  std::string message;                    ///< the optimizer's termination message (OptimizerResult::message)

  nlohmann::json to_json() const;
  static RunRecord from_json(const nlohmann::json& j);
};

/// Fields that measure time and so differ between identical runs.
inline const std::vector<std::string>& timing_fields() {
  static const std::vector<std::string> fields{"wall_s"};
  return fields;
}

/// The append-only store of one matrix's results.
class ResultsStore {
 public:
  /// Creates `dir` for `matrix`, or reopens it when `resume` is set.
  /// Throws ConfigError when the directory already holds results and
  /// `resume` is not set, or when `resume` finds a different matrix.
  ResultsStore(const std::filesystem::path& dir, const Matrix& matrix, bool resume,
               const nlohmann::json& manifest);
  ~ResultsStore();

  ResultsStore(const ResultsStore&) = delete;
  ResultsStore& operator=(const ResultsStore&) = delete;

  const std::filesystem::path& dir() const noexcept { return dir_; }

  /// True when (cell, run) is already recorded.
  bool has(std::size_t cell, int run) const;

  /// Number of runs recorded so far.
  std::size_t size() const;

  /// Appends one record, flushed and fsync'd before returning. Thread-safe.
  void append(const RunRecord& record);

  /// Writes a run's trace (CSV) under traces/ and returns its relative path.
  std::string write_trace(std::size_t cell, int run, const std::string& csv) const;

  /// Every record in the store's runs.jsonl, sorted by (cell, run).
  static std::vector<RunRecord> read_runs(const std::filesystem::path& dir);

  /// True when `dir` holds a store (runs.jsonl or matrix.json).
  static bool exists(const std::filesystem::path& dir);

 private:
  std::filesystem::path dir_;
  mutable std::mutex mutex_;
  std::set<std::pair<std::size_t, int>> done_;
  int fd_ = -1;
};

}  // namespace noisebench
