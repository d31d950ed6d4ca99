// End-to-end: the real noisebench binary on small matrices.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <sstream>

using namespace noisebench;
using nlohmann::json;

namespace {

const char* kMatrix = R"({
  "name": "e2e", "seed": 11, "runs": 3, "budget": {"evaluations": 300},
  "problems": [{"plugin": "sphere", "params": {"dimension": 5}},
               {"plugin": "griewank", "params": {"dimension": 5}}],
  "noise": [{"plugin": "gaussian", "sweep": {"sigma": [0, 2]}}],
  "optimizers": [{"label": "RS", "plugin": "random_search", "params": {"batch_size": 10}}]
})";

std::string q(const std::filesystem::path& p) { return test::quoted(p); }

}  // namespace

TEST(Run, WritesTheStoreAndPrintsTheSummary) {
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  const auto r = test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "out") + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("problem"), std::string::npos);
  EXPECT_NE(r.out.find("gaussian(sigma=2)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("3/3"), std::string::npos) << r.out;
  const auto runs = test::runs_without_timing(dir / "out");
  ASSERT_EQ(runs.size(), 2u * 2u * 3u);
  for (const auto& j : runs) {
    for (const char* f : {"problem", "noise", "optimizer", "run", "seed", "status", "evaluations", "value", "believed",
                          "recommendation", "population_mean"}) {
      EXPECT_TRUE(j.contains(f)) << f;
    }
    EXPECT_EQ(j.at("status"), "ok");
    EXPECT_EQ(j.at("evaluations"), 300);
    EXPECT_EQ(j.at("recommendation").size(), 5u);
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / j.at("trace").get<std::string>()));
  }
  // The noise-free value is what is scored: sphere's value is the squared norm of the recommendation.
  const auto& first = runs.front();
  double norm2 = 0;
  for (double v : first.at("recommendation")) norm2 += v * v;
  EXPECT_NEAR(first.at("value").get<double>(), norm2, 1e-9 * norm2);
  const json manifest = json::parse(test::read_file(dir / "out" / "manifest.json"));
  EXPECT_TRUE(manifest.contains("git_commit"));
  EXPECT_TRUE(manifest.at("plugins").contains("sphere"));
}

TEST(Run, SameMatrixAndSeedGiveIdenticalResultsWhateverTheJobs) {
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  ASSERT_EQ(test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "a") + " -q --jobs 1").exit_code, 0);
  ASSERT_EQ(test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "b") + " -q --jobs 2").exit_code, 0);
  EXPECT_EQ(test::runs_without_timing(dir / "a"), test::runs_without_timing(dir / "b"));
  // Traces too.
  EXPECT_EQ(test::read_file(dir / "a" / "traces" / "c0003_r0002.csv"),
            test::read_file(dir / "b" / "traces" / "c0003_r0002.csv"));
}

TEST(Run, ResumeRunsExactlyTheMissingRuns) {
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  ASSERT_EQ(test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "full") + " -q").exit_code, 0);
  ASSERT_EQ(test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "part") + " -q").exit_code, 0);
  // Keep 5 whole lines and a torn sixth, as a killed run would leave.
  const std::string all = test::read_file(dir / "part" / "runs.jsonl");
  std::size_t pos = 0;
  for (int i = 0; i < 5; ++i) pos = all.find('\n', pos) + 1;
  test::write_file(dir / "part" / "runs.jsonl", all.substr(0, pos) + all.substr(pos, 20));
  const auto r = test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "part") + " -q --resume");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(test::runs_without_timing(dir / "part"), test::runs_without_timing(dir / "full"));
}

TEST(Run, ARunWhoseOptimizerThrowsKeepsItsEvaluationsAndTrace) {
  // pso_avg's power mean refuses values <= 0, which noise on a sphere gives
  // once the swarm nears the optimum: the optimizer throws after a few
  // iterations (3 and 4 with these seeds).
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({
    "name": "throws", "runs": 2, "budget": {"evaluations": 2000},
    "problems": [{"plugin": "sphere", "params": {"dimension": 2}}],
    "noise": [{"plugin": "gaussian", "params": {"sigma": 1}}],
    "optimizers": [{"plugin": "pso_avg", "params": {"swarm_size": 10, "aggregate": {"power": 2}}}]})");
  const auto r = test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "out") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  const auto runs = test::runs_without_timing(dir / "out");
  ASSERT_EQ(runs.size(), 2u);
  for (const auto& j : runs) {
    EXPECT_EQ(j.at("status"), "failed");
    EXPECT_NE(j.at("error").get<std::string>().find("power mean is defined for positive values only"),
              std::string::npos)
        << j.dump();
    // Iterations of 10 moves and 10 re-evaluations came before the throw.
    EXPECT_GE(j.at("evaluations").get<int>(), 30) << j.dump();
    EXPECT_LT(j.at("evaluations").get<int>(), 2000) << j.dump();
    EXPECT_GE(j.at("iterations").get<int>(), 1) << j.dump();
    ASSERT_NE(j.at("trace").get<std::string>(), "") << j.dump();
    // The trace's last row comes before the throw: at most the evaluations recorded.
    const std::string csv = test::read_file(dir / "out" / j.at("trace").get<std::string>());
    std::istringstream lines(csv);
    std::string row, last;
    while (std::getline(lines, row)) last = row;
    // iteration,evaluations,...: the second field.
    std::istringstream fields(last);
    std::string iteration, evals;
    std::getline(fields, iteration, ',');
    std::getline(fields, evals, ',');
    EXPECT_GT(std::stoll(evals), 0) << csv;
    EXPECT_LE(std::stoll(evals), j.at("evaluations").get<long long>()) << csv;
  }
}

