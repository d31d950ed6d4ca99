// Running the real CMA-ES plugin in-process: the registry over the built
// plugin directory, the core BudgetedObjective and NoiseStack, a recording
// objective and observer, and in-test problems (sphere, ellipsoid with
// condition 1e6, optionally rotated, Rosenbrock) that the CMA-ES tests share.
#pragma once

#include "recording_objective.hpp"
#include "recording_observer.hpp"
#include "test_support.hpp"

#include <noisebench/evaluation.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/rng.hpp>

#include <Eigen/QR>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace cmaes_test {

inline const noisebench::Registry& registry() { return noisebench::test::bundled(); }

using Report = noisebench::test::Report;
using RecordingObserver = noisebench::test::RecordingObserver;
using RecordingObjective = noisebench::test::RecordingObjective;

enum class Kind { sphere, ellipsoid, rosenbrock };

/// A test function with an initialisation box [-5.12, 5.12]^n and, unless
/// `bounded`, no bounds (the reference counts are for unconstrained runs).
/// The ellipsoid is sum 10^(6 (i - 1) / (n - 1)) y_i^2 with y = R x for a
/// fixed random rotation R when `rotated`.
class Function final : public noisebench::Problem {
 public:
  Function(Kind kind, int n, bool rotated = false, bool bounded = false)
      : kind_(kind), n_(n), bounded_(bounded), scale_(n) {
    for (int i = 0; i < n; ++i) scale_[i] = n > 1 ? std::pow(10.0, 6.0 * i / (n - 1)) : 1.0;
    rotation_ = Eigen::MatrixXd::Identity(n, n);
    if (rotated) {
      noisebench::Rng rng(20090101);
      Eigen::MatrixXd g(n, n);
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) g(i, j) = rng.normal();
      rotation_ = Eigen::HouseholderQR<Eigen::MatrixXd>(g).householderQ();
    }
  }
  noisebench::ProblemInfo info() const override {
    noisebench::ProblemInfo i;
    i.dimension = n_;
    i.init_box = noisebench::Box::uniform(n_, -5.12, 5.12);
    if (bounded_) i.bounds = i.init_box;
    i.optimum = 0.0;
    return i;
  }
  void evaluate(const noisebench::CandidatesRef& x, noisebench::ValuesRef out, noisebench::Rng&) override {
    evaluate_true(x, out);
  }
  void evaluate_true(const noisebench::CandidatesRef& x, noisebench::ValuesRef out) override {
    for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = value(x.col(j));
  }
  double value(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    switch (kind_) {
      case Kind::sphere:
        return x.squaredNorm();
      case Kind::ellipsoid: {
        const Eigen::VectorXd y = rotation_ * x;
        return (scale_.array() * y.array().square()).sum();
      }
      case Kind::rosenbrock: {
        double f = 0.0;
        for (int i = 0; i + 1 < n_; ++i) f += 100.0 * std::pow(x[i] * x[i] - x[i + 1], 2) + std::pow(1.0 - x[i], 2);
        return f;
      }
    }
    return 0.0;
  }

 private:
  Kind kind_;
  int n_;
  bool bounded_;
  Eigen::VectorXd scale_;
  Eigen::MatrixXd rotation_;
};

/// One finished run and what was seen along the way.
struct Outcome {
  noisebench::OptimizerResult result;
  std::vector<Report> reports;
  std::vector<RecordingObjective::Call> calls;
  std::vector<Eigen::VectorXd> batches;
  std::int64_t used = 0;
  double true_value = 0;  ///< noise-free value of the recommendation
  /// Evaluations at the end of the first call that observed a value <= target
  /// (-1: never).
  std::int64_t evaluations_to(double target) const {
    std::int64_t n = 0;
    for (std::size_t c = 0; c < calls.size(); ++c) {
      n += calls[c].evaluated;
      if (batches[c].size() > 0 && batches[c].minCoeff() <= target) return n;
    }
    return -1;
  }
};

struct RunSetup {
  std::string optimizer = "cmaes_native";
  nlohmann::json optimizer_params = nullptr;
  std::unique_ptr<noisebench::Problem> problem;  ///< default: sphere-10
  std::string problem_component;                 ///< instead of `problem`: a bundled component
  nlohmann::json problem_params = nullptr;
  double multiplicative_sigma = 0.0;  ///< > 0: the multiplicative noise plugin
  std::int64_t budget = 20000;
  std::uint64_t seed = 1;
};

inline Outcome run(RunSetup setup) {
  using namespace noisebench;
  const auto& reg = registry();
  std::unique_ptr<Problem> problem =
      !setup.problem_component.empty()
          ? reg.make_problem(setup.problem_component, setup.problem_params)
          : (setup.problem ? std::move(setup.problem) : std::make_unique<Function>(Kind::sphere, 10));
  const ProblemInfo info = problem->info();
  NoiseStack noise;
  if (setup.multiplicative_sigma > 0) {
    noise.push(reg.make_noise("multiplicative", {{"sigma", setup.multiplicative_sigma}}), "multiplicative", info);
  }
  auto optimizer = reg.make_optimizer(setup.optimizer, setup.optimizer_params);
  optimizer->check(info);

  const std::uint64_t rs = run_seed(setup.seed, "cmaes-test", 0);
  Rng init(stream_seed(rs, Purpose::initialisation)), algorithm(stream_seed(rs, Purpose::algorithm));
  Rng problem_rng(stream_seed(rs, Purpose::problem)), noise_rng(stream_seed(rs, Purpose::noise));
  BudgetedObjective objective(*problem, info, noise, setup.budget, problem_rng, noise_rng);
  RecordingObjective logged(objective);
  RecordingObserver observer;
  RunContext ctx{init, algorithm, observer};

  Outcome out;
  out.result = optimizer->run(logged, ctx);
  out.reports = std::move(observer.reports);
  out.calls = std::move(logged.calls);
  out.batches = std::move(logged.batches);
  out.used = objective.used();
  Eigen::VectorXd v(1);
  problem->evaluate_true(out.result.recommendation, v);
  out.true_value = v[0];
  return out;
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace cmaes_test
