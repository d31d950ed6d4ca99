// Reading a results directory back (layout in core/include/noisebench/results.hpp).
#include <noisebench/error.hpp>
#include <noisebench/reports/dataset.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>

namespace fs = std::filesystem;
using nlohmann::json;

namespace noisebench::reports {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

json read_optional_json(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return nullptr;
  try {
    return json::parse(slurp(file));
  } catch (const std::exception&) {
    return nullptr;
  }
}

/// A JSON part of the store, null when absent or unreadable.
json read_optional_part(const fs::path& dir, StorePart part) {
  std::error_code ec;
  if (!fs::is_regular_file(store_path(dir, part), ec)) return nullptr;
  try {
    return ResultsStore::read_document(dir, part);
  } catch (const std::exception&) {
    return nullptr;
  }
}

void add_swept(CellInfo& c, const std::string& role, const json& swept) {
  if (!swept.is_object()) return;
  for (const auto& [k, v] : swept.items()) {
    std::string key = role;
    key += '.';
    key += k;
    c.swept[key] = v;
  }
}

double parse_number(std::string_view s) {
  if (s.empty()) return kNaN;
  double v = kNaN;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  // "nan", "inf" spelled oddly, out of range or garbage: treat as missing.
  return ec == std::errc() && end == s.data() + s.size() ? v : kNaN;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char ch : line) {
    if (ch == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (ch != '\r') {
      cur += ch;
    }
  }
  out.push_back(cur);
  return out;
}

std::vector<std::pair<double, double>> parse_points(const json& j) {
  std::vector<std::pair<double, double>> pts;
  if (j.is_array()) {
    for (const auto& p : j) pts.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
  } else if (j.is_object() && j.contains("x") && j.contains("y")) {
    const auto& xs = j.at("x");
    const auto& ys = j.at("y");
    const std::size_t n = std::min(xs.size(), ys.size());
    for (std::size_t i = 0; i < n; ++i) pts.emplace_back(xs[i].get<double>(), ys[i].get<double>());
  }
  return pts;
}

/// A disc obstacle {"x", "y", "radius"|"r"} as a 32-gon, so that it draws like the others.
std::vector<std::pair<double, double>> disc(double x, double y, double r) {
  std::vector<std::pair<double, double>> pts;
  for (int i = 0; i <= 32; ++i) {
    const double a = 2 * M_PI * i / 32;
    pts.emplace_back(x + r * std::cos(a), y + r * std::sin(a));
  }
  return pts;
}

void find_extras(ResultsData& d) {
  std::error_code ec;
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(d.dir, fs::directory_options::skip_permission_denied, ec);
       it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const fs::path rel = fs::relative(it->path(), d.dir, ec);
    const std::string first = rel.begin() != rel.end() ? rel.begin()->string() : std::string();
    // A report or an export written into the store is output, not input.
    if (it->is_directory() && (first == "report" || first.rfind("export", 0) == 0 || ResultsStore::is_part(rel))) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && it->path().extension() == ".json") files.push_back(rel);
  }
  std::sort(files.begin(), files.end());
  for (const auto& rel : files) {
    const std::string name = rel.filename().string();
    if (ResultsStore::is_part(rel)) continue;
    const bool trajectory_name = name.size() > 16 && name.ends_with(".trajectory.json");
    const bool in_trajectories = rel.begin()->string() == "trajectories";
    const json doc = read_optional_json(d.dir / rel);
    if (doc.is_null()) {
      if (trajectory_name || in_trajectories)
        d.notes.push_back(fmt::format("{}: not valid JSON, skipped", rel.string()));
      continue;
    }
    if (doc.is_object() && doc.contains("benchmarks") && doc["benchmarks"].is_array() && doc.contains("context")) {
      d.benchmarks.push_back({rel, doc});
    } else if (trajectory_name || in_trajectories) {
      try {
        Trajectory t = parse_trajectory(doc);
        t.file = rel;
        d.trajectories.push_back(std::move(t));
      } catch (const std::exception& e) {
        d.notes.push_back(fmt::format("{}: not a trajectory file ({}), skipped", rel.string(), e.what()));
      }
    }
  }
}

}  // namespace

