// bench_evaluation: what the evaluation path costs between an optimizer and a
// function. Sphere-30 batches through the Objective an optimizer is handed
// (core's BudgetedObjective over the `sphere` component of the functions
// plugin and the `gaussian` noise component, both loaded through the real
// plugin boundary), against an inline loop computing the same values: the
// functions plugin's Eigen expression per column, then sigma * Rng::normal()
// per value from a stream seeded alike.
//
//   evaluation/<noise>/batch:<B>/objective   BudgetedObjective::evaluate on
//                                            batches of B points
//   evaluation/<noise>/batch:<B>/inline      the inline loop alone
//   evaluation/<noise>/batch:<B>/ratio       the paths, in alternating blocks timed
//                                            in thread CPU time (fair on a busy
//                                            machine); counters objective_ns,
//                                            inline_ns (per evaluation), ratio
//                                            = objective / inline,
//                                            batch_overhead_ns (what the path
//                                            adds per call: (objective -
//                                            inline) x B), identical (1 when
//                                            every value of the paths is the
//                                            same double), checked_inline_ns
//                                            (the inline loop plus the
//                                            objective's two finiteness checks)
//                                            and ratio_to_checked = objective /
//                                            checked inline: what the boundary,
//                                            budget and noise stack add beyond
//                                            validating the values
//
// <noise> is `gaussian` (sigma 1, the Pugh 2005 function matrix's model) or
// `none` (noise-free: the path's overhead against the bare function).
// B is 20 (a swarm of 20 evaluated in one call) and 1 (optimizers that
// evaluate one point per call, such as pagmo2's through its fitness()).
// Points cycle through 64 fixed batches drawn uniformly from [-5.12, 5.12]^30.
// Goal: the path within 1.10 times an inline loop doing the same work, for
// gaussian, batch 20: ratio_to_checked <= 1.10 (ratio is the same path
// against a loop that skips the validation; figures, why the checks stay
// and what was tried: docs/performance.md, "The evaluation path"). Unaligned, the inline loop's
// own speed moved with where the linker placed it (the noise-free sphere-30
// loop took 3.3 ns per evaluation in one build and 4.0-4.2 ns in others of
// the same source), and the ratio with it; this program is built with its
// loops aligned to 64 bytes (CMakeLists.txt), as the functions plugin is.
#include "bench_support.hpp"

#include <noisebench/evaluation.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/rng.hpp>

#include <benchmark/benchmark.h>

#include <cstdint>
#include <ctime>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace {

constexpr int kDim = 30;
constexpr Eigen::Index kPool = 64;
constexpr double kSigma = 1.0;
constexpr std::int64_t kBudget = std::numeric_limits<std::int64_t>::max() / 2;

using noisebench::bench::registry;

using noisebench::bench::thread_seconds;

/// kPool batches of `batch` points, side by side.
Eigen::MatrixXd candidate_pool(Eigen::Index batch) {
  noisebench::Rng rng(2005);
  Eigen::MatrixXd x(kDim, kPool * batch);
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    for (Eigen::Index i = 0; i < kDim; ++i) x(i, j) = rng.uniform(-5.12, 5.12);
  }
  return x;
}

/// The path under test: sphere and noise components behind a BudgetedObjective.
class ObjectivePath {
 public:
  explicit ObjectivePath(bool noisy)
      : problem_(registry().make_problem("sphere", {{"dimension", kDim}})),
        info_(problem_->info()),
        problem_rng_(3),
        noise_rng_(4) {
    if (noisy) noise_.push(registry().make_noise("gaussian", {{"sigma", kSigma}}), "gaussian", info_);
    objective_ =
        std::make_unique<noisebench::BudgetedObjective>(*problem_, info_, noise_, kBudget, problem_rng_, noise_rng_);
    // As in a run: the objective calls the plugins' ports straight.
    if (!objective_->calls_ports()) throw std::runtime_error("the objective does not call the plugins' ports");
  }
  // Through the Objective interface, as an optimizer plugin calls it.
  void operator()(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::VectorXd> out) {
    noisebench::Objective& o = *objective_;
    benchmark::DoNotOptimize(o.evaluate(x, out));
  }

 private:
  std::unique_ptr<noisebench::Problem> problem_;
  noisebench::ProblemInfo info_;
  noisebench::NoiseStack noise_;
  noisebench::Rng problem_rng_, noise_rng_;
  std::unique_ptr<noisebench::BudgetedObjective> objective_;
};

