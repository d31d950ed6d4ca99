// `noisebench export`: tidy CSV and the IOHprofiler layout.
#include "report_fixture.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <noisebench/reports/export.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <unistd.h>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace reports_test;

namespace {

/// (cell, run) -> evaluations of the ok runs of the store.
std::map<std::pair<int, int>, long> ok_runs() {
  std::map<std::pair<int, int>, long> out;
  std::istringstream in(read_file(store().results / "runs.jsonl"));
  for (std::string line; std::getline(in, line);) {
    const json j = json::parse(line);
    if (j["status"] == "ok") out[{j["cell"].get<int>(), j["run"].get<int>()}] = j["evaluations"].get<long>();
  }
  return out;
}

}  // namespace

TEST(Export, CsvHasOneTidyRowPerRun) {
  const auto& s = store();
  ASSERT_TRUE(s.error.empty()) << s.error;
  std::istringstream in(read_file(s.csv / "runs.csv"));
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "cell,problem,noise,optimizer,noise.sigma,run,seed,status,evaluations,budget,iterations,value,believed,"
            "population_mean,assessment,wall_s,error");
  int rows = 0, failed = 0;
  for (std::string line; std::getline(in, line);) {
    ++rows;
    if (line.find(",failed,") != std::string::npos) {
      ++failed;
      EXPECT_NE(line.find("injected failure"), std::string::npos);
    }
  }
  EXPECT_EQ(rows, 19);  // 20 runs, one removed
  EXPECT_EQ(failed, 1);
  EXPECT_TRUE(fs::exists(s.csv / "traces.csv"));
}

TEST(Export, IohProfilerFilesParseAndHoldEveryRun) {
  const auto& s = store();
  ASSERT_TRUE(s.error.empty()) << s.error;
  const auto expected = ok_runs();
  std::multiset<long> evals_expected;
  for (const auto& [k, e] : expected) evals_expected.insert(e);
  std::multiset<long> evals_json, evals_dat;
  int json_files = 0;
  for (const auto& e : fs::recursive_directory_iterator(s.ioh)) {
    if (e.path().extension() != ".json") continue;
    ++json_files;
    const json meta = json::parse(read_file(e.path()));
    for (const char* key :
         {"version", "suite", "function_id", "function_name", "maximization", "algorithm", "attributes", "scenarios"}) {
      EXPECT_TRUE(meta.contains(key)) << key << " in " << e.path();
    }
    // IOHanalyzer reads a meta file with its current reader only when
    // compareVersion(version, "0.3.3") >= 0 (R/readFiles.R, check_format).
    ASSERT_TRUE(meta["version"].is_string());
    EXPECT_EQ(meta["version"], "0.3.3");
    EXPECT_EQ(meta["attributes"], json::array({"evaluations", "raw_y"}));
    EXPECT_TRUE(meta["algorithm"].contains("name"));
    EXPECT_EQ(meta["maximization"], false);
    EXPECT_EQ(e.path().filename().string(), "IOHprofiler_f" + std::to_string(meta["function_id"].get<int>()) + "_" +
                                                meta["function_name"].get<std::string>() + ".json");
    for (const auto& sc : meta["scenarios"]) {
      EXPECT_EQ(sc["dimension"], 3);
      for (const char* key : {"dimension", "path", "runs"}) EXPECT_TRUE(sc.contains(key)) << key;
      const fs::path dat = e.path().parent_path() / sc["path"].get<std::string>();
      ASSERT_TRUE(fs::exists(dat)) << dat;
      for (const auto& r : sc["runs"]) evals_json.insert(r["evals"].get<long>());
      // Blocks: a header line "evaluations raw_y", then rows; the last row of
      // a block is the run's final evaluation count.
      std::istringstream in(read_file(dat));
      int blocks = 0;
      long last = -1;
      for (std::string line; std::getline(in, line);) {
        if (line == "evaluations raw_y") {
          if (last >= 0) evals_dat.insert(last);
          ++blocks;
          last = -1;
          continue;
        }
        std::istringstream row(line);
        long ev;
        double y;
        ASSERT_TRUE(static_cast<bool>(row >> ev >> y)) << line;
        EXPECT_GT(ev, last) << "evaluations increase within a run";
        last = ev;
      }
      if (last >= 0) evals_dat.insert(last);
      EXPECT_EQ(blocks, static_cast<int>(sc["runs"].size()));
    }
  }
  EXPECT_EQ(json_files, 4);  // 2 algorithms x 2 functions (sphere under two noise levels)
  EXPECT_EQ(evals_json, evals_expected);
  EXPECT_EQ(evals_dat, evals_expected);
}

