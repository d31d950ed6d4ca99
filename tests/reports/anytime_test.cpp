// Targets, ERT, bootstrap ranges, ECDF points and groups on hand-made runs
// whose numbers are worked out by hand in each test.
#include "../../reports/src/anytime_report.hpp"
#include "../../reports/src/figure_script.hpp"

#include <noisebench/error.hpp>
#include <noisebench/reports/anytime.hpp>
#include <noisebench/reports/dataset.hpp>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace noisebench;
using namespace noisebench::reports;

namespace {

/// A trace from (evaluations, noise-free value) rows.
std::vector<TracePoint> trace(std::initializer_list<std::pair<std::int64_t, double>> rows) {
  std::vector<TracePoint> t;
  std::int64_t it = 0;
  for (const auto& [e, y] : rows) {
    TracePoint p;
    p.iteration = it++;
    p.evaluations = e;
    p.true_value = y;
    p.believed = NAN;
    t.push_back(p);
  }
  return t;
}

const Sense kMin = Sense::minimize, kMax = Sense::maximize;

/// Three minimisation runs: A improves to 5, 1, 0.1 at 10, 20, 30 (30
/// evaluations used); B to 3, 0.5 at 10, 50 (50 used); C failed after 40.
std::vector<RunCurve> three_runs() {
  return {make_curve(trace({{10, 5}, {20, 1}, {30, 0.1}}), 30, kMin, true),
          make_curve(trace({{10, 3}, {30, 4}, {50, 0.5}}), 50, kMin, true),
          make_curve(trace({{10, 0.0}}), 40, kMin, false)};
}

}  // namespace

TEST(Anytime, CurveKeepsBestSoFarAndTheBetterValueAtOneCount) {
  const auto c = make_curve(trace({{5, 8}, {10, 9}, {10, 6}, {10, 7}, {12, NAN}, {20, 2}, {20, 1}}), 25, kMin, true);
  ASSERT_EQ(c.evaluations, (std::vector<std::int64_t>{5, 10, 20}));
  EXPECT_EQ(c.best, (std::vector<double>{8, 6, 1}));
  EXPECT_EQ(c.total, 25);
  EXPECT_TRUE(std::isnan(value_at(c, 4)));
  EXPECT_EQ(value_at(c, 15), 6);
  EXPECT_EQ(value_at(c, 1000), 1);
}

TEST(Anytime, ARecommendationBeforeAnyEvaluationCountsAtTheFirst) {
  const auto c = make_curve(trace({{0, 3}, {1, 2}, {10, 0.5}}), 10, kMin, true);
  ASSERT_EQ(c.evaluations, (std::vector<std::int64_t>{1, 10}));
  EXPECT_EQ(c.best, (std::vector<double>{2, 0.5}));
  EXPECT_EQ(hitting_time(c, 3.0, kMin), std::optional<std::int64_t>{1});
}

TEST(Anytime, ErtAndSuccessesByHand) {
  const auto runs = three_runs();
  // Target 1: A hits at 20, B at 50, C (failed) never: (20 + 50 + 40) / 2.
  auto e = estimate_ert(runs, 1.0, kMin, 7);
  EXPECT_EQ(e.successes, 2);
  EXPECT_EQ(e.runs, 3);
  EXPECT_DOUBLE_EQ(e.ert, 55.0);
  // Target 0.1: only A, at 30: (30 + 50 + 40) / 1.
  e = estimate_ert(runs, 0.1, kMin, 7);
  EXPECT_EQ(e.successes, 1);
  EXPECT_DOUBLE_EQ(e.ert, 120.0);
  // Target 10: A and B at their first row: (10 + 10 + 40) / 2.
  e = estimate_ert(runs, 10.0, kMin, 7);
  EXPECT_EQ(e.successes, 2);
  EXPECT_DOUBLE_EQ(e.ert, 30.0);
}

TEST(Anytime, NoRunHitsATarget) {
  const auto e = estimate_ert(three_runs(), 0.01, kMin, 7);
  EXPECT_EQ(e.successes, 0);
  EXPECT_EQ(e.runs, 3);
  EXPECT_TRUE(std::isinf(e.ert));
  EXPECT_TRUE(std::isinf(e.lo));
  EXPECT_TRUE(std::isinf(e.hi));
}

TEST(Anytime, AllRunsHitAtTheFirstEvaluation) {
  std::vector<RunCurve> runs;
  for (int k = 0; k < 4; ++k) runs.push_back(make_curve(trace({{1, 0.0}, {100, 0.0}}), 100, kMin, true));
  const auto e = estimate_ert(runs, 1e-8, kMin, 7);
  EXPECT_EQ(e.successes, 4);
  EXPECT_DOUBLE_EQ(e.ert, 1.0);
  EXPECT_DOUBLE_EQ(e.lo, 1.0);
  EXPECT_DOUBLE_EQ(e.hi, 1.0);
}

