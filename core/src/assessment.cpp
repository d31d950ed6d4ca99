#include <noisebench/assessment.hpp>
#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>

#include <fmt/format.h>

namespace noisebench {

AssessmentResult assess(Problem& problem, const ProblemInfo& info, const OptimizerResult& result,
                        const AssessmentSpec& spec, Rng& rng) {
  using Mode = AssessmentSpec::Mode;
  if (result.recommendation.size() != info.dimension) {
    throw EvaluationError(fmt::format("optimizer returned a recommendation of size {}, the problem has dimension {}",
                                      result.recommendation.size(), info.dimension));
  }
  const bool use_true = spec.mode == Mode::true_value || (spec.mode == Mode::automatic && info.has_true_value);
  AssessmentResult out;
  if (use_true) {
    if (!info.has_true_value) {
      throw ConfigError("assessment: mode must be reevaluate for a problem without a noise-free value");
    }
    Eigen::VectorXd f(1);
    problem.evaluate_true(result.recommendation, f);
    check_finite(f, "problem (noise-free value)");
    out.value = f[0];
    out.method = "true_value";
    out.selected = result.recommendation;
    return out;
  }

  // The 2005 protocol: select by re-evaluation, then assess by re-evaluation.
  Eigen::MatrixXd candidates = result.population;
  if (candidates.cols() == 0 || candidates.rows() != info.dimension) candidates = result.recommendation;
  const Eigen::Index n = candidates.cols();
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd f(n);
  for (int s = 0; s < spec.selection_samples; ++s) {
    problem.evaluate(candidates, f, rng);
    check_finite(f, "problem (assessment)");
    mean += f;
    out.evaluations += n;
  }
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < n; ++i) {
    if (better(info.sense, mean[i], mean[best])) best = i;
  }
  out.selected = candidates.col(best);
  // One batch of final_samples copies: batch problems (scenario 3) see a full arena.
  Eigen::MatrixXd copies = out.selected.replicate(1, spec.final_samples);
  Eigen::VectorXd g(spec.final_samples);
  problem.evaluate(copies, g, rng);
  check_finite(g, "problem (assessment)");
  out.evaluations += spec.final_samples;
  out.value = g.mean();
  out.method = "reevaluate";
  return out;
}

}  // namespace noisebench
