/// @file matrix.hpp
/// The experiment matrix: parsed, validated and expanded.
///
/// A matrix file (format in docs/matrix.md, schema in docs/matrix.schema.json)
/// names problems, noise stacks and optimizers; its cells are their product
/// and each cell runs `runs` times. `Matrix::load` checks everything before
/// the first evaluation: structure and types, unknown fields, component names
/// ("did you mean"), every parameter against its schema, each component's own
/// checks (it is instantiated once), and each optimizer against each problem.
/// Every error is a ConfigError of the shape
///   `<file>: <field> must <rule>, got <value> (at <pointer>)`.
///
/// Example:
///   noisebench::Registry reg; reg.load_search_path({});
///   auto m = noisebench::Matrix::load("examples/quickstart.json", reg);
///   for (const auto& cell : m.cells) { ... }
#pragma once

#include <noisebench/loader.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace noisebench {

/// One component entry after sweep expansion.
struct ComponentSpec {
  std::string plugin;                  ///< component name
  std::string label;                   ///< name in results and reports
  nlohmann::json params;               ///< resolved: every schema parameter present
  nlohmann::json swept;                ///< the swept values of this expansion ({} when none)
  std::string pointer;                 ///< JSON pointer of the entry in the matrix
  std::optional<std::int64_t> budget;  ///< entry-level budget, if given
};

/// A stack of noise models applied in order (empty: noise-free).
struct NoiseSpec {
  std::vector<ComponentSpec> layers;
  std::string label;  ///< "none", "gaussian(sigma=0.5)", "gaussian(sigma=1)+outlier(p=0.1)"
  std::string pointer;
};

/// How a run's final score is measured (docs/matrix.md, "Assessment").
struct AssessmentSpec {
  enum class Mode { automatic, true_value, reevaluate };
  Mode mode = Mode::automatic;  ///< automatic: true value where there is one
  int selection_samples = 5;    ///< evaluations of each final population member
  int final_samples = 30;       ///< evaluations of the selected candidate
};

/// One problem x noise x optimizer combination.
struct Cell {
  std::size_t index = 0;
  ComponentSpec problem;
  NoiseSpec noise;
  ComponentSpec optimizer;
  std::int64_t budget = 0;  ///< evaluations (optimizer, then problem, then top level)
  std::string key;          ///< "problem|noise|optimizer" labels: part of every run's seed
};

/// Longest label (and matrix name) accepted: labels name files of reports and exports.
inline constexpr std::size_t kMaxLabelLength = 200;

/// Caps on what a matrix may expand to, checked before anything is expanded
/// (`noisebench run/validate --max-cells N --max-runs N` raise them).
struct MatrixLimits {
  std::size_t max_cells = 10'000;    ///< problems x noise stacks x optimizers, after sweeps
  std::size_t max_runs = 1'000'000;  ///< cells x runs
};

/// A validated matrix.
class Matrix {
 public:
  /// Reads, parses and validates a matrix file. Throws ConfigError.
  static Matrix load(const std::filesystem::path& file, const Registry& registry, const MatrixLimits& limits = {});

  /// Validates a parsed document; `file` only names it in messages.
  static Matrix from_json(const nlohmann::json& doc, const std::string& file, const Registry& registry,
                          const MatrixLimits& limits = {});

  std::string name;
  std::string description;
  std::uint64_t seed = 0;
  int runs = 1;
  AssessmentSpec assessment;
  std::vector<Cell> cells;
  nlohmann::json source;  ///< the document as given (written as results/matrix.json)

  /// Total number of runs (cells x runs).
  std::size_t run_count() const noexcept { return cells.size() * static_cast<std::size_t>(runs); }

  /// The seed of run `run` of `cell`.
  std::uint64_t seed_of(const Cell& cell, int run) const noexcept;
};

/// Deepest nesting of arrays and objects any JSON input may have (a matrix
/// needs about 6; a deeper document would exhaust the stack of code that walks it).
inline constexpr std::size_t kMaxJsonDepth = 64;

/// Largest JSON file read (a matrix is a few kilobytes).
inline constexpr std::size_t kMaxJsonFileBytes = std::size_t{64} << 20;

/// The byte offset where `text` first nests deeper than `max_depth`, or
/// std::string::npos. Brackets inside strings do not count.
std::size_t json_depth_exceeded(std::string_view text, std::size_t max_depth = kMaxJsonDepth);

/// Parses JSON text, refusing nesting deeper than `max_depth`. Throws
/// ConfigError "<subject>: malformed JSON: <what> (at line L, column C)" or
/// "<subject>: JSON must nest at most N levels deep, got more (at line L, column C)".
nlohmann::json parse_json_text(const std::string& text, const std::string& subject,
                               std::size_t max_depth = kMaxJsonDepth);

/// Reads and parses a JSON file (a regular file or a pipe, at most
/// kMaxJsonFileBytes); ConfigError with line and column when malformed.
nlohmann::json read_json_file(const std::filesystem::path& file);

}  // namespace noisebench
