// The runner library's commands called directly (no binary, no shell): list,
// describe, validate, evaluate, run, merge of two shards, export, report and
// check-plugin on good and bad libraries. Each command returns its exit code
// and throws ConfigError / PluginLoadError for what main turns into exit 2.
#include <gtest/gtest.h>

#include "commands/check_plugin.hpp"
#include "commands/evaluate.hpp"
#include "commands/export.hpp"
#include "commands/info.hpp"
#include "commands/merge.hpp"
#include "commands/report.hpp"
#include "commands/run.hpp"
#include "test_support.hpp"

#include <noisebench/error.hpp>

#include <functional>
#include <string>

using namespace noisebench;
using namespace noisebench::cli;
namespace fs = std::filesystem;

namespace {

const char* kMatrix = R"({
  "name": "library", "seed": 5, "runs": 3, "budget": {"evaluations": 200},
  "problems": [{"plugin": "sphere", "params": {"dimension": 3}}],
  "noise": [{"plugin": "gaussian", "sweep": {"sigma": [0, 1]}}],
  "optimizers": [{"label": "RS", "plugin": "random_search", "params": {"batch_size": 10}}]
})";

/// The bundled plugins only, no progress output.
Globals globals() {
  Globals g;
  g.plugin_dirs = {NOISEBENCH_TEST_PLUGIN_DIR};
  g.quiet = true;
  g.argv = {"noisebench", "test"};
  return g;
}

/// What `command` printed on stdout, and its exit code.
struct Printed {
  int exit_code = -1;
  std::string out;
};

Printed printed(const std::function<int()>& command) {
  testing::internal::CaptureStdout();
  Printed p;
  try {
    p.exit_code = command();
  } catch (...) {
    testing::internal::GetCapturedStdout();
    throw;
  }
  p.out = testing::internal::GetCapturedStdout();
  return p;
}

