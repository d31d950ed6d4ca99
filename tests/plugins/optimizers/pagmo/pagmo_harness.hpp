// Shared fixtures of the pagmo plugin tests: a shifted sphere written here
// (so that every value is known), its pagmo2 twin for direct calls, a
// recording noise model and observer, and a helper that runs a component of
// the real plugin library, loaded through the real Registry, against a
// BudgetedObjective with the seeds the runner would derive.
#pragma once

#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/optimizer.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pagmo/types.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace pgtest {

using noisebench::Box;
using noisebench::CandidatesRef;
using noisebench::ProblemInfo;
using noisebench::Rng;
using noisebench::Sense;
using noisebench::ValuesRef;

/// The optimum of the test sphere, away from the box's centre.
inline double shift(int i) { return 1.3 - 0.25 * i; }

/// sum (x_i - shift_i)^2 on [-5.12, 5.12]^d; or its negation maximised; or
/// unbounded with the initialisation box [-2, 2]^d; or intrinsically stochastic.
class Sphere final : public noisebench::Problem {
 public:
  enum class Kind { bounded, maximise, unbounded, stochastic };
  explicit Sphere(int d, Kind kind = Kind::bounded) : d_(d), kind_(kind) {}

  ProblemInfo info() const override {
    ProblemInfo i;
    i.dimension = d_;
    i.sense = kind_ == Kind::maximise ? Sense::maximize : Sense::minimize;
    if (kind_ == Kind::unbounded) {
      i.init_box = Box::uniform(d_, -2.0, 2.0);
    } else {
      i.bounds = Box::uniform(d_, -5.12, 5.12);
      i.init_box = i.bounds;
    }
    i.stochastic = kind_ == Kind::stochastic;
    i.has_true_value = kind_ != Kind::stochastic;
    i.optimum = 0.0;
    return i;
  }
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng&) override {
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      double s = 0;
      for (int i = 0; i < d_; ++i) s += (x(i, j) - shift(i)) * (x(i, j) - shift(i));
      out[j] = kind_ == Kind::maximise ? -s : s;
      max_abs = std::max(max_abs, x.col(j).cwiseAbs().maxCoeff());
    }
    ++calls;
  }
  void evaluate_true(const CandidatesRef& x, ValuesRef out) override {
    Rng unused;
    evaluate(x, out, unused);
  }
  double max_abs = 0;  ///< largest |x_i| evaluated
  int calls = 0;       ///< evaluate calls (batches)

 private:
  int d_;
  Kind kind_;
};

/// The same sphere as a pagmo2 user-defined problem.
struct PagmoSphere {
  int d = 5;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    double s = 0;
    for (int i = 0; i < d; ++i) s += (x[i] - shift(i)) * (x[i] - shift(i));
    return {s};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(d, -5.12), pagmo::vector_double(d, 5.12)};
  }
};

/// Additive N(0, sigma^2) noise that counts the values it sees.
class CountingNoise final : public noisebench::NoiseModel {
 public:
  explicit CountingNoise(double sigma) : sigma_(sigma) {}
  void apply(const CandidatesRef&, ValuesRef values, Rng& rng) override {
    for (Eigen::Index j = 0; j < values.size(); ++j) {
      if (sigma_ > 0) values[j] += sigma_ * rng.normal();
    }
    seen += values.size();
    batches.push_back(values.size());
  }
  std::int64_t seen = 0;
  std::vector<Eigen::Index> batches;

 private:
  double sigma_;
};

struct Report {
  std::int64_t iteration, evaluations;
  double believed, population_mean;
};

class RecordingObserver final : public noisebench::Observer {
 public:
  void on_iteration(const noisebench::IterationReport& r) noexcept override {
    reports.push_back({r.iteration, r.evaluations, r.believed, r.population_mean});
  }
  std::vector<Report> reports;
};

