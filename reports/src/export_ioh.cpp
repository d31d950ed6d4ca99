// IOHprofiler export: the JSON + .dat layout of IOHexperimenter's Analyzer
// logger (v2, the one IOHanalyzer reads), written from noisebench traces.
//
// Mapping, and where it departs from a native IOHexperimenter run:
// - algorithm = optimizer label (one folder each, as IOHexperimenter writes
//   one folder per experiment); function = a problem label under a noise
//   label, numbered 1.. in the order of the matrix (the same id in every
//   folder); scenario = the problem's dimension; instance = 1 for every run
//   (noisebench repeats runs of one instance with different seeds).
// - raw_y is the recommendation's noise-free value from the trace (the
//   `believed` value for problems without one). Rows are written when it
//   improves on the best so far (IOH's on-improvement trigger; an improvement
//   at the count already written replaces that row) and the last row is
//   always the run's final evaluation count, as IOHanalyzer expects.
// - "best" of a run holds the final recommendation (what noisebench
//   assesses): its x, its raw_y and the run's evaluation count. The assessed
//   value is added as the run attribute "assessed_value".
// - Only successful runs are exported.
#include "text.hpp"

#include <noisebench/error.hpp>
#include <noisebench/reports/export.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace fs = std::filesystem;
using nlohmann::json;