TEST(Anytime, Maximisation) {
  // Values rise: 0.2 at 10, 0.7 at 20, 0.9 at 40; the other run reaches 0.6 at 30 of 60.
  const std::vector<RunCurve> runs{make_curve(trace({{10, 0.2}, {20, 0.7}, {30, 0.5}, {40, 0.9}}), 40, kMax, true),
                                   make_curve(trace({{10, 0.1}, {30, 0.6}}), 60, kMax, true)};
  EXPECT_EQ(runs[0].best, (std::vector<double>{0.2, 0.7, 0.9}));
  EXPECT_EQ(hitting_time(runs[0], 0.7, kMax).value_or(-1), 20);
  EXPECT_FALSE(hitting_time(runs[1], 0.7, kMax).has_value());
  // Target 0.6: 20 and 30 -> 25; target 0.8: 40 and 60 (unsuccessful) -> 100.
  EXPECT_DOUBLE_EQ(estimate_ert(runs, 0.6, kMax, 1).ert, 25.0);
  const auto e = estimate_ert(runs, 0.8, kMax, 1);
  EXPECT_EQ(e.successes, 1);
  EXPECT_DOUBLE_EQ(e.ert, 100.0);
}

TEST(Anytime, BootstrapIsReproducibleAndHoldsTheEstimate) {
  const auto runs = three_runs();
  const auto a = estimate_ert(runs, 1.0, kMin, 42), b = estimate_ert(runs, 1.0, kMin, 42);
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  EXPECT_LE(a.lo, a.ert);
  EXPECT_GE(a.hi, a.ert);
  // One run hits at 10, the other spends 100 and misses: a simulated run
  // costs 100 k + 10 with k failures first, P(k) = 2^-(k+1). The 10 % quantile
  // is 10 (half the draws succeed at once); the 90 % quantile lies between
  // k = 2 (P(k <= 2) = 0.875) and k = 3: 210 to 310. ERT = 110.
  const std::vector<RunCurve> two{make_curve(trace({{10, 0.0}}), 10, kMin, true),
                                  make_curve(trace({{10, 5.0}}), 100, kMin, true)};
  const auto e = estimate_ert(two, 1.0, kMin, 3, 4000);
  EXPECT_DOUBLE_EQ(e.ert, 110.0);
  EXPECT_DOUBLE_EQ(e.lo, 10.0);
  EXPECT_GE(e.hi, 210.0);
  EXPECT_LE(e.hi, 310.0);
  EXPECT_LE(e.lo, e.ert);
  EXPECT_GE(e.hi, e.ert);
}

TEST(Anytime, EcdfPointsByHand) {
  // Runs x targets of three_runs at targets 10, 1, 0.1, 0.01: runtimes
  // A: 10 20 30 inf, B: 10 50 inf inf, C: inf x4 -> 12 pairs.
  const auto runs = three_runs();
  std::vector<double> rt;
  for (const auto& r : runs) {
    for (double t : {10.0, 1.0, 0.1, 0.01}) {
      const auto h = hitting_time(r, t, kMin);
      rt.push_back(h ? static_cast<double>(*h) : kInf);
    }
  }
  const auto pts = ecdf(rt, {5, 10, 25, 30, 50, 1000});
  ASSERT_EQ(pts.size(), 6u);
  const double expected[] = {0, 2, 3, 4, 5, 5};
  for (int k = 0; k < 6; ++k) EXPECT_DOUBLE_EQ(pts[k].fraction, expected[k] / 12.0) << pts[k].x;
}

TEST(Anytime, TargetGridIsCocos) {
  const auto g = delta_grid(AnytimeOptions{});
  ASSERT_EQ(g.size(), 51u);
  EXPECT_DOUBLE_EQ(g.front(), 100.0);
  EXPECT_NEAR(g[5], 10.0, 1e-12);
  EXPECT_NEAR(g.back(), 1e-8, 1e-22);
  AnytimeOptions o;
  o.per_decade = 1;
  o.from_exponent = 1;
  o.to_exponent = -1;
  EXPECT_EQ(delta_grid(o).size(), 3u);
}

