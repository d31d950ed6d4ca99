// `noisebench report` on a small real store: table numbers, figures, links.
#include "report_fixture.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>

#include <cmath>
#include <map>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace reports_test;

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"')
      quoted = !quoted;
    else if (c == ',' && !quoted) {
      out.push_back(cur);
      cur.clear();
    } else
      cur += c;
  }
  out.push_back(cur);
  return out;
}

}  // namespace

TEST(Report, StoreAndReportAreMade) {
  const auto& s = store();
  ASSERT_TRUE(s.error.empty()) << s.error;
  EXPECT_TRUE(fs::exists(s.report / "index.html"));
  EXPECT_TRUE(fs::exists(s.report / "report.md"));
  for (const char* f :
       {"sphere.md", "sphere.tex", "sphere.csv", "ranks.md", "ranks.tex", "ranks.csv", "timing.csv", "failures.csv"}) {
    EXPECT_TRUE(fs::exists(s.report / "tables" / f)) << f;
  }
}

TEST(Report, TablesHoldTheMeansAndStdsOfRunsJsonl) {
  const auto& s = store();
  ASSERT_TRUE(s.error.empty()) << s.error;
  std::map<int, std::vector<double>> values;
  std::istringstream in(read_file(s.results / "runs.jsonl"));
  for (std::string line; std::getline(in, line);) {
    const json j = json::parse(line);
    if (j["status"] == "ok") values[j["cell"].get<int>()].push_back(j["value"].get<double>());
  }
  ASSERT_EQ(values.size(), 4u);
  std::istringstream csv(read_file(s.report / "tables" / "sphere.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "noise,optimizer,cell,n,expected,failed,mean,std,best,significant,p,p_holm");
  int rows = 0;
  while (std::getline(csv, line)) {
    const auto f = split(line);
    ASSERT_EQ(f.size(), 12u) << line;
    const auto& v = values.at(std::stoi(f[2]));
    double mean = 0, ss = 0;
    for (double x : v) mean += x;
    mean /= static_cast<double>(v.size());
    for (double x : v) ss += (x - mean) * (x - mean);
    const double sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
    EXPECT_EQ(std::stoi(f[3]), static_cast<int>(v.size()));
    EXPECT_EQ(std::stoi(f[4]), 5);
    EXPECT_NEAR(std::stod(f[6]), mean, 1e-9 * std::abs(mean));
    EXPECT_NEAR(std::stod(f[7]), sd, 1e-9 * std::abs(sd));
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  const std::string md = read_file(s.report / "report.md");
  EXPECT_NE(md.find("(4/5)"), std::string::npos) << "cells missing runs must say n/expected";
  EXPECT_NE(md.find("injected failure <for the report>"), std::string::npos);
  const std::string tex = read_file(s.report / "tables" / "sphere.tex");
  EXPECT_NE(tex.find("\\toprule"), std::string::npos);
}

TEST(Report, FiguresAreValidSvgAndPngWithDataAndScript) {
  const auto& s = store();
  ASSERT_TRUE(s.error.empty()) << s.error;
  std::map<std::string, int> kinds;
  for (const auto& e : fs::directory_iterator(s.report / "figures")) {
    const fs::path p = e.path();
    if (p.extension() == ".svg") {
      const std::string text = read_file(p);
      ASSERT_FALSE(text.empty()) << p;
      std::string root, why;
      EXPECT_TRUE(well_formed_xml(text, root, why)) << p << ": " << why;
      EXPECT_EQ(root, "svg") << p;
      fs::path png = p;
      png.replace_extension(".png");
      const std::string bytes = read_file(png);
      ASSERT_GT(bytes.size(), 8u) << png;
      EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png;
      for (const char* ext : {".dat", ".gp"}) {
        fs::path side = p;
        side.replace_extension(ext);
        EXPECT_TRUE(fs::exists(side)) << side;
      }
      ++kinds[p.stem().string().substr(0, p.stem().string().find('_'))];
    }
  }
  EXPECT_EQ(kinds["convergence"], 2);
  EXPECT_EQ(kinds["population"], 2);
  EXPECT_EQ(kinds["final"], 1);
  EXPECT_EQ(kinds["trajectory"], 1);
  // The trajectory's caption says how far the robot went and how much it
  // turned (the fixture's file has headings but no wheel speeds).
  const std::string html = read_file(s.report / "index.html");
  EXPECT_NE(html.find("Robot 1: path 0.51, turned 1.0 rad."), std::string::npos) << html;
  // Final bars on a linear axis start at 0; on a log axis there is no such range.
  for (const auto& e : fs::directory_iterator(s.report / "figures")) {
    if (e.path().extension() != ".gp" || !e.path().stem().string().starts_with("final_")) continue;
    const std::string gp = read_file(e.path());
    const bool log = gp.find("set logscale y") != std::string::npos;
    EXPECT_NE(log, gp.find("set yrange [0:*]") != std::string::npos) << gp;
  }
  // Anytime views of the two problems (sphere under two noise labels; no
  // group of several problems within one noise label).
  EXPECT_EQ(kinds["ecdf"], 2);
  EXPECT_EQ(kinds["fixed"], 2);
}

TEST(Report, IndexLinksOnlyToFilesThatExist) {
  const auto& s = store();
  ASSERT_TRUE(s.error.empty()) << s.error;
  const std::string html = read_file(s.report / "index.html");
  const std::regex link("(?:href|src)=\"([^\"]*)\"");
  int links = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator(); ++it) {
    const std::string target = (*it)[1];
    if (target.rfind('#', 0) == 0) continue;  // in-page anchor
    EXPECT_EQ(target.find("://"), std::string::npos) << target;
    EXPECT_NE(target.front(), '/') << target;
    EXPECT_TRUE(fs::exists(s.report / target)) << target;
    ++links;
  }
  EXPECT_GT(links, 20);
  EXPECT_NE(html.find("injected failure &lt;for the report&gt;"), std::string::npos);
  EXPECT_NE(html.find("sphere/d:30"), std::string::npos) << "timing table folded in";
  EXPECT_NE(html.find("items_per_second"), std::string::npos);
}

TEST(Report, RejectsADirectoryWithoutResults) {
  std::string out;
  const fs::path empty = fs::temp_directory_path() / "noisebench-reports-test-empty";
  fs::create_directories(empty);
  EXPECT_EQ(run(std::string("'") + NOISEBENCH_TEST_BINARY + "' report '" + empty.string() + "'", out), 2) << out;
  EXPECT_NE(out.find(empty.string() + ": no cells.json: not a results directory"), std::string::npos) << out;
  // A damaged cells.json is named with what is wrong in it, not as missing.
  std::ofstream(empty / "cells.json") << "{\"cells\":";
  EXPECT_EQ(run(std::string("'") + NOISEBENCH_TEST_BINARY + "' report '" + empty.string() + "'", out), 2) << out;
  EXPECT_NE(out.find((empty / "cells.json").string() + ": malformed JSON"), std::string::npos) << out;
  std::ofstream(empty / "cells.json") << "[]";
  EXPECT_EQ(run(std::string("'") + NOISEBENCH_TEST_BINARY + "' export '" + empty.string() + "' --format csv --out '" +
                    (empty / "csv").string() + "'",
                out),
            2)
      << out;
  EXPECT_NE(out.find((empty / "cells.json").string() + ": cells must be an array of the store's cells"),
            std::string::npos)
      << out;
  fs::remove_all(empty);
}
