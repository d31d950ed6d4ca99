#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace noisebench;
using nlohmann::json;

namespace {

Matrix small(int runs = 2) {
  json d = json::parse(R"({"name": "r", "runs": 2, "budget": {"evaluations": 10},
    "problems": [{"plugin": "sphere", "params": {"dimension": 2}}],
    "optimizers": [{"plugin": "random_search"}]})");
  d["runs"] = runs;
  return Matrix::from_json(d, "m.json", test::bundled());
}

RunRecord record(std::size_t cell, int run) {
  RunRecord r;
  r.cell = cell;
  r.run = run;
  r.problem = "sphere";
  r.noise = "none";
  r.optimizer = "random_search";
  r.value = 1.5;
  r.believed = std::numeric_limits<double>::quiet_NaN();
  r.recommendation = {0.25, -1};
  return r;
}

}  // namespace

TEST(RunRecord, RoundTripsThroughJsonWithTheContractFields) {
  RunRecord r = record(3, 4);
  r.population_mean = 2.5;
  r.error = "boom";
  r.status = "failed";
  const json j = r.to_json();
  for (const char* f : {"problem", "noise", "optimizer", "run", "seed", "status", "evaluations", "value", "believed",
                        "recommendation", "population_mean", "wall_s", "error"}) {
    EXPECT_TRUE(j.contains(f)) << f;
  }
  EXPECT_TRUE(j.at("believed").is_null());  // NaN is stored as null
  const RunRecord back = RunRecord::from_json(j);
  EXPECT_EQ(back.cell, 3u);
  EXPECT_EQ(back.run, 4);
  EXPECT_EQ(back.value, 1.5);
  EXPECT_TRUE(std::isnan(back.believed));
  EXPECT_EQ(*back.population_mean, 2.5);
  EXPECT_EQ(back.recommendation, (std::vector<double>{0.25, -1}));
  EXPECT_EQ(back.error, "boom");
}

TEST(ResultsStore, WritesTheLayoutAndRefusesToOverwrite) {
  test::TempDir dir;
  const Matrix m = small();
  {
    ResultsStore store(dir.path(), m, false, json{{"noisebench_version", "x"}});
    store.append(record(0, 0));
    store.append(record(0, 0));  // a duplicate is ignored
    EXPECT_EQ(store.size(), 1u);
    EXPECT_TRUE(store.has(0, 0));
    EXPECT_FALSE(store.has(0, 1));
  }
  for (const char* f : {"matrix.json", "manifest.json", "cells.json", "runs.jsonl"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  try {
    ResultsStore again(dir.path(), m, false, json::object());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), dir.path().string() +
                                         ": output directory already holds results; pass --resume to continue them "
                                         "or choose another --out");
  }
}

TEST(ResultsStore, ResumeDropsATornLineAndKeepsWholeOnes) {
  test::TempDir dir;
  const Matrix m = small();
  {
    ResultsStore store(dir.path(), m, false, json::object());
    store.append(record(0, 0));
  }
  {
    std::ofstream out(dir / "runs.jsonl", std::ios::app);
    out << R"({"cell": 0, "run": 1, "probl)";  // killed mid-write
  }
  ResultsStore store(dir.path(), m, true, json::object());
  EXPECT_TRUE(store.has(0, 0));
  EXPECT_FALSE(store.has(0, 1));
  store.append(record(0, 1));
  const auto runs = ResultsStore::read_runs(dir.path());
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].run, 1);
}

TEST(ResultsStore, ResumeRefusesAnotherMatrix) {
  test::TempDir dir;
  { ResultsStore store(dir.path(), small(2), false, json::object()); }
  try {
    ResultsStore store(dir.path(), small(3), true, json::object());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--resume refused: the stored matrix differs from the one given"),
              std::string::npos);
  }
}
