/// @file report.hpp
/// The report a researcher reads after a matrix has run (docs/reports.md).
///
/// `write_report` reads a results directory and writes a self-contained
/// report directory (relative links only; opens offline):
///   index.html         tables, figures, timing, failed runs, caveats
///   report.md          the same in Markdown
///   tables/<id>.md|.tex|.csv   one comparison table per problem (booktabs LaTeX)
///   tables/ranks.md|.tex|.csv  average ranks of the algorithms
///   tables/timing.md|.csv      Google Benchmark results, when present
///   tables/failures.csv        failed runs with their messages
///   tables/ert_overview.*, ert_<problem>.*     ERT tables (anytime.hpp)
///   tables/fixed_budget_<group>.*              fixed-budget tables
///   figures/<id>.dat|.gp|.svg|.png   see figures.hpp (and ecdf_*, fixed_budget_*)
/// Called by `noisebench report` and `noisebench run --report`.
///
/// Example:
///   auto s = noisebench::reports::write_report("results/quickstart", "results/quickstart/report", &reg, {});
#pragma once

#include <noisebench/loader.hpp>
#include <noisebench/reports/anytime.hpp>
#include <noisebench/reports/figures.hpp>
#include <noisebench/reports/tables.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace noisebench::reports {

/// Anytime settings given on the command line; each one given replaces the
/// matrix's "report" object's (which replaces the default).
struct AnytimeOverrides {
  std::optional<int> per_decade;
  std::optional<std::pair<double, double>> exponents;  ///< delta-f from 10^first to 10^second
  std::optional<std::vector<double>> absolute;
  std::optional<std::vector<std::int64_t>> budgets;
};

/// What a report shows and how.
struct ReportOptions {
  RowAxis rows = RowAxis::automatic;  ///< what the table rows are
  double alpha = 0.05;                ///< significance level of the marker
  bool skip_bad = false;              ///< read a store with bad lines without them (load_results)
  FigureOptions figures;
  AnytimeOverrides anytime;
  bool anytime_views = true;  ///< false: no ERT, ECDF or fixed-budget views
  unsigned threads = 0;       ///< threads reading traces (0: the machine's cores, at most 8)
};

/// The anytime options of a store: defaults, then the matrix's "report"
/// object (`matrix`, may be null), then `o`. Throws ConfigError.
AnytimeOptions resolve_anytime_options(const nlohmann::json& matrix, const std::string& file,
                                       const AnytimeOverrides& o);

/// What was written.
struct ReportSummary {
  std::filesystem::path dir;  ///< the report directory
  std::size_t tables = 0;
  std::size_t figures = 0;  ///< figures rendered
  std::size_t failed_runs = 0;
  std::vector<std::string> notes;  ///< caveats, also printed in the report
};

/// Writes the report of `results_dir` into `out_dir` (created; existing files
/// of the same names are replaced). `registry` (may be null) supplies each
/// problem's sense. Throws ConfigError when `results_dir` is not a results
/// directory, Error when a file cannot be written.
ReportSummary write_report(const std::filesystem::path& results_dir, const std::filesystem::path& out_dir,
                           const Registry* registry, const ReportOptions& options);

}  // namespace noisebench::reports
