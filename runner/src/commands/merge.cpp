// noisebench merge DIR... --out DIR: one results store from several stores of
// the same matrix, typically the shards of a job array (`run --shard K/N`).
//
// The stores must hold the same matrix.json and cells.json (the same plugin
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

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace noisebench::cli {

namespace {

json read_store_file(const fs::path& dir, const char* name) {
  const fs::path p = dir / name;
  if (!fs::exists(p)) return nullptr;
  return read_json_file(p);
}

/// A string field of a manifest, "" when absent or not a string.
std::string text_field(const json& manifest, const char* key) {
  if (!manifest.is_object() || !manifest.contains(key) || !manifest.at(key).is_string()) return "";
  return manifest.at(key).get<std::string>();
}

std::string read_text_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("merge: {}: cannot read", path.string()));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& path, const std::string& text) { write_file_atomically(path, text); }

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

void merge_stores(const std::vector<std::string>& inputs, const fs::path& out, bool skip_bad, const Globals& g) {
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    throw ConfigError(fmt::format("merge: --out must be a directory, got a file: {}", out.string()));
  }
  fs::create_directories(out, ec);
  if (ec)
    throw ConfigError(fmt::format("merge: cannot create the output directory {}: {}", out.string(), ec.message()));
  const StoreLock lock(out, "merge");
  if (ResultsStore::exists(out)) {
    throw ConfigError(fmt::format("merge: --out {} already holds results; choose a new directory", out.string()));
  }
  std::vector<fs::path> dirs(inputs.begin(), inputs.end());
  json matrix, cells;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const fs::path& d = dirs[i];
    if (!fs::exists(d / "matrix.json") || !fs::exists(d / "runs.jsonl")) {
      throw ConfigError(
          fmt::format("merge: {}: not a results directory (needs matrix.json and runs.jsonl)", d.string()));
    }
    const json m = read_store_file(d, "matrix.json");
    const json c = read_store_file(d, "cells.json");
    if (i == 0) {
      matrix = m;
      cells = c;
    } else if (m != matrix) {
      throw ConfigError(
          fmt::format("merge: {}: holds results of another matrix than {}; only stores of one matrix "
                      "can be merged",
                      d.string(), dirs[0].string()));
    } else if (c != cells) {
      throw ConfigError(
          fmt::format("merge: {}: its cells.json differs from {}'s (other plugin versions or "
                      "defaults); merge stores run with the same plugins",
                      d.string(), dirs[0].string()));
    }
  }

  for (const char* name : {"traces", "runs.jsonl", "runs.jsonl.tmp", "matrix.json", "cells.json", "manifest.json"}) {
    if (fs::is_symlink(out / name, ec)) {
      throw ConfigError(
          fmt::format("merge: {} is a symbolic link; noisebench does not write through links in a "
                      "results directory: remove it or choose another --out",
                      (out / name).string()));
    }
  }
  // Every store read and checked before anything is written.
  std::vector<std::string> texts(dirs.size());
  std::vector<StoreContents> contents(dirs.size());
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    texts[i] = read_text_file(dirs[i] / "runs.jsonl");
    contents[i] = ResultsStore::check_lines(texts[i], StoreLayout::read(dirs[i]));
    if (!contents[i].bad.empty()) {
      if (!skip_bad) {
        throw ConfigError(fmt::format("merge: {}; pass --skip-bad to merge without them",
                                      ResultsStore::describe_bad(dirs[i] / "runs.jsonl", contents[i])));
      }
      skipped += contents[i].bad.size();
    }
  }

  fs::create_directories(out / "traces");
  if (fs::is_symlink(out / "traces", ec)) {
    throw ConfigError(
        fmt::format("merge: {} is a symbolic link; noisebench does not write through links in a results "
                    "directory: remove it or choose another --out",
                    (out / "traces").string()));
  }
  const fs::path runs_tmp = out / "runs.jsonl.tmp";
  std::ofstream runs(runs_tmp, std::ios::binary | std::ios::trunc);
  std::map<std::pair<std::size_t, int>, Kept> kept;
  std::size_t duplicates = 0, conflicts = 0, missing_traces = 0;
  json sources = json::array();
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    // The valid lines, in file order, byte for byte.
    std::vector<std::size_t> valid = contents[i].run_lines;
    std::sort(valid.begin(), valid.end());
    std::vector<std::string> valid_lines;
    {
      const std::string& text = texts[i];
      std::size_t start = 0, number = 0, k = 0;
      while (start < text.size() && k < valid.size()) {
        ++number;
        const std::size_t nl = text.find('\n', start);
        if (nl == std::string::npos) break;
        if (number == valid[k]) {
          valid_lines.push_back(text.substr(start, nl - start));
          ++k;
        }
        start = nl + 1;
      }
    }
    std::size_t lines = 0;
    for (const std::string& line : valid_lines) {
      json j = json::parse(line);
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
        if (fs::is_symlink(out / trace, ec)) {
          throw ConfigError(
              fmt::format("merge: {} is a symbolic link; noisebench does not write through links in a "
                          "results directory",
                          (out / trace).string()));
        }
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
                       {"host", text_field(manifest, "host")},
                       {"start_time", text_field(manifest, "start_time")},
                       {"shard", text_field(manifest, "shard")}});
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

  if (skipped > 0) {
    std::cerr << fmt::format(
        "merge: warning: skipped {} bad lines (--skip-bad); the merged store holds only valid "
        "records\n",
        skipped);
  }
  if (missing_traces > 0) {
    std::cerr << fmt::format("merge: warning: {} recorded traces were missing from their stores\n", missing_traces);
  }
  if (conflicts > 0) {
    std::cerr << fmt::format(
        "merge: warning: {} runs differ between stores (same seeds should give the same "
        "values: were the stores made by different builds?)\n",
        conflicts);
  }
  if (!g.quiet) {
    std::size_t total = 0;
    if (cells.is_object()) total = cells.at("cells").size() * cells.at("runs").get<std::size_t>();
    std::cerr << fmt::format("merged {} runs from {} stores into {} ({} duplicates dropped)", kept.size(), dirs.size(),
                             out.string(), duplicates);
    if (total > 0) std::cerr << fmt::format("; {} of the matrix's {} runs", kept.size(), total);
    std::cerr << "\n";
    if (total > kept.size()) {
      std::cerr << fmt::format("the missing runs: noisebench run MATRIX --out {} --resume\n", out.string());
    }
  }
}

}  // namespace

int merge_command(const MergeOptions& o, const Globals& g) {
  merge_stores(o.inputs, o.out, o.skip_bad, g);
  return kExitOk;
}

}  // namespace noisebench::cli
