#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>

#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace noisebench {

namespace {

// JSON has no NaN: store non-finite numbers as null and read them back as NaN.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number_of(const json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return std::numeric_limits<double>::quiet_NaN();
  return j.at(key).get<double>();
}

void write_file_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(fmt::format("{}: cannot write: {}", tmp.string(), std::strerror(errno)));
    out << text;
    out.flush();
    if (!out) throw Error(fmt::format("{}: write failed", tmp.string()));
  }
  fs::rename(tmp, path);
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

json RunRecord::to_json() const {
  json j{{"cell", cell},
         {"problem", problem},
         {"noise", noise},
         {"optimizer", optimizer},
         {"run", run},
         {"seed", seed},
         {"status", status},
         {"evaluations", evaluations},
         {"budget", budget},
         {"iterations", iterations},
         {"value", number(value)},
         {"believed", number(believed)},
         {"population_mean", population_mean ? number(*population_mean) : json(nullptr)},
         {"recommendation", recommendation},
         {"assessment", assessment},
         {"trace", trace},
         {"wall_s", wall_s}};
  if (!error.empty()) j["error"] = error;
  if (!message.empty()) j["message"] = message;
  return j;
}

RunRecord RunRecord::from_json(const json& j) {
  RunRecord r;
  r.cell = j.at("cell").get<std::size_t>();
  r.problem = j.value("problem", "");
  r.noise = j.value("noise", "");
  r.optimizer = j.value("optimizer", "");
  r.run = j.at("run").get<int>();
  r.seed = j.value("seed", std::uint64_t{0});
  r.status = j.value("status", "ok");
  r.evaluations = j.value("evaluations", std::int64_t{0});
  r.budget = j.value("budget", std::int64_t{0});
  r.iterations = j.value("iterations", std::int64_t{0});
  r.value = number_of(j, "value");
  r.believed = number_of(j, "believed");
  if (j.contains("population_mean") && !j.at("population_mean").is_null()) {
    r.population_mean = j.at("population_mean").get<double>();
  }
  if (j.contains("recommendation") && j.at("recommendation").is_array()) {
    for (const auto& v : j.at("recommendation")) r.recommendation.push_back(v.is_null() ? NAN : v.get<double>());
  }
  r.assessment = j.value("assessment", "");
  r.trace = j.value("trace", "");
  r.wall_s = j.value("wall_s", 0.0);
  r.error = j.value("error", "");
  r.message = j.value("message", "");
  return r;
}

bool ResultsStore::exists(const fs::path& dir) {
  return fs::exists(dir / "runs.jsonl") || fs::exists(dir / "matrix.json");
}

