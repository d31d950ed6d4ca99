// Every kind of bad input: one line naming file, pointer, field, rule and
// value; exit code 2; nothing written.
#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace noisebench;
using nlohmann::json;

namespace {

json good() {
  return json::parse(R"({"name": "bad", "runs": 2, "budget": {"evaluations": 40},
    "problems": [{"plugin": "sphere", "params": {"dimension": 3}}],
    "noise": [{"plugin": "gaussian", "sweep": {"sigma": [0, 1]}}],
    "optimizers": [{"plugin": "random_search"}]})");
}

/// Runs the matrix text and expects exit 2, one line ending with `tail`, and no output directory.
void expect_refused(const std::string& text, const std::string& expected_line) {
  test::TempDir dir;
  test::write_file(dir / "m.json", text);
  const auto r = test::noisebench("run '" + (dir / "m.json").string() + "' --out '" + (dir / "out").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  std::string expected = expected_line;
  const std::string file = (dir / "m.json").string();
  for (auto p = expected.find("FILE"); p != std::string::npos; p = expected.find("FILE")) {
    expected.replace(p, 4, file);
  }
  EXPECT_EQ(r.out, "noisebench: error: " + expected + "\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "nothing may be written";
}

}  // namespace

TEST(BadInput, MissingFile) {
  const auto r = test::noisebench("run /nonexistent/m.json --out /tmp/never-written-noisebench");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "noisebench: error: /nonexistent/m.json: cannot open file: no such file or not readable\n");
  EXPECT_FALSE(std::filesystem::exists("/tmp/never-written-noisebench"));
}

TEST(BadInput, MalformedJsonGivesLineAndColumn) {
  expect_refused("{\n  \"name\": \"x\",\n  \"runs\": ,\n}\n",
                 "FILE: malformed JSON: parse error at line 3, column 11: syntax error while parsing value - "
                 "unexpected ','; expected '[', '{', or a literal");
}

TEST(BadInput, WrongType) {
  json d = good();
  d["runs"] = "2";
  expect_refused(d.dump(), "FILE: runs must be an integer >= 1, got \"2\" (at /runs)");
}

TEST(BadInput, UnknownField) {
  json d = good();
  d["problems"][0]["parms"] = json::object();
  expect_refused(d.dump(), "FILE: unknown field 'parms'; did you mean 'params'? (at /problems/0/parms)");
}

TEST(BadInput, UnknownPluginSuggestsTheClosest) {
  json d = good();
  d["noise"][0]["plugin"] = "gausian";
  expect_refused(d.dump(), "FILE: unknown noise 'gausian'; did you mean 'gaussian'? (at /noise/0/plugin)");
}

TEST(BadInput, ParameterOutOfRange) {
  json d = good();
  d["problems"][0]["params"]["dimension"] = 0;
  expect_refused(d.dump(),
                 "sphere: dimension must be an integer in [1, 100000], got 0 (at /problems/0/params/dimension in FILE)");
}

TEST(BadInput, UnknownParameterSuggestsTheClosest) {
  json d = good();
  d["problems"][0]["params"] = {{"dimensoin", 3}};
  expect_refused(d.dump(), "sphere: unknown parameter 'dimensoin'; did you mean 'dimension'? (at "
                           "/problems/0/params/dimensoin in FILE)");
}

TEST(BadInput, EmptySweep) {
  json d = good();
  d["noise"][0]["sweep"]["sigma"] = json::array();
  expect_refused(d.dump(), "FILE: sweep.sigma must be a non-empty array of values or a range {\"from\": a, \"to\": b}, got [] "
                  "(at /noise/0/sweep/sigma)");
}

TEST(BadInput, ZeroRuns) {
  json d = good();
  d["runs"] = 0;
  expect_refused(d.dump(), "FILE: runs must be an integer >= 1, got 0 (at /runs)");
}

TEST(BadInput, ZeroBudget) {
  json d = good();
  d["budget"]["evaluations"] = 0;
  expect_refused(d.dump(), "FILE: budget.evaluations must be an integer >= 1, got 0 (at /budget/evaluations)");
}

TEST(BadInput, OutputDirectoryWithResultsNeedsResume) {
  test::TempDir dir;
  test::write_file(dir / "m.json", good().dump());
  const std::string cmd = "run '" + (dir / "m.json").string() + "' --out '" + (dir / "out").string() + "' -q";
  ASSERT_EQ(test::noisebench(cmd).exit_code, 0);
  const std::string before = test::read_file(dir / "out" / "runs.jsonl");
  const auto r = test::noisebench(cmd);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "noisebench: error: " + (dir / "out").string() +
                       ": output directory already holds results; pass --resume to continue them or choose another "
                       "--out\n");
  EXPECT_EQ(test::read_file(dir / "out" / "runs.jsonl"), before) << "results already written are kept";
}

TEST(BadInput, ResumeWithAnotherMatrixIsRefused) {
  test::TempDir dir;
  test::write_file(dir / "m.json", good().dump());
  const std::string out = " --out '" + (dir / "out").string() + "' -q";
  ASSERT_EQ(test::noisebench("run '" + (dir / "m.json").string() + "'" + out).exit_code, 0);
  json d = good();
  d["runs"] = 3;
  test::write_file(dir / "m2.json", d.dump());
  const auto r = test::noisebench("run '" + (dir / "m2.json").string() + "'" + out + " --resume");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("--resume refused: the stored matrix differs from the one given"), std::string::npos) << r.out;
}

TEST(BadInput, UnknownCommandAndMissingArgument) {
  auto r = test::noisebench("frobnicate");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  r = test::noisebench("run");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("matrix is required"), std::string::npos) << r.out;
}

TEST(BadInput, BrokenPluginDirectory) {
  const auto r = test::noisebench("--plugin-dir '" NOISEBENCH_TEST_FIXTURE_DIR "/wrong_abi' list");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("plugin ABI version 999 does not match"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

TEST(BadInput, SwarmScenarioTypoSuggestsSwarm) {
  json d = good();
  d["problems"][0] = {{"plugin", "khepera"}, {"params", {{"scenario", "swarn"}}}};
  expect_refused(d.dump(), "FILE: khepera: scenario must be 1, 2, 3 or \"swarm\", got \"swarn\"; did you mean "
                           "'swarm'? (at /problems/0)");
}

TEST(BadInput, ProximityTopologyTypoSuggestsProximity) {
  json d = good();
  d["optimizers"][0] = {{"plugin", "pso"}, {"params", {{"topology", "proximty"}}}};
  expect_refused(d.dump(), "pso: topology must be one of ring, global, von_neumann, proximity, got \"proximty\"; did "
                           "you mean 'proximity'? (at /optimizers/0/params/topology in FILE)");
}
