// noisebench merge DIR... --out DIR: one results store from several stores of
// the same matrix, typically the shards of a job array (`run --shard K/N`).
//
// The stores must hold the same matrix and the same cells (the same plugin
// defaults), else the merge is refused. Runs are streamed line by line, the
// first copy of each (cell, run) kept in the order the stores are given, and
// each kept run's trace copied. The lines are copied byte for byte. The
// result is a store like any other: `run --resume` accepts it and runs what
// is still missing.
#include "commands/merge.hpp"
#include "commands/commands.hpp"
#include "execution/run_support.hpp"

#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>

#include <fmt/format.h>

#include <functional>
#include <iostream>
#include <map>

namespace fs = std::filesystem;
using nlohmann::json;

namespace noisebench::cli {

namespace {

/// A string field of a manifest, "" when absent or not a string.
std::string text_field(const json& manifest, const char* key) {
  if (!manifest.is_object() || !manifest.contains(key) || !manifest.at(key).is_string()) return "";
  return manifest.at(key).get<std::string>();
}

/// What the stores to merge must share: one matrix.json and one cells.json.
struct Shared {
  json matrix, cells;
};

Shared read_shared(const std::vector<fs::path>& dirs) {
  Shared s;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const fs::path& d = dirs[i];
    if (!ResultsStore::complete(d)) {
      throw ConfigError(fmt::format("merge: {}: not a results directory (needs {} and {})", d.string(),
                                    store_part_name(StorePart::matrix), store_part_name(StorePart::runs)));
    }
    const json m = ResultsStore::read_document(d, StorePart::matrix);
    // Required, and of the shape every reader of the merged store relies on.
    const json c = ResultsStore::read_cells(d);
    if (i == 0) {
      s.matrix = m;
      s.cells = c;
    } else if (m != s.matrix) {
      throw ConfigError(
          fmt::format("merge: {}: holds results of another matrix than {}; only stores of one matrix "
                      "can be merged",
                      d.string(), dirs[0].string()));
    } else if (c != s.cells) {
      throw ConfigError(
          fmt::format("merge: {}: its {} differs from {}'s (other plugin versions or "
                      "defaults); merge stores run with the same plugins",
                      d.string(), store_part_name(StorePart::cells), dirs[0].string()));
    }
  }
  return s;
}

/// One store's runs, read and checked before anything is written.
struct Input {
  StoreText text;
  /// What is wrong with each valid line's trace (nullopt: sound or none).
  std::vector<std::optional<std::string>> damaged;
};

/// Every store's runs and traces read and checked before anything is
/// written: bad lines and damaged traces are refused unless `skip_bad`; the
/// number of bad lines skipped.
std::size_t read_runs_of(const std::vector<fs::path>& dirs, bool skip_bad, std::vector<Input>& inputs) {
  std::size_t skipped = 0;
  inputs.resize(dirs.size());
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    inputs[i].text = ResultsStore::read_text(dirs[i], StoreLayout::read(dirs[i]));
    const StoreContents& c = inputs[i].text.contents;
    if (!c.bad.empty() && !skip_bad) {
      throw ConfigError(fmt::format("merge: {}; pass --skip-bad to merge without them",
                                    ResultsStore::describe_bad(store_path(dirs[i], StorePart::runs), c)));
    }
    skipped += c.bad.size();
    // A trace that report and export would refuse is refused here, not
    // copied into a store that then cannot be read.
    inputs[i].damaged = ResultsStore::damaged_traces(dirs[i], c.runs);
    for (std::size_t k = 0; k < c.runs.size(); ++k) {
      if (!inputs[i].damaged[k]) continue;
      if (!skip_bad) {
        throw ConfigError(
            fmt::format("merge: {}: {} (the trace of cell {} run {}); pass --skip-bad to merge the "
                        "runs without those traces",
                        ResultsStore::trace_path(dirs[i], c.runs[k]).string(), *inputs[i].damaged[k], c.runs[k].cell,
                        c.runs[k].run));
      }
    }
  }
  return skipped;
}

/// The runs kept so far: the first copy of each (cell, run).
struct Kept {
  std::uint64_t digest;  // of the line without timing fields: tells a conflict from a copy
  std::size_t source;
};

struct Tally {
  std::map<std::pair<std::size_t, int>, Kept> kept;
  std::size_t duplicates = 0, conflicts = 0, missing_traces = 0, dropped_traces = 0;
  json sources = json::array();
};

/// Streams the valid lines of store `i` into `writer`, byte for byte, with
/// their traces; a line whose trace is damaged (merged with --skip-bad)
/// goes without it.
void merge_one(const std::vector<fs::path>& dirs, std::size_t i, const Input& input, StoreWriter& writer, Tally& t) {
  std::size_t lines = 0;
  for (const std::string_view line : input.text.valid_lines()) {
    json j = json::parse(line);
    const bool damaged = input.damaged[lines].has_value();
    ++lines;
    const std::pair<std::size_t, int> key{j.at("cell").get<std::size_t>(), j.at("run").get<int>()};
    for (const auto& f : timing_fields()) j.erase(f);
    const std::uint64_t digest = std::hash<std::string>{}(j.dump());
    const auto [it, fresh] = t.kept.try_emplace(key, Kept{digest, i});
    if (!fresh) {
      ++t.duplicates;
      if (it->second.digest != digest && ++t.conflicts <= 5) {
        std::cerr << fmt::format("merge: warning: cell {} run {} differs between {} and {}; keeping the first\n",
                                 key.first, key.second, dirs[it->second.source].string(), dirs[i].string());
      }
      continue;
    }
    if (damaged) {
      json without = json::parse(line);
      without["trace"] = "";
      writer.add_line(without.dump());
      ++t.dropped_traces;
      continue;
    }
    writer.add_line(line);
    const std::string trace = j.value("trace", std::string());
    if (!trace.empty() && !writer.copy_trace(dirs[i], trace)) ++t.missing_traces;
  }
  const json manifest = ResultsStore::read_document(dirs[i], StorePart::manifest);
  t.sources.push_back({{"dir", fs::absolute(dirs[i]).lexically_normal().string()},
                       {"runs", lines},
                       {"host", text_field(manifest, "host")},
                       {"start_time", text_field(manifest, "start_time")},
                       {"shard", text_field(manifest, "shard")}});
}

