// noisebench report: tables, figures and timing of a results directory as a
// self-contained HTML page plus Markdown, LaTeX and CSV (reports/report.hpp).
#include "commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/reports/report.hpp>

#include <fmt/format.h>

#include <iostream>

namespace fs = std::filesystem;

namespace noisebench::cli {

void write_report_for(const fs::path& results, const fs::path& out, const Registry* registry, const Globals& g,
                      const reports::ReportOptions& options) {
  const auto s = reports::write_report(results, out, registry, options);
  if (!g.quiet) {
    for (const auto& n : s.notes) std::cerr << "report: note: " << n << "\n";
    std::cerr << fmt::format("report in {} ({} tables, {} figures, {} failed runs listed)\n",
                             (out / "index.html").string(), s.tables, s.figures, s.failed_runs);
  }
}

void add_report_command(CLI::App& app, Globals& g) {
  struct Options {
    std::string results;
    std::string out;
    std::string rows = "auto";
    double alpha = 0.05;
    bool no_figures = false;
    std::string gnuplot = "gnuplot";
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("report", "write the report (HTML, Markdown, LaTeX, CSV, figures) of a results directory");
  cmd->add_option("results", o->results, "results directory written by noisebench run")->required();
  cmd->add_option("-o,--out", o->out, "report directory (default: RESULTS/report)");
  cmd->add_option("--rows", o->rows, "table rows: auto, noise or problem (default: auto)");
  cmd->add_option("--alpha", o->alpha, "significance level of the rank-sum marker (default: 0.05)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--no-figures", o->no_figures, "write figure data and scripts but do not run gnuplot");
  cmd->add_option("--gnuplot", o->gnuplot, "gnuplot executable (default: gnuplot on PATH)");
  cmd->callback([&g, o] {
    const fs::path results(o->results);
    if (!fs::is_directory(results)) {
      throw ConfigError(fmt::format("report: results must be an existing directory, got {}", o->results));
    }
    reports::ReportOptions options;
    options.rows = reports::parse_row_axis(o->rows);
    options.alpha = o->alpha;
    options.figures.render = !o->no_figures;
    options.figures.gnuplot = o->gnuplot;
    const auto reg = g.registry();
    write_report_for(results, o->out.empty() ? results / "report" : fs::path(o->out), reg.get(), g, options);
  });
}

}  // namespace noisebench::cli
