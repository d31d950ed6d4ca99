// The anytime views of a report: per-problem targets and ERT, problem groups,
// runtime ECDFs and fixed-budget values, gathered once from the store and
// written as tables and figures (internal header; computations in anytime.hpp).
#pragma once

#include <noisebench/reports/anytime.hpp>
#include <noisebench/reports/dataset.hpp>
#include <noisebench/reports/figures.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace noisebench::reports::detail {

/// A table in the shape every anytime view prints: a head row, labelled rows,
/// text cells (the best of a row marked), written as Markdown, LaTeX, CSV, HTML.
struct TextTable {
  std::string id, title, note;
  std::vector<std::string> head;  ///< first entry: the row label's heading
  struct Cell {
    std::string text;
    bool best = false;
  };
  struct Row {
    std::string label;
    std::vector<Cell> cells;
  };
  std::vector<Row> rows;
  std::string csv;  ///< the machine-readable form (own columns)
};

std::string to_markdown(const TextTable& t);
std::string to_latex(const TextTable& t);
std::string to_html(const TextTable& t);

/// One problem (a problem label under a noise label) with its targets.
struct ProblemView {
  std::string problem, noise, id, title;
  int dimension = 0;
  Sense sense = Sense::minimize;
  std::optional<double> optimum;
  bool proxy = false;                 ///< believed values stand in for noise-free ones
  bool delta = true;                  ///< targets are f_opt + delta-f (false: absolute)
  std::vector<double> targets;        ///< target values, easiest first
  std::vector<double> target_labels;  ///< delta-f (or the absolute value)
  std::string bbob_group;
  std::vector<std::size_t> cells;  ///< indices into AnytimeContent::cells
};

/// One cell's runs and ERT per target of its problem.
struct CellView {
  const CellInfo* cell = nullptr;
  std::size_t problem = 0;       ///< index into AnytimeContent::problems
  std::vector<RunCurve> curves;  ///< every recorded run (failed ones too)
  std::vector<ErtEstimate> ert;  ///< per target of the problem
};

/// A set of problems viewed together.
struct Group {
  std::string id, title, kind;  ///< kind: problem, all, dimension, bbob
  std::vector<std::size_t> problems;
  bool pooled_precision = false;  ///< fixed-budget values are f - f_opt (else raw values of one problem)
};

struct AnytimeContent {
  AnytimeOptions options;
  std::vector<std::string> optimizers;  ///< labels in matrix order
  std::vector<ProblemView> problems;
  std::vector<CellView> cells;
  std::vector<Group> groups;
  std::vector<TextTable> tables;  ///< ERT tables, then fixed-budget tables
  std::vector<Figure> figures;    ///< ecdf_*, fixed_budget_*
  std::vector<std::string> notes;
};

/// Reads every run's trace once (on `threads` threads) and computes ERT per
/// cell and target; groups the problems. Notes say which problems are left out.
AnytimeContent build_anytime(const ResultsData& data, const AnytimeOptions& options, unsigned threads = 2);

/// Targets of `p` shown in the overview ERT table (delta-f nearest to 10^1,
/// 10^-1, ..., 10^-7; at most five absolute targets).
std::vector<std::size_t> headline_target_indices(const ProblemView& p);

/// Builds the ERT and fixed-budget tables, writes them under `report_dir`/tables
/// and the ECDF and fixed-budget figures under `report_dir`/figures (not rendered).
void write_anytime(AnytimeContent& a, const std::filesystem::path& report_dir, const FigureOptions& o,
                   const std::string& png_terminal);

}  // namespace noisebench::reports::detail
