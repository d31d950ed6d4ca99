// Time of a whole report (tables, anytime views, every figure rendered by
// gnuplot) of a large store: 10,000 runs whose traces have 400 iterations.
//
// The store is written once before timing, in a temporary directory: 20
// problems (sphere, rastrigin, rosenbrock and griewank of the functions
// plugin in 2, 5, 10, 20 and 30 dimensions) under 2 noise labels, 5
// optimizers, 50 runs per cell (200 cells); each trace row holds a
// decreasing noise-free value, a believed value and a population mean, as
// `noisebench run` writes them. The registry loads the real plugins so the
// report knows each problem's sense and optimum.
//
// Counters: runs and trace rows read; goal_s = 30 (the speed goal on two
// cores) and ratio_to_goal = measured seconds / 30 (below 1: goal met).
#include <noisebench/loader.hpp>
#include <noisebench/reports/report.hpp>
#include <noisebench/results.hpp>

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <random>
#include <unistd.h>

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr int kRunsPerCell = 50;
constexpr int kIterations = 400;
constexpr double kGoalSeconds = 30;
const char* const kProblems[] = {"sphere", "rastrigin", "rosenbrock", "griewank"};
const int kDimensions[] = {2, 5, 10, 20, 30};
const char* const kNoises[] = {"none", "gaussian sigma=1"};
const char* const kOptimizers[] = {"PSO", "PSOmin", "PSOavg", "GA", "RS"};

std::size_t g_runs = 0, g_rows = 0;

/// One cell of the store's cells.json.
json cell_document(int cell, const char* problem, const std::string& label, int d, const char* noise, int o) {
  json layers = json::array();
  if (std::string(noise) != "none")
    layers.push_back({{"plugin", "gaussian"}, {"label", noise}, {"params", {{"sigma", 1.0}}}});
  return {{"cell", cell},
          {"budget", 20 * kIterations},
          {"problem",
           {{"plugin", problem}, {"label", label}, {"params", {{"dimension", d}, {"lower", -5.12}, {"upper", 5.12}}}}},
          {"noise", {{"label", noise}, {"layers", layers}}},
          {"optimizer", {{"plugin", "pso"}, {"label", kOptimizers[o]}, {"params", json::object()}}}};
}

/// A decreasing trace of one run; its last noise-free value in `f`.
std::string trace_csv(std::mt19937_64& g, int d, int o, double& f) {
  std::uniform_real_distribution<double> u(0, 1);
  std::string text = "iteration,evaluations,true_value,believed,population_mean,positions_mean\n";
  f = 50.0 * d * (1 + u(g));
  const double rate = 0.01 + 0.05 * u(g) / (1 + o);
  for (int i = 0; i < kIterations; ++i) {
    f *= std::exp(-rate * u(g) * 2);
    const double believed = f - std::fabs(u(g) - 0.5);
    text += fmt::format("{},{},{:.10g},{:.10g},{:.10g},{:.10g}\n", i, 20 * (i + 1), f, believed, f * 1.5, u(g));
  }
  return text;
}

/// The store, written through the results store's writer.
fs::path make_store() {
  const fs::path dir = fs::temp_directory_path() / fmt::format("noisebench-bench-report-{}", ::getpid());
  fs::remove_all(dir);
  noisebench::StoreWriter store(dir, "bench_report");
  store.begin();
  json cells = json::array();
  std::mt19937_64 g(2005);
  int cell = 0;
  for (const char* problem : kProblems) {
    for (const int d : kDimensions) {
      for (const char* noise : kNoises) {
        for (int o = 0; o < 5; ++o) {
          const std::string label = fmt::format("{} d={}", problem, d);
          cells.push_back(cell_document(cell, problem, label, d, noise, o));
          for (int r = 0; r < kRunsPerCell; ++r) {
            double f = 0;
            const std::string trace = store.write_trace(cell, r, trace_csv(g, d, o, f));
            store.add_line(json{
                {"cell", cell},
                {"problem", label},
                {"noise", noise},
                {"optimizer", kOptimizers[o]},
                {"run", r},
                {"seed", r},
                {"status", "ok"},
                {"evaluations", 20 * kIterations},
                {"budget", 20 * kIterations},
                {"iterations", kIterations},
                {"value", f},
                {"believed", f},
                {"trace",
                 trace}}.dump());
            ++g_runs;
            g_rows += kIterations;
          }
          ++cell;
        }
      }
    }
  }
  store.finish(json{{"name", "bench-report"}, {"runs", kRunsPerCell}}, json{{"runs", kRunsPerCell}, {"cells", cells}},
               json::object());
  return dir;
}

void report(benchmark::State& state, const noisebench::Registry& registry, const fs::path& store, bool figures) {
  noisebench::reports::ReportOptions o;
  o.figures.render = figures;
  o.threads = 2;
  o.figures.processes = 2;
  std::size_t tables = 0, rendered = 0;
  for (auto _ : state) {
    const auto s = noisebench::reports::write_report(store, store / "report", &registry, o);
    tables = s.tables;
    rendered = s.figures;
    if (!s.notes.empty()) state.SetLabel(fmt::format("{} notes, first: {}", s.notes.size(), s.notes.front()));
  }
  state.counters["runs"] = static_cast<double>(g_runs);
  state.counters["trace_rows"] = static_cast<double>(g_rows);
  state.counters["tables"] = static_cast<double>(tables);
  state.counters["figures"] = static_cast<double>(rendered);
  state.counters["goal_s"] = kGoalSeconds;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  static noisebench::Registry registry;
  try {
    registry.load_directory(NOISEBENCH_BENCH_PLUGIN_DIR);
  } catch (const std::exception& e) {
    std::cerr << "bench_report: " << e.what() << "\n";
    return 1;
  }
  static const fs::path store = make_store();
  for (const bool figures : {false, true}) {
    benchmark::RegisterBenchmark(
        fmt::format("report/runs:{}/iterations:{}/{}", g_runs, kIterations, figures ? "figures" : "no_figures").c_str(),
        [figures](benchmark::State& s) {
          const auto t0 = std::chrono::steady_clock::now();
          report(s, registry, store, figures);
          const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
                              static_cast<double>(std::max<benchmark::IterationCount>(1, s.iterations()));
          s.counters["ratio_to_goal"] = secs / kGoalSeconds;
        })
        ->Iterations(1)
        ->UseRealTime()
        ->Unit(benchmark::kSecond);
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::error_code ec;
  fs::remove_all(store, ec);
  return 0;
}
