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
///   runs.rejected.jsonl  lines `--resume` moved out of runs.jsonl (bad, foreign,
///                  duplicated or torn), each with its line number and the reason
///   .lock          held (flock) by the one process writing the store; holds its pid
/// A line of runs.jsonl is written whole and fsync'd before the run counts as
/// done. Every reader goes through `ResultsStore::read_store`, which checks
/// each line (a complete, well-typed record of a cell and run of the matrix,
/// recorded once) and reports the others with their line numbers.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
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
  std::string status = "ok";  ///< ok | failed | crashed
  std::int64_t evaluations = 0;
  std::int64_t budget = 0;
  std::int64_t iterations = 0;
  double value = 0.0;                     ///< assessed score
  double believed = 0.0;                  ///< the optimizer's own value for its recommendation
  std::optional<double> population_mean;  ///< mean believed value of the final population
  std::vector<double> recommendation;
  std::string assessment;  ///< "true_value" | "reevaluate"
  std::string trace;       ///< path of the trace, relative to the store
  double wall_s = 0.0;
  std::string error;    ///< when not ok
  std::string message;  ///< the optimizer's termination message (OptimizerResult::message)

  nlohmann::json to_json() const;
  static RunRecord from_json(const nlohmann::json& j);
};

/// A line of runs.jsonl that is not a valid record of the store's matrix.
struct BadLine {
  std::size_t line = 0;  ///< 1-based line number in runs.jsonl
  std::string reason;    ///< "not valid JSON: ...", "cell 7 is outside the matrix (2 cells)", ...
  std::string text;      ///< the line as stored (without its newline)
};

/// What a store must hold: its cells and runs per cell. Unknown parts
/// (a store without cells.json, a matrix without a seed) are not checked.
struct StoreLayout {
  struct CellLabels {
    std::string key, problem, noise, optimizer;  ///< empty: not known
  };
  std::optional<std::size_t> cells;   ///< number of cells
  std::optional<int> runs;            ///< runs per cell
  std::optional<std::uint64_t> seed;  ///< matrix seed: records' seeds are checked against it
  std::vector<CellLabels> labels;     ///< per cell, when cells.json names them

  /// The layout of a validated matrix.
  static StoreLayout of(const Matrix& matrix);
  /// The layout a store's cells.json and matrix.json describe (parts missing stay unknown).
  static StoreLayout read(const std::filesystem::path& dir);
  /// The layout of parsed cells.json and matrix.json documents (null: absent);
  /// ConfigError naming `where` when cells.json is malformed.
  static StoreLayout from_documents(const nlohmann::json& cells, const nlohmann::json& matrix,
                                    const std::string& where);
  /// Cells x runs, or 0 when unknown.
  std::size_t expected() const noexcept { return cells && runs ? *cells * static_cast<std::size_t>(*runs) : 0; }
};

/// runs.jsonl checked line by line.
struct StoreContents {
  std::vector<RunRecord> runs;         ///< valid records, one per (cell, run), sorted by (cell, run)
  std::vector<std::size_t> run_lines;  ///< line number of each of `runs`
  std::vector<BadLine> bad;            ///< refused lines, in line order
  std::vector<BadLine> copies;         ///< identical copies of a kept record (harmless; resume moves them)
  std::optional<BadLine> torn;         ///< a last line without newline: a write in progress or cut short
  std::size_t expected = 0;            ///< cells x runs of the layout (0: unknown)
};

/// How a reader treats bad lines.
struct ReadOptions {
  bool skip_bad = false;                      ///< read without them instead of refusing the store
  std::vector<std::string>* notes = nullptr;  ///< receives "skipped N bad lines ..." and the like
  bool traces = false;  ///< also check each record's trace file (missing or damaged is bad; skipped: trace cleared)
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
  ResultsStore(const std::filesystem::path& dir, const Matrix& matrix, bool resume, const nlohmann::json& manifest);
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

  /// Every record in the store's runs.jsonl, sorted by (cell, run). Throws
  /// ConfigError naming the first bad line (and how many there are) unless
  /// `options.skip_bad`; identical duplicates are dropped; an incomplete last
  /// line (a run being written) is not read.
  static std::vector<RunRecord> read_runs(const std::filesystem::path& dir, const ReadOptions& options = {});

  /// The checked contents of a store's runs.jsonl, bad lines included.
  static StoreContents read_store(const std::filesystem::path& dir, const StoreLayout& layout);

  /// Checks the text of a runs.jsonl against a layout (the core of read_store).
  static StoreContents check_lines(const std::string& text, const StoreLayout& layout);

  /// Checks a trace CSV as the runner writes it: a header naming `iteration`
  /// and `evaluations`, rows of as many fields as the header, each empty or
  /// a number (`iteration` and `evaluations` whole numbers), every line
  /// ending with a newline. Returns "line N: reason", or nullopt when sound.
  static std::optional<std::string> check_trace(std::string_view csv);

  /// One line describing the bad lines of `contents`, or "" when there are none.
  static std::string describe_bad(const std::filesystem::path& file, const StoreContents& contents);

  /// What reopening the store did (bad lines moved aside), one line each.
  const std::vector<std::string>& notices() const noexcept { return notices_; }

  /// True when `dir` holds a store (runs.jsonl or matrix.json).
  static bool exists(const std::filesystem::path& dir);

 private:
  std::filesystem::path dir_;
  mutable std::mutex mutex_;
  std::set<std::pair<std::size_t, int>> done_;
  std::vector<std::string> notices_;
  int lock_fd_ = -1;
  int fd_ = -1;
};

/// An exclusive flock on DIR/.lock, held for the object's life by every
/// process that writes a store. The lock file holds the holder's pid; a
/// second writer gets a ConfigError naming it. Released when the process ends,
/// however it ends.
class StoreLock {
 public:
  StoreLock(const std::filesystem::path& dir, const std::string& command);
  ~StoreLock();
  StoreLock(const StoreLock&) = delete;
  StoreLock& operator=(const StoreLock&) = delete;
  int release() noexcept;  ///< gives up ownership of the descriptor (kept open, so still locked)

 private:
  int fd_ = -1;
};

/// Opens `path` for writing without following a symbolic link (O_NOFOLLOW)
/// and returns the descriptor; ConfigError when `path` is a link, Error on
/// other failures. `flags` are added to O_WRONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW.
int open_for_writing(const std::filesystem::path& path, int flags);

/// Writes `text` to `path` through a temporary file renamed over it, refusing
/// symbolic links on the way (the file, and `path`'s directory inside `root`).
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

/// Throws ConfigError when `path` (or one of its parents below `root`) is a symbolic link.
void refuse_symlinks(const std::filesystem::path& root, const std::filesystem::path& path);

}  // namespace noisebench
