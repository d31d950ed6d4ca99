// Helpers shared by the test programs: the built plugins, temporary
// directories, and running the real noisebench binary.
#pragma once

#include <noisebench/loader.hpp>

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace noisebench::test {

/// A registry with every bundled plugin of the build tree.
inline const Registry& bundled() {
  static const std::unique_ptr<Registry> reg = [] {
    auto r = std::make_unique<Registry>();
    r->load_directory(NOISEBENCH_TEST_PLUGIN_DIR);
    return r;
  }();
  return *reg;
}

/// A fresh directory removed when the object dies.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("noisebench-test-" + std::to_string(::getpid()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& s) const { return path_ / s; }

 private:
  std::filesystem::path path_;
};

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// What a command printed and how it ended.
struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< stdout and stderr, interleaved
};

/// Runs a shell command, capturing stdout+stderr.
inline CommandResult run_shell(const std::string& command) {
  CommandResult r;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

/// A path in single quotes, for a shell command line. Appended piecewise:
/// GCC 12 warns falsely (-Wrestrict) on "'" + s + "'".
inline std::string quoted(const std::filesystem::path& p) {
  std::string s = p.string();
  s.insert(s.begin(), '\'');
  s.push_back('\'');
  return s;
}

/// Runs the real noisebench binary with the given arguments (already quoted).
inline CommandResult noisebench(const std::string& args) {
  return run_shell(std::string("'") + NOISEBENCH_TEST_BINARY + "' " + args);
}

/// The lines of runs.jsonl, parsed, without timing fields, sorted by (cell, run).
inline std::vector<nlohmann::json> runs_without_timing(const std::filesystem::path& dir) {
  std::vector<nlohmann::json> out;
  std::istringstream in(read_file(dir / "runs.jsonl"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto j = nlohmann::json::parse(line);
    j.erase("wall_s");
    out.push_back(std::move(j));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return std::make_pair(a.at("cell").template get<int>(), a.at("run").template get<int>()) <
           std::make_pair(b.at("cell").template get<int>(), b.at("run").template get<int>());
  });
  return out;
}

}  // namespace noisebench::test
