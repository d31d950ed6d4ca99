// Helpers shared by the GA tests: the real plugin registry, a recording
// observer, a recording objective and small in-test problems and noise.
#pragma once

#include "recording_objective.hpp"
#include "recording_observer.hpp"
#include "test_support.hpp"

#include <noisebench/evaluation.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/problem.hpp>
#include <noisebench/rng.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ga_test {

/// Every built plugin, loaded once per test binary.
inline const noisebench::Registry& registry() { return noisebench::test::bundled(); }

using Report = noisebench::test::Report;
using Recorder = noisebench::test::RecordingObserver;
using RecordingObjective = noisebench::test::RecordingObjective;

/// A deterministic "noise" that makes exactly one evaluation lucky: the
/// `lucky`-th column ever evaluated (0-based) is observed `gain` better than
/// its true value (minimisation); every other evaluation is exact.
class LuckyNoise final : public noisebench::NoiseModel {
 public:
  LuckyNoise(std::int64_t lucky, double gain) : lucky_(lucky), gain_(gain) {}
  void apply(const noisebench::CandidatesRef& /*x*/, noisebench::ValuesRef values, noisebench::Rng& /*rng*/) override {
    for (Eigen::Index i = 0; i < values.size(); ++i, ++seen_) {
      if (seen_ == lucky_) values[i] -= gain_;
    }
  }

 private:
  std::int64_t lucky_;
  double gain_;
  std::int64_t seen_ = 0;
};

/// sum (x_i - target)^2, minimised; `bounds` optional, initialisation box
/// [init_lo, init_hi]^d always.
class ShiftedSphere final : public noisebench::Problem {
 public:
  ShiftedSphere(int d, double target, double init_lo, double init_hi, std::optional<noisebench::Box> bounds)
      : d_(d), target_(target), init_(noisebench::Box::uniform(d, init_lo, init_hi)), bounds_(std::move(bounds)) {}
  noisebench::ProblemInfo info() const override {
    noisebench::ProblemInfo i;
    i.dimension = d_;
    i.bounds = bounds_;
    i.init_box = init_;
    return i;
  }
  void evaluate(const noisebench::CandidatesRef& x, noisebench::ValuesRef out, noisebench::Rng&) override {
    evaluate_true(x, out);
  }
  void evaluate_true(const noisebench::CandidatesRef& x, noisebench::ValuesRef out) override {
    out = (x.array() - target_).square().colwise().sum().transpose();
  }

 private:
  int d_;
  double target_;
  noisebench::Box init_;
  std::optional<noisebench::Box> bounds_;
};

/// What one run produced.
struct Outcome {
  noisebench::OptimizerResult result;
  std::vector<Report> reports;
  std::int64_t used = 0;
  std::vector<Eigen::VectorXd> batches;  // evaluated values of each batch
};

/// Runs `optimizer` on `problem` with `noise` for `budget` evaluations; every
/// random stream is derived from `seed`.
inline Outcome run(noisebench::Optimizer& optimizer, noisebench::Problem& problem, noisebench::NoiseStack& noise,
                   std::int64_t budget, std::uint64_t seed) {
  using noisebench::Purpose;
  const noisebench::ProblemInfo info = problem.info();
  noisebench::Rng init(noisebench::stream_seed(seed, Purpose::initialisation));
  noisebench::Rng algorithm(noisebench::stream_seed(seed, Purpose::algorithm));
  noisebench::Rng problem_rng(noisebench::stream_seed(seed, Purpose::problem));
  noisebench::Rng noise_rng(noisebench::stream_seed(seed, Purpose::noise));
  noisebench::BudgetedObjective objective(problem, info, noise, budget, problem_rng, noise_rng);
  RecordingObjective recording(objective);
  Recorder recorder;
  noisebench::RunContext ctx{init, algorithm, recorder};
  Outcome o;
  o.result = optimizer.run(recording, ctx);
  o.reports = std::move(recorder.reports);
  o.used = objective.used();
  o.batches = std::move(recording.batches);
  return o;
}

/// A noise-free run of a registry optimizer on the functions plugin's sphere.
inline Outcome run_on_sphere(const std::string& optimizer, const nlohmann::json& params, int dimension,
                             std::int64_t budget, std::uint64_t seed) {
  auto opt = registry().make_optimizer(optimizer, params);
  auto sphere = registry().make_problem("sphere", {{"dimension", dimension}});
  noisebench::NoiseStack noise;
  return run(*opt, *sphere, noise, budget, seed);
}

}  // namespace ga_test