/// The same values by hand; Checked adds the objective's two finiteness
/// checks (noisebench::all_finite on the function's values, then on the
/// noisy ones), so that the ratio to it is what the plugin boundary, budget
/// and noise stack add beyond the validation. Unchecked, the loop is the same
/// code as without the template.
template <bool Checked>
class InlineLoop {
 public:
  explicit InlineLoop(bool noisy) : noisy_(noisy), noise_rng_(4) {}
  void operator()(const Eigen::Ref<const Eigen::MatrixXd>& x, Eigen::Ref<Eigen::VectorXd> out) {
    for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = x.col(j).array().square().sum();
    if constexpr (Checked) {
      if (!noisebench::all_finite(out)) throw std::runtime_error("not finite");
    }
    if (noisy_) {
      // The stream as a local, so that its state stays in registers: the
      // fastest form of this loop.
      noisebench::Rng rng = noise_rng_;
      for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] += kSigma * rng.normal();
      noise_rng_ = rng;
      if constexpr (Checked) {
        if (!noisebench::all_finite(out)) throw std::runtime_error("not finite");
      }
    }
  }

 private:
  bool noisy_;
  noisebench::Rng noise_rng_;
};
using InlinePath = InlineLoop<false>;

template <class Path>
void bm_path(benchmark::State& state, bool noisy, Eigen::Index batch) {
  try {
    Path path(noisy);
    const Eigen::MatrixXd pool = candidate_pool(batch);
    Eigen::VectorXd out(batch);
    Eigen::Index next = 0;
    for (auto _ : state) {
      path(pool.middleCols(next * batch, batch), out);
      benchmark::DoNotOptimize(out.data());
      next = (next + 1) % kPool;
    }
    state.SetItemsProcessed(state.iterations() * batch);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

void bm_ratio(benchmark::State& state, bool noisy, Eigen::Index batch) {
  try {
    ObjectivePath objective(noisy);
    InlinePath inline_path(noisy);
    InlineLoop<true> checked_path(noisy);
    const Eigen::MatrixXd pool = candidate_pool(batch);
    Eigen::VectorXd a(batch), b(batch), c(batch);
    // Enough calls per block that the clock's resolution does not matter.
    const int block = static_cast<int>(4096 / batch);
    double objective_s = 0, inline_s = 0, checked_s = 0;
    std::int64_t evaluations = 0;
    bool identical = true;
    Eigen::Index next = 0;
    for (auto _ : state) {
      // Each path keeps its own streams, so the same calls in the same order
      // give the same values: compare them once per block.
      const double t0 = thread_seconds();
      for (int k = 0; k < block; ++k) objective(pool.middleCols(((next + k) % kPool) * batch, batch), a);
      const double t1 = thread_seconds();
      for (int k = 0; k < block; ++k) inline_path(pool.middleCols(((next + k) % kPool) * batch, batch), b);
      const double t2 = thread_seconds();
      for (int k = 0; k < block; ++k) checked_path(pool.middleCols(((next + k) % kPool) * batch, batch), c);
      const double t3 = thread_seconds();
      identical = identical && a == b && a == c;
      objective_s += t1 - t0;
      inline_s += t2 - t1;
      checked_s += t3 - t2;
      evaluations += block * batch;
      next = (next + block) % kPool;
    }
    const auto per_evaluation = [&](double s) { return 1e9 * s / static_cast<double>(evaluations); };
    const double objective_ns = per_evaluation(objective_s);
    const double inline_ns = per_evaluation(inline_s);
    const double checked_ns = per_evaluation(checked_s);
    state.counters["objective_ns"] = objective_ns;
    state.counters["inline_ns"] = inline_ns;
    state.counters["ratio"] = objective_ns / inline_ns;
    state.counters["batch_overhead_ns"] = (objective_ns - inline_ns) * static_cast<double>(batch);
    state.counters["checked_inline_ns"] = checked_ns;
    state.counters["ratio_to_checked"] = objective_ns / checked_ns;
    state.counters["identical"] = identical ? 1.0 : 0.0;
    state.SetItemsProcessed(3 * evaluations);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  for (const bool noisy : {true, false}) {
    for (const Eigen::Index batch : {20, 1}) {
      const std::string family =
          std::string("evaluation/") + (noisy ? "gaussian" : "none") + "/batch:" + std::to_string(batch);
      benchmark::RegisterBenchmark((family + "/objective").c_str(), bm_path<ObjectivePath>, noisy, batch);
      benchmark::RegisterBenchmark((family + "/inline").c_str(), bm_path<InlinePath>, noisy, batch);
      benchmark::RegisterBenchmark((family + "/ratio").c_str(), bm_ratio, noisy, batch)->MinTime(1.0);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