TEST(Run, AResamplingSwarmWhoseBudgetCannotCompleteOneParticleFails) {
  // 1000 samples per particle, 100 evaluations: no particle is ever
  // evaluated in full, so there is nothing to recommend.
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({"name": "er", "runs": 1, "budget": {"evaluations": 100},
    "problems": [{"plugin": "sphere", "params": {"dimension": 3}}], "noise": [{"plugin": "gaussian"}],
    "optimizers": [{"plugin": "pso_er", "params": {"samples": 1000}}]})");
  const auto r = test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "out") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  const auto runs = test::runs_without_timing(dir / "out");
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].at("status"), "failed");
  EXPECT_EQ(runs[0].at("error"),
            "optimizer 'pso_er': run failed: the budget ended before any particle had all its 1000 samples (100 "
            "evaluations used): raise the budget or lower samples");
  EXPECT_EQ(runs[0].at("evaluations"), 100);
  EXPECT_TRUE(runs[0].at("value").is_null());
}

TEST(Run, ARecommendationThatIsNotAPointFailsTheRunAndNamesTheOptimizer) {
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({"name": "bad", "runs": 1, "budget": {"evaluations": 10},
    "problems": [{"plugin": "sphere", "params": {"dimension": 3}}],
    "optimizers": [{"label": "nan", "plugin": "fixture_bad_recommendation", "params": {"mode": "nan"}},
                   {"label": "short", "plugin": "fixture_bad_recommendation", "params": {"mode": "short"}}]})");
  const auto r = test::noisebench("--plugin-dir '" NOISEBENCH_TEST_FIXTURE_DIR "/bad_recommendation' run " +
                                  q(dir / "m.json") + " --out " + q(dir / "out") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  const auto runs = test::runs_without_timing(dir / "out");
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].at("status"), "failed");
  EXPECT_EQ(runs[0].at("error"), "optimizer 'nan' returned a recommendation whose coordinate 0 is nan");
  EXPECT_EQ(runs[1].at("error"), "optimizer 'short' returned a recommendation of size 2, the problem has dimension 3");
  for (const auto& j : runs) EXPECT_EQ(j.at("evaluations"), 1) << j.dump();
}

TEST(Run, ResumeRunsAgainTheRunsWhoseTraceIsMissingOrDamaged) {
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  ASSERT_EQ(test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "full") + " -q").exit_code, 0);
  ASSERT_EQ(test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "part") + " -q").exit_code, 0);
  // One trace deleted, one cut short mid-line: the store no longer reads whole.
  const auto traces = dir / "part" / "traces";
  std::filesystem::remove(traces / "c0001_r0002.csv");
  const std::string cut = test::read_file(traces / "c0003_r0000.csv");
  test::write_file(traces / "c0003_r0000.csv", cut.substr(0, cut.size() / 2 + 3));
  EXPECT_NE(test::noisebench("report " + q(dir / "part") + " --no-figures").exit_code, 0);
  const auto r = test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "part") + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("resume: moved 2 lines of"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the trace traces/c0001_r0002.csv of cell 1 run 2 is missing"), std::string::npos) << r.out;
  // Both runs again, the same as in the store that was never damaged.
  EXPECT_EQ(test::runs_without_timing(dir / "part"), test::runs_without_timing(dir / "full"));
  EXPECT_EQ(test::read_file(traces / "c0001_r0002.csv"), test::read_file(dir / "full" / "traces" / "c0001_r0002.csv"));
  EXPECT_EQ(test::read_file(traces / "c0003_r0000.csv"), test::read_file(dir / "full" / "traces" / "c0003_r0000.csv"));
  EXPECT_EQ(test::noisebench("report " + q(dir / "part") + " --no-figures").exit_code, 0);
}

TEST(Run, FailingRunsAreRecordedAndTheMatrixGoesOn) {
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({
    "name": "faults", "runs": 2, "budget": {"evaluations": 50},
    "problems": [{"label": "good", "plugin": "faulty"},
                 {"label": "throws", "plugin": "faulty", "params": {"mode": "throw", "after": 20}},
                 {"label": "nan", "plugin": "faulty", "params": {"mode": "nan", "after": 20}}],
    "optimizers": [{"plugin": "random_search", "params": {"batch_size": 10}}]})");
  const auto r = test::noisebench("--plugin-dir '" NOISEBENCH_TEST_FIXTURE_DIR "/faulty' run " + q(dir / "m.json") +
                                  " --out " + q(dir / "out") + " -q");
  EXPECT_EQ(r.exit_code, 1) << r.out;
  const auto runs = test::runs_without_timing(dir / "out");
  ASSERT_EQ(runs.size(), 6u);
  for (const auto& j : runs) {
    if (j.at("problem") == "good") {
      EXPECT_EQ(j.at("status"), "ok");
    } else {
      EXPECT_EQ(j.at("status"), "failed");
    }
  }
  EXPECT_EQ(runs[2].at("error"), "problem 'faulty': evaluate failed: faulty: evaluate threw on purpose");
  EXPECT_EQ(runs[4].at("error"), "problem returned nan for candidate 0 of the batch");
  EXPECT_NE(r.out.find("(2 failed)"), std::string::npos) << r.out;
}