/// The message of the ConfigError `command` throws ("" when it throws none).
std::string config_error(const std::function<int()>& command) {
  try {
    printed(command);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string fixture(const std::string& name) {
  return std::string(NOISEBENCH_TEST_FIXTURE_DIR) + "/" + name + "/lib" + name + ".so";
}

RunOptions run_options(const fs::path& matrix, const fs::path& out, const std::string& shard = "") {
  RunOptions o;
  o.matrix = matrix.string();
  o.out = out.string();
  o.shard = shard;
  o.jobs = 2;
  return o;
}

}  // namespace

TEST(ListCommand, FiltersByKindAndRefusesUnknownKinds) {
  const Globals g = globals();
  const auto r = printed([&] { return list_command({"noise", true, false}, g); });
  EXPECT_EQ(r.exit_code, kExitOk);
  EXPECT_NE(r.out.find("gaussian"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("sphere"), std::string::npos) << r.out;
  const auto all = printed([&] { return list_command({"", false, true}, g); });
  const auto j = nlohmann::json::parse(all.out);
  ASSERT_TRUE(j.is_array());
  EXPECT_TRUE(std::any_of(j.begin(), j.end(), [](const auto& c) { return c.at("name") == "pso"; })) << all.out;
  EXPECT_EQ(config_error([&] {
              return list_command({"optimisers", false, false}, g);
            }),
            "list: kind must be one of problems, noise, optimizers, got \"optimisers\"; did you mean 'optimizers'?");
}

TEST(DescribeCommand, ShowsParametersAndSuggestsNames) {
  const Globals g = globals();
  const auto r = printed([&] { return describe_command({"gaussian", true}, g); });
  EXPECT_EQ(r.exit_code, kExitOk);
  EXPECT_EQ(nlohmann::json::parse(r.out).at("params").at(0).at("name"), "sigma");
  EXPECT_EQ(config_error([&] {
              return describe_command({"rastrign", false}, g);
            }),
            "describe: unknown component 'rastrign'; did you mean 'rastrigin'?");
}

TEST(ValidateCommand, ListsTheCellsAndRefusesABadMatrix) {
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  const Globals g = globals();
  const auto r = printed([&] { return validate_command({(dir / "m.json").string(), {}}, g); });
  EXPECT_EQ(r.exit_code, kExitOk);
  EXPECT_NE(r.out.find(": ok: 'library', 2 cells x 3 runs = 6 runs"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n  cell   1: "), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir / "results"));
  MatrixLimits tight;
  tight.max_runs = 5;
  EXPECT_NE(config_error([&] { return validate_command({(dir / "m.json").string(), tight}, g); }), "");
}

TEST(EvaluateCommand, PrintsOneValuePerPointAndNamesABadLine) {
  test::TempDir dir;
  test::write_file(dir / "points", "# x y\n1 2\n[0.5, -1]\n");
  const Globals g = globals();
  EvaluateOptions o;
  o.component = "sphere";
  o.params = R"({"dimension": 2})";
  o.points = (dir / "points").string();
  o.true_value = true;
  const auto r = printed([&] { return evaluate_command(o, g); });
  EXPECT_EQ(r.exit_code, kExitOk);
  EXPECT_EQ(r.out, "5\n1.25\n");
  test::write_file(dir / "points", "1 2\n1 2 3\n");
  EXPECT_EQ(config_error([&] { return evaluate_command(o, g); }),
            "evaluate: line 2 of " + o.points + " must have 2 coordinates (sphere's dimension), got 3");
}

TEST(RunAndMergeCommands, TwoShardsMergeIntoTheWholeRun) {
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  const Globals g = globals();
  const auto whole = printed([&] { return run_command(run_options(dir / "m.json", dir / "whole"), g); });
  ASSERT_EQ(whole.exit_code, kExitOk);
  EXPECT_NE(whole.out.find("gaussian(sigma=1)"), std::string::npos) << whole.out;
  for (const char* shard : {"1/2", "2/2"}) {
    const fs::path out = dir / (std::string("shard") + shard[0]);
    ASSERT_EQ(printed([&] { return run_command(run_options(dir / "m.json", out, shard), g); }).exit_code, kExitOk);
  }
  EXPECT_EQ(test::runs_without_timing(dir / "shard1").size(), 3u);
  EXPECT_EQ(test::runs_without_timing(dir / "shard2").size(), 3u);

  const MergeOptions merge{{(dir / "shard1").string(), (dir / "shard2").string()}, (dir / "merged").string(), false};
  EXPECT_EQ(merge_command(merge, g), kExitOk);
  EXPECT_EQ(test::runs_without_timing(dir / "merged"), test::runs_without_timing(dir / "whole"));
  EXPECT_EQ(test::read_file(dir / "merged" / "traces" / "c0001_r0002.csv"),
            test::read_file(dir / "whole" / "traces" / "c0001_r0002.csv"));
  const auto manifest = nlohmann::json::parse(test::read_file(dir / "merged" / "manifest.json"));
  EXPECT_EQ(manifest.at("merged_from").size(), 2u);
  EXPECT_EQ(manifest.at("merge_command"), nlohmann::json(g.argv));
  // A store that already holds results is never merged into.
  EXPECT_NE(config_error([&] { return merge_command(merge, g); }).find("already holds results"), std::string::npos);

  // The merged store is a store like any other: resume finds nothing to do.
  RunOptions resume = run_options(dir / "m.json", dir / "merged");
  resume.resume = true;
  EXPECT_EQ(printed([&] { return run_command(resume, g); }).exit_code, kExitOk);
  EXPECT_EQ(test::runs_without_timing(dir / "merged").size(), 6u);
}

TEST(ExportAndReportCommands, WriteTheirFilesAndRefuseAMissingStore) {
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  const Globals g = globals();
  ASSERT_EQ(printed([&] { return run_command(run_options(dir / "m.json", dir / "out"), g); }).exit_code, kExitOk);

  ExportOptions e;
  e.results = (dir / "out").string();
  EXPECT_EQ(export_command(e, g), kExitOk);
  EXPECT_TRUE(fs::is_directory(dir / "out" / "export-csv"));
  EXPECT_FALSE(fs::is_empty(dir / "out" / "export-csv"));
  e.format = "xml";
  EXPECT_NE(config_error([&] { return export_command(e, g); }), "");

  ReportOptions r;
  r.results = (dir / "out").string();
  r.no_figures = true;
  r.jobs = 1;
  EXPECT_EQ(report_command(r, g), kExitOk);
  EXPECT_TRUE(fs::exists(dir / "out" / "report" / "index.html"));
  r.budgets = "10,0.5";
  EXPECT_EQ(config_error([&] { return report_command(r, g); }),
            "report: --budgets must be whole evaluation counts in [1, 9e15], got 0.5 in '10,0.5'");
  r.budgets.clear();
  r.results = (dir / "missing").string();
  EXPECT_EQ(config_error([&] { return report_command(r, g); }),
            "report: results must be an existing directory, got " + r.results);
}

TEST(CheckPluginCommand, GoodLibraryPassesFaultyComponentFailsBrokenLibraryDoesNotLoad) {
  CheckPluginOptions o;
  o.library = std::string(NOISEBENCH_TEST_PLUGIN_DIR) + "/libnoisebench_functions.so";
  const auto good = printed([&] { return check_plugin_command(o); });
  EXPECT_EQ(good.exit_code, kExitOk) << good.out;
  EXPECT_EQ(good.out.find("FAIL"), std::string::npos) << good.out;
  EXPECT_NE(good.out.find(" 0 failed\n"), std::string::npos) << good.out;

  o.library = fixture("faulty");
  o.component = "faulty";
  o.params = R"({"mode": "throw"})";
  const auto bad = printed([&] { return check_plugin_command(o); });
  EXPECT_EQ(bad.exit_code, kExitRunsFailed) << bad.out;
  EXPECT_NE(bad.out.find("FAIL faulty: evaluate:"), std::string::npos) << bad.out;

  o.params = "[1]";
  EXPECT_EQ(config_error([&] { return check_plugin_command(o); }),
            "check-plugin: --params must be a JSON object, got [1]");
  o.params.clear();
  o.library = fixture("no_entry");
  EXPECT_THROW(check_plugin_command(o), PluginLoadError);
}
