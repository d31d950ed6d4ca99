// Every kind of bad input: one line naming file, pointer, field, rule and
// value; exit code 2; nothing written.
#include <fmt/format.h>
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

TEST(BadInput, AKeyGivenTwiceInOneObject) {
  // A JSON parser keeps one of the two values: the matrix would run what its
  // author did not read.
  expect_refused(R"({"name": "bad", "runs": 2, "budget": {"evaluations": 40}, "runs": 3,
    "problems": [{"plugin": "sphere"}], "optimizers": [{"plugin": "random_search"}]})",
                 "FILE: key 'runs' must appear once in an object, got it twice (at /runs)");
  expect_refused(R"({"name": "bad", "runs": 2, "budget": {"evaluations": 40},
    "problems": [{"plugin": "sphere"}, {"plugin": "sphere", "params": {"dimension": 2, "dimension": 3}}],
    "optimizers": [{"plugin": "random_search"}]})",
                 "FILE: key 'dimension' must appear once in an object, got it twice (at /problems/1/params/dimension)");
  // The same key in two objects is no duplicate.
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({"name": "ok", "runs": 1, "budget": {"evaluations": 10},
    "problems": [{"plugin": "sphere", "params": {"dimension": 2}}, {"plugin": "rastrigin", "params": {"dimension": 2}}],
    "optimizers": [{"plugin": "random_search"}]})");
  EXPECT_EQ(test::noisebench("validate '" + (dir / "m.json").string() + "'").exit_code, 0);
}

