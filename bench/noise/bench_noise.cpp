// bench_noise: cost per noisy value of each noise model, through the real
// plugin boundary (Registry::load_directory, make_noise, apply on a batch of
// 1000 values, as the Objective calls it). Names follow the matrix labels:
// noise/<component>(<param>=<value>), noise/<layer>+<layer> for a stack.
// items_per_second is noisy values per second.
#include <benchmark/benchmark.h>

#include <exception>
#include <iostream>
#include <memory>
#include <noisebench/evaluation.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/rng.hpp>
#include <string>
#include <vector>

namespace {

constexpr Eigen::Index kBatch = 1000;
constexpr int kDimension = 30;

struct Case {
  std::string label;
  std::vector<std::pair<std::string, nlohmann::json>> layers;
};

std::vector<Case> cases() {
  using nlohmann::json;
  std::vector<Case> c = {
      {"gaussian", {{"gaussian", {{"sigma", 1.0}}}}},
      {"gaussian(sigma=0)", {{"gaussian", {{"sigma", 0.0}}}}},
      {"multiplicative", {{"multiplicative", {{"sigma", 0.1}}}}},
      {"student_t", {{"student_t", {{"nu", 3.0}}}}},
      {"student_t(nu=0.5)", {{"student_t", {{"nu", 0.5}}}}},
      {"outlier(p=0.1)", {{"outlier", {{"p", 0.1}}}}},
      {"gaussian+outlier(p=0.1)", {{"gaussian", {{"sigma", 1.0}}}, {"outlier", {{"p", 0.1}}}}},
  };
  for (const char* model : {"coco_gaussian", "coco_uniform", "coco_cauchy"}) {
    for (const char* level : {"moderate", "severe"}) {
      c.push_back({std::string(model) + "(level=" + level + ")", {{model, {{"level", level}}}}});
    }
  }
  return c;
}

void run_case(benchmark::State& state, const noisebench::Registry& registry, const Case& c) {
  noisebench::ProblemInfo info;
  info.dimension = kDimension;
  info.optimum = 0.0;
  noisebench::NoiseStack stack;
  try {
    for (const auto& [name, params] : c.layers) stack.push(registry.make_noise(name, params), name, info);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  noisebench::Rng setup(1);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Zero(kDimension, kBatch);
  Eigen::VectorXd base(kBatch);
  for (Eigen::Index i = 0; i < kBatch; ++i) base[i] = setup.uniform(1.0, 100.0);
  Eigen::VectorXd values(kBatch);
  noisebench::Rng rng(2);
  for (auto _ : state) {
    values = base;  // fresh true values each batch (a few hundred ns of the total)
    stack.apply(x, values, rng);
    benchmark::DoNotOptimize(values.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kBatch);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  static noisebench::Registry registry;
  try {
    registry.load_directory(NOISEBENCH_BENCH_PLUGIN_DIR);
  } catch (const std::exception& e) {
    std::cerr << "bench_noise: " << e.what() << "\n";
    return 1;
  }
  static const std::vector<Case> all = cases();
  for (const auto& c : all) {
    benchmark::RegisterBenchmark(("noise/" + c.label).c_str(),
                                 [&c](benchmark::State& state) { run_case(state, registry, c); });
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
