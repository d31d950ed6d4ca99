/// @file tables.hpp
/// The comparison tables of a report, in the shape the 2005 paper prints them:
/// one table per problem, rows = noise level, columns = algorithms, each cell
/// the mean/std over runs of the assessed value, the best mean per row in
/// bold (sense-aware), and a marker where a cell differs from the row's best
/// by a two-sided Mann-Whitney U test, Holm-corrected over the row.
///
/// Where the matrix varies only the problem (the three robot scenarios, say),
/// the rows are problems instead and there is one table per noise label.
/// Cells missing runs carry "(n/expected)"; they are never silently averaged.
///
/// Example:
///   auto tables = build_tables(data, RowAxis::automatic, 0.05);
///   std::cout << to_markdown(tables.front());
#pragma once

#include <noisebench/reports/dataset.hpp>
#include <noisebench/reports/stats.hpp>

#include <set>
#include <string>
#include <vector>

namespace noisebench::reports {

/// What the rows of a table are.
enum class RowAxis { automatic, noise, problem };

/// Parses "auto", "noise" or "problem"; throws ConfigError otherwise.
RowAxis parse_row_axis(const std::string& s);

/// One (row, column) entry of a table.
struct TableCell {
  bool present = false;      ///< the matrix has this combination
  std::size_t cell = 0;      ///< cell index, when present
  int n = 0;                 ///< successful runs with a finite value
  int expected = 0;          ///< runs the matrix asks for
  int failed = 0;            ///< failed or crashed runs
  double mean = 0, std = 0;  ///< NaN when n == 0
  std::vector<double> values;
  bool best = false;         ///< best mean of its row
  bool significant = false;  ///< differs from the row's best (Holm-adjusted p < alpha)
  double p = 1, p_holm = 1;  ///< raw and adjusted p against the best (1 for the best itself)
  bool tested = false;       ///< a test against the best was made
};

/// One row: a noise level (or a problem).
struct TableRow {
  std::string label;
  Sense sense = Sense::minimize;
  bool sense_known = false;
  std::vector<TableCell> cols;  ///< in the order of ComparisonTable::columns
};

/// One comparison table.
struct ComparisonTable {
  std::string title;     ///< "sphere" (or the noise label when rows are problems)
  std::string id;        ///< file-name-safe title
  std::string row_axis;  ///< "noise" or "problem"
  std::vector<std::string> columns;
  std::vector<TableRow> rows;
  double alpha = 0.05;
  std::set<MannWhitneyMethod> methods;  ///< how the p-values of this table were computed
  bool incomplete = false;              ///< some cell misses runs
};

/// Average rank of each algorithm across the rows of all tables.
struct RankTable {
  std::vector<std::string> columns;
  std::vector<double> mean_rank;  ///< NaN when no row was usable
  int rows_used = 0;              ///< rows where every algorithm has a value
  int rows_total = 0;
};

/// Builds the tables of a results directory.
std::vector<ComparisonTable> build_tables(const ResultsData& data, RowAxis axis, double alpha);

/// Ranks the algorithms in each complete row (1 = best mean, ties averaged)
/// and averages the ranks per algorithm.
RankTable build_ranks(const std::vector<ComparisonTable>& tables);

/// The explanatory note printed under a table.
std::string table_note(const ComparisonTable& t);

/// Writers. Markdown and HTML carry the note; LaTeX uses booktabs rules and
/// puts the note in a footnotesize paragraph; CSV is one line per cell.
std::string to_markdown(const ComparisonTable& t);
std::string to_latex(const ComparisonTable& t);
std::string to_csv(const ComparisonTable& t);
std::string to_html(const ComparisonTable& t);

std::string to_markdown(const RankTable& r);
std::string to_latex(const RankTable& r);
std::string to_csv(const RankTable& r);
std::string to_html(const RankTable& r);

}  // namespace noisebench::reports
