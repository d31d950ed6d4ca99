// noisebench merge DIR... --out DIR: one results store from several stores of
// the same matrix, typically the shards of a job array (`run --shard K/N`).
//
// The stores must hold the same matrix.json and cells.json (the same plugin
// defaults), else the merge is refused. Runs are streamed line by line, the
// first copy of each (cell, run) kept in the order the stores are given, and
// each kept run's trace copied. The lines are copied byte for byte. The
// result is a store like any other: `run --resume` accepts it and runs what
// is still missing.
#include "commands.hpp"
#include "run_support.hpp"

#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>

#include <fmt/format.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>

namespace fs = std::filesystem;
using nlohmann::json;

namespace noisebench::cli {

namespace {

json read_store_file(const fs::path& dir, const char* name) {
  const fs::path p = dir / name;
  if (!fs::exists(p)) return nullptr;
  return read_json_file(p);
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw Error(fmt::format("{}: write failed", path.string()));
}

void fsync_file(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw Error(fmt::format("{}: fsync failed: {}", path.string(), std::strerror(err)));
  }
  ::close(fd);
}

struct Kept {
  std::uint64_t digest;  // of the line without timing fields: tells a conflict from a copy
  std::size_t source;
};

void merge_stores(const std::vector<std::string>& inputs, const fs::path& out, Globals& g) {
  if (ResultsStore::exists(out)) {
    throw ConfigError(fmt::format("merge: --out {} already holds results; choose a new directory", out.string()));
  }
  std::vector<fs::path> dirs(inputs.begin(), inputs.end());
  json matrix, cells;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const fs::path& d = dirs[i];
    if (!fs::exists(d / "matrix.json") || !fs::exists(d / "runs.jsonl")) {
      throw ConfigError(fmt::format("merge: {}: not a results directory (needs matrix.json and runs.jsonl)",
                                    d.string()));
    }
    const json m = read_store_file(d, "matrix.json");
    const json c = read_store_file(d, "cells.json");
    if (i == 0) {
      matrix = m;
      cells = c;
    } else if (m != matrix) {
      throw ConfigError(fmt::format("merge: {}: holds results of another matrix than {}; only stores of one matrix "
                                    "can be merged",
                                    d.string(), dirs[0].string()));
    } else if (c != cells) {
      throw ConfigError(fmt::format("merge: {}: its cells.json differs from {}'s (other plugin versions or "
                                    "defaults); merge stores run with the same plugins",
                                    d.string(), dirs[0].string()));
    }
  }

  fs::create_directories(out / "traces");
  const fs::path runs_tmp = out / "runs.jsonl.tmp";
  std::ofstream runs(runs_tmp, std::ios::binary | std::ios::trunc);
  std::map<std::pair<std::size_t, int>, Kept> kept;
  std::size_t duplicates = 0, conflicts = 0, missing_traces = 0;
  json sources = json::array();
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    std::ifstream in(dirs[i] / "runs.jsonl", std::ios::binary);
    std::string line;
    std::size_t lines = 0;
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      json j;
      try {
        j = json::parse(line);
      } catch (const std::exception&) {
        break;  // a torn last line, as a killed run leaves it
      }
      ++lines;
      const std::pair<std::size_t, int> key{j.at("cell").get<std::size_t>(), j.at("run").get<int>()};
      for (const auto& f : timing_fields()) j.erase(f);
      const std::uint64_t digest = std::hash<std::string>{}(j.dump());
      const auto [it, fresh] = kept.try_emplace(key, Kept{digest, i});
      if (!fresh) {
        ++duplicates;
        if (it->second.digest != digest && ++conflicts <= 5) {
          std::cerr << fmt::format("merge: warning: cell {} run {} differs between {} and {}; keeping the first\n",
                                   key.first, key.second, dirs[it->second.source].string(), dirs[i].string());
        }
        continue;
      }
      runs << line << '\n';
      const std::string trace = j.value("trace", std::string());
      if (!trace.empty()) {
        const fs::path from = dirs[i] / trace;
        if (fs::exists(from)) {
          fs::create_directories((out / trace).parent_path());
          fs::copy_file(from, out / trace, fs::copy_options::overwrite_existing);
        } else {
          ++missing_traces;
        }
      }
    }
    const json manifest = read_store_file(dirs[i], "manifest.json");
    sources.push_back({{"dir", fs::absolute(dirs[i]).lexically_normal().string()},
                       {"runs", lines},
                       {"host", manifest.is_object() ? manifest.value("host", "") : ""},
                       {"start_time", manifest.is_object() ? manifest.value("start_time", "") : ""},
                       {"shard", manifest.is_object() ? manifest.value("shard", "") : ""}});
  }
  runs.flush();
  if (!runs) throw Error(fmt::format("{}: write failed", runs_tmp.string()));
  runs.close();
  fsync_file(runs_tmp);

  // The first store's manifest (versions, plugins, commit) plus where the runs came from.
  json manifest = read_store_file(dirs[0], "manifest.json");
  if (!manifest.is_object()) manifest = json::object();
  manifest.erase("shard");
  manifest["merged_from"] = sources;
  manifest["merge_time"] = utc_now();
  manifest["merge_command"] = g.argv;
  if (!cells.is_null()) write_text(out / "cells.json", cells.dump(1) + "\n");
  write_text(out / "manifest.json", manifest.dump(2) + "\n");
  fs::rename(runs_tmp, out / "runs.jsonl");
  write_text(out / "matrix.json", matrix.dump(2) + "\n");

  if (missing_traces > 0) {
    std::cerr << fmt::format("merge: warning: {} recorded traces were missing from their stores\n", missing_traces);
  }
  if (conflicts > 0) {
    std::cerr << fmt::format("merge: warning: {} runs differ between stores (same seeds should give the same "
                             "values: were the stores made by different builds?)\n",
                             conflicts);
  }
  if (!g.quiet) {
    std::size_t total = 0;
    if (cells.is_object()) total = cells.at("cells").size() * cells.at("runs").get<std::size_t>();
    std::cerr << fmt::format("merged {} runs from {} stores into {} ({} duplicates dropped)", kept.size(),
                             dirs.size(), out.string(), duplicates);
    if (total > 0) std::cerr << fmt::format("; {} of the matrix's {} runs", kept.size(), total);
    std::cerr << "\n";
    if (total > kept.size()) {
      std::cerr << fmt::format("the missing runs: noisebench run MATRIX --out {} --resume\n", out.string());
    }
  }
}

}  // namespace

void add_merge_command(CLI::App& app, Globals& g) {
  struct Options {
    std::vector<std::string> inputs;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("merge", "merge results directories of one matrix (such as shards) into one");
  cmd->add_option("dirs", o->inputs, "results directories to merge")->required();
  cmd->add_option("-o,--out", o->out, "the merged results directory (must not hold results)")->required();
  cmd->callback([&g, o] { merge_stores(o->inputs, o->out, g); });
}

}  // namespace noisebench::cli
