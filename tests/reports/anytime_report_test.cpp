// A reduced bbob-style study (sphere and rastrigin, known optimum 0, in 2 and
// 3 dimensions; random search and PSO) run by the real noisebench command:
// its report holds every anytime table and figure, renders in headless
// Chromium, and bad anytime options are refused with exit status 2.
#include "report_fixture.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace reports_test;

namespace {

struct Study {
  fs::path base, results, report;
  std::string error, output;
};

const Study& study() {
  static const Study s = [] {
    Study s;
    s.base = fs::temp_directory_path() / ("noisebench-anytime-study-" + std::to_string(::getpid()));
    fs::remove_all(s.base);
    fs::create_directories(s.base);
    s.results = s.base / "results";
    s.report = s.results / "report";
    const json matrix = {
        {"name", "reduced bbob-style study"},
        {"seed", 11},
        {"runs", 3},
        {"budget", {{"evaluations", 400}}},
        {"problems", json::array({{{"plugin", "sphere"}, {"sweep", {{"dimension", json::array({2, 3})}}}},
                                  {{"plugin", "rastrigin"}, {"sweep", {{"dimension", json::array({2, 3})}}}}})},
        {"optimizers", json::array({{{"label", "RS"}, {"plugin", "random_search"}},
                                    {{"label", "PSO"}, {"plugin", "pso"}, {"params", {{"swarm_size", 10}}}}})},
        {"report", {{"targets", {{"per_decade", 2}}}, {"budgets", json::array({20, 100, 400})}}}};
    std::ofstream(s.base / "matrix.json") << matrix.dump(2);
    const std::string exe = NOISEBENCH_TEST_BINARY;
    std::string out;
    if (run("'" + exe + "' -q run '" + (s.base / "matrix.json").string() + "' --out '" + s.results.string() + "'",
            out) != 0) {
      s.error = "run failed: " + out;
    } else if (run("'" + exe + "' report '" + s.results.string() + "'", s.output) != 0) {
      s.error = "report failed: " + s.output;
    }
    return s;
  }();
  struct Remove {
    fs::path dir;
    ~Remove() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  };
  static const Remove remove{s.base};
  return s;
}

std::vector<std::string> group_ids() {
  std::vector<std::string> ids{"all", "dim2", "dim3"};
  for (const auto& e : fs::directory_iterator(study().report / "tables")) {
    const std::string n = e.path().filename().string();
    if (n.rfind("ert_", 0) == 0 && n.ends_with(".csv") && n != "ert_overview.csv")
      ids.push_back(n.substr(4, n.size() - 8));
  }
  return ids;
}

}  // namespace

TEST(AnytimeReport, WritesEveryTableAndFigure) {
  const auto& s = study();
  ASSERT_TRUE(s.error.empty()) << s.error;
  const auto ids = group_ids();
  ASSERT_EQ(ids.size(), 7u) << "three groups and four problems";
  for (const char* ext : {".md", ".tex", ".csv"}) {
    EXPECT_TRUE(fs::exists(s.report / "tables" / (std::string("ert_overview") + ext))) << ext;
  }
  for (const auto& id : ids) {
    if (id.rfind("dim", 0) != 0 && id != "all") {
      for (const char* ext : {".md", ".tex", ".csv"})
        EXPECT_TRUE(fs::exists(s.report / "tables" / ("ert_" + id + ext))) << id;
    }
    for (const char* ext : {".md", ".tex", ".csv"}) {
      EXPECT_TRUE(fs::exists(s.report / "tables" / ("fixed_budget_" + id + ext))) << id << ext;
    }
    for (const std::string kind : {"ecdf_", "fixed_budget_"}) {
      for (const char* ext : {".dat", ".gp", ".svg", ".png"}) {
        const fs::path f = s.report / "figures" / (kind + id + ext);
        ASSERT_TRUE(fs::exists(f)) << f;
        EXPECT_GT(fs::file_size(f), 100u) << f;
      }
      std::string root, why;
      EXPECT_TRUE(well_formed_xml(read_file(s.report / "figures" / (kind + id + ".svg")), root, why)) << why;
      EXPECT_EQ(root, "svg");
    }
  }
  // The matrix's report object set 2 targets per decade: 10^2 .. 10^-8 is 21
  // targets, so 21 rows per (cell) in each problem's CSV; budgets 20, 100, 400.
  const std::string csv = read_file(s.report / "tables" / ("ert_" + ids[3] + ".csv"));
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 21 * 2) << csv;
  const std::string fb = read_file(s.report / "tables" / "fixed_budget_all.csv");
  EXPECT_NE(fb.find("all,20,RS,"), std::string::npos) << fb;
  EXPECT_NE(fb.find("all,400,PSO,12,"), std::string::npos) << fb;  // 4 problems x 3 runs
  // The ECDF of "all": 4 problems x 3 runs x 21 targets pairs per optimizer, and the reference.
  const std::string ecdf = read_file(s.report / "figures" / "ecdf_all.dat");
  EXPECT_NE(ecdf.find("# optimizer: RS (252 pairs)"), std::string::npos) << ecdf.substr(0, 300);
  EXPECT_NE(ecdf.find("# optimizer: best of all (252 pairs)"), std::string::npos);
}