TEST(BadInput, CommandLineNumbersSayTheRuleInOneLine) {
  test::TempDir dir;
  test::write_file(dir / "m.json", good().dump());
  const std::string m = "'" + (dir / "m.json").string() + "' --out '" + (dir / "out").string() + "'";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"run " + m + " --jobs -1", "--jobs: must be a whole number >= 0, got '-1'"},
      {"run " + m + " --jobs abc", "--jobs: must be a whole number >= 0, got 'abc'"},
      {"run " + m + " --max-cells 0", "--max-cells: must be a whole number >= 1, got '0'"},
      {"run " + m + " --max-runs 1.5", "--max-runs: must be a whole number >= 1, got '1.5'"},
      {"report '" + dir.path().string() + "' --alpha nan", "--alpha: must be a number in [0, 1], got 'nan'"},
      {"report '" + dir.path().string() + "' --alpha 2", "--alpha: must be a number in [0, 1], got '2'"},
      {"run '" + (dir / "m.json").string() + "' --out ''", "--out: must name a path, got ''"},
      {"report '" + dir.path().string() + "' -o ''", "--out: must name a path, got ''"},
  };
  for (const auto& [command, message] : cases) {
    const auto r = test::noisebench(command);
    EXPECT_EQ(r.exit_code, 2) << command;
    // The help of the command the option belongs to.
    const std::string name = command.substr(0, command.find(' '));
    EXPECT_EQ(r.out, fmt::format("noisebench: error: {} (see noisebench {} --help)\n", message, name)) << command;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

TEST(BadInput, MistypedOptionsAndWordsTooManySayWhichInOneLine) {
  test::TempDir dir;
  test::write_file(dir / "m.json", good().dump());
  const std::string m = "'" + (dir / "m.json").string() + "'";
  const std::string out = " --out '" + (dir / "out").string() + "'";
  const std::string store = "'" + dir.path().string() + "'";
  const std::vector<std::pair<std::string, std::string>> cases = {
      // An unknown option, with the command's close name where there is one.
      {"run " + m + out + " --frobnicate", "run: unknown option '--frobnicate' (see noisebench run --help)"},
      {"run --job 2 " + m + out, "run: unknown option '--job'; did you mean '--jobs'? (see noisebench run --help)"},
      {"run " + m + out + " --job=2",
       "run: unknown option '--job'; did you mean '--jobs'? (see noisebench run --help)"},
      {"run " + m + out + " -resume",
       "run: unknown option '-resume'; did you mean '--resume'? (see noisebench run --help)"},
      {"run " + m + out + " -J 2", "run: unknown option '-J'; did you mean '-j'? (see noisebench run --help)"},
      {"run " + m + out + " -qx", "run: unknown option '-x' (see noisebench run --help)"},
      {"validate " + m + " --resume", "validate: unknown option '--resume' (see noisebench validate --help)"},
      {"replay " + store + " --cel 0 --run 0",  // and not "--cell is required"
       "replay: unknown option '--cel'; did you mean '--cell'? (see noisebench replay --help)"},
      // Before the command: the main command's options.
      {"--quite run " + m + out, "unknown option '--quite'; did you mean '--quiet'? (see noisebench --help)"},
      // Words too many, in the order given.
      {"report a b c",
       "report: unexpected arguments 'b' and 'c' (report takes 1 argument: results; see noisebench "
       "report --help)"},
      {"report a b a",
       "report: unexpected arguments 'b' and 'a' (report takes 1 argument: results; see noisebench "
       "report --help)"},
      {"run " + m + out + " -1",
       "run: unexpected argument '-1' (run takes 1 argument: matrix; see noisebench run --help)"},
      {"list problems noise",
       "list: unexpected argument 'noise' (list takes at most 1 argument: kind; see noisebench list --help)"},
      // A value that is not of the option's type: the option, the rule, the value.
      {"replay " + store + " --cell 0 --run 0 --x 1,a",
       "--x: must be numbers separated by commas, got '1,a' (see noisebench replay --help)"},
      {"replay " + store + " --cell 0 --run 0 --x=1,2 --x a",
       "--x: must be numbers separated by commas, got '1,2,a' (see noisebench replay --help)"},
      {"report " + store + " -j 1.5", "--jobs: must be an integer, got '1.5' (see noisebench report --help)"},
      {"report " + store + " --targets-per-decade abc",
       "--targets-per-decade: must be an integer, got 'abc' (see noisebench report --help)"},
      {"bench " + m + " --batch 1 x", "--batch: must be integers, got '1 x' (see noisebench bench --help)"},
      {"run " + m + out + " --resume=abc", "--resume: takes no value, got 'abc' (see noisebench run --help)"},
      {"check-plugin lib.so --budget 5",
       "--budget: must be a whole number in [10, 1000000], got '5' (see noisebench check-plugin --help)"},
      // A value missing or given twice.
      {"run " + m + " --out", "--out: needs a value (see noisebench run --help)"},
      {"--plugin-dir", "--plugin-dir: needs a value (see noisebench --help)"},
      {"run " + m + out + " -o x",
       "--out: must be given once, got '" + (dir / "out").string() + "' and 'x' (see noisebench run --help)"},
      // Something required missing.
      {"", "a command is required (see noisebench --help)"},
      {"-q", "a command is required (see noisebench --help)"},
      {"run", "run: matrix is required (see noisebench run --help)"},
      {"merge " + store, "merge: --out is required (see noisebench merge --help)"},
  };
  for (const auto& [command, message] : cases) {
    const auto r = test::noisebench(command);
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_EQ(r.out, "noisebench: error: " + message + "\n") << command;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "nothing may be written";
  EXPECT_FALSE(std::filesystem::exists("x"));
}

TEST(BadInput, MisspelledChoicesOfCommandsAndAggregatesAreSuggested) {
  json d = good();
  d["optimizers"][0] = json::parse(R"({"plugin": "pso_avg", "params": {"aggregate": "meen"}})");
  expect_refused(d.dump(),
                 "pso_avg: aggregate must be one of worst, best, mean, median or {\"power\": s}, got \"meen\"; "
                 "did you mean 'mean'? (at /optimizers/0/params/aggregate in FILE)");
  test::TempDir dir;
  const std::string store = "'" + dir.path().string() + "'";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"report " + store + " --rows nosie",
       "--rows: must be one of auto, noise, problem, got nosie; did you mean 'noise'?"},
      {"export " + store + " -f cvs", "--format: must be csv or iohprofiler, got cvs; did you mean 'csv'?"},
      {"describe PSO", "describe: unknown component 'PSO'; did you mean 'pso'?"},
      // Nothing close: where components come from.
      {"describe ''", "describe: unknown component '': not among the " +
                          std::to_string(test::bundled().components().size()) +
                          " loaded components (noisebench list); a plugin of your own needs --plugin-dir or "
                          "NOISEBENCH_PLUGIN_PATH"},
  };
  for (const auto& [command, message] : cases) {
    const auto r = test::noisebench(command);
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_EQ(r.out, "noisebench: error: " + message + "\n") << command;
  }
}

