/// @file assessment.hpp
/// Measuring a finished run's final score (docs/matrix.md, "Assessment").
///
/// Called by the runner after the optimizer returns, with the run's own
/// assessment stream; its evaluations are not charged to the optimizer.
///  - Problems with a noise-free value: the score is the noise-free value of
///    the recommendation.
///  - Intrinsically noisy problems (the robot task), the protocol of Pugh,
///    Zhang & Martinoli (2005): evaluate every final population member
///    `selection_samples` times, pick the best mean, evaluate it
///    `final_samples` times and report that mean. The problem is evaluated
///    as itself: the matrix's added noise stack is not applied, since the
///    score should measure the controller, not the perturbation.
#pragma once

#include <noisebench/matrix.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/problem.hpp>
#include <noisebench/rng.hpp>

#include <string>

namespace noisebench {

/// The score of one run.
struct AssessmentResult {
  double value = 0.0;
  std::string method;            ///< "true_value" | "reevaluate"
  Eigen::VectorXd selected;      ///< the candidate that was scored
  std::int64_t evaluations = 0;  ///< evaluations the assessment spent
};

/// Scores `result` on `problem`. Throws EvaluationError when the problem
/// fails, ConfigError when `spec` asks for a noise-free value that the
/// problem does not have.
AssessmentResult assess(Problem& problem, const ProblemInfo& info, const OptimizerResult& result,
                        const AssessmentSpec& spec, Rng& rng);

}  // namespace noisebench
