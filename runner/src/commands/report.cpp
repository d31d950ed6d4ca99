// noisebench report: tables, figures and timing of a results directory as a
// self-contained HTML page plus Markdown, LaTeX and CSV (reports/report.hpp).
#include "commands/report.hpp"
#include "commands/commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/reports/report.hpp>

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include <unistd.h>

namespace fs = std::filesystem;

namespace noisebench::cli {

namespace {

/// Comma-separated numbers of a command-line option, each once, read as
/// the reports read numbers (std::from_chars: no spaces, no '+', no hex);
/// ConfigError naming the option.
std::vector<double> number_list(const std::string& option, const std::string& text) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item(text.data() + start, comma - start);
    double v = NAN;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || end != item.data() + item.size() || !std::isfinite(v)) {
      throw ConfigError(fmt::format("report: {} must be finite numbers separated by commas, got '{}'", option, text));
    }
    if (std::find(out.begin(), out.end(), v) != out.end()) {
      throw ConfigError(fmt::format("report: {} must list each value once, got {} twice in '{}'", option, item, text));
    }
    out.push_back(v);
    if (comma == text.size()) break;
    start = comma + 1;
  }
  return out;
}

/// --budgets: positive whole evaluation counts.
std::vector<std::int64_t> budget_list(const std::string& text) {
  std::vector<std::int64_t> b;
  for (double v : number_list("--budgets", text)) {
    if (v < 1 || v != std::floor(v) || v > 9e15) {
      throw ConfigError(
          fmt::format("report: --budgets must be whole evaluation counts in [1, 9e15], got {} in '{}'", v, text));
    }
    b.push_back(static_cast<std::int64_t>(v));
  }
  return b;
}

/// Whether `name` is an executable file: a path when it holds a '/', else a
/// program found on PATH.
bool executable(const std::string& name) {
  namespace fs = std::filesystem;
  const auto runs = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string::npos) return runs(name);
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (runs(fs::path(dir.empty() ? "." : dir) / name)) return true;
  }
  return false;
}

/// The report library's options from the command's.
reports::ReportOptions report_options(const ReportOptions& o) {
  reports::ReportOptions options;
  options.rows = reports::parse_row_axis(o.rows);
  options.alpha = o.alpha;
  options.skip_bad = o.skip_bad;
  options.figures.render = !o.no_figures;
  // A gnuplot named on the command line must exist; the default one,
  // missing, only leaves the images out (the report says so).
  if (o.gnuplot != ReportOptions{}.gnuplot && !o.no_figures && !executable(o.gnuplot)) {
    throw ConfigError(fmt::format("report: --gnuplot must name an executable program, got '{}'", o.gnuplot));
  }
  options.figures.gnuplot = o.gnuplot;
  options.anytime_views = !o.no_anytime;
  if (o.jobs) {
    if (*o.jobs < 1) throw ConfigError(fmt::format("report: --jobs must be >= 1, got {}", *o.jobs));
    options.figures.processes = static_cast<unsigned>(*o.jobs);
    options.threads = static_cast<unsigned>(*o.jobs);
  }
  if (o.per_decade != -1) options.anytime.per_decade = o.per_decade;
  if (!o.target_range.empty()) {
    const auto r = number_list("--target-range", o.target_range);
    if (r.size() != 2) {
      throw ConfigError(fmt::format("report: --target-range must be two exponents FROM,TO, got '{}'", o.target_range));
    }
    options.anytime.exponents = std::make_pair(r[0], r[1]);
  }
  if (!o.targets.empty()) {
    // As in a matrix's report.targets: absolute values or the grid, not both.
    if (o.per_decade != -1 || !o.target_range.empty()) {
      throw ConfigError(
          fmt::format("report: --targets replaces the delta-f grid: give either --targets or {}, not "
                      "both",
                      o.per_decade != -1 ? "--targets-per-decade" : "--target-range"));
    }
    options.anytime.absolute = number_list("--targets", o.targets);
  }
  if (!o.budgets.empty()) options.anytime.budgets = budget_list(o.budgets);
  return options;
}

void write_report_for(const fs::path& results, const fs::path& out, const Registry* registry, const Globals& g,
                      const reports::ReportOptions& options) {
  const auto s = reports::write_report(results, out, registry, options);
  if (!g.quiet) {
    for (const auto& n : s.notes) std::cerr << "report: note: " << n << "\n";
    std::cerr << fmt::format("report in {} ({} tables, {} figures, {} failed runs listed)\n",
                             (out / "index.html").string(), s.tables, s.figures, s.failed_runs);
  }
}

}  // namespace

int report_command(const ReportOptions& o, const Globals& g) {
  const fs::path results(o.results);
  if (!fs::is_directory(results)) {
    throw ConfigError(fmt::format("report: results must be an existing directory, got {}", o.results));
  }
  const reports::ReportOptions options = report_options(o);
  const auto reg = g.registry();
  const fs::path out = o.out.empty() ? results / "report" : fs::path(o.out);
  check_output_dir(out, "report");
  write_report_for(results, out, reg.get(), g, options);
  return kExitOk;
}

}  // namespace noisebench::cli
