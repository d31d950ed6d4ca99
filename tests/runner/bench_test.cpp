// noisebench bench: Google Benchmark output for every component of a matrix.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <set>

using namespace noisebench;
using nlohmann::json;

namespace {

std::set<std::string> names_in(const json& j) {
  std::set<std::string> out;
  for (const auto& b : j.at("benchmarks")) out.insert(b.at("name").get<std::string>());
  return out;
}

const json* find_benchmark(const json& j, const std::string& name) {
  for (const auto& b : j.at("benchmarks")) {
    if (b.at("name") == name) return &b;
  }
  return nullptr;
}

}  // namespace

TEST(Bench, OneBenchmarkPerComponentWithGoogleBenchmarkJson) {
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({"name": "b", "runs": 1, "budget": {"evaluations": 200},
    "problems": [{"plugin": "sphere", "params": {"dimension": 5}}],
    "noise": [{"plugin": "gaussian", "params": {"sigma": 0.5}}],
    "optimizers": [{"label": "RS", "plugin": "random_search"}]})");
  const auto r = test::noisebench("bench '" + (dir / "m.json").string() + "' --out '" + (dir / "t.json").string() +
                                  "' --benchmark_min_time=0.01");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json j = json::parse(test::read_file(dir / "t.json"));
  EXPECT_EQ(names_in(j), (std::set<std::string>{"problem/sphere/d:5/batch:1", "problem/sphere/d:5/batch:20",
                                                "noise/gaussian", "optimizer/RS/sphere"}));
  EXPECT_EQ(j.at("context").at("noisebench_version"), "0.1.0");
  EXPECT_TRUE(j.at("context").contains("plugin:random_search"));
  const json* p = find_benchmark(j, "problem/sphere/d:5/batch:20");
  ASSERT_NE(p, nullptr);
  EXPECT_GT(p->at("overhead_ratio").get<double>(), 0.0);
  EXPECT_GT(p->at("raw_ns_per_candidate").get<double>(), 0.0);
  const json* o = find_benchmark(j, "optimizer/RS/sphere");
  ASSERT_NE(o, nullptr);
  EXPECT_EQ(o->at("evaluations_per_run").get<double>(), 200.0);
  EXPECT_GE(o->at("overhead_ns_per_evaluation").get<double>(), 0.0);
}

TEST(Bench, FilterAndExtraPluginDirectories) {
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({"name": "b", "runs": 1, "budget": {"evaluations": 100},
    "problems": [{"plugin": "faulty"}], "optimizers": [{"plugin": "random_search"}]})");
  const auto r = test::noisebench("--plugin-dir '" NOISEBENCH_TEST_FIXTURE_DIR "/faulty' bench '" +
                                  (dir / "m.json").string() + "' --out '" + (dir / "t.json").string() +
                                  "' --benchmark_min_time=0.01 --benchmark_filter=problem/");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const json j = json::parse(test::read_file(dir / "t.json"));
  EXPECT_EQ(names_in(j), (std::set<std::string>{"problem/faulty/d:2/batch:1", "problem/faulty/d:2/batch:20"}));
}

TEST(Bench, UnknownFlagsAreRefused) {
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({"name": "b", "runs": 1, "budget": {"evaluations": 100},
    "problems": [{"plugin": "sphere"}], "optimizers": [{"plugin": "random_search"}]})");
  const auto r = test::noisebench("bench '" + (dir / "m.json").string() + "' --benchmark_nonsense=1");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out,
            "noisebench: error: bench: unrecognised argument '--benchmark_nonsense=1' (Google Benchmark's flags are "
            "--benchmark_filter, --benchmark_min_time, --benchmark_repetitions, ...: see noisebench bench --help)\n");
}

TEST(Bench, AFilterThatMatchesNothingOrAnOutputInNoDirectoryIsAnError) {
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({"name": "b", "runs": 1, "budget": {"evaluations": 100},
    "problems": [{"plugin": "sphere"}], "optimizers": [{"plugin": "random_search"}]})");
  const std::string m = "bench '" + (dir / "m.json").string() + "'";
  for (const char* filter : {"--benchmark_filter=[", "--benchmark_filter=no_such_benchmark"}) {
    const auto r = test::noisebench(m + " '" + filter + "'");
    EXPECT_EQ(r.exit_code, 2) << filter << "\n" << r.out;
    EXPECT_NE(r.out.find("noisebench: error: bench: no benchmark ran: --benchmark_filter matched none (or is not a "
                         "valid regular expression)\n"),
              std::string::npos)
        << r.out;
  }
  const std::string out = (dir / "no" / "t.json").string();
  const auto r = test::noisebench(m + " --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out, "noisebench: error: bench: --out must be in an existing directory, got '" + out +
                       "' (no directory '" + (dir / "no").string() + "')\n");
}

TEST(Bench, AFailedBenchLeavesOutAsItWasAndAStoresOwnFilesAndLinksAreRefused) {
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({"name": "b", "runs": 1, "budget": {"evaluations": 100},
    "problems": [{"plugin": "sphere", "params": {"dimension": 2}}], "optimizers": [{"plugin": "random_search"}]})");
  const std::string m = "bench '" + (dir / "m.json").string() + "' --benchmark_min_time=0.01";
  // A failed bench (its filter matches nothing) leaves an existing --out as it was.
  test::write_file(dir / "t.json", "precious");
  auto r = test::noisebench(m + " --benchmark_filter=no_such_benchmark --out '" + (dir / "t.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(test::read_file(dir / "t.json"), "precious");
  // A results store's own files are refused, whatever the filter, and left as they were.
  ASSERT_EQ(
      test::noisebench("run '" + (dir / "m.json").string() + "' --out '" + (dir / "s").string() + "' -q").exit_code, 0);
  const std::string runs = test::read_file(dir / "s" / "runs.jsonl");
  ASSERT_FALSE(runs.empty());
  for (const char* name : {"runs.jsonl", "cells.json", "matrix.json", "manifest.json"}) {
    const std::string out = (dir / "s" / name).string();
    std::string command = m;
    command += " --out '";
    command += out;
    command += "'";
    r = test::noisebench(command);
    EXPECT_EQ(r.exit_code, 2) << name << "\n" << r.out;
    EXPECT_EQ(r.out, "noisebench: error: bench: --out must not replace the results store's own " + std::string(name) +
                         ", got '" + out + "' (name another file, e.g. '" + (dir / "s" / "timing.json").string() +
                         "')\n");
  }
  EXPECT_EQ(test::read_file(dir / "s" / "runs.jsonl"), runs);
  // A symbolic link is refused, and what it points at is left as it was.
  std::filesystem::create_symlink(dir / "s" / "runs.jsonl", dir / "link.json");
  r = test::noisebench(m + " --out '" + (dir / "link.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_EQ(r.out, "noisebench: error: bench: --out must not be a symbolic link, got '" + (dir / "link.json").string() +
                       "'\n");
  EXPECT_EQ(test::read_file(dir / "s" / "runs.jsonl"), runs);
  // Another name inside the store is written, and no temporary file is left.
  r = test::noisebench(m + " --benchmark_filter=problem/ --out '" + (dir / "s" / "timing.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_FALSE(json::parse(test::read_file(dir / "s" / "timing.json")).at("benchmarks").empty());
  for (const auto& e : std::filesystem::directory_iterator(dir / "s")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}