TEST(BadInput, TheReportSectionIsCheckedBeforeAnyRun) {
  // Its values are the report's to read, but a bad one is refused when the
  // matrix is, not after the last run.
  json d = good();
  d["report"] = json::parse(R"({"budgets": [-1, "x"]})");
  expect_refused(d.dump(), "FILE: report.budgets must hold positive integers, got -1 (at /report/budgets/0)");
  d["report"] = json::parse(R"({"targets": {"per_decade": 0}})");
  test::TempDir dir;
  test::write_file(dir / "m.json", d.dump());
  const auto r = test::noisebench("validate '" + (dir / "m.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out, "noisebench: error: " + (dir / "m.json").string() +
                       ": report.targets.per_decade must be an integer in [1, 100], got 0 (at "
                       "/report/targets/per_decade)\n");
}

TEST(BadInput, AReportBudgetNoRunReachesIsRefused) {
  // Its fixed-budget row would only repeat the final values.
  json d = good();
  d["report"] = json::parse(R"({"budgets": [10, 40, 400]})");
  expect_refused(d.dump(),
                 "FILE: report.budgets must be at most the largest run budget (40), got 400 (at /report/budgets/2)");
  d["report"] = json::parse(R"({"budgets": [10, 40]})");
  test::TempDir dir;
  test::write_file(dir / "m.json", d.dump());
  EXPECT_EQ(test::noisebench("validate '" + (dir / "m.json").string() + "'").exit_code, 0);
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
  // Nothing close: most often a plugin of the user's own, not loaded.
  d = good();
  d["problems"][0]["plugin"] = "my_ellipsoid";
  expect_refused(d.dump(), "FILE: unknown problem 'my_ellipsoid': not among the " +
                               std::to_string(test::bundled().components(ComponentKind::problem).size()) +
                               " loaded problems (noisebench list); a plugin of your own needs --plugin-dir or "
                               "NOISEBENCH_PLUGIN_PATH (at /problems/0/plugin)");
}

TEST(BadInput, ParameterOutOfRange) {
  json d = good();
  d["problems"][0]["params"]["dimension"] = 0;
  expect_refused(
      d.dump(), "sphere: dimension must be an integer in [1, 100000], got 0 (at /problems/0/params/dimension in FILE)");
}

TEST(BadInput, UnknownParameterSuggestsTheClosest) {
  json d = good();
  d["problems"][0]["params"] = {{"dimensoin", 3}};
  expect_refused(d.dump(),
                 "sphere: unknown parameter 'dimensoin'; did you mean 'dimension'? (at "
                 "/problems/0/params/dimensoin in FILE)");
}

TEST(BadInput, EmptySweep) {
  json d = good();
  d["noise"][0]["sweep"]["sigma"] = json::array();
  expect_refused(d.dump(),
                 "FILE: sweep.sigma must be a non-empty array of values or a range {\"from\": a, \"to\": b}, got [] "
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
  EXPECT_NE(r.out.find("--resume refused: the stored matrix differs from the one given at /runs (stored 2, given 3); "
                       "resume with the same matrix or choose another --out\n"),
            std::string::npos)
      << r.out;
  // An entry added to a list: the lists are shown.
  d = good();
  d["optimizers"].push_back({{"label", "RS2"}, {"plugin", "random_search"}});
  test::write_file(dir / "m3.json", d.dump());
  const auto r3 = test::noisebench("run '" + (dir / "m3.json").string() + "'" + out + " --resume");
  EXPECT_EQ(r3.exit_code, 2);
  EXPECT_NE(r3.out.find("the stored matrix differs from the one given at /optimizers (stored [{"), std::string::npos)
      << r3.out;
  // The store's matrix.json replaced by the new matrix: the text agrees, but
  // the runs were made with other cells (cells.json), and are not mixed in.
  d = good();
  d["problems"][0]["params"]["dimension"] = 5;
  test::write_file(dir / "m4.json", d.dump());
  test::write_file(dir / "out" / "matrix.json", d.dump());
  const std::string before = test::read_file(dir / "out" / "runs.jsonl");
  const auto r4 = test::noisebench("run '" + (dir / "m4.json").string() + "'" + out + " --resume");
  EXPECT_EQ(r4.exit_code, 2) << r4.out;
  EXPECT_EQ(r4.out, "noisebench: error: " + (dir / "out" / "cells.json").string() +
                        ": --resume refused: the runs recorded were made with other cells than the matrix given "
                        "resolves to at /cells/0/problem/params/dimension (stored 3, given 5) (a matrix.json that was "
                        "replaced, or plugin defaults that changed); resume with the matrix and plugins they were "
                        "made with, or choose another --out\n");
  EXPECT_EQ(test::read_file(dir / "out" / "runs.jsonl"), before) << "results already written are kept";
}

TEST(BadInput, UnknownCommandAndMissingArgument) {
  auto r = test::noisebench("frobnicate");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out, "noisebench: error: unknown command 'frobnicate' (see noisebench --help)\n");
  r = test::noisebench("-q valdate m.json");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out, "noisebench: error: unknown command 'valdate'; did you mean 'validate'? (see noisebench --help)\n");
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

// ---- damaged stores, output paths, limits ----

namespace {

std::string q(const std::filesystem::path& p) { return test::quoted(p); }

/// A finished store of good() in dir/out.
void make_store(const test::TempDir& dir) {
  test::write_file(dir / "m.json", good().dump());
  ASSERT_EQ(test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "out") + " -q").exit_code, 0);
}

}  // namespace

