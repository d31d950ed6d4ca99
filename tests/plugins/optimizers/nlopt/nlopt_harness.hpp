// Shared fixtures of the nlopt plugin tests: small problems written here (so
// that every value is known), a recording noise model and observer, and a
// helper that runs a component of the real plugin library, loaded through the
// real Registry, against a BudgetedObjective.
#pragma once

#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/optimizer.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace nbtest {

using noisebench::Box;
using noisebench::CandidatesRef;
using noisebench::ProblemInfo;
using noisebench::Rng;
using noisebench::Sense;
using noisebench::ValuesRef;

/// The shift of the test sphere: its optimum, away from the box's centre 0.
inline double shift(int i) { return 1.3 - 0.25 * i; }

/// sum (x_i - shift_i)^2 on [-5.12, 5.12]^d, or its negation maximised, or
/// the same function without bounds (initialisation box [-2, 2]^d; with
/// `far`, the optimum lies at shift + 10, outside that box).
class Sphere final : public noisebench::Problem {
 public:
  enum class Kind { bounded, maximise, unbounded };
  explicit Sphere(int d, Kind kind = Kind::bounded, bool far = false) : d_(d), kind_(kind), far_(far) {}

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
    i.optimum = 0.0;
    return i;
  }
  void evaluate(const CandidatesRef& x, ValuesRef out, Rng&) override { evaluate_true(x, out); }
  void evaluate_true(const CandidatesRef& x, ValuesRef out) override {
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      double s = 0;
      for (int i = 0; i < d_; ++i) {
        const double t = x(i, j) - shift(i) - (far_ ? 10.0 : 0.0);
        s += t * t;
      }
      out[j] = kind_ == Kind::maximise ? -s : s;
      if (x.col(j).cwiseAbs().maxCoeff() > max_abs_) max_abs_ = x.col(j).cwiseAbs().maxCoeff();
      if (first_.size() == 0) first_ = x.col(j);
    }
  }
  /// Largest |x_i| of any candidate evaluated so far.
  double max_abs() const { return max_abs_; }
  /// The first candidate evaluated.
  const Eigen::VectorXd& first() const { return first_; }

 private:
  int d_;
  Kind kind_;
  bool far_;
  mutable double max_abs_ = 0;
  Eigen::VectorXd first_;
};

/// A problem with neither bounds nor an initialisation box.
class Boxless final : public noisebench::Problem {
 public:
  ProblemInfo info() const override {
    ProblemInfo i;
    i.dimension = 3;
    return i;
  }
  void evaluate(const CandidatesRef&, ValuesRef out, Rng&) override { out.setZero(); }
};

/// Additive N(0, sigma^2) noise that records every observed value and the
/// candidate it belongs to.
class RecordingNoise final : public noisebench::NoiseModel {
 public:
  explicit RecordingNoise(double sigma) : sigma_(sigma) {}
  void apply(const CandidatesRef& x, ValuesRef values, Rng& rng) override {
    for (Eigen::Index j = 0; j < values.size(); ++j) {
      if (sigma_ > 0) values[j] += sigma_ * rng.normal();
      observed.push_back(values[j]);
      points.push_back(x.col(j));
    }
  }
  std::vector<double> observed;
  std::vector<Eigen::VectorXd> points;

 private:
  double sigma_;
};

/// One observer report, copied.
struct Report {
  std::int64_t iteration, evaluations;
  Eigen::VectorXd recommendation;
  double believed;
};

class RecordingObserver final : public noisebench::Observer {
 public:
  void on_iteration(const noisebench::IterationReport& r) noexcept override {
    reports.push_back({r.iteration, r.evaluations, r.recommendation, r.believed});
  }
  std::vector<Report> reports;
};

/// The plugin library, loaded once per test binary.
inline const noisebench::Registry& registry() {
  static const auto reg = [] {
    auto r = std::make_unique<noisebench::Registry>();
    r->load_library(std::filesystem::path(NOISEBENCH_TEST_PLUGIN_DIR) / "libnoisebench_nlopt.so");
    return r;
  }();
  return *reg;
}

/// Resolves `params` against the component's schema and creates it.
inline std::unique_ptr<noisebench::Optimizer> make(const nlohmann::json& params, const std::string& name = "nlopt") {
  return registry().make_optimizer(name, params);
}

/// The message of the ConfigError that making the component throws.
inline std::string make_error(const nlohmann::json& params, const std::string& name = "nlopt") {
  try {
    make(params, name);
  } catch (const noisebench::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

/// Seeds of one run, as the runner derives them.
struct Seeds {
  std::uint64_t init, algorithm, noise;
  explicit Seeds(std::uint64_t run) {
    const auto s = noisebench::run_seed(2005, "nlopt-test", run);
    init = noisebench::stream_seed(s, noisebench::Purpose::initialisation);
    algorithm = noisebench::stream_seed(s, noisebench::Purpose::algorithm);
    noise = noisebench::stream_seed(s, noisebench::Purpose::noise);
  }
};

/// What one run produced.
struct Outcome {
  noisebench::OptimizerResult result;
  std::int64_t used = 0;
  bool failed = false;
  std::vector<Report> reports;
  std::vector<double> observed;
  std::vector<Eigen::VectorXd> points;
};

/// Runs `opt` on `problem` with `budget` evaluations and optional noise.
inline Outcome run(noisebench::Optimizer& opt, noisebench::Problem& problem, std::int64_t budget,
                   std::uint64_t run_index = 0, double sigma = 0.0) {
  const Seeds seeds(run_index);
  const ProblemInfo info = problem.info();
  noisebench::NoiseStack noise;
  auto model = std::make_unique<RecordingNoise>(sigma);
  RecordingNoise* recorder = model.get();
  noise.push(std::move(model), "recording", info);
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
  out.observed = recorder->observed;
  out.points = recorder->points;
  return out;
}

/// Noise-free value of a point of the (bounded, minimised) test sphere.
inline double sphere_value(const Eigen::VectorXd& x) {
  double s = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    s += (x[i] - shift(static_cast<int>(i))) * (x[i] - shift(static_cast<int>(i)));
  return s;
}

/// True when two vectors hold the same doubles, bit for bit.
inline bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) return false;
  }
  return true;
}

}  // namespace nbtest