TEST(Anytime, ReportOptionsFromTheMatrix) {
  const auto o = parse_anytime_options(
      json::parse(R"({"targets": {"per_decade": 2, "from": 1, "to": -3}, "budgets": [10, 100]})"), "m.json", {});
  EXPECT_EQ(o.per_decade, 2);
  EXPECT_EQ(o.to_exponent, -3);
  EXPECT_EQ(o.budgets, (std::vector<std::int64_t>{10, 100}));
  const auto abs = parse_anytime_options(json::parse(R"({"targets": {"values": [0.5, 0.6]}})"), "m.json", {});
  EXPECT_EQ(abs.absolute, (std::vector<double>{0.5, 0.6}));
  auto message = [](const char* text) {
    try {
      parse_anytime_options(json::parse(text), "m.json", {});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"target": {}})"), "m.json: unknown field 'target' at /report (allowed: targets, budgets)");
  EXPECT_EQ(
      message(R"({"targets": {"per_decade": 2.5}})"),
      "m.json: report.targets.per_decade must be an integer in [1, 100], got 2.5 (at /report/targets/per_decade)");
  EXPECT_EQ(
      message(R"({"targets": {"per_decade": 1e30}})"),
      "m.json: report.targets.per_decade must be an integer in [1, 100], got 1e+30 (at /report/targets/per_decade)");
  EXPECT_EQ(message(R"({"targets": {"per_decade": 0}})"),
            "m.json: report.targets.per_decade must be an integer in [1, 100], got 0 (at /report/targets/per_decade)");
  EXPECT_EQ(message(R"({"budgets": [10, 0]})"),
            "m.json: report.budgets must hold positive integers, got 0 (at /report/budgets/1)");
  EXPECT_EQ(message(R"({"budgets": [1000, 10, 10]})"),
            "m.json: report.budgets must hold each budget once, got 10 (at /report/budgets/2)");
  EXPECT_EQ(message(R"({"targets": {"values": [5, 1, 5.0]}})"),
            "m.json: report.targets.values must hold each target once, got 5.0 (at /report/targets/values/2)");
  EXPECT_EQ(message(R"({"targets": {"values": []}})"),
            "m.json: report.targets.values must be a non-empty array of numbers, got [] (at /report/targets/values)");
  EXPECT_EQ(message(R"({"targets": {"values": [1, "x"]}})"),
            "m.json: report.targets.values must be a finite number, got \"x\" (at /report/targets/values/1)");
  EXPECT_EQ(message(R"({"targets": {"values": [1], "per_decade": 3}})"),
            "m.json: report.targets must give either values or the grid's per_decade, from and to, not both, got "
            "{\"per_decade\":3,\"values\":[1]} (at /report/targets)");
  EXPECT_EQ(message(R"({"targets": {"from": -9}})"),
            "m.json: report.targets.from must be >= to (-8): the grid runs from the larger to the smaller exponent, "
            "got -9 (at /report/targets/from)");
  EXPECT_EQ(message(R"({"targets": {"from": -8, "to": 2}})"),
            "m.json: report.targets.to must be <= from (-8): the grid runs from the larger to the smaller exponent, "
            "got 2 (at /report/targets/to)");
}

TEST(Anytime, BbobGroupsFromCellParams) {
  CellInfo c;
  c.problem_plugin = "bbob";
  const std::pair<int, const char*> cases[] = {{1, "separable"},        {5, "separable"},   {6, "moderate"},
                                               {10, "ill-conditioned"}, {19, "multimodal"}, {24, "weakly structured"}};
  for (const auto& [f, g] : cases) {
    c.problem_params = {{"function", f}, {"instance", 1}, {"dimension", 2}};
    EXPECT_EQ(bbob_group(c), g) << f;
  }
  c.problem_plugin = "bbob_noisy";
  c.problem_params = {{"function", 101}};
  EXPECT_EQ(bbob_group(c), "moderate noise");
  c.problem_params = {{"function", 130}};
  EXPECT_EQ(bbob_group(c), "severe noise multimodal");
  c.problem_plugin = "sphere";
  EXPECT_EQ(bbob_group(c), "");
}

