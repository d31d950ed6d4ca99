// Running the real PSO plugin in-process: the registry over the built plugin
// directory, the core BudgetedObjective and NoiseStack, and small in-test
// doubles (an objective that records every call, an observer that keeps
// every report) that the PSO tests share.
#pragma once

#include "recording_objective.hpp"
#include "recording_observer.hpp"
#include "test_support.hpp"

#include <noisebench/evaluation.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/rng.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pso_test {

/// Every plugin of the build tree, loaded once.
inline const noisebench::Registry& registry() { return noisebench::test::bundled(); }

using Report = noisebench::test::Report;
using RecordingObserver = noisebench::test::RecordingObserver;
using RecordingObjective = noisebench::test::RecordingObjective;

/// One finished run and what was seen along the way.
struct Outcome {
  noisebench::OptimizerResult result;
  std::vector<Report> reports;
  std::vector<RecordingObjective::Call> calls;
  std::int64_t used = 0;
  double true_value = 0;  ///< noise-free value of the recommendation (NaN without one)
};

/// What to run; `noise` is a list of (component, params) or custom models.
struct Setup {
  std::string optimizer = "pso";
  nlohmann::json optimizer_params = nullptr;
  std::string problem = "sphere";
  nlohmann::json problem_params = nullptr;
  double gaussian_sigma = 0.0;                           ///< > 0: the gaussian plugin
  std::unique_ptr<noisebench::NoiseModel> custom_noise;  ///< an in-test model, applied after gaussian
  std::unique_ptr<noisebench::Problem> custom_problem;   ///< replaces `problem` when set
  std::int64_t budget = 8000;
  std::uint64_t seed = 1;
};

inline Outcome run(Setup setup) {
  using namespace noisebench;
  const auto& reg = registry();
  std::unique_ptr<Problem> problem =
      setup.custom_problem ? std::move(setup.custom_problem) : reg.make_problem(setup.problem, setup.problem_params);
  const ProblemInfo info = problem->info();
  NoiseStack noise;
  if (setup.gaussian_sigma > 0)
    noise.push(reg.make_noise("gaussian", {{"sigma", setup.gaussian_sigma}}), "gaussian", info);
  if (setup.custom_noise) noise.push(std::move(setup.custom_noise), "test noise", info);
  auto optimizer = reg.make_optimizer(setup.optimizer, setup.optimizer_params);
  optimizer->check(info);

  const std::uint64_t rs = run_seed(setup.seed, "pso-test", 0);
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
  out.used = objective.used();
  out.true_value = std::numeric_limits<double>::quiet_NaN();
  if (info.has_true_value && out.result.recommendation.size() == info.dimension) {
    Eigen::VectorXd v(1);
    problem->evaluate_true(out.result.recommendation, v);
    out.true_value = v[0];
  }
  return out;
}

}  // namespace pso_test
