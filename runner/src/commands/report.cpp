// noisebench report: tables, figures and timing of a results directory as a
// self-contained HTML page plus Markdown, LaTeX and CSV (reports/report.hpp).
#include "commands/commands.hpp"
#include "execution/run_support.hpp"

#include <noisebench/error.hpp>
#include <noisebench/reports/report.hpp>

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <sstream>

namespace fs = std::filesystem;

namespace noisebench::cli {

namespace {

/// Comma-separated numbers of a command-line option; ConfigError naming the option.
std::vector<double> number_list(const std::string& option, const std::string& text) {
  std::vector<double> out;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    std::size_t used = 0;
    double v = NAN;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v)) {
      throw ConfigError(fmt::format("report: {} must be finite numbers separated by commas, got '{}'", option, text));
    }
    out.push_back(v);
  }
  if (out.empty()) throw ConfigError(fmt::format("report: {} must list at least one number, got '{}'", option, text));
  return out;
}

}  // namespace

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
    int per_decade = -1;  // -1: not given
    std::string target_range, targets, budgets;
    bool no_anytime = false;
    int jobs = -1;  // -1: not given (every core)
    bool skip_bad = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd =
      app.add_subcommand("report", "write the report (HTML, Markdown, LaTeX, CSV, figures) of a results directory");
  cmd->add_option("results", o->results, "results directory written by noisebench run")->required();
  cmd->add_option("-o,--out", o->out, "report directory (default: RESULTS/report)");
  cmd->add_option("--rows", o->rows, "table rows: auto, noise or problem (default: auto)");
  cmd->add_option("--alpha", o->alpha, "significance level of the rank-sum marker (default: 0.05)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--no-figures", o->no_figures, "write figure data and scripts but do not run gnuplot");
  cmd->add_option("--gnuplot", o->gnuplot, "gnuplot executable (default: gnuplot on PATH)");
  cmd->add_option("--targets-per-decade", o->per_decade,
                  "delta-f targets per decade (default: 5, or the matrix's report.targets)");
  cmd->add_option("--target-range", o->target_range,
                  "delta-f exponents FROM,TO of the target grid (default: 2,-8, i.e. 10^2 down to 10^-8)");
  cmd->add_option("--targets", o->targets,
                  "absolute target values V1,V2,... (replace the delta-f grid on every problem)");
  cmd->add_option("--budgets", o->budgets,
                  "evaluation budgets B1,B2,... of the fixed-budget view (default: powers of ten)");
  cmd->add_flag("--no-anytime", o->no_anytime, "leave out the ERT, runtime ECDF and fixed-budget views");
  cmd->add_option("-j,--jobs", o->jobs,
                  "gnuplot processes and trace-reading threads (default: all cores); "
                  "the files are the same whatever the number");
  cmd->add_flag("--skip-bad", o->skip_bad, "report a store with bad lines in runs.jsonl, leaving those lines out");
  cmd->callback([&g, o] {
    const fs::path results(o->results);
    if (!fs::is_directory(results)) {
      throw ConfigError(fmt::format("report: results must be an existing directory, got {}", o->results));
    }
    reports::ReportOptions options;
    options.rows = reports::parse_row_axis(o->rows);
    options.alpha = o->alpha;
    options.skip_bad = o->skip_bad;
    options.figures.render = !o->no_figures;
    options.figures.gnuplot = o->gnuplot;
    options.anytime_views = !o->no_anytime;
    if (o->jobs != -1) {
      if (o->jobs < 1) throw ConfigError(fmt::format("report: --jobs must be >= 1, got {}", o->jobs));
      options.figures.processes = static_cast<unsigned>(o->jobs);
      options.threads = static_cast<unsigned>(o->jobs);
    }
    if (o->per_decade != -1) options.anytime.per_decade = o->per_decade;
    if (!o->target_range.empty()) {
      const auto r = number_list("--target-range", o->target_range);
      if (r.size() != 2) {
        throw ConfigError(
            fmt::format("report: --target-range must be two exponents FROM,TO, got '{}'", o->target_range));
      }
      options.anytime.exponents = std::make_pair(r[0], r[1]);
    }
    if (!o->targets.empty()) options.anytime.absolute = number_list("--targets", o->targets);
    if (!o->budgets.empty()) {
      std::vector<std::int64_t> b;
      for (double v : number_list("--budgets", o->budgets)) {
        if (v < 1 || v != std::floor(v) || v > 9e15) {
          throw ConfigError(
              fmt::format("report: --budgets must be positive whole evaluation counts, got '{}'", o->budgets));
        }
        b.push_back(static_cast<std::int64_t>(v));
      }
      options.anytime.budgets = b;
    }
    const auto reg = g.registry();
    const fs::path out = o->out.empty() ? results / "report" : fs::path(o->out);
    check_output_dir(out, "report");
    write_report_for(results, out, reg.get(), g, options);
  });
}

}  // namespace noisebench::cli
