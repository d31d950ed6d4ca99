// noisebench export: a results directory as tidy CSV or in the IOHprofiler
// (IOHanalyzer) layout (reports/export.hpp).
#include "commands/commands.hpp"
#include "execution/run_support.hpp"

#include <noisebench/error.hpp>
#include <noisebench/reports/export.hpp>

#include <fmt/format.h>

#include <iostream>

namespace fs = std::filesystem;

namespace noisebench::cli {

void add_export_command(CLI::App& app, Globals& g) {
  struct Options {
    std::string results;
    std::string format = "csv";
    std::string out;
    bool skip_bad = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("export", "export a results directory as CSV or for IOHanalyzer");
  cmd->add_option("results", o->results, "results directory written by noisebench run")->required();
  cmd->add_option("-f,--format", o->format, "csv or iohprofiler (default: csv)");
  cmd->add_option("-o,--out", o->out, "output directory (default: RESULTS/export-FORMAT)");
  cmd->add_flag("--skip-bad", o->skip_bad, "export a store with bad lines in runs.jsonl, leaving those lines out");
  cmd->callback([&g, o] {
    const fs::path results(o->results);
    if (!fs::is_directory(results)) {
      throw ConfigError(fmt::format("export: results must be an existing directory, got {}", o->results));
    }
    const auto format = reports::parse_export_format(o->format);
    // The registry tells the export each problem's sense (IOH "maximization").
    const auto reg = g.registry();
    const auto data = reports::load_results(results, reg.get(), o->skip_bad);
    const fs::path out = o->out.empty() ? results / ("export-" + o->format) : fs::path(o->out);
    check_output_dir(out, "export");
    const auto files = reports::export_results(data, format, out);
    if (!g.quiet) {
      for (const auto& n : data.notes) std::cerr << "export: note: " << n << "\n";
      std::cerr << fmt::format("{} files written to {}\n", files.size(), out.string());
    }
  });
}

}  // namespace noisebench::cli
