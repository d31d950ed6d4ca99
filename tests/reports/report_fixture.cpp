#include "report_fixture.hpp"

#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <array>
#include <cctype>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <unistd.h>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace reports_test {

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(const std::string& command, std::string& output) {
  output.clear();
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (!p) return -1;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) output.append(buf.data(), n);
  const int status = ::pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

namespace {

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

std::string fmt_command(const std::string& exe, const fs::path& base) {
  return "'" + exe + "' -q run '" + (base / "matrix.json").string() + "' --out '" + (base / "results").string() + "'";
}

Store make() {
  Store s;
  const fs::path base = fs::temp_directory_path() / ("noisebench-reports-test-" + std::to_string(::getpid()));
  fs::remove_all(base);
  fs::create_directories(base);
  s.base = base;
  s.results = base / "results";
  s.report = s.results / "report";
  s.csv = base / "csv";
  s.ioh = base / "ioh";
  const json matrix = {
      {"name", "tiny report"},
      {"seed", 3},
      {"runs", 5},
      {"budget", {{"evaluations", 300}}},
      {"problems", json::array({{{"plugin", "sphere"}, {"params", {{"dimension", 3}}}}})},
      {"noise", json::array({{{"plugin", "gaussian"}, {"sweep", {{"sigma", json::array({0, 1})}}}}})},
      {"optimizers",
       json::array({{{"label", "rs"}, {"plugin", "random_search"}},
                    {{"label", "rs_big"}, {"plugin", "random_search"}, {"params", {{"batch_size", 50}}}}})}};
  write(base / "matrix.json", matrix.dump(2));
  const std::string exe = NOISEBENCH_TEST_BINARY;
  std::string out;
  if (run(fmt_command(exe, base), out) != 0) {
    s.error = "run failed: " + out;
    return s;
  }
  // Doctor the store: cell 1 run 2 failed, cell 2 run 4 missing.
  std::istringstream in(read_file(s.results / "runs.jsonl"));
  std::string line, kept;
  while (std::getline(in, line)) {
    json j = json::parse(line);
    if (j["cell"] == 2 && j["run"] == 4) continue;
    if (j["cell"] == 1 && j["run"] == 2) {
      j["status"] = "failed";
      j["error"] = "injected failure <for the report>";
      j["value"] = nullptr;
    }
    kept += j.dump() + "\n";
  }
  write(s.results / "runs.jsonl", kept);
  write(s.results / "bench" / "timing.json", json{{"context", {{"date", "today"}, {"num_cpus", 2}}},
                                                  {"benchmarks", json::array({{{"name", "sphere/d:30"},
                                                                               {"run_type", "iteration"},
                                                                               {"iterations", 1000},
                                                                               {"real_time", 12.5},
                                                                               {"cpu_time", 12.25},
                                                                               {"time_unit", "us"},
                                                                               {"items_per_second", 2.4e6}}})}}
                                                 .dump(2));
  write(s.results / "trajectories" / "best.trajectory.json",
        json{{"arena", {{"polygon", json::array({{0, 0}, {1, 0}, {1, 1}, {0, 1}})}}},
             {"robots", json::array({{{"x", {0.1, 0.2, 0.4}}, {"y", {0.1, 0.3, 0.5}}, {"heading", {0, 0.5, 1}}}})}}
            .dump());
  const std::string q = " '" + s.results.string() + "'";
  if (run(exe + " report" + q, out) != 0)
    s.error = "report failed: " + out;
  else if (run(exe + " export" + q + " --format csv --out '" + s.csv.string() + "'", out) != 0)
    s.error = "csv export failed: " + out;
  else if (run(exe + " export" + q + " --format iohprofiler --out '" + s.ioh.string() + "'", out) != 0)
    s.error = "ioh export failed: " + out;
  return s;
}

}  // namespace

const Store& store() {
  static const Store s = make();
  // Removes the temporary directory when the test binary exits.
  struct Remove {
    fs::path dir;
    ~Remove() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  };
  static const Remove remove{s.base};
  return s;
}

bool well_formed_xml(const std::string& t, std::string& root, std::string& why) {
  std::vector<std::string> stack;
  bool seen_root = false;
  std::size_t i = 0;
  while (i < t.size()) {
    if (t[i] != '<') {
      if (stack.empty() && !std::isspace(static_cast<unsigned char>(t[i]))) {
        why = "text outside the root element";
        return false;
      }
      ++i;
      continue;
    }
    auto skip_to = [&](const char* end) {
      const std::size_t e = t.find(end, i);
      if (e == std::string::npos) return false;
      i = e + std::strlen(end);
      return true;
    };
    if (t.compare(i, 4, "<!--") == 0) {
      if (!skip_to("-->")) {
        why = "open comment";
        return false;
      }
      continue;
    }
    if (t.compare(i, 9, "<![CDATA[") == 0) {
      if (!skip_to("]]>")) {
        why = "open CDATA";
        return false;
      }
      continue;
    }
    if (t.compare(i, 2, "<?") == 0) {
      if (!skip_to("?>")) {
        why = "open declaration";
        return false;
      }
      continue;
    }
    if (t.compare(i, 2, "<!") == 0) {
      if (!skip_to(">")) {
        why = "open doctype";
        return false;
      }
      continue;
    }
    const bool closing = t.compare(i, 2, "</") == 0;
    std::size_t j = i + (closing ? 2 : 1);
    std::string name;
    while (j < t.size() && !std::isspace(static_cast<unsigned char>(t[j])) && t[j] != '>' && t[j] != '/')
      name += t[j++];
    if (name.empty()) {
      why = "empty tag name";
      return false;
    }
    char quote = 0;
    while (j < t.size() && (quote || t[j] != '>')) {
      if (quote && t[j] == quote)
        quote = 0;
      else if (!quote && (t[j] == '"' || t[j] == '\''))
        quote = t[j];
      ++j;
    }
    if (j >= t.size()) {
      why = "unterminated tag " + name;
      return false;
    }
    const bool self_closing = t[j - 1] == '/';
    i = j + 1;
    if (closing) {
      if (stack.empty() || stack.back() != name) {
        why = "mismatched </" + name + ">";
        return false;
      }
      stack.pop_back();
    } else {
      if (stack.empty()) {
        if (seen_root) {
          why = "two root elements";
          return false;
        }
        seen_root = true;
        root = name;
      }
      if (!self_closing) stack.push_back(name);
    }
  }
  if (!stack.empty()) {
    why = "unclosed <" + stack.back() + ">";
    return false;
  }
  if (!seen_root) {
    why = "no element";
    return false;
  }
  return true;
}

}  // namespace reports_test
