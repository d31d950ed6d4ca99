// Parallel figure rendering: the report's figure files are the same bytes
// whatever the number of gnuplot processes, and `report --jobs` is checked.
#include "report_fixture.hpp"

#include <noisebench/reports/report.hpp>

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace fs = std::filesystem;
using namespace reports_test;

namespace {

/// Every file of `dir` (not recursive) by name, with its bytes.
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file()) out[e.path().filename().string()] = read_file(e.path());
  }
  return out;
}

noisebench::reports::ReportSummary report_with(const fs::path& results, const fs::path& out, unsigned processes) {
  noisebench::reports::ReportOptions o;
  o.figures.processes = processes;
  o.threads = processes;
  return noisebench::reports::write_report(results, out, nullptr, o);
}

}  // namespace

TEST(Render, FiguresAreByteIdenticalWithOneAndSeveralProcesses) {
  const auto& s = store();
  ASSERT_TRUE(s.error.empty()) << s.error;
  const fs::path base = s.base / "render";
  const auto one = report_with(s.results, base / "one", 1);
  ASSERT_GT(one.figures, 5u) << "figures must be rendered for the comparison to mean anything";
  const auto reference = files_of(base / "one" / "figures");
  std::size_t images = 0;
  for (const auto& [name, bytes] : reference) {
    const std::string ext = fs::path(name).extension().string();
    if (ext == ".svg" || ext == ".png") {
      ++images;
      EXPECT_FALSE(bytes.empty()) << name;
    }
  }
  EXPECT_EQ(images, 2 * one.figures);
  // 2: the batches of a small report are single figures; 3: uneven shares.
  for (unsigned processes : {2u, 3u}) {
    std::string name = std::to_string(processes);
    name.insert(name.begin(), 'p');  // not "p" + s: GCC 12 warns falsely (-Wrestrict) on that form
    const fs::path dir = base / name;
    const auto many = report_with(s.results, dir, processes);
    EXPECT_EQ(many.figures, one.figures);
    const auto got = files_of(dir / "figures");
    ASSERT_EQ(got.size(), reference.size()) << processes << " processes";
    for (const auto& [name, bytes] : reference) {
      const auto it = got.find(name);
      ASSERT_NE(it, got.end()) << name << " missing with " << processes << " processes";
      EXPECT_TRUE(it->second == bytes) << name << " differs between 1 and " << processes << " processes";
    }
  }
}

TEST(Render, ReportJobsMustBePositive) {
  const auto& s = store();
  ASSERT_TRUE(s.error.empty()) << s.error;
  std::string out;
  const std::string cmd = std::string("'") + NOISEBENCH_TEST_BINARY + "' report '" + s.results.string() + "' --out '" +
                          (s.base / "render-bad").string() + "' --jobs 0";
  EXPECT_EQ(run(cmd, out), 2) << out;
  EXPECT_NE(out.find("report: --jobs must be >= 1, got 0"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(s.base / "render-bad" / "index.html"));
  // -1 is a number like 0, not "not given".
  EXPECT_EQ(run(cmd.substr(0, cmd.size() - 1) + "-1", out), 2) << out;
  EXPECT_NE(out.find("report: --jobs must be >= 1, got -1"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(s.base / "render-bad" / "index.html"));
}

TEST(Render, AGnuplotNamedOnTheCommandLineMustExist) {
  const auto& s = store();
  ASSERT_TRUE(s.error.empty()) << s.error;
  for (const std::string& gnuplot : {(s.base / "no-such-gnuplot").string(), std::string("no-such-gnuplot-on-path")}) {
    std::string out;
    const std::string cmd = std::string("'") + NOISEBENCH_TEST_BINARY + "' report '" + s.results.string() +
                            "' --out '" + (s.base / "render-gp").string() + "' --gnuplot '" + gnuplot + "'";
    EXPECT_EQ(run(cmd, out), 2) << out;
    EXPECT_EQ(out, "noisebench: error: report: --gnuplot must name an executable program, got '" + gnuplot + "'\n");
    EXPECT_FALSE(fs::exists(s.base / "render-gp" / "index.html"));
  }
}
