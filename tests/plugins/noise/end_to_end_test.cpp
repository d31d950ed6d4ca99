// The real `noisebench` command on a tiny matrix with noise stacks, a sweep
// on one layer of a stack, and the COCO presets swept by level: every run
// finishes and runs.jsonl carries the joined labels.
#include <cstdlib>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "noise_support.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

class EndToEnd : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() / ("noisebench-noise-e2e-" + std::to_string(rd()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// Runs the binary with `args`; returns its exit status and fills `output`.
  int run(const std::string& args, std::string& output) const {
    const fs::path log = dir_ / "output.txt";
    const std::string cmd =
        std::string("\"") + NOISEBENCH_TEST_BINARY + "\" " + args + " > \"" + log.string() + "\" 2>&1";
    const int status = std::system(cmd.c_str());
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    output = ss.str();
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  fs::path write_matrix(const json& m) const {
    const fs::path file = dir_ / "matrix.json";
    std::ofstream(file) << m.dump(2);
    return file;
  }

  fs::path dir_;
};

json base_matrix() {
  return {{"name", "noise-stacks"},
          {"seed", 7},
          {"runs", 2},
          {"budget", {{"evaluations", 60}}},
          {"problems", json::array({{{"plugin", "sphere"}, {"params", {{"dimension", 2}}}}})},
          {"optimizers", json::array({{{"plugin", "random_search"}}})}};
}

TEST_F(EndToEnd, StacksAndSweepsRunAndAreLabelled) {
  json m = base_matrix();
  m["noise"] = json::array({
      json::array({{{"plugin", "gaussian"}, {"sweep", {{"sigma", {0, 1}}}}},
                   {{"plugin", "outlier"}, {"sweep", {{"p", {0.1}}}}}}),
      {{"plugin", "coco_cauchy"}, {"sweep", {{"level", {"moderate", "severe"}}}}},
      json::array({{{"plugin", "student_t"}, {"params", {{"nu", 3}}}},
                   {{"plugin", "multiplicative"}, {"params", {{"sigma", 0.1}}}}}),
      {{"plugin", "coco_uniform"}},
      {{"plugin", "coco_gaussian"}, {"params", {{"level", "custom"}}}, {"sweep", {{"beta", {0.5}}}}},
  });
  const fs::path matrix = write_matrix(m);
  const fs::path out = dir_ / "results";
  std::string output;
  ASSERT_EQ(run("-q run \"" + matrix.string() + "\" -o \"" + out.string() + "\" -j 1", output), 0) << output;

  std::ifstream in(out / "runs.jsonl");
  ASSERT_TRUE(in) << "no runs.jsonl";
  std::map<std::string, int> runs;
  std::string line;
  while (std::getline(in, line)) {
    const json r = json::parse(line);
    EXPECT_EQ(r.at("status"), "ok") << line;
    EXPECT_EQ(r.at("evaluations"), 60) << line;
    EXPECT_TRUE(r.at("value").is_number()) << line;
    ++runs[r.at("noise").get<std::string>()];
  }
  const std::map<std::string, int> expected{
      {"gaussian(sigma=0)+outlier(p=0.1)", 2}, {"gaussian(sigma=1)+outlier(p=0.1)", 2},
      {"coco_cauchy(level=moderate)", 2},      {"coco_cauchy(level=severe)", 2},
      {"student_t+multiplicative", 2},         {"coco_uniform", 2},
      {"coco_gaussian(beta=0.5)", 2},
  };
  EXPECT_EQ(runs, expected);
}

TEST_F(EndToEnd, SameMatrixGivesIdenticalRuns) {
  json m = base_matrix();
  m["noise"] =
      json::array({json::array({{{"plugin", "gaussian"}}, {{"plugin", "outlier"}, {"params", {{"p", 0.2}}}}})});
  const fs::path matrix = write_matrix(m);
  std::string output;
  std::vector<std::vector<json>> results;
  for (const char* name : {"a", "b"}) {
    const fs::path out = dir_ / name;
    ASSERT_EQ(run("-q run \"" + matrix.string() + "\" -o \"" + out.string() + "\" -j 2", output), 0) << output;
    std::ifstream in(out / "runs.jsonl");
    std::vector<json> rs;
    std::string line;
    while (std::getline(in, line)) {
      json r = json::parse(line);
      rs.push_back({r.at("noise"), r.at("run"), r.at("value"), r.at("believed"), r.at("recommendation")});
    }
    std::sort(rs.begin(), rs.end());
    results.push_back(rs);
  }
  ASSERT_EQ(results[0].size(), 2u);
  EXPECT_EQ(results[0], results[1]);
  EXPECT_EQ(results[0][0][0], "gaussian+outlier");
}

TEST_F(EndToEnd, InvalidLayerParameterIsRefusedWithItsPointer) {
  json m = base_matrix();
  m["noise"] = json::array({json::array({{{"plugin", "gaussian"}}, {{"plugin", "outlier"}, {"params", {{"p", 2}}}}})});
  const fs::path matrix = write_matrix(m);
  std::string output;
  EXPECT_EQ(run("validate \"" + matrix.string() + "\"", output), 2) << output;
  EXPECT_NE(output.find("outlier: p must be a number in [0, 1], got 2 (at /noise/0/1/params/p"), std::string::npos)
      << output;
}

TEST_F(EndToEnd, CocoParameterWithAPresetIsRefused) {
  json m = base_matrix();
  m["noise"] = json::array({{{"plugin", "coco_cauchy"}, {"params", {{"level", "severe"}, {"p", 0.5}}}}});
  const fs::path matrix = write_matrix(m);
  std::string output;
  EXPECT_EQ(run("validate \"" + matrix.string() + "\"", output), 2) << output;
  EXPECT_NE(output.find("coco_cauchy: p must be left out unless level is custom, got 0.5 (level is severe)"),
            std::string::npos)
      << output;
}

}  // namespace
