// What the report names its files after (labels made file-safe and kept
// within the file system's 255 bytes), and the thread pool that writes and
// reads them, whose failures reach the caller instead of ending the process.
#include "../../reports/src/text.hpp"

#include <noisebench/execute.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/reports/dataset.hpp>
#include <noisebench/reports/export.hpp>
#include <noisebench/reports/report.hpp>
#include <noisebench/results.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <atomic>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace noisebench;
using noisebench::reports::detail::for_each_index;
using noisebench::reports::detail::slug;

TEST(FileNames, ALongLabelIsCutAndKeepsAHashOfTheWhole) {
  EXPECT_EQ(slug("sphere / sigma 1"), "sphere_sigma_1");
  EXPECT_EQ(slug(std::string(120, 'a')), std::string(120, 'a'));  // at the limit: as it is
  const std::string a = slug(std::string(121, 'a'));
  const std::string b = slug(std::string(120, 'a') + "b");
  EXPECT_EQ(a.size(), 120u);
  EXPECT_EQ(a.substr(0, 112), std::string(111, 'a') + "_");
  EXPECT_NE(a, b) << "labels differing beyond the cut keep different names";
  EXPECT_EQ(a, slug(std::string(121, 'a'))) << "the same label, the same name";
}

TEST(FileNames, APoolRethrowsTheFailureOfTheLowestIndexWhateverTheThreads) {
  for (const unsigned threads : {1u, 2u, 8u}) {
    std::atomic<int> calls{0};
    const auto fn = [&](std::size_t k) {
      ++calls;
      if (k == 7 || k == 30) throw std::runtime_error("failed at " + std::to_string(k));
    };
    try {
      for_each_index(threads, 100, fn);
      ADD_FAILURE() << "no failure reached the caller with " << threads << " threads";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "failed at 7") << threads << " threads";
    }
    EXPECT_GE(calls.load(), 8) << "every index below the failure ran";
    EXPECT_LT(calls.load(), 100) << "no more indices were handed out after the failure";
    std::vector<int> seen(50, 0);
    for_each_index(threads, seen.size(), [&](std::size_t k) { ++seen[k]; });
    EXPECT_EQ(seen, std::vector<int>(50, 1)) << "each index once, with " << threads << " threads";
  }
}

TEST(FileNames, LabelsAsLongAsTheMatrixAllowsAreReportedAndExported) {
  // Problem and noise labels of 118 bytes each (a matrix allows 200): the
  // report's names for the pair (convergence_<problem>_<noise>.svg, ...)
  // would pass 255 bytes uncut; on several threads that failure ended the
  // process.
  const std::string problem(118, 'P'), noise(118, 'N');
  json doc = json::parse(R"({"name": "long", "seed": 3, "runs": 2, "budget": {"evaluations": 40},
    "problems": [{"plugin": "sphere", "params": {"dimension": 2}}],
    "noise": [{"plugin": "gaussian", "params": {"sigma": 0.5}}],
    "optimizers": [{"plugin": "random_search"}, {"plugin": "pso"}]})");
  doc["problems"][0]["label"] = problem;
  doc["noise"][0]["label"] = noise;
  const Matrix m = Matrix::from_json(doc, "long.json", test::bundled());
  test::TempDir dir;
  const fs::path results = dir / "results";
  {
    ResultsStore store(results, m, false, {{"noisebench_version", "test"}});
    for (const auto& cell : m.cells) {
      for (int run = 0; run < m.runs; ++run) {
        RunOutput out = execute_run(m, cell, run, test::bundled());
        out.record.trace = store.write_trace(cell.index, run, out.trace_csv);
        store.append(out.record);
      }
    }
  }
  reports::ReportOptions o;
  o.figures.processes = 2;
  o.threads = 2;
  const auto summary = reports::write_report(results, dir / "report", &test::bundled(), o);
  EXPECT_GT(summary.figures, 0u);
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "report")) {
    ++files;
    EXPECT_LE(e.path().filename().string().size(), 255u) << e.path();
  }
  EXPECT_GT(files, 10u);
  EXPECT_TRUE(fs::exists(dir / "report" / "figures" / ("convergence_" + slug(problem + "_" + noise) + ".gp")));
  const auto data = reports::load_results(results, &test::bundled());
  for (const auto format : {reports::ExportFormat::csv, reports::ExportFormat::iohprofiler}) {
    const auto written = reports::export_results(data, format, dir / "export");
    EXPECT_FALSE(written.empty());
    for (const auto& f : written) {
      for (const auto& part : f) EXPECT_LE(part.string().size(), 255u) << f;
    }
  }
}