/// The plugin library, loaded once per test binary.
inline const noisebench::Registry& registry() {
  static const auto reg = [] {
    auto r = std::make_unique<noisebench::Registry>();
    r->load_library(std::filesystem::path(NOISEBENCH_TEST_PLUGIN_DIR) / "libnoisebench_pagmo.so");
    return r;
  }();
  return *reg;
}

inline std::unique_ptr<noisebench::Optimizer> make(const nlohmann::json& params, const std::string& name = "pagmo") {
  return registry().make_optimizer(name, params);
}

/// The message of the ConfigError that making the component throws.
inline std::string make_error(const nlohmann::json& params, const std::string& name = "pagmo") {
  try {
    make(params, name);
  } catch (const noisebench::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

/// Seeds of one run, as the runner derives them, and the 32-bit seeds the
/// plugin hands pagmo2 (one draw each from the initialisation and algorithm streams).
struct Seeds {
  std::uint64_t init, algorithm, noise;
  explicit Seeds(std::uint64_t run) {
    const auto s = noisebench::run_seed(2005, "pagmo-test", run);
    init = noisebench::stream_seed(s, noisebench::Purpose::initialisation);
    algorithm = noisebench::stream_seed(s, noisebench::Purpose::algorithm);
    noise = noisebench::stream_seed(s, noisebench::Purpose::noise);
  }
  unsigned population_seed() const { return static_cast<unsigned>(Rng(init).next_u64() >> 32); }
  unsigned algorithm_seed() const { return static_cast<unsigned>(Rng(algorithm).next_u64() >> 32); }
};

struct Outcome {
  noisebench::OptimizerResult result;
  std::int64_t used = 0, seen = 0;
  bool failed = false;
  std::vector<Report> reports;
  std::vector<Eigen::Index> batches;
  double max_abs = 0;
};

/// Runs `opt` on `problem` with `budget` evaluations and optional noise.
inline Outcome run(noisebench::Optimizer& opt, noisebench::Problem& problem, std::int64_t budget,
                   std::uint64_t run_index = 0, double sigma = 0.0) {
  const Seeds seeds(run_index);
  const ProblemInfo info = problem.info();
  noisebench::NoiseStack noise;
  auto model = std::make_unique<CountingNoise>(sigma);
  CountingNoise* counter = model.get();
  noise.push(std::move(model), "counting", info);
  Rng problem_rng(1), noise_rng(seeds.noise), init_rng(seeds.init), algorithm_rng(seeds.algorithm);
  noisebench::BudgetedObjective objective(problem, info, noise, budget, problem_rng, noise_rng);
  RecordingObserver observer;
  noisebench::RunContext ctx{init_rng, algorithm_rng, observer};
  opt.check(info);
  Outcome out;
  out.result = opt.run(objective, ctx);
  out.used = objective.used();
  out.failed = objective.failed();
  out.reports = std::move(observer.reports);
  out.seen = counter->seen;
  out.batches = counter->batches;
  return out;
}

inline Outcome run(const nlohmann::json& params, std::int64_t budget, std::uint64_t run_index = 0, int d = 5,
                   double sigma = 0.0, Sphere::Kind kind = Sphere::Kind::bounded) {
  auto opt = make(params);
  Sphere problem(d, kind);
  Outcome o = run(*opt, problem, budget, run_index, sigma);
  o.max_abs = problem.max_abs;
  return o;
}

inline double sphere_value(const Eigen::VectorXd& x) {
  double s = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double t = x[i] - shift(static_cast<int>(i));
    s += t * t;
  }
  return s;
}

/// True when two vectors hold the same doubles, bit for bit.
inline bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}
inline bool same_bits(const Eigen::VectorXd& a, const pagmo::vector_double& b) {
  return a.size() == static_cast<Eigen::Index>(b.size()) &&
         std::memcmp(a.data(), b.data(), sizeof(double) * b.size()) == 0;
}

}  // namespace pgtest
