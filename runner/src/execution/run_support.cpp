// Shards, the run list, the manifest, default parallelism, recording a finished run.
#include "execution/run_support.hpp"

#include <noisebench/error.hpp>
#include <noisebench/version.hpp>

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <thread>

namespace fs = std::filesystem;

namespace noisebench::cli {

namespace {

bool parse_int(std::string_view s, int& v) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

std::string hostname() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

Shard parse_shard(const std::string& text) {
  Shard s;
  if (text.empty()) return s;
  const auto slash = text.find('/');
  const bool ok = slash != std::string::npos && parse_int(std::string_view(text).substr(0, slash), s.index) &&
                  parse_int(std::string_view(text).substr(slash + 1), s.count) && s.count >= 1 && s.index >= 1 &&
                  s.index <= s.count;
  if (!ok) {
    throw ConfigError(fmt::format("run: --shard must be K/N with 1 <= K <= N (shards count from 1, e.g. 2/8), got {}",
                                  text.empty() ? "nothing" : text));
  }
  return s;
}

std::vector<Task> plan_runs(const Matrix& matrix, const ResultsStore& store, const Shard& shard) {
  std::vector<Task> todo;
  std::size_t i = 0;
  for (const auto& c : matrix.cells) {
    for (int r = 0; r < matrix.runs; ++r, ++i) {
      if (i % static_cast<std::size_t>(shard.count) != static_cast<std::size_t>(shard.index - 1)) continue;
      if (!store.has(c.index, r)) todo.emplace_back(&c, r);
    }
  }
  return todo;
}

std::unique_ptr<ResultsStore> open_store(const RunOptions& options, const Matrix& matrix,
                                         const nlohmann::json& manifest) {
  auto store = std::make_unique<ResultsStore>(output_dir(options, matrix), matrix, options.resume, manifest);
  for (const auto& n : store->notices()) std::cerr << "noisebench: " << n << "\n";
  return store;
}

void test_hold(std::size_t recorded) {
  static const std::pair<std::size_t, std::string> hold = [] {
    const char* env = std::getenv("NOISEBENCH_TEST_HOLD");
    if (env == nullptr) return std::pair<std::size_t, std::string>{0, ""};
    const std::string s(env);
    const auto colon = s.find(':');
    std::size_t n = 0;
    if (colon == std::string::npos || std::from_chars(s.data(), s.data() + colon, n).ec != std::errc()) {
      return std::pair<std::size_t, std::string>{0, ""};
    }
    return std::pair<std::size_t, std::string>{n, s.substr(colon + 1)};
  }();
  if (hold.second.empty() || recorded != hold.first) return;
  { std::ofstream(hold.second) << ::getpid() << "\n"; }
  std::error_code ec;
  while (fs::exists(hold.second, ec)) std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

fs::path output_dir(const RunOptions& options, const Matrix& matrix) {
  return options.out.empty() ? fs::path("results") / matrix.name : fs::path(options.out);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json make_manifest(const Registry& reg, const Globals& g) {
  nlohmann::json plugins = nlohmann::json::object();
  for (const auto* c : reg.components()) {
    plugins[c->name] = {{"kind", to_string(c->kind)},
                        {"version", c->version},
                        {"library", c->library.filename().string()},
                        {"sdk_version", c->library_sdk_version}};
  }
  return {{"noisebench_version", kSdkVersion},
          {"abi_version", kAbiVersion},
          {"git_commit", NOISEBENCH_GIT_COMMIT},
          {"build_type", NOISEBENCH_BUILD_TYPE},
          {"host", hostname()},
          {"start_time", utc_now()},
          {"command", g.argv},
          {"plugins", plugins}};
}

int default_jobs(int processes) {
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, processes));
}

void record_output(ResultsStore& store, RunOutput& output, Progress& progress) {
  // The trace first: once the line is in runs.jsonl the run counts, and its
  // trace must then be there. A trace without a line is rewritten on resume.
  if (!output.trace_csv.empty()) {
    output.record.trace = store.write_trace(output.record.cell, output.record.run, output.trace_csv);
  }
  store.append(output.record);
  progress.done(output.record.status, output.record.evaluations);
  static std::size_t recorded = 0;  // the one driving thread records
  test_hold(++recorded);
}

}  // namespace noisebench::cli