std::vector<TracePoint> parse_trace(const std::string& csv) {
  std::vector<TracePoint> out;
  const std::string_view text(csv);
  std::size_t pos = 0;
  auto next_line = [&](std::string_view& line) {
    if (pos >= text.size()) return false;
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    line = text.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    return true;
  };
  std::string_view line;
  if (!next_line(line)) return out;
  const auto header = split_csv_line(std::string(line));
  auto col = [&](const char* name) -> int {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int ci = col("iteration"), ce = col("evaluations"), ct = col("true_value"), cb = col("believed"),
            cp = col("population_mean"), cx = col("positions_mean");
  std::vector<std::string_view> f;
  out.reserve(text.size() / 48);
  while (next_line(line)) {
    if (line.empty()) continue;
    f.clear();
    for (std::size_t a = 0;;) {
      const std::size_t b = line.find(',', a);
      if (b == std::string_view::npos) {
        f.push_back(line.substr(a));
        break;
      }
      f.push_back(line.substr(a, b - a));
      a = b + 1;
    }
    auto field = [&](int c) { return c >= 0 && c < static_cast<int>(f.size()) ? parse_number(f[c]) : kNaN; };
    TracePoint p;
    const double it = field(ci), ev = field(ce);
    // In range of the integers (ResultsStore::check_trace refuses others).
    const auto whole = [](double v) { return std::isfinite(v) && v >= 0 && v < 0x1p63; };
    p.iteration = whole(it) ? static_cast<std::int64_t>(it) : static_cast<std::int64_t>(out.size());
    p.evaluations = whole(ev) ? static_cast<std::int64_t>(ev) : 0;
    p.true_value = field(ct);
    p.believed = field(cb);
    p.population_mean = field(cp);
    p.positions_mean = field(cx);
    out.push_back(p);
  }
  return out;
}

Trajectory parse_trajectory(const json& doc) {
  Trajectory t;
  if (!doc.is_object()) throw std::runtime_error("top level must be an object");
  if (doc.contains("arena")) {
    const json& a = doc.at("arena");
    if (a.is_array())
      t.arena = parse_points(a);
    else if (a.contains("polygon"))
      t.arena = parse_points(a.at("polygon"));
    else if (a.contains("vertices"))
      t.arena = parse_points(a.at("vertices"));
    else if (a.contains("walls")) {
      // docs/khepera.md: walls [[ax, ay, bx, by], ...] in order around the arena.
      for (const auto& w : a.at("walls")) t.arena.emplace_back(w.at(0).get<double>(), w.at(1).get<double>());
    }
  }
  if (doc.contains("obstacles")) {
    for (const auto& o : doc.at("obstacles")) {
      if (o.is_object() && o.contains("polygon")) {
        t.obstacles.push_back(parse_points(o.at("polygon")));
      } else if (o.is_object() && (o.contains("radius") || o.contains("r"))) {
        const double r = o.contains("radius") ? o.at("radius").get<double>() : o.at("r").get<double>();
        t.obstacles.push_back(disc(o.at("x").get<double>(), o.at("y").get<double>(), r));
      } else {
        t.obstacles.push_back(parse_points(o));
      }
    }
  }
  if (!doc.contains("robots") || !doc.at("robots").is_array()) throw std::runtime_error("no \"robots\" array");
  t.metres = doc.value("format", "") == "noisebench-khepera-trajectory";
  for (const auto& r : doc.at("robots")) {
    if (r.is_object() && r.contains("path"))
      t.robots.push_back(parse_points(r.at("path")));
    else
      t.robots.push_back(parse_points(r));
    t.roles.push_back(r.is_object() && r.contains("role") && r["role"].is_string() ? r["role"].get<std::string>() : "");
    t.motion.push_back(motion_of(r, t.robots.back()));
  }
  if (t.robots.empty()) throw std::runtime_error("\"robots\" is empty");
  return t;
}

Motion motion_of(const json& robot, const std::vector<std::pair<double, double>>& path) {
  Motion m;
  for (std::size_t i = 1; i < path.size(); ++i)
    m.path += std::hypot(path[i].first - path[i - 1].first, path[i].second - path[i - 1].second);
  if (!robot.is_object()) return m;
  if (robot.contains("wheel_speeds")) {
    m.forward_steps = m.backward_steps = m.reversals = 0;
    int last = 0;  // the sign of the last step that moved
    for (const auto& w : robot.at("wheel_speeds")) {
      const double sum = w.at(0).get<double>() + w.at(1).get<double>();
      const int sign = sum > 0 ? 1 : sum < 0 ? -1 : 0;
      if (sign == 0) continue;
      (sign > 0 ? m.forward_steps : m.backward_steps) += 1;
      if (last != 0 && sign != last) ++m.reversals;
      last = sign;
    }
  }
  if (robot.contains("heading")) {
    const auto& h = robot.at("heading");
    m.turn = 0;
    for (std::size_t i = 1; i < h.size(); ++i)
      m.turn += std::abs(std::remainder(h[i].get<double>() - h[i - 1].get<double>(), 2 * M_PI));
  }
  return m;
}

std::vector<const RunRecord*> ResultsData::runs_of(std::size_t cell) const {
  std::vector<const RunRecord*> out;
  for (const auto& r : runs) {
    if (r.cell == cell) out.push_back(&r);
  }
  return out;
}

std::vector<TracePoint> ResultsData::trace(const RunRecord& run) const {
  const auto csv = ResultsStore::read_trace(dir, run);
  return csv ? parse_trace(*csv) : std::vector<TracePoint>{};
}

namespace {

/// One cell of cells.json, before its problem's facts are known.
CellInfo cell_info(const json& c) {
  CellInfo ci;
  ci.index = c.at("cell").get<std::size_t>();
  ci.problem = c.at("problem").at("label").get<std::string>();
  ci.noise = c.at("noise").at("label").get<std::string>();
  ci.optimizer = c.at("optimizer").at("label").get<std::string>();
  ci.problem_plugin = c.at("problem").value("plugin", "");
  ci.optimizer_plugin = c.at("optimizer").value("plugin", "");
  ci.problem_params = c.at("problem").value("params", json::object());
  ci.optimizer_params = c.at("optimizer").value("params", json::object());
  ci.budget = c.value("budget", std::int64_t{0});
  add_swept(ci, "problem", c.at("problem").value("swept", json::object()));
  const json layers = c.at("noise").value("layers", json::array());
  for (const auto& l : layers) {
    // One layer: "noise.sigma"; a stack: "noise.<plugin>.sigma" to keep the layers apart.
    add_swept(ci, layers.size() > 1 ? "noise." + l.value("plugin", std::string("layer")) : "noise",
              l.value("swept", json::object()));
  }
  add_swept(ci, "optimizer", c.at("optimizer").value("swept", json::object()));
  if (ci.problem_params.contains("dimension") && ci.problem_params["dimension"].is_number_integer()) {
    ci.dimension = ci.problem_params["dimension"].get<int>();
  }
  return ci;
}

/// Learns each problem's sense, dimension and optimum by instantiating it once
/// (per plugin and parameters); the problems that could not be are named in `unavailable`.
class ProblemFacts {
 public:
  explicit ProblemFacts(const Registry* registry) : registry_(registry) {}

  void fill(CellInfo& ci) {
    const std::string key = ci.problem_plugin + "\n" + ci.problem_params.dump();
    if (auto it = known_.find(key); it != known_.end()) {
      apply(ci, it->second);
    } else if (registry_ && registry_->find(ci.problem_plugin)) {
      try {
        // Resolved again against the schema: a stored parameter out of its range
        // is refused before the plugin sees it (cells.json may have been edited).
        const auto p = registry_->make_problem(ci.problem_plugin, ci.problem_params);
        const ProblemInfo info = p->info();
        apply(ci, info);
        known_[key] = info;
      } catch (const std::exception& e) {
        unavailable_.push_back(fmt::format("{} ({})", ci.problem, e.what()));
      }
    } else {
      unavailable_.push_back(ci.problem + " (plugin " + ci.problem_plugin + " not loaded)");
    }
  }

  /// One note per problem whose sense is unknown.
  void add_notes(std::vector<std::string>& notes) {
    std::sort(unavailable_.begin(), unavailable_.end());
    unavailable_.erase(std::unique(unavailable_.begin(), unavailable_.end()), unavailable_.end());
    for (const auto& u : unavailable_) notes.push_back("sense of problem " + u + " unknown: taken as minimised");
  }

 private:
  static void apply(CellInfo& ci, const ProblemInfo& info) {
    ci.sense = info.sense;
    ci.dimension = info.dimension;
    ci.optimum = info.optimum;
    ci.has_true_value = info.has_true_value;
    ci.sense_known = true;
  }

  const Registry* registry_;
  std::map<std::string, ProblemInfo> known_;  // plugin + params -> the problem's facts
  std::vector<std::string> unavailable_;
};

}  // namespace

ResultsData load_results(const fs::path& dir, const Registry* registry, bool skip_bad) {
  ResultsData d;
  d.dir = dir;
  // Missing, malformed, or not the store's cells: the reason, in one line.
  const json cells = ResultsStore::read_cells(dir);
  d.matrix = read_optional_part(dir, StorePart::matrix);
  d.manifest = read_optional_part(dir, StorePart::manifest);
  d.runs_expected = cells.value("runs", 0);
  ProblemFacts facts(registry);
  for (const auto& c : cells.at("cells")) {
    CellInfo ci = cell_info(c);
    facts.fill(ci);
    d.cells.push_back(std::move(ci));
  }
  std::sort(d.cells.begin(), d.cells.end(), [](const CellInfo& a, const CellInfo& b) { return a.index < b.index; });
  facts.add_notes(d.notes);
  d.runs = ResultsStore::read_runs(dir, {skip_bad, &d.notes, true});
  find_extras(d);
  return d;
}

}  // namespace noisebench::reports