TEST(AnytimeReport, HtmlHasASectionPerView) {
  const auto& s = study();
  ASSERT_TRUE(s.error.empty()) << s.error;
  const std::string html = read_file(s.report / "index.html");
  for (const char* id : {"id=\"ert\"", "id=\"ecdf\"", "id=\"fixed-budget\"", "figures/ecdf_all.svg",
                         "figures/fixed_budget_dim2.svg", "ERT overview"}) {
    EXPECT_NE(html.find(id), std::string::npos) << id;
  }
  const std::string md = read_file(s.report / "report.md");
  EXPECT_NE(md.find("## Runtime ECDFs"), std::string::npos);
  EXPECT_NE(md.find("## Fixed budget"), std::string::npos);
}

TEST(AnytimeReport, RendersInHeadlessChromium) {
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "/usr/bin/chromium is not installed (Debian package chromium)";
  const auto& s = study();
  ASSERT_TRUE(s.error.empty()) << s.error;
  const fs::path profile = fs::temp_directory_path() / ("noisebench-chromium-anytime-" + std::to_string(::getpid()));
  const fs::path shot = profile.string() + "-shot.png";
  fs::remove_all(profile);
  const std::string cmd =
      "timeout 120 /usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-background-networking "
      "--disable-component-update --disable-sync --no-first-run --enable-logging=stderr --v=0 --user-data-dir='" +
      profile.string() + "' --screenshot='" + shot.string() + "' --window-size=1200,900 'file://" +
      fs::absolute(s.report / "index.html").string() + "'";
  std::string out;
  EXPECT_EQ(run(cmd, out), 0) << out;
  EXPECT_EQ(out.find("Uncaught"), std::string::npos) << out;
  EXPECT_EQ(out.find("ERR_FILE_NOT_FOUND"), std::string::npos) << out;
  EXPECT_GT(read_file(shot).size(), 1000u) << out;
  fs::remove_all(profile);
  fs::remove(shot);
}

TEST(AnytimeReport, BadOptionsExitWithStatus2) {
  const auto& s = study();
  ASSERT_TRUE(s.error.empty()) << s.error;
  const std::string exe = std::string("'") + NOISEBENCH_TEST_BINARY + "' report '" + s.results.string() + "' --out '" +
                          (s.base / "bad").string() + "' --no-figures ";
  const std::pair<const char*, const char*> cases[] = {
      {"--targets 0.5,x", "report: --targets must be finite numbers separated by commas, got '0.5,x'"},
      {"--target-range 2", "report: --target-range must be two exponents FROM,TO, got '2'"},
      {"--target-range=-8,2",
       "report: target range must go from a larger to a smaller delta-f exponent (e.g. 2 to -8), got [-8.0,2.0]"},
      {"--targets-per-decade 0", "report: targets per decade must be in [1, 100], got 0"},
      {"--budgets 10,0.5", "report: --budgets must be whole evaluation counts in [1, 9e15], got 0.5 in '10,0.5'"},
      // Read as strictly as the matrix's report section.
      {"--budgets 100,100", "report: --budgets must list each value once, got 100 twice in '100,100'"},
      {"--targets 1,1.0", "report: --targets must list each value once, got 1.0 twice in '1,1.0'"},
      {"--targets 0x10", "report: --targets must be finite numbers separated by commas, got '0x10'"},
      {"--budgets ' 5,+7'", "report: --budgets must be finite numbers separated by commas, got ' 5,+7'"},
      {"--budgets 1,,2", "report: --budgets must be finite numbers separated by commas, got '1,,2'"},
      {"--budgets 9223372036854775807",
       "report: --budgets must be whole evaluation counts in [1, 9e15], got 9.223372036854776e+18 in "
       "'9223372036854775807'"},
      {"--targets 1,2 --targets-per-decade 3",
       "report: --targets replaces the delta-f grid: give either --targets or --targets-per-decade, not both"},
      {"--targets 1,2 --target-range 1,0",
       "report: --targets replaces the delta-f grid: give either --targets or --target-range, not both"},
  };
  for (const auto& [args, message] : cases) {
    std::string out;
    EXPECT_EQ(run(exe + args, out), 2) << args << ": " << out;
    EXPECT_NE(out.find(message), std::string::npos) << args << ": " << out;
  }
  // A bad "report" object in the matrix is refused before anything runs.
  std::ofstream(s.base / "bad.json") << R"({"name": "x", "runs": 1, "budget": {"evaluations": 10},
    "problems": [{"plugin": "sphere"}], "optimizers": [{"plugin": "random_search"}], "report": {"budget": [1]}})";
  std::string out;
  EXPECT_EQ(run(std::string("'") + NOISEBENCH_TEST_BINARY + "' validate '" + (s.base / "bad.json").string() + "'", out),
            2)
      << out;
  EXPECT_NE(out.find("unknown field 'budget'"), std::string::npos) << out;
  EXPECT_NE(out.find("did you mean 'budgets'"), std::string::npos) << out;
}

TEST(AnytimeReport, CustomTargetsOnTheCommandLine) {
  const auto& s = study();
  ASSERT_TRUE(s.error.empty()) << s.error;
  const fs::path out_dir = s.base / "absolute";
  std::string out;
  ASSERT_EQ(run(std::string("'") + NOISEBENCH_TEST_BINARY + "' report '" + s.results.string() + "' --out '" +
                    out_dir.string() + "' --no-figures --targets 10,1,0.1 --budgets 50",
                out),
            0)
      << out;
  const std::string csv = read_file(out_dir / "tables" / "fixed_budget_all.csv");
  EXPECT_EQ(csv.find(",400,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("all,50,RS,"), std::string::npos) << csv;
  const std::string md = read_file(out_dir / "tables" / "ert_overview.md");
  EXPECT_NE(md.find("f = 0.1"), std::string::npos) << md;
}