namespace {

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

}  // namespace

namespace {

/// A store of one sphere run in `dir` with the given labels: improvements to
/// 5 at 10 evaluations, then 3 and 2 both at 20; 30 evaluations used in all.
void write_one_run_store(const fs::path& dir, const std::string& problem_label, const std::string& optimizer_label) {
  fs::remove_all(dir);
  write(
      dir / "cells.json",
      json{{"runs", 1},
           {"cells",
            json::array({{{"cell", 0},
                          {"budget", 30},
                          {"problem", {{"plugin", "sphere"}, {"label", problem_label}, {"params", {{"dimension", 2}}}}},
                          {"noise", {{"label", "none"}, {"layers", json::array()}}},
                          {"optimizer",
                           {{"plugin", "random_search"}, {"label", optimizer_label}, {"params", json::object()}}}}})}}
          .dump());
  write(dir / "traces" / "t.csv",
        "iteration,evaluations,true_value,believed,population_mean,positions_mean\n"
        "0,10,5,,,\n1,20,3,,,\n2,20,2,,,\n3,25,4,,,\n");
  write(dir / "runs.jsonl", json{{"cell", 0},
                                 {"run", 0},
                                 {"status", "ok"},
                                 {"evaluations", 30},
                                 {"value", 4},
                                 {"trace", "traces/t.csv"},
                                 {"recommendation", {0.1, 0.2}}}
                                    .dump() +
                                "\n");
}

}  // namespace

TEST(Export, IohKeepsTheBetterOfTwoImprovementsAtOneCount) {
  // Expected rows: 10 5, 20 2, 30 2.
  const fs::path dir = fs::temp_directory_path() / ("noisebench-ioh-same-count-" + std::to_string(::getpid()));
  write_one_run_store(dir, "sphere", "rs");
  const auto data = noisebench::reports::load_results(dir, nullptr);
  const auto files = noisebench::reports::export_iohprofiler(data, dir / "ioh");
  fs::path dat;
  for (const auto& f : files) {
    if (f.extension() == ".dat") dat = dir / "ioh" / f;
  }
  ASSERT_FALSE(dat.empty());
  EXPECT_EQ(read_file(dat), "evaluations raw_y\n10 5\n20 2\n30 2\n");
  fs::remove_all(dir);
}

TEST(Export, LabelsOfDotsStayInsideTheExportDirectory) {
  // Labels name folders and files: ".." must not climb out of the export.
  const fs::path dir = fs::temp_directory_path() / ("noisebench-ioh-dots-" + std::to_string(::getpid()));
  write_one_run_store(dir, "..", "..");
  const auto data = noisebench::reports::load_results(dir, nullptr);
  const auto files = noisebench::reports::export_iohprofiler(data, dir / "ioh");
  ASSERT_EQ(files.size(), 2u);
  for (const auto& f : files) {
    const fs::path where = fs::weakly_canonical(dir / "ioh" / f);
    const auto rel = where.lexically_relative(fs::weakly_canonical(dir / "ioh"));
    EXPECT_NE(*rel.begin(), "..") << f;
    EXPECT_NE(f.string().front(), '.') << f;
    EXPECT_TRUE(fs::exists(where)) << where;
  }
  EXPECT_EQ(files[0].begin()->string(), "__");
  // Only the store's own files beside the export.
  std::vector<std::string> top;
  for (const auto& e : fs::directory_iterator(dir)) top.push_back(e.path().filename().string());
  std::sort(top.begin(), top.end());
  EXPECT_EQ(top, (std::vector<std::string>{"cells.json", "ioh", "runs.jsonl", "traces"}));
  fs::remove_all(dir);
}
