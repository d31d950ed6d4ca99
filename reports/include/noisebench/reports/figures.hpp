/// @file figures.hpp
/// The report's figures, drawn by gnuplot (docs/reports.md, "Figures").
///
/// Each figure is written as three files a user can restyle and re-render
/// (`gnuplot NAME.gp` in the figures directory): NAME.dat (the plotted
/// numbers, whitespace-separated, commented header), NAME.gp (the script; it
/// writes NAME.svg, then NAME.png) and the two images. Kinds:
///   convergence  per problem and noise: the recommendation's noise-free value
///                (trace column true_value; `believed` where the problem has
///                none) against evaluations, median and interquartile band
///                over the successful runs, log scale where values span decades;
///   population   per problem and noise: the mean over runs of the population's
///                mean believed value against iteration (the paper's Figs. 6-10);
///   final        per table: mean assessed value per algorithm and row as bars
///                with standard-deviation error bars (the paper's Fig. 5);
///   trajectory   per trajectory file: the robots' paths in the arena.
/// The report adds the anytime figures (anytime.hpp): ecdf (runtime ECDF per
/// problem and problem group) and fixed_budget (per problem and group).
///
/// Departure from the paper: convergence is summarised by median and quartiles,
/// not the mean, since a few diverging runs would otherwise dominate a log plot.
#pragma once

#include <noisebench/reports/dataset.hpp>
#include <noisebench/reports/tables.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace noisebench::reports {

/// One figure and its files (paths relative to the report directory).
struct Figure {
  std::string id;    ///< file stem, unique in the report
  std::string kind;  ///< convergence | population | final | trajectory
  std::string title;
  std::string caption;
  std::filesystem::path svg, png, data, script;
  bool rendered = false;  ///< both images exist
  std::string error;      ///< gnuplot's message when not rendered
};

/// How figures are drawn.
struct FigureOptions {
  bool render = true;               ///< false: write data and scripts only
  std::string gnuplot = "gnuplot";  ///< executable (looked up on PATH)
  int width = 800, height = 500;    ///< pixels
  unsigned processes = 0;           ///< gnuplot processes run side by side (0: one per core);
                                    ///< the files are identical whatever the number
  std::string png_terminal;         ///< empty: "pngcairo" when gnuplot has it, else "png"
};

/// Writes every figure under `report_dir`/figures and renders them. Problems
/// found (gnuplot missing, a script failing) are appended to `notes`; the
/// figure is then listed with `rendered == false`.
std::vector<Figure> write_figures(const ResultsData& data, const std::vector<ComparisonTable>& tables,
                                  const std::filesystem::path& report_dir, const FigureOptions& options,
                                  std::vector<std::string>& notes);

/// True when `gnuplot` runs and knows the pngcairo terminal.
bool gnuplot_has_pngcairo(const std::string& gnuplot);

/// Runs `gnuplot` on `scripts` (file names) in directory `dir`. Returns the
/// exit status (127 when it cannot be started); stderr goes to `error`.
int run_gnuplot(const std::string& gnuplot, const std::filesystem::path& dir, const std::vector<std::string>& scripts,
                std::string& error);

}  // namespace noisebench::reports