TEST(BadInput, ReadersRefuseADamagedStoreUnlessToldToSkip) {
  test::TempDir dir;
  make_store(dir);
  std::string text = test::read_file(dir / "out" / "runs.jsonl");
  const auto second = text.find('\n', text.find('\n') + 1) + 1;
  text.insert(second, "junk{\n");  // line 3 of 5
  test::write_file(dir / "out" / "runs.jsonl", text);
  const std::string file = (dir / "out" / "runs.jsonl").string();
  for (const std::string& cmd : {"report " + q(dir / "out") + " --no-figures -q", "export " + q(dir / "out") + " -q",
                                 "merge " + q(dir / "out") + " --out " + q(dir / "merged") + " -q"}) {
    const auto r = test::noisebench(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find(file + ":3: not valid JSON"), std::string::npos) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find("--skip-bad"), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    const auto skipped = test::noisebench(cmd.substr(0, cmd.size() - 3) + " --skip-bad");
    EXPECT_EQ(skipped.exit_code, 0) << cmd << ": " << skipped.out;
    EXPECT_NE(skipped.out.find("skipped 1 bad lines"), std::string::npos) << cmd << ": " << skipped.out;
  }
  EXPECT_EQ(test::runs_without_timing(dir / "merged").size(), 4u);
  // Resume repairs it: every valid record kept, the bad line moved aside, and it says so.
  const auto r = test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "out") + " --resume -q");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("resume: moved 1 lines of " + file), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("runs.rejected.jsonl"), std::string::npos) << r.out;
  EXPECT_EQ(test::runs_without_timing(dir / "out").size(), 4u);
  EXPECT_EQ(test::noisebench("report " + q(dir / "out") + " --no-figures -q").exit_code, 0);
}

TEST(BadInput, OutputsThatCannotBeWrittenAreUserErrors) {
  test::TempDir dir;
  make_store(dir);
  test::write_file(dir / "file", "x");
  for (const std::string& cmd : {"run " + q(dir / "m.json") + " --out " + q(dir / "file"),
                                 "report " + q(dir / "out") + " --no-figures --out " + q(dir / "file"),
                                 "export " + q(dir / "out") + " --out " + q(dir / "file"),
                                 "merge " + q(dir / "out") + " --out " + q(dir / "file")}) {
    const auto r = test::noisebench(cmd + " -q");
    EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.out;
    EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("got a file"), std::string::npos) << cmd << ": " << r.out;
  }
  if (::geteuid() != 0) {
    // (root writes anywhere; the message is checked where permissions apply)
    std::filesystem::create_directory(dir / "ro");
    std::filesystem::permissions(dir / "ro", std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    const auto r = test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "ro" / "x") + " -q");
    EXPECT_EQ(r.exit_code, 2) << r.out;
  }
}