ResultsStore::ResultsStore(const fs::path& dir, const Matrix& matrix, bool resume, const json& manifest)
    : dir_(dir) {
  const bool present = exists(dir);
  if (present && !resume) {
    throw ConfigError(fmt::format("{}: output directory already holds results; pass --resume to continue them or "
                                  "choose another --out",
                                  dir.string()));
  }
  fs::create_directories(dir / "traces");
  if (present) {
    const fs::path stored = dir / "matrix.json";
    if (fs::exists(stored)) {
      json old;
      try {
        old = json::parse(read_file(stored));
      } catch (const std::exception&) {
        throw ConfigError(fmt::format("{}: stored matrix.json is unreadable; cannot resume", stored.string()));
      }
      if (old != matrix.source) {
        throw ConfigError(fmt::format("{}: --resume refused: the stored matrix differs from the one given; resume "
                                      "with the same matrix or choose another --out",
                                      stored.string()));
      }
    }
    // Keep only whole lines: a run killed mid-write leaves a torn last line.
    const fs::path runs = dir / "runs.jsonl";
    if (fs::exists(runs)) {
      const std::string text = read_file(runs);
      std::size_t keep = 0;
      std::size_t start = 0;
      while (start < text.size()) {
        const std::size_t nl = text.find('\n', start);
        if (nl == std::string::npos) break;
        try {
          const auto j = json::parse(text.substr(start, nl - start));
          done_.emplace(j.at("cell").get<std::size_t>(), j.at("run").get<int>());
        } catch (const std::exception&) {
          break;  // a damaged line: everything from here on is re-run
        }
        keep = nl + 1;
        start = nl + 1;
      }
      if (keep < text.size()) fs::resize_file(runs, keep);
    }
  }
  if (!fs::exists(dir / "matrix.json")) write_file_atomically(dir / "matrix.json", matrix.source.dump(2) + "\n");
  json cells = json::array();
  for (const auto& c : matrix.cells) {
    json layers = json::array();
    for (const auto& l : c.noise.layers) layers.push_back({{"plugin", l.plugin}, {"label", l.label}, {"params", l.params}, {"swept", l.swept}});
    cells.push_back({{"cell", c.index},
                     {"key", c.key},
                     {"budget", c.budget},
                     {"problem", {{"plugin", c.problem.plugin}, {"label", c.problem.label}, {"params", c.problem.params}, {"swept", c.problem.swept}}},
                     {"noise", {{"label", c.noise.label}, {"layers", layers}}},
                     {"optimizer", {{"plugin", c.optimizer.plugin}, {"label", c.optimizer.label}, {"params", c.optimizer.params}, {"swept", c.optimizer.swept}}}});
  }
  write_file_atomically(dir / "cells.json", json{{"runs", matrix.runs}, {"cells", cells}}.dump(1) + "\n");
  if (!present || !fs::exists(dir / "manifest.json")) {
    write_file_atomically(dir / "manifest.json", manifest.dump(2) + "\n");
  }
  fd_ = ::open((dir / "runs.jsonl").c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw Error(fmt::format("{}: cannot open for appending: {}", (dir / "runs.jsonl").string(), std::strerror(errno)));
  }
}

ResultsStore::~ResultsStore() {
  if (fd_ >= 0) ::close(fd_);
}

bool ResultsStore::has(std::size_t cell, int run) const {
  std::lock_guard lock(mutex_);
  return done_.count({cell, run}) != 0;
}

std::size_t ResultsStore::size() const {
  std::lock_guard lock(mutex_);
  return done_.size();
}

void ResultsStore::append(const RunRecord& record) {
  const std::string line = record.to_json().dump() + "\n";
  std::lock_guard lock(mutex_);
  if (done_.count({record.cell, record.run}) != 0) return;
  // One write call per line (O_APPEND), then fsync: the line is whole on disk
  // before the run counts as done.
  std::size_t written = 0;
  while (written < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + written, line.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw Error(fmt::format("{}: write failed: {}", (dir_ / "runs.jsonl").string(), std::strerror(errno)));
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd_) != 0) {
    throw Error(fmt::format("{}: fsync failed: {}", (dir_ / "runs.jsonl").string(), std::strerror(errno)));
  }
  done_.emplace(record.cell, record.run);
}

std::string ResultsStore::write_trace(std::size_t cell, int run, const std::string& csv) const {
  const std::string rel = fmt::format("traces/c{:04d}_r{:04d}.csv", cell, run);
  write_file_atomically(dir_ / rel, csv);
  return rel;
}

std::vector<RunRecord> ResultsStore::read_runs(const fs::path& dir) {
  std::vector<RunRecord> out;
  std::ifstream in(dir / "runs.jsonl");
  if (!in) throw ConfigError(fmt::format("{}: no runs.jsonl: not a results directory", dir.string()));
  std::string line;
  std::set<std::pair<std::size_t, int>> seen;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      auto r = RunRecord::from_json(json::parse(line));
      if (seen.emplace(r.cell, r.run).second) out.push_back(std::move(r));
    } catch (const std::exception&) {
      break;  // a torn last line
    }
  }
  std::sort(out.begin(), out.end(), [](const RunRecord& a, const RunRecord& b) {
    return std::tie(a.cell, a.run) < std::tie(b.cell, b.run);
  });
  return out;
}

}  // namespace noisebench
