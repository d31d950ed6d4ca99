// noisebench evaluate: values equal those of a run through the Objective, the
// two point formats, seeds, and every bad input with its line number and exit 2.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "test_support.hpp"

using namespace noisebench;
using nlohmann::json;

namespace {

std::string q(const std::filesystem::path& p) { return test::quoted(p); }

/// Runs `noisebench evaluate ARGS` with `input` on stdin.
test::CommandResult evaluate(const std::string& args, const std::string& input, const test::TempDir& dir) {
  test::write_file(dir / "stdin.txt", input);
  return test::run_shell(std::string("'") + NOISEBENCH_TEST_BINARY + "' evaluate " + args + " < " +
                         q(dir / "stdin.txt"));
}

std::vector<double> numbers(const std::string& out) {
  std::vector<double> v;
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) v.push_back(std::strtod(line.c_str(), nullptr));
  return v;
}

const char* kF3 = R"(bbob --params '{"function": 3, "instance": 2, "dimension": 4}')";

TEST(Evaluate, ValuesEqualTheRunsNoiseFreeValueOfItsRecommendation) {
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({"name": "e", "seed": 5, "runs": 3, "budget": {"evaluations": 60},
    "problems": [{"plugin": "bbob", "params": {"function": 3, "instance": 2, "dimension": 4}}],
    "optimizers": [{"plugin": "random_search"}]})");
  ASSERT_EQ(test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "out") + " -q").exit_code, 0);
  std::string points;
  std::vector<double> values;
  for (const auto& r : test::runs_without_timing(dir / "out")) {
    points += r.at("recommendation").dump() + "\n";
    values.push_back(r.at("value").get<double>());
  }
  const auto r = evaluate(std::string(kF3) + " --true", points, dir);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(numbers(r.out), values) << r.out;
}

TEST(Evaluate, WhitespaceAndJsonPointsFromAFileOrStdin) {
  test::TempDir dir;
  test::write_file(dir / "p.txt", "# x_1 .. x_4\n0 0 0 0\n\n[1, -2.5, 3e-1, 4]\n  1\t-2.5 0.3   4  \n");
  const auto a = test::noisebench(std::string("evaluate ") + kF3 + " --points " + q(dir / "p.txt"));
  ASSERT_EQ(a.exit_code, 0) << a.out;
  const auto v = numbers(a.out);
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v[1], v[2]);
  EXPECT_NE(v[0], v[1]);
  const auto b = evaluate(kF3, test::read_file(dir / "p.txt"), dir);
  EXPECT_EQ(a.out, b.out);
  // Full precision: the printed text reads back as the same double.
  for (double x : v) EXPECT_EQ(std::strtod(fmt::format("{}", x).c_str(), nullptr), x);
}

TEST(Evaluate, NoisyProblemsUseTheSeedAndTrueGivesTheNoiseFreeValue) {
  test::TempDir dir;
  const std::string params = R"(bbob_noisy --params '{"function": 108, "dimension": 2}')";
  const std::string pts = "1 1\n1 1\n2 -3\n";
  const auto a = evaluate(params + " --seed 4", pts, dir);
  const auto b = evaluate(params + " --seed 4", pts, dir);
  const auto c = evaluate(params + " --seed 5", pts, dir);
  const auto t = evaluate(params + " --true", pts, dir);
  ASSERT_EQ(a.exit_code, 0) << a.out;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  const auto tv = numbers(t.out), av = numbers(a.out);
  EXPECT_EQ(tv[0], tv[1]);
  EXPECT_NE(av[0], av[1]) << "two draws of the noise";
  const auto bbob = evaluate(R"(bbob --params '{"function": 1, "dimension": 2}' --true)", pts, dir);
  EXPECT_EQ(bbob.out, t.out) << "f108's noise-free value is f1's";
}

TEST(Evaluate, BadInputNamesTheLineAndExitsWith2) {
  test::TempDir dir;
  const struct {
    std::string args, input, message;
  } cases[] = {
      {kF3, "1 2 3 4\n1 2 3\n", "evaluate: line 2 of stdin must have 4 coordinates (bbob's dimension), got 3"},
      {kF3, "1 2 3 4\n\n1 2 abc 4\n", "evaluate: coordinate 3 on line 3 of stdin must be a finite number, got \"abc\""},
      {kF3, "[1, 2, \"x\", 4]\n", "evaluate: coordinate 3 on line 1 of stdin must be a finite number, got \"x\""},
      {kF3, "[1, 2, 3, 4\n", "evaluate: line 1 of stdin must be a JSON array of numbers, got \"[1, 2, 3, 4\""},
      {kF3, "1 2 nan 4\n", "evaluate: coordinate 3 on line 1 of stdin must be a finite number, got \"nan\""},
      {kF3, "# nothing\n", "evaluate: stdin must hold at least one point, got none"},
      {"bbbo", "1 2\n", "unknown problem 'bbbo'; did you mean 'bbob'?"},
      {"bbob --params '{\"function\": 25}'", "1 2\n", "bbob: function must be an integer in [1, 24], got 25"},
      {"bbob --params '{\"function\": 1, \"dimension\": 1}'", "1\n",
       "bbob: dimension must be an integer in [2, 1000], got 1"},
      {"bbob --params '{\"function\": 1'", "1 2\n",
       "evaluate: --params: malformed JSON: parse error at line 1, column 15: syntax error while parsing object - "
       "unexpected end of input; expected '}'"},
      {"bbob --params '{\"function\": 1, \"function\": 2}'", "1 2\n",
       "evaluate: --params: key 'function' must appear once in an object, got it twice (at /function)"},
      {std::string(kF3) + " --points /dev/zero", "",
       "evaluate: line 1 of /dev/zero must be at most 4416 bytes (4 coordinates), got more"},
      {kF3, std::string(5000, '1') + "\n",
       "evaluate: line 1 of stdin must be at most 4416 bytes (4 coordinates), got more"},
      {"bbob --params '[1]'", "1 2\n", "evaluate: --params must be a JSON object, got [1]"},
      {std::string(kF3) + " --points /nonexistent/p.txt", "", "evaluate: --points must name a readable file"},
      {std::string(kF3) + " --points /tmp", "", "evaluate: --points must name a readable file, got the directory /tmp"},
  };
  for (const auto& c : cases) {
    const auto r = evaluate(c.args, c.input, dir);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;
  }
}

TEST(Evaluate, AProblemThatFailsIsAOneLineErrorNotAnInternalOne) {
  // A plugin's failure is no bug of noisebench's: exit 2 with the host's
  // message, as replay does when the problem refuses to record.
  test::TempDir dir;
  const std::string faulty =
      std::string("faulty --plugin-dir '") + NOISEBENCH_TEST_FIXTURE_DIR + "/faulty' --params '{\"mode\": \"throw\"}'";
  for (const std::string extra : {"", " --true"}) {
    const auto r = evaluate(faulty + extra, "0 0\n", dir);
    EXPECT_EQ(r.exit_code, 2) << extra << "\n" << r.out;
    EXPECT_EQ(r.out, std::string("noisebench: error: evaluate: problem 'faulty': evaluate") +
                         (extra.empty() ? "" : "_true") + " failed: faulty: evaluate threw on purpose\n")
        << r.out;
  }
}

}  // namespace