TEST(BadInput, SymbolicLinksInAReportDirectoryAreRefused) {
  test::TempDir dir;
  make_store(dir);
  test::write_file(dir / "victim", "precious\n");
  std::filesystem::create_directories(dir / "rep");
  std::filesystem::create_symlink(dir / "victim", dir / "rep" / "index.html");
  const auto r = test::noisebench("report " + q(dir / "out") + " --no-figures -q --out " + q(dir / "rep"));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out, "noisebench: error: report: " + (dir / "rep" / "index.html").string() +
                       " is a symbolic link; noisebench does not write through links in an output directory: remove "
                       "it or choose another --out\n");
  EXPECT_EQ(test::read_file(dir / "victim"), "precious\n");
}

TEST(BadInput, AnEntrySymbolThatIsAFunctionIsNotAPlugin) {
  for (const char* cmd : {"--plugin-dir '" NOISEBENCH_TEST_FIXTURE_DIR "/entry_function' list",
                          "check-plugin '" NOISEBENCH_TEST_FIXTURE_DIR "/entry_function/libentry_function.so'"}) {
    const auto r = test::noisebench(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.out;
    EXPECT_NE(r.out.find("not a noisebench plugin (its entry symbol 'noisebench_plugin_entry' is a function"),
              std::string::npos)
        << cmd << ": " << r.out;
  }
}

TEST(BadInput, NumbersBeyondADoubleAndDeepNestingGiveALocation) {
  expect_refused("{\"name\": \"x\",\n \"runs\": 1e400}",
                 "FILE: malformed JSON: number overflow parsing '1e400': numbers must fit a double (at line 2, "
                 "column 10)");
  expect_refused(std::string(100000, '[') + std::string(100000, ']'),
                 "FILE: JSON must nest at most 64 levels deep, got more (at line 1, column 65)");
}

TEST(BadInput, TheMatrixNameCannotLeadOutOfResults) {
  json d = good();
  d["name"] = "../../somewhere/else";
  test::TempDir dir;
  test::write_file(dir / "m.json", d.dump());
  const auto r = test::run_shell("cd " + q(dir.path()) + " && '" NOISEBENCH_TEST_BINARY "' run m.json -q");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("name must be a file name"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir.path().parent_path().parent_path() / "somewhere"));
}

TEST(BadInput, TheCellCapIsAFlag) {
  test::TempDir dir;
  test::write_file(dir / "m.json", good().dump());
  const auto r = test::noisebench("validate " + q(dir / "m.json") + " --max-cells 1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out, "noisebench: error: " + (dir / "m.json").string() +
                       ": sweep must expand to at most 1 combinations (--max-cells), got {\"sigma\":[0,1]} (2 "
                       "combinations) (at /noise/0/sweep)\n");
  EXPECT_EQ(test::noisebench("validate " + q(dir / "m.json") + " --max-cells 2").exit_code, 0);
}

TEST(BadInput, SwarmScenarioTypoSuggestsSwarm) {
  json d = good();
  d["problems"][0] = {{"plugin", "khepera"}, {"params", {{"scenario", "swarn"}}}};
  expect_refused(d.dump(),
                 "FILE: khepera: scenario must be 1, 2, 3 or \"swarm\", got \"swarn\"; did you mean "
                 "'swarm'? (at /problems/0/params/scenario)");
}

TEST(BadInput, ProximityTopologyTypoSuggestsProximity) {
  json d = good();
  d["optimizers"][0] = {{"plugin", "pso"}, {"params", {{"topology", "proximty"}}}};
  expect_refused(d.dump(),
                 "pso: topology must be one of ring, global, von_neumann, proximity, got \"proximty\"; did "
                 "you mean 'proximity'? (at /optimizers/0/params/topology in FILE)");
}
