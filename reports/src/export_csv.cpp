// Tidy CSV export (see export.hpp).
#include "text.hpp"

#include <noisebench/error.hpp>
#include <noisebench/suggest.hpp>
#include <noisebench/reports/export.hpp>

#include <fmt/format.h>

#include <cmath>
#include <set>

namespace fs = std::filesystem;

namespace noisebench::reports {

namespace {

std::string json_cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return detail::csv_field(v.get<std::string>());
  if (v.is_number_float()) return detail::full(v.get<double>());
  if (v.is_number() || v.is_boolean()) return v.dump();
  return detail::csv_field(v.dump());
}

std::string number_or_empty(double v) { return std::isfinite(v) ? detail::full(v) : std::string(); }

}  // namespace

ExportFormat parse_export_format(const std::string& s) {
  if (s == "csv") return ExportFormat::csv;
  if (s == "iohprofiler") return ExportFormat::iohprofiler;
  throw ConfigError(
      fmt::format("--format: must be csv or iohprofiler, got {}{}", s, did_you_mean(s, {"csv", "iohprofiler"})));
}

std::vector<fs::path> export_results(const ResultsData& data, ExportFormat format, const fs::path& out) {
  return format == ExportFormat::csv ? export_csv(data, out) : export_iohprofiler(data, out);
}

std::vector<fs::path> export_csv(const ResultsData& data, const fs::path& out) {
  std::set<std::string> swept;
  for (const auto& c : data.cells) {
    for (const auto& [k, v] : c.swept) swept.insert(k);
  }
  std::string runs = "cell,problem,noise,optimizer";
  for (const auto& k : swept) runs += fmt::format(",{}", detail::csv_field(k));
  runs += ",run,seed,status,evaluations,budget,iterations,value,believed,population_mean,assessment,wall_s,error\n";
  std::string traces = "cell,run,iteration,evaluations,true_value,believed,population_mean,positions_mean\n";
  for (const auto& r : data.runs) {
    const CellInfo* ci =
        r.cell < data.cells.size() && data.cells[r.cell].index == r.cell ? &data.cells[r.cell] : nullptr;
    runs += fmt::format("{},{},{},{}", r.cell, detail::csv_field(r.problem), detail::csv_field(r.noise),
                        detail::csv_field(r.optimizer));
    for (const auto& k : swept) {
      runs += ",";
      if (ci) {
        const auto it = ci->swept.find(k);
        if (it != ci->swept.end()) runs += json_cell(it->second);
      }
    }
    runs += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{}\n", r.run, r.seed, r.status, r.evaluations, r.budget,
                        r.iterations, number_or_empty(r.value), number_or_empty(r.believed),
                        r.population_mean ? number_or_empty(*r.population_mean) : std::string(), r.assessment,
                        detail::full(r.wall_s), detail::csv_field(r.error));
    for (const auto& p : data.trace(r)) {
      traces += fmt::format("{},{},{},{},{},{},{},{}\n", r.cell, r.run, p.iteration, p.evaluations,
                            number_or_empty(p.true_value), number_or_empty(p.believed),
                            number_or_empty(p.population_mean), number_or_empty(p.positions_mean));
    }
  }
  write_file_atomically(out / "runs.csv", runs);
  write_file_atomically(out / "traces.csv", traces);
  return {"runs.csv", "traces.csv"};
}

}  // namespace noisebench::reports
