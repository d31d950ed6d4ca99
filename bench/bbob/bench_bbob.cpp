// bench_bbob: cost per evaluation of COCO's functions in noisebench.
//
//   bbob/fNN/d:D          the `bbob` (f1-f24) or `bbob_noisy` (f101-f130)
//                         component loaded through the real plugin loader,
//                         evaluate() on a batch of 20 points in [-5, 5]^D,
//                         D = 10 and 40; counter ns_per_eval.
//   bbob/fNN/d:D/ratio    f1 (sphere), f15 (Rastrigin) and f21 (Gallagher 101
//                         peaks): the plugin and a plain inline loop of the same
//                         formula on the same instance data, interleaved batch by
//                         batch and timed in thread CPU time; counters plugin_ns,
//                         inline_ns (per evaluation), ratio = plugin / inline and
//                         max_rel_diff between the two values.
// Goal: ratio <= 1.2.
#include "bench_support.hpp"

#include "bbob.hpp"

#include <noisebench/loader.hpp>
#include <noisebench/problem.hpp>

#include <benchmark/benchmark.h>

#include <time.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

namespace {

constexpr int kBatch = 20;

using noisebench::bench::registry;

Eigen::MatrixXd batch(int d) {
  noisebench::Rng rng(42);
  Eigen::MatrixXd x(d, kBatch);
  for (Eigen::Index j = 0; j < x.cols(); ++j)
    for (Eigen::Index i = 0; i < x.rows(); ++i) x(i, j) = rng.uniform(-5.0, 5.0);
  return x;
}

std::unique_ptr<noisebench::Problem> make(int id, int d) {
  return registry().make_problem(id > 100 ? "bbob_noisy" : "bbob",
                                 {{"function", id}, {"instance", 1}, {"dimension", d}});
}

void bm_function(benchmark::State& state, int id, int d) {
  try {
    auto p = make(id, d);
    const Eigen::MatrixXd x = batch(d);
    Eigen::VectorXd out(kBatch);
    noisebench::Rng rng(1);
    for (auto _ : state) {
      p->evaluate(x, out, rng);
      benchmark::DoNotOptimize(out.data());
      benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kBatch);
    state.counters["ns_per_eval"] = benchmark::Counter(static_cast<double>(state.iterations() * kBatch),
                                                       benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

// ---- Plain inline loops of the same formulas, on the same instance data ----

/// f1: sum (x_i - xopt_i)^2 + f_opt.
void inline_sphere(const noisebench::bbob::Function& f, const Eigen::MatrixXd& x, double* out) {
  const int n = f.dimension();
  const double* xopt = f.x_opt().data();
  for (int c = 0; c < kBatch; ++c) {
    const double* xc = x.data() + static_cast<std::ptrdiff_t>(c) * n;
    double s = 0.0;
    for (int i = 0; i < n; ++i) {
      const double t = xc[i] - xopt[i];
      s += t * t;
    }
    out[c] = s + f.f_opt();
  }
}

inline double tosz(double v) {
  if (v == 0.0) return 0.0;
  const double t = std::log(std::abs(v)) / 0.1;
  const double a = v > 0.0 ? std::sin(t) + std::sin(0.79 * t) : std::sin(0.55 * t) + std::sin(0.31 * t);
  const double y = std::pow(std::exp(t + 0.49 * a), 0.1);
  return v > 0.0 ? y : -y;
}

/// f15: z = M T_asy(T_osz(R (x - xopt))), 10 (D - sum cos 2 pi z) + |z|^2 + f_opt.
void inline_rastrigin(const noisebench::bbob::Function& f, const Eigen::MatrixXd& x, double* out,
                      std::vector<double>& a, std::vector<double>& b) {
  const int n = f.dimension();
  const double* xopt = f.x_opt().data();
  const double* r = f.rotation().data();    // column-major
  const double* m = f.linear_map().data();  // column-major
  const double* asy = f.asymmetry().data();
  for (int c = 0; c < kBatch; ++c) {
    const double* xc = x.data() + static_cast<std::ptrdiff_t>(c) * n;
    for (int i = 0; i < n; ++i) b[static_cast<std::size_t>(i)] = xc[i] - xopt[i];
    for (int i = 0; i < n; ++i) a[static_cast<std::size_t>(i)] = 0.0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) a[static_cast<std::size_t>(i)] += r[j * n + i] * b[static_cast<std::size_t>(j)];
    for (int i = 0; i < n; ++i) {
      double v = tosz(a[static_cast<std::size_t>(i)]);
      if (v > 0.0) v = std::pow(v, 1.0 + asy[i] * std::sqrt(v));
      a[static_cast<std::size_t>(i)] = v;
    }
    for (int i = 0; i < n; ++i) b[static_cast<std::size_t>(i)] = 0.0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) b[static_cast<std::size_t>(i)] += m[j * n + i] * a[static_cast<std::size_t>(j)];
    double s1 = 0.0, s2 = 0.0;
    for (int i = 0; i < n; ++i) {
      const double z = b[static_cast<std::size_t>(i)];
      s1 += std::cos(2.0 * std::numbers::pi * z);
      s2 += z * z;
    }
    out[c] = 10.0 * (n - s1) + s2 + f.f_opt();
  }
}

/// f21: 10 - max_k h_k exp(-1/(2D) sum_i s_ki (R x - y_k)_i^2), T_osz, squared, + f_pen + f_opt.
void inline_gallagher(const noisebench::bbob::Function& f, const Eigen::MatrixXd& x, double* out,
                      std::vector<double>& a) {
  const int n = f.dimension();
  const double* r = f.rotation().data();
  const double* y = f.peaks().data();
  const double* s = f.peak_scales().data();
  const double* h = f.peak_heights().data();
  const int peaks = static_cast<int>(f.peaks().cols());
  for (int c = 0; c < kBatch; ++c) {
    const double* xc = x.data() + static_cast<std::ptrdiff_t>(c) * n;
    for (int i = 0; i < n; ++i) a[static_cast<std::size_t>(i)] = 0.0;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) a[static_cast<std::size_t>(i)] += r[j * n + i] * xc[j];
    double best = 0.0;
    for (int k = 0; k < peaks; ++k) {
      double d = 0.0;
      for (int i = 0; i < n; ++i) {
        const double t = a[static_cast<std::size_t>(i)] - y[k * n + i];
        d += s[k * n + i] * t * t;
      }
      best = std::max(best, h[k] * std::exp(-0.5 / n * d));
    }
    double pen = 0.0;
    for (int i = 0; i < n; ++i) {
      const double t = std::abs(xc[i]) - 5.0;
      if (t > 0.0) pen += t * t;
    }
    const double v = tosz(10.0 - best);
    out[c] = v * v + pen + f.f_opt();
  }
}

using noisebench::bench::thread_seconds;

void bm_ratio(benchmark::State& state, int id, int d) {
  try {
    auto p = make(id, d);
    const noisebench::bbob::Function f(id, 1, d);
    const Eigen::MatrixXd x = batch(d);
    Eigen::VectorXd plugin(kBatch), hand(kBatch);
    std::vector<double> a(static_cast<std::size_t>(d)), b(static_cast<std::size_t>(d));
    noisebench::Rng rng(1);
    double plugin_s = 0.0, hand_s = 0.0, diff = 0.0;
    for (auto _ : state) {
      const double t0 = thread_seconds();
      p->evaluate(x, plugin, rng);
      benchmark::DoNotOptimize(plugin.data());
      const double t1 = thread_seconds();
      if (id == 1) inline_sphere(f, x, hand.data());
      if (id == 15) inline_rastrigin(f, x, hand.data(), a, b);
      if (id == 21) inline_gallagher(f, x, hand.data(), a);
      benchmark::DoNotOptimize(hand.data());
      const double t2 = thread_seconds();
      plugin_s += t1 - t0;
      hand_s += t2 - t1;
      benchmark::ClobberMemory();
    }
    for (int c = 0; c < kBatch; ++c) diff = std::max(diff, std::abs(plugin[c] - hand[c]) / std::abs(hand[c]));
    const double evals = static_cast<double>(state.iterations() * kBatch);
    state.counters["plugin_ns"] = plugin_s / evals * 1e9;
    state.counters["inline_ns"] = hand_s / evals * 1e9;
    state.counters["ratio"] = plugin_s / hand_s;
    state.counters["max_rel_diff"] = diff;
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> ids;
  for (int id = 1; id <= 24; ++id) ids.push_back(id);
  for (int id = 101; id <= 130; ++id) ids.push_back(id);
  for (int d : {10, 40}) {
    for (int id : ids) {
      const std::string name = "bbob/f" + std::to_string(id) + "/d:" + std::to_string(d);
      benchmark::RegisterBenchmark(name.c_str(), bm_function, id, d);
    }
    for (int id : {1, 15, 21}) {
      const std::string name = "bbob/f" + std::to_string(id) + "/d:" + std::to_string(d) + "/ratio";
      benchmark::RegisterBenchmark(name.c_str(), bm_ratio, id, d);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
