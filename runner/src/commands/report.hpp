// noisebench report: tables, figures and timing of a results directory as a
// self-contained HTML page plus Markdown, LaTeX and CSV.
#pragma once

#include "commands/commands.hpp"

#include <optional>
#include <string>

namespace noisebench::cli {

/// The options of `noisebench report`, as given on the command line.
struct ReportOptions {
  std::string results;  ///< the results directory
  std::string out;      ///< empty: RESULTS/report
  std::string rows = "auto";
  double alpha = 0.05;
  bool no_figures = false;
  std::string gnuplot = "gnuplot";
  int per_decade = -1;  ///< -1: not given
  std::string target_range, targets, budgets;
  bool no_anytime = false;
  std::optional<int> jobs;  ///< not given: every core
  bool skip_bad = false;
};

/// Writes the report and says where on stderr. Returns the exit code (0).
int report_command(const ReportOptions& options, const Globals& g);

}  // namespace noisebench::cli
