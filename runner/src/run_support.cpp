// Shards, the run list, default parallelism, recording a finished run.
#include "run_support.hpp"

#include <noisebench/error.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <thread>

namespace fs = std::filesystem;

namespace noisebench::cli {

namespace {

bool parse_int(std::string_view s, int& v) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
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

fs::path output_dir(const RunOptions& options, const Matrix& matrix) {
  return options.out.empty() ? fs::path("results") / matrix.name : fs::path(options.out);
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
  progress.done(output.record.status == "ok", output.record.evaluations);
}

}  // namespace noisebench::cli