/// The first store's manifest (versions, plugins, commit) plus where the runs came from.
json merged_manifest(const fs::path& first, const Tally& t, const Globals& g) {
  json manifest = ResultsStore::read_document(first, StorePart::manifest);
  if (!manifest.is_object()) manifest = json::object();
  manifest.erase("shard");
  manifest["merged_from"] = t.sources;
  manifest["merge_time"] = utc_now();
  manifest["merge_command"] = g.argv;
  return manifest;
}

void print_outcome(const std::vector<fs::path>& dirs, const fs::path& out, const json& cells, std::size_t skipped,
                   const Tally& t, const Globals& g) {
  if (skipped > 0) {
    std::cerr << fmt::format(
        "merge: warning: skipped {} bad lines (--skip-bad); the merged store holds only valid "
        "records\n",
        skipped);
  }
  if (t.dropped_traces > 0) {
    std::cerr << fmt::format(
        "merge: warning: {} run{} merged without {} damaged trace{} (--skip-bad); the records are kept\n",
        t.dropped_traces, t.dropped_traces == 1 ? "" : "s", t.dropped_traces == 1 ? "its" : "their",
        t.dropped_traces == 1 ? "" : "s");
  }
  if (t.missing_traces > 0) {
    std::cerr << fmt::format("merge: warning: {} recorded traces were missing from their stores\n", t.missing_traces);
  }
  if (t.conflicts > 0) {
    std::cerr << fmt::format(
        "merge: warning: {} runs differ between stores (same seeds should give the same "
        "values: were the stores made by different builds?)\n",
        t.conflicts);
  }
  if (g.quiet) return;
  std::size_t total = 0;
  if (cells.is_object()) total = cells.at("cells").size() * cells.at("runs").get<std::size_t>();
  std::cerr << fmt::format("merged {} runs from {} stores into {} ({} duplicates dropped)", t.kept.size(), dirs.size(),
                           out.string(), t.duplicates);
  if (total > 0) std::cerr << fmt::format("; {} of the matrix's {} runs", t.kept.size(), total);
  std::cerr << "\n";
  if (total > t.kept.size()) {
    std::cerr << fmt::format("the missing runs: noisebench run MATRIX --out {} --resume\n", out.string());
  }
}

/// Removes what a failed merge wrote into the directory it created, while
/// it still holds the directory's lock (so nothing else wrote there): every
/// entry but the lock file.
void remove_written(const fs::path& dir) {
  std::error_code ec;
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename() != store_part_name(StorePart::lock)) entries.push_back(e.path());
  }
  for (const auto& e : entries) fs::remove_all(e, ec);
}

/// Removes `dir` when it holds nothing but the lock a failed merge left.
void remove_if_only_the_lock(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename() != store_part_name(StorePart::lock)) return;
  }
  if (!ec) fs::remove_all(dir, ec);
}

/// Every input into `writer`'s store.
void merge_into(StoreWriter& writer, const std::vector<std::string>& inputs, const fs::path& out, bool skip_bad,
                const Globals& g) {
  const std::vector<fs::path> dirs(inputs.begin(), inputs.end());
  const Shared shared = read_shared(dirs);
  writer.refuse_links();
  std::vector<Input> read;
  const std::size_t skipped = read_runs_of(dirs, skip_bad, read);
  // Every manifest is read again below, once writing has begun: a damaged
  // one is refused now, before anything is written.
  for (const auto& dir : dirs) ResultsStore::read_document(dir, StorePart::manifest);
  writer.begin();
  Tally tally;
  for (std::size_t i = 0; i < dirs.size(); ++i) merge_one(dirs, i, read[i], writer, tally);
  writer.finish(shared.matrix, shared.cells, merged_manifest(dirs[0], tally, g));
  print_outcome(dirs, out, shared.cells, skipped, tally, g);
}

void write_merged(const std::vector<std::string>& inputs, const fs::path& out, bool skip_bad, const Globals& g,
                  bool created) {
  StoreWriter writer(out, "merge");
  try {
    merge_into(writer, inputs, out, skip_bad, g);
  } catch (...) {
    if (created) remove_written(out);
    throw;
  }
}

void merge_stores(const std::vector<std::string>& inputs, const fs::path& out, bool skip_bad, const Globals& g) {
  // A merge that fails (another matrix, a missing input, not a store, a
  // damaged file) leaves no output directory behind that it created.
  std::error_code ec;
  const bool existed = fs::exists(out, ec);
  try {
    write_merged(inputs, out, skip_bad, g, !existed);
  } catch (...) {
    if (!existed) remove_if_only_the_lock(out);
    throw;
  }
}

}  // namespace

int merge_command(const MergeOptions& o, const Globals& g) {
  merge_stores(o.inputs, o.out, o.skip_bad, g);
  return kExitOk;
}

}  // namespace noisebench::cli
