// noisebench export: a results directory as tidy CSV or in the IOHprofiler
// (IOHanalyzer) layout (reports/export.hpp).
#include "commands/export.hpp"
#include "commands/commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/reports/export.hpp>

#include <fmt/format.h>

#include <iostream>

namespace fs = std::filesystem;

namespace noisebench::cli {

int export_command(const ExportOptions& o, const Globals& g) {
  const fs::path results(o.results);
  if (!fs::is_directory(results)) {
    throw ConfigError(fmt::format("export: results must be an existing directory, got {}", o.results));
  }
  const auto format = reports::parse_export_format(o.format);
  // The registry tells the export each problem's sense (IOH "maximization").
  const auto reg = g.registry();
  const auto data = reports::load_results(results, reg.get(), o.skip_bad);
  const fs::path out = o.out.empty() ? results / ("export-" + o.format) : fs::path(o.out);
  check_output_dir(out, "export");
  const auto files = reports::export_results(data, format, out);
  if (!g.quiet) {
    for (const auto& n : data.notes) std::cerr << "export: note: " << n << "\n";
    std::cerr << fmt::format("{} files written to {}\n", files.size(), out.string());
  }
  return kExitOk;
}

}  // namespace noisebench::cli
