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
///
/// This header (with core/src/results.cpp) is the only code that knows these
/// names and formats: `store_path` names each part, `ResultsStore` writes a
/// store while it runs and reads one back (`read_runs`, `read_cells`,
/// `read_document`, `read_trace`), and `StoreWriter` writes a new store from
/// parts of others (`noisebench merge`).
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

/// The parts of a results directory.
enum class StorePart {
  matrix,    ///< matrix.json
  manifest,  ///< manifest.json
  cells,     ///< cells.json
  runs,      ///< runs.jsonl
  traces,    ///< traces/
  rejected,  ///< runs.rejected.jsonl
  lock,      ///< .lock
};

/// The path of `part` in the store `dir`.
std::filesystem::path store_path(const std::filesystem::path& dir, StorePart part);

/// The file name of `part` ("cells.json"), for messages.
inline std::string store_part_name(StorePart part) { return store_path({}, part).string(); }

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
  /// assessment "reevaluate": the population member the assessment selected
  /// by re-evaluation, whose final re-evaluations `value` averages (it may
  /// differ from the recommendation); empty otherwise.
  std::vector<double> selected;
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

/// A store's runs.jsonl as stored, with its checked contents.
struct StoreText {
  std::string text;        ///< the file's bytes
  StoreContents contents;  ///< `text` checked line by line

  /// The lines of `contents.runs`, in file order, byte for byte and without their newlines.
  std::vector<std::string_view> valid_lines() const;
};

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

  /// The text of a store's runs.jsonl with its checked contents (what merge copies).
  static StoreText read_text(const std::filesystem::path& dir, const StoreLayout& layout);

  /// Checks the text of a runs.jsonl against a layout (the core of read_store).
  static StoreContents check_lines(const std::string& text, const StoreLayout& layout);

  /// Checks a trace CSV as the runner writes it: a header naming `iteration`
  /// and `evaluations`, rows of as many fields as the header, each empty or
  /// a number (`iteration` and `evaluations` whole numbers), every line
  /// ending with a newline. Returns "line N: reason", or nullopt when sound.
  static std::optional<std::string> check_trace(std::string_view csv);

  /// What is wrong with each record's trace file, in the records' order
  /// (nullopt: sound, or no trace): a link, missing, not a regular file, or
  /// what check_trace finds. Checked on all cores (up to 8); what is found
  /// does not depend on how many.
  static std::vector<std::optional<std::string>> damaged_traces(const std::filesystem::path& dir,
                                                                const std::vector<RunRecord>& runs);

  /// One line describing the bad lines of `contents`, or "" when there are none.
  static std::string describe_bad(const std::filesystem::path& file, const StoreContents& contents);

  /// What reopening the store did (bad lines moved aside), one line each.
  const std::vector<std::string>& notices() const noexcept { return notices_; }

  /// True when `dir` holds a store (runs.jsonl or matrix.json).
  static bool exists(const std::filesystem::path& dir);

  /// True when `dir` holds both a matrix.json and a runs.jsonl (a store merge can read).
  static bool complete(const std::filesystem::path& dir);

  /// A JSON part of a store (matrix, manifest or cells): null when absent,
  /// ConfigError when malformed.
  static nlohmann::json read_document(const std::filesystem::path& dir, StorePart part);

  /// Writes a JSON part of a store (matrix, manifest or cells) as the store
  /// writes it: atomically, indented (cells.json by 1, the others by 2).
  static void write_document(const std::filesystem::path& dir, StorePart part, const nlohmann::json& doc);

  /// The store's cells.json, an object whose `cells` is an array of the
  /// store's cells (and `runs` the runs per cell). ConfigError when it is
  /// missing ("DIR: no cells.json: not a results directory") or not such an
  /// object (check_cells).
  static nlohmann::json read_cells(const std::filesystem::path& dir);

  /// Throws ConfigError, in one line naming `where` and the JSON pointer,
  /// unless `doc` has the shape cells_document writes: `runs` an integer in
  /// [0, 2^31 - 1], and cell k of `cells` an object with `cell` k, a string
  /// `key`, an integer `budget` >= 1, `problem` and `optimizer` objects with
  /// a string `plugin` and `label`, an object `params` and (when present)
  /// `swept`, and `noise` an object with a string `label` and an array
  /// `layers` of such components. Every reader of a store may then take
  /// these fields as they are.
  static void check_cells(const nlohmann::json& doc, const std::string& where);

  /// The cells.json document of a matrix: each cell's resolved components and parameters.
  static nlohmann::json cells_document(const Matrix& matrix);

  /// The file of a record's trace, or an empty path when it has none.
  static std::filesystem::path trace_path(const std::filesystem::path& dir, const RunRecord& record);

  /// A record's trace CSV; nullopt when it has none or it is not a regular file.
  static std::optional<std::string> read_trace(const std::filesystem::path& dir, const RunRecord& record);

  /// True when `relative` (a path inside a store) is one of the parts listed above.
  static bool is_part(const std::filesystem::path& relative);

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

/// Writes a new store from parts of others (`noisebench merge`). The directory
/// is created and locked first and must not hold results; runs.jsonl lines are
/// taken as given (byte for byte), each with its trace, and the store is
/// written at `finish`: cells.json and manifest.json, then runs.jsonl
/// (fsync'd), then matrix.json. A writer that does not finish leaves no store.
class StoreWriter {
 public:
  /// Creates and locks `dir`; ConfigError naming `command` when `dir` is a
  /// file, cannot be created, or already holds results.
  StoreWriter(const std::filesystem::path& dir, const std::string& command);

  StoreWriter(const StoreWriter&) = delete;
  StoreWriter& operator=(const StoreWriter&) = delete;

  const std::filesystem::path& dir() const noexcept { return dir_; }

  /// ConfigError when a part the writer writes is a symbolic link.
  void refuse_links() const;

  /// Creates traces/ (refusing a link there).
  void begin();

  /// Adds one line of runs.jsonl as given (without its newline).
  void add_line(std::string_view line);

  /// Adds one record (as `ResultsStore::append` writes it).
  void add(const RunRecord& record);

  /// Copies the trace `relative` of the store `from` into this one; false when `from` does not hold it.
  bool copy_trace(const std::filesystem::path& from, const std::string& relative) const;

  /// Writes a run's trace (CSV) under traces/ and returns its relative path.
  std::string write_trace(std::size_t cell, int run, const std::string& csv) const;

  /// Writes cells.json (unless null) and manifest.json, then runs.jsonl, then matrix.json.
  void finish(const nlohmann::json& matrix, const nlohmann::json& cells, const nlohmann::json& manifest);

 private:
  std::filesystem::path dir_;
  std::string command_;
  std::string runs_;
  StoreLock lock_;
};

/// Opens `path` for writing without following a symbolic link (O_NOFOLLOW)
/// and returns the descriptor; ConfigError when `path` is a link, Error on
/// other failures. `flags` are added to O_WRONLY | O_CREAT | O_CLOEXEC | O_NOFOLLOW.
int open_for_writing(const std::filesystem::path& path, int flags);

/// Writes `text` to `path` through a temporary file renamed over it, creating
/// `path`'s directory, refusing symbolic links (the file and the temporary).
/// With `sync`, the file is fsync'd before it is renamed into place. The one
/// writer of whole files: the store's documents and every report and export file.
void write_file_atomically(const std::filesystem::path& path, const std::string& text, bool sync = false);

/// Throws ConfigError when `path` (or one of its parents below `root`) is a symbolic link.
void refuse_symlinks(const std::filesystem::path& root, const std::filesystem::path& path);

}  // namespace noisebench