namespace noisebench::reports {

namespace {

/// The format version IOHanalyzer's reader dispatches on: meta files with a
/// "version" of at least 0.3.3 are read by its current (JSON + .dat) reader.
constexpr const char* kIohFormatVersion = "0.3.3";

struct Function {
  int id = 0;
  std::string problem, noise, name;
};

/// Rows "evaluations raw_y" of one run, after the header line. A row is
/// written at each count where the best so far improved; an improvement at
/// the count of the row just written replaces that row's value, so every row
/// carries the best value at its count and no improvement is lost.
std::string dat_block(const ResultsData& data, const RunRecord& r, const CellInfo& c, double& final_y) {
  const auto trace = data.trace(r);
  bool use_true = false;
  for (const auto& p : trace) use_true = use_true || std::isfinite(p.true_value);
  std::vector<std::pair<std::int64_t, double>> rows;
  double best = NAN;
  final_y = NAN;
  for (const auto& p : trace) {
    const double y = use_true ? p.true_value : p.believed;
    if (!std::isfinite(y)) continue;
    final_y = y;
    if (!std::isnan(best) && !better(c.sense, y, best)) continue;
    best = y;
    const std::int64_t e = std::max<std::int64_t>(1, p.evaluations);
    if (!rows.empty() && rows.back().first >= e)
      rows.back().second = y;
    else
      rows.emplace_back(e, y);
  }
  if (std::isnan(final_y)) final_y = r.value;  // no trace: the assessed value is all there is
  // The last row is the run's final evaluation count, as IOHanalyzer expects,
  // with the best value so far (IOHanalyzer takes the best so far anyway).
  const double last = std::isnan(best) ? final_y : best;
  if (std::isfinite(last) && (rows.empty() || rows.back().first < r.evaluations)) {
    rows.emplace_back(std::max<std::int64_t>(1, r.evaluations), last);
  }
  std::string s = "evaluations raw_y\n";
  for (const auto& [e, y] : rows) s += fmt::format("{} {}\n", e, detail::full(y));
  return s;
}

/// One function per (problem, noise) of the store, numbered from 1 in matrix order.
std::vector<Function> ioh_functions(const ResultsData& data) {
  std::vector<Function> functions;
  for (const auto& c : data.cells) {
    const bool known = std::any_of(functions.begin(), functions.end(),
                                   [&](const Function& f) { return f.problem == c.problem && f.noise == c.noise; });
    if (known) continue;
    Function f;
    f.id = static_cast<int>(functions.size()) + 1;
    f.problem = c.problem;
    f.noise = c.noise;
    f.name = detail::slug(c.noise == "none" ? c.problem : c.problem + "_" + c.noise);
    functions.push_back(f);
  }
  return functions;
}

const Function& function_of(const std::vector<Function>& functions, const CellInfo& c) {
  for (const auto& f : functions) {
    if (f.problem == c.problem && f.noise == c.noise) return f;
  }
  throw Error(fmt::format("export: no function for problem {} under noise {}", c.problem, c.noise));
}

/// The JSON meta file of one algorithm folder and function, before its scenarios.
json ioh_meta(const CellInfo& c, const Function& f) {
  return {{"version", kIohFormatVersion},
          {"suite", "noisebench"},
          {"function_id", f.id},
          {"function_name", f.name},
          {"maximization", c.sense == Sense::maximize},
          {"algorithm", {{"name", c.optimizer}, {"info", c.optimizer_plugin + " " + c.optimizer_params.dump()}}},
          {"experiment_attributes",
           json::array({{{"problem", c.problem}}, {{"noise", c.noise}}, {{"problem_plugin", c.problem_plugin}}})},
          {"run_attributes", json::array({"assessed_value"})},
          {"attributes", json::array({"evaluations", "raw_y"})},
          {"scenarios", json::array()}};
}

/// The export's contents: (algorithm folder, function id) -> JSON meta file, and -> dimension -> .dat text.
struct IohFiles {
  std::map<std::pair<std::string, int>, json> metas;
  std::map<std::pair<std::string, int>, std::map<int, std::string>> dats;
};

/// Adds the successful runs of one cell to its meta file's scenario and its .dat text.
void add_cell(const ResultsData& data, const CellInfo& c, const Function& f, const std::string& folder,
              IohFiles& files) {
  const auto key = std::make_pair(folder, f.id);
  json& meta = files.metas[key];
  if (meta.is_null()) meta = ioh_meta(c, f);
  const int dim = c.dimension;
  const std::string dat = fmt::format("data_f{}_{}/IOHprofiler_f{}_DIM{}.dat", f.id, f.name, f.id, dim);
  json* scenario = nullptr;
  for (auto& s : meta["scenarios"]) {
    if (s["dimension"] == dim) scenario = &s;
  }
  if (!scenario) {
    meta["scenarios"].push_back({{"dimension", dim}, {"path", dat}, {"runs", json::array()}});
    scenario = &meta["scenarios"].back();
  }
  std::string& text = files.dats[key][dim];
  for (const RunRecord* r : data.runs_of(c.index)) {
    if (r->status != "ok" || !std::isfinite(r->value)) continue;
    double final_y = NAN;
    text += dat_block(data, *r, c, final_y);
    (*scenario)["runs"].push_back({{"instance", 1},
                                   {"evals", r->evaluations},
                                   {"best",
                                    {{"evals", r->evaluations},
                                     {"y", std::isfinite(final_y) ? json(final_y) : json(nullptr)},
                                     {"x", r->recommendation}}},
                                   {"assessed_value", r->value}});
  }
}

}  // namespace

std::vector<fs::path> export_iohprofiler(const ResultsData& data, const fs::path& out) {
  const std::vector<Function> functions = ioh_functions(data);
  IohFiles contents;
  std::map<std::string, std::string> folder_of;  // optimizer label -> folder
  std::map<std::string, int> folder_uses;
  for (const auto& c : data.cells) {
    if (!folder_of.count(c.optimizer)) {
      std::string folder = detail::slug(c.optimizer);
      if (const int k = folder_uses[folder]++; k > 0) folder += fmt::format("_{}", k + 1);
      folder_of[c.optimizer] = folder;
    }
    add_cell(data, c, function_of(functions, c), folder_of[c.optimizer], contents);
  }
  std::vector<fs::path> files;
  for (const auto& [key, meta] : contents.metas) {
    const auto& [folder, id] = key;
    const fs::path json_file =
        fs::path(folder) / fmt::format("IOHprofiler_f{}_{}.json", id, meta["function_name"].get<std::string>());
    write_file_atomically(out / json_file, meta.dump(1, '\t') + "\n");
    files.push_back(json_file);
    for (const auto& [dim, text] : contents.dats[key]) {
      const fs::path dat = fs::path(folder) / fmt::format("data_f{}_{}/IOHprofiler_f{}_DIM{}.dat", id,
                                                          meta["function_name"].get<std::string>(), id, dim);
      write_file_atomically(out / dat, text);
      files.push_back(dat);
    }
  }
  return files;
}

}  // namespace noisebench::reports