namespace {

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

/// A store of bbob-style cells (no plugin needed): functions 1 and 15 in
/// dimensions 2 and 3, two optimizers, two runs each with a two-row trace.
fs::path bbob_store() {
  const fs::path dir = fs::temp_directory_path() / ("noisebench-anytime-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  json cells = json::array();
  std::string runs;
  int index = 0;
  for (int f : {1, 15}) {
    for (int d : {2, 3}) {
      for (const char* opt : {"a", "b"}) {
        const std::string label = "bbob_f" + std::to_string(f) + "_d" + std::to_string(d);
        cells.push_back(
            {{"cell", index},
             {"budget", 100},
             {"problem",
              {{"plugin", "bbob"}, {"label", label}, {"params", {{"function", f}, {"instance", 1}, {"dimension", d}}}}},
             {"noise", {{"label", "none"}, {"layers", json::array()}}},
             {"optimizer", {{"plugin", "random_search"}, {"label", opt}, {"params", json::object()}}}});
        for (int r = 0; r < 2; ++r) {
          const std::string t = "traces/c" + std::to_string(index) + "_r" + std::to_string(r) + ".csv";
          // At 50 evaluations optimizer a reaches f_opt + 9e-4 (past the 1e-3
          // target, short of 10^-3.2), b reaches f_opt + 0.9 (past 1, short of 10^-0.2).
          const double last = opt[0] == 'a' ? 9e-4 : 0.9;
          write(dir / t,
                "iteration,evaluations,true_value,believed,population_mean,positions_mean\n0,10,110,,,\n1,50," +
                    std::to_string(100 + last) + ",,,\n");
          runs += json{{"cell", index},       {"run", r},  {"status", "ok"}, {"evaluations", 100},
                       {"value", 100 + last}, {"trace", t}}
                      .dump() +
                  "\n";
        }
        ++index;
      }
    }
  }
  write(dir / "cells.json", json{{"runs", 2}, {"cells", cells}}.dump());
  write(dir / "runs.jsonl", runs);
  return dir;
}

}  // namespace

TEST(Anytime, GroupsOfABbobStore) {
  const fs::path dir = bbob_store();
  auto data = load_results(dir, nullptr);
  for (auto& c : data.cells) c.optimum = 100.0;  // what the bbob plugin would say (f_opt of this fake instance)
  const auto a = noisebench::reports::detail::build_anytime(data, AnytimeOptions{}, 2);
  ASSERT_EQ(a.problems.size(), 4u);
  std::vector<std::string> ids;
  for (const auto& g : a.groups) ids.push_back(g.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"bbob_f1_d2_none", "bbob_f1_d3_none", "bbob_f15_d2_none", "bbob_f15_d3_none",
                                           "all", "dim2", "dim3", "bbob_separable", "bbob_multimodal"}));
  // (A function group in one dimension holds one problem here: that problem's own view.)
  // Optimizer a at delta-f = 1e-3 (index 25 of the grid): both runs hit at 50.
  const auto& cell_a = a.cells[a.problems[0].cells[0]];
  EXPECT_EQ(cell_a.cell->optimizer, "a");
  EXPECT_NEAR(a.problems[0].target_labels[25], 1e-3, 1e-15);
  EXPECT_EQ(cell_a.ert[25].successes, 2);
  EXPECT_DOUBLE_EQ(cell_a.ert[25].ert, 50.0);
  // Below 1e-3 nobody hits; b hits delta-f = 1 (index 10) at 50 as well.
  EXPECT_EQ(cell_a.ert[26].successes, 0);
  const auto& cell_b = a.cells[a.problems[0].cells[1]];
  EXPECT_DOUBLE_EQ(cell_b.ert[10].ert, 50.0);
  EXPECT_EQ(cell_b.ert[11].successes, 0);
  fs::remove_all(dir);
}

TEST(Anytime, ProblemsWithoutOptimumAreLeftOutWithANote) {
  const fs::path dir = bbob_store();
  const auto data = load_results(dir, nullptr);  // no registry: no optimum known
  const auto a = noisebench::reports::detail::build_anytime(data, AnytimeOptions{}, 1);
  EXPECT_TRUE(a.problems.empty());
  ASSERT_FALSE(a.notes.empty());
  // Without the registry no plugin is loaded: the note says the plugin
  // could not make the problem (the sense note says why), not only that the
  // optimum is unknown.
  EXPECT_NE(a.notes.front().find(
                ": its plugin (bbob) could not make it (see the note on its sense), so its optimum is not known; give "
                "absolute"),
            std::string::npos)
      << a.notes.front();
  // Absolute targets include them.
  AnytimeOptions o;
  o.absolute = {101, 100.5};
  const auto b = noisebench::reports::detail::build_anytime(data, o, 1);
  ASSERT_EQ(b.problems.size(), 4u);
  EXPECT_EQ(b.problems[0].targets, (std::vector<double>{101, 100.5}));
  EXPECT_EQ(b.cells[b.problems[0].cells[0]].ert[1].successes, 2);  // a reaches 100.0009
  EXPECT_EQ(b.cells[b.problems[0].cells[1]].ert[1].successes, 0);  // b only 100.9
  fs::remove_all(dir);
}

TEST(FigureScale, TheValueAxisTurnsLogarithmicBeyondTwoDecades) {
  using noisebench::reports::detail::spans_decades;
  EXPECT_FALSE(spans_decades({1.0, 100.0}));  // two decades exactly: linear
  EXPECT_TRUE(spans_decades({1.0, 100.5}));
  EXPECT_TRUE(spans_decades({0.5, 142.5}));        // sphere, sigma 0.5: 285 times
  EXPECT_FALSE(spans_decades({0.5, 142.5, 0.0}));  // a zero cannot be drawn on a log axis
  EXPECT_FALSE(spans_decades({-1.0, 1000.0}));
  EXPECT_FALSE(spans_decades({1.0, INFINITY}));
  EXPECT_TRUE(spans_decades({1.0, NAN, 1000.0}));  // missing values are left out
  EXPECT_FALSE(spans_decades({NAN}));
  EXPECT_FALSE(spans_decades({}));
}
