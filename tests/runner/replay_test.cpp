// noisebench replay: a run's recommendation re-played on the robot task.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <algorithm>
#include <regex>
#include <string>
#include <vector>

using namespace noisebench;
using nlohmann::json;

TEST(Replay, WritesTheTrajectoryOfARunsRecommendation) {
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({"name": "r", "runs": 1, "budget": {"evaluations": 20},
    "problems": [{"plugin": "khepera", "params": {"scenario": 2, "steps": 40}}],
    "optimizers": [{"plugin": "random_search", "params": {"batch_size": 10}}],
    "assessment": {"selection_samples": 1, "final_samples": 2}})");
  const std::string out = (dir / "out").string();
  ASSERT_EQ(test::noisebench("run '" + (dir / "m.json").string() + "' --out '" + out + "' -q").exit_code, 0);
  auto r = test::noisebench("replay '" + out + "' --cell 0 --run 0");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto file = dir / "out" / "trajectories" / "c0000_r0000.trajectory.json";
  ASSERT_TRUE(std::filesystem::exists(file)) << r.out;
  const json j = json::parse(test::read_file(file));
  EXPECT_EQ(j.at("format"), "noisebench-khepera-trajectory");
  EXPECT_EQ(j.at("robots").size(), 2u);  // the learner and the moving obstacle
  // The same seed replays the same episode.
  r = test::noisebench("replay '" + out + "' --cell 0 --run 0 --out '" + (dir / "again.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(test::read_file(dir / "again.json"), test::read_file(file));
  // The record names the controller its assessed value belongs to, and the
  // replay drives that one (here made recognisable in the store).
  json line = json::parse(test::read_file(dir / "out" / "runs.jsonl"));
  ASSERT_TRUE(line.contains("selected"));
  EXPECT_EQ(line.at("selected").size(), 22u);
  EXPECT_EQ(j.at("robots").at(0).at("weights"), line.at("selected"));
  line["selected"] = std::vector<double>(22, 0.5);
  test::write_file(dir / "out" / "runs.jsonl", line.dump() + "\n");
  r = test::noisebench("replay '" + out + "' --cell 0 --run 0 --out '" + (dir / "chosen.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(json::parse(test::read_file(dir / "chosen.json")).at("robots").at(0).at("weights"),
            json(std::vector<double>(22, 0.5)));
  r = test::noisebench("replay '" + out + "' --cell 3 --run 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "noisebench: error: replay: --cell must be < 1, got 3\n");
  r = test::noisebench("replay '" + out + "' --cell 0 --run 0 --x 1,2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "noisebench: error: replay: the point must have 22 values, got 2\n");
}

namespace {

/// A small robot store and a sphere store in `dir`.
void robot_and_sphere_stores(const test::TempDir& dir) {
  test::write_file(dir / "k.json", R"({"name": "k", "runs": 1, "budget": {"evaluations": 20},
    "problems": [{"plugin": "khepera", "params": {"steps": 20}}],
    "optimizers": [{"plugin": "random_search", "params": {"batch_size": 10}}],
    "assessment": {"selection_samples": 1, "final_samples": 2}})");
  test::write_file(dir / "s.json", R"({"name": "s", "runs": 1, "budget": {"evaluations": 20},
    "problems": [{"plugin": "sphere", "params": {"dimension": 2}}],
    "optimizers": [{"plugin": "random_search"}]})");
  ASSERT_EQ(
      test::noisebench("run '" + (dir / "k.json").string() + "' --out '" + (dir / "k").string() + "' -q").exit_code, 0);
  ASSERT_EQ(
      test::noisebench("run '" + (dir / "s.json").string() + "' --out '" + (dir / "s").string() + "' -q").exit_code, 0);
}

}  // namespace

TEST(Replay, NeverReplacesTheStoresOwnFilesNorWritesThroughALink) {
  test::TempDir dir;
  robot_and_sphere_stores(dir);
  const std::string k = (dir / "k").string();
  const std::string runs = test::read_file(dir / "k" / "runs.jsonl");
  const std::string matrix = test::read_file(dir / "k" / "matrix.json");
  for (const char* target : {"runs.jsonl", "matrix.json", "traces/c0000_r0000.csv"}) {
    const std::string file = (dir / "k" / target).string();
    const auto r = test::noisebench(fmt::format("replay '{}' --cell 0 --run 0 -o '{}'", k, file));
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_EQ(r.out, fmt::format("noisebench: error: replay: -o inside the results directory must be under its "
                                 "trajectories/ folder (the store's own files are not replaced), got '{}'\n",
                                 file));
  }
  EXPECT_EQ(test::read_file(dir / "k" / "runs.jsonl"), runs);
  EXPECT_EQ(test::read_file(dir / "k" / "matrix.json"), matrix);

  // A link where the recording would go: refused, its target untouched.
  std::filesystem::create_directories(dir / "k" / "trajectories");
  test::write_file(dir / "victim", "keep");
  std::filesystem::create_symlink(dir / "victim", dir / "k" / "trajectories" / "c0000_r0000.trajectory.json");
  auto r = test::noisebench("replay '" + k + "' --cell 0 --run 0");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("is a symbolic link"), std::string::npos) << r.out;
  EXPECT_EQ(test::read_file(dir / "victim"), "keep");
  r = test::noisebench("replay '" + k + "' --cell 0 --run 0 -o '" + (dir / "plain.json").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out;  // a plain new file outside the store
  std::filesystem::create_symlink(dir / "victim", dir / "outside-link");
  r = test::noisebench("replay '" + k + "' --cell 0 --run 0 -o '" + (dir / "outside-link").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out, "noisebench: error: replay: -o must not be a symbolic link, got '" +
                       (dir / "outside-link").string() + "'\n");
  EXPECT_EQ(test::read_file(dir / "victim"), "keep");

  // trajectories/ itself a link to a directory elsewhere.
  std::filesystem::remove_all(dir / "k" / "trajectories");
  std::filesystem::create_directories(dir / "elsewhere");
  std::filesystem::create_directory_symlink(dir / "elsewhere", dir / "k" / "trajectories");
  r = test::noisebench("replay '" + k + "' --cell 0 --run 0");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("trajectories: is a symbolic link"), std::string::npos) << r.out;
  r = test::noisebench("replay '" + k + "' --cell 0 --run 0 -o '" + k + "/trajectories/a.json'");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("trajectories: is a symbolic link"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::is_empty(dir / "elsewhere"));
}

TEST(Replay, UserMistakesAreUsageErrorsWithOneLine) {
  test::TempDir dir;
  robot_and_sphere_stores(dir);
  const std::string k = (dir / "k").string();
  const std::string s = (dir / "s").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"replay '" + s + "' --cell 0 --run 0",
       "noisebench: error: replay: cell 0 run 0: problem 'sphere': record failed: this problem cannot record an "
       "evaluation\n"},
      {"replay '" + k + "' --cell 0 --run 0 --x 0,nan,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0",
       "noisebench: error: replay: --x must hold finite numbers, got nan at position 2\n"},
      {"replay '" + k + "' --cell 0 --run 1",
       "noisebench: error: replay: --run must be < 1 (the runs per cell), got 1\n"},
      {"replay '" + k + "' --cell 0 --run 0 -o '" + dir.path().string() + "'",
       "noisebench: error: replay: -o must name a file, got the directory '" + dir.path().string() + "'\n"},
      {"replay '" + k + "' --cell 0 --run 0 -o '" + (dir / "no" / "x.json").string() + "'",
       "noisebench: error: replay: -o must be in an existing directory, got '" + (dir / "no" / "x.json").string() +
           "' (no directory '" + (dir / "no").string() + "')\n"},
      {"replay '" + k + "' --cell -1 --run 0",
       "noisebench: error: --cell: must be a whole number >= 0, got '-1' (see noisebench replay --help)\n"},
      {"replay '" + k + "' --cell 0 --run 0 --seed -1",
       "noisebench: error: --seed: must be a whole number >= 0, got '-1' (see noisebench replay --help)\n"},
  };
  for (const auto& [command, message] : cases) {
    const auto r = test::noisebench(command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.out;
    EXPECT_EQ(r.out, message) << command;
  }
  // Nothing half-written was left behind.
  EXPECT_FALSE(std::filesystem::exists(dir / "s" / "trajectories" / "c0000_r0000.trajectory.json.tmp"));
  EXPECT_FALSE(std::filesystem::exists(dir / "k" / "trajectories" / "c0000_r0000.trajectory.json"));
}

TEST(Replay, AGivenPointGoesToAFileOfItsOwn) {
  test::TempDir dir;
  robot_and_sphere_stores(dir);
  const std::string k = (dir / "k").string();
  const auto trajectories = dir / "k" / "trajectories";
  const auto own = trajectories / "c0000_r0000.trajectory.json";
  auto r = test::noisebench("replay '" + k + "' --cell 0 --run 0");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string recording = test::read_file(own);
  const auto names = [&trajectories] {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(trajectories)) out.push_back(e.path().filename());
    std::sort(out.begin(), out.end());
    return out;
  };

  // --x without -o: the run's own recording stays, the point gets its name.
  std::vector<double> x(22, 0.0);
  x[0] = 1;
  r = test::noisebench("replay '" + k + "' --cell 0 --run 0 --x " + fmt::format("{}", fmt::join(x, ",")));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(test::read_file(own), recording);
  auto files = names();
  ASSERT_EQ(files.size(), 2u) << r.out;
  EXPECT_EQ(files[0], "c0000_r0000.trajectory.json");
  const std::string given = files[1];
  EXPECT_TRUE(std::regex_match(given, std::regex(R"(c0000_r0000_x[0-9a-f]{8}\.trajectory\.json)"))) << given;
  EXPECT_EQ(r.out, "wrote " + (trajectories / given).string() + "\n");
  EXPECT_EQ(json::parse(test::read_file(trajectories / given)).at("robots").at(0).at("weights"), json(x));

  // The same values written otherwise: the same file; another point: another.
  r = test::noisebench("replay '" + k + "' --cell 0 --run 0 --x 1.0," +
                       fmt::format("{}", fmt::join(x.begin() + 1, x.end(), ",")));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(r.out, "wrote " + (trajectories / given).string() + "\n");
  EXPECT_EQ(names().size(), 2u);
  x[1] = 0.5;
  r = test::noisebench("replay '" + k + "' --cell 0 --run 0 --x " + fmt::format("{}", fmt::join(x, ",")));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  files = names();
  ASSERT_EQ(files.size(), 3u) << r.out;
  EXPECT_EQ(test::read_file(own), recording);

  // -o still decides where.
  r = test::noisebench("replay '" + k + "' --cell 0 --run 0 --x " + fmt::format("{}", fmt::join(x, ",")) + " -o '" +
                       (dir / "mine.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "mine.json"));
  EXPECT_EQ(names().size(), 3u);
  EXPECT_EQ(test::read_file(own), recording);
}

TEST(Replay, StoredParametersAreCheckedAgainstTheSchemaAgain) {
  // A cells.json edited by hand: a dimension beyond the schema's range was
  // handed to the plugin as it was, which then allocated for a billion
  // variables. Replay refuses it; report and export note it and go on.
  test::TempDir dir;
  robot_and_sphere_stores(dir);
  const auto cells_file = dir / "s" / "cells.json";
  nlohmann::json cells = nlohmann::json::parse(test::read_file(cells_file));
  cells["cells"][0]["problem"]["params"]["dimension"] = 1000000000;
  test::write_file(cells_file, cells.dump());
  const std::string s = (dir / "s").string();
  const std::string refused = "sphere: dimension must be an integer in [1, 100000], got 1000000000 (at /dimension)";
  auto r = test::noisebench("replay '" + s + "' --cell 0 --run 0 --x 0,0");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out, "noisebench: error: replay: cell 0 of " + cells_file.string() + ": " + refused + "\n");
  r = test::noisebench("report '" + s + "' --no-figures --no-anytime -o '" + (dir / "r").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("sense of problem sphere (" + refused + ") unknown: taken as minimised"), std::string::npos)
      << r.out;
  r = test::noisebench("export '" + s + "' -o '" + (dir / "e").string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.out;
}
