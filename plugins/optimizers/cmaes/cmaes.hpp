/// @file cmaes.hpp
/// CMA-ES and UH-CMA-ES, written on Eigen.
///
/// CMA-ES: the (mu/mu_w, lambda)-CMA-ES with cumulative step-size adaptation
/// (CSA), rank-one and rank-mu covariance updates, as summarised in
/// Hansen, N. (2016), "The CMA Evolution Strategy: A Tutorial",
/// arXiv:1604.00772, Appendix A (Table 1 for the default strategy
/// parameters), with positive recombination weights only. Per generation g,
/// with m the mean, sigma the step size, C = B D^2 B^T:
///
///   z_k ~ N(0, I), y_k = B D z_k, x_k = m + sigma y_k           k = 1..lambda
///   rank the x_k, <y>_w = sum_{i<=mu} w_i y_{i:lambda}
///   m     <- m + sigma <y>_w                                      (c_m = 1)
///   p_s   <- (1 - c_s) p_s + sqrt(c_s (2 - c_s) mu_eff) B D^-1 B^T <y>_w
///   h_s   =  [ |p_s| / sqrt(1 - (1 - c_s)^(2 (g + 1))) < (1.4 + 2 / (n + 1)) E|N(0, I)| ]
///   p_c   <- (1 - c_c) p_c + h_s sqrt(c_c (2 - c_c) mu_eff) <y>_w
///   C     <- (1 - c_1 - c_mu) C + c_1 (p_c p_c^T + (1 - h_s) c_c (2 - c_c) C)
///                               + c_mu sum_{i<=mu} w_i y_{i:lambda} y_{i:lambda}^T
///   sigma <- sigma exp((c_s / d_s) (|p_s| / E|N(0, I)| - 1))
///
/// lambda = 4 + floor(3 ln n), mu = floor(lambda / 2),
/// w_i ~ ln((lambda + 1) / 2) - ln i normalised to sum 1, mu_eff = 1 / sum w_i^2,
/// c_s = (mu_eff + 2) / (n + mu_eff + 5),
/// d_s = 1 + 2 max(0, sqrt((mu_eff - 1) / (n + 1)) - 1) + c_s,
/// c_c = (4 + mu_eff / n) / (n + 4 + 2 mu_eff / n),
/// c_1 = 2 / ((n + 1.3)^2 + mu_eff),
/// c_mu = min(1 - c_1, 2 (mu_eff - 2 + 1 / mu_eff) / ((n + 2)^2 + mu_eff)),
/// E|N(0, I)| ~ sqrt(n) (1 - 1 / (4 n) + 1 / (21 n^2)).
/// B and D are recomputed lazily, as the tutorial's Appendix B.2 recommends:
/// only when more than lambda / ((c_1 + c_mu) n 10) evaluations were made
/// since the last decomposition (the covariance is kept exactly; only its
/// factorisation is reused).
///
/// UH-CMA-ES (`uncertainty_handling`): Hansen, Niederberger, Guzzella &
/// Koumoutsakos (2009), IEEE TEC 13(1), Section III (uncertainty
/// measurement, III-A; treatment, III-B): each
/// generation lambda_reev offspring (r_lambda lambda on average) are evaluated
/// again, at x + epsilon sigma y' for a fresh y' ~ N(0, C); the rank changes
/// give s (uncertainty.hpp), smoothed as s_bar <- (1 - c_s) s_bar + c_s s;
/// when s_bar > 0 the evaluations per candidate grow by alpha_t up to a
/// maximum, and shrink by alpha_t down to 1 when s_bar < 0 (treatment
/// `evaluations`, the default), or sigma <- alpha_sigma sigma (treatment
/// `sigma`).
///
/// Where this code chooses (the papers are silent or the setting differs):
/// bounds (projection, or resampling), the initial mean and step size taken
/// from the box, the recommendation (mean or best evaluated point), the last
/// generation cut to the remaining budget (evaluated, never used for an
/// update), and in UH-CMA-ES which offspring are re-evaluated (the first
/// lambda_reev, all being independent) and the values used for selection
/// (the mean of an offspring's evaluations). docs/cmaes.md lists them.
#pragma once

#include <noisebench/optimizer.hpp>
#include <noisebench/params.hpp>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

namespace noisebench::cmaes {

/// How a sample outside the bounds of a bounded problem is handled.
enum class Boundary {
  project,   ///< evaluate its projection onto the box; the projection enters the update
  resample,  ///< draw it again (up to kMaxResamples times), then project
};

/// Where the initial mean lies in the initialisation box.
enum class InitialMean { uniform, centre };

/// What the run recommends.
enum class Recommend {
  mean,  ///< the distribution's mean (no evaluation of its own)
  best,  ///< the best believed offspring seen in the run
};

/// What UH-CMA-ES does when the measured uncertainty is too large.
enum class Treatment {
  evaluations,  ///< more evaluations per candidate (up to a maximum; fewer again when s_bar < 0)
  sigma,        ///< sigma <- alpha_sigma sigma
};

/// How many times `resample` draws a sample before projecting it.
inline constexpr int kMaxResamples = 100;

/// Resolved parameters of one instance (absent optional values: their
/// dimension-dependent defaults, filled in by `Strategy`).
struct Settings {
  std::optional<int> population_size;  ///< lambda; default 4 + floor(3 ln n)
  double sigma0 = 0.3;                 ///< initial sigma as a fraction of the mean box width
  InitialMean initial_mean = InitialMean::uniform;
  Boundary boundary = Boundary::project;
  Recommend recommend = Recommend::mean;
  double tol_x = 1e-12;  ///< stop when sigma * max sqrt(C_ii) falls below this
  // UH-CMA-ES
  bool uncertainty_handling = false;
  std::optional<double> reevaluation_rate;  ///< r_lambda; default max(0.1, 2 / lambda)
  double epsilon = 1e-7;
  double theta = 0.2;
  double c_s = 0.3;
  std::optional<double> alpha_sigma;  ///< default 1 + 2 / (n + 10)
  Treatment treatment = Treatment::evaluations;
  double alpha_evaluations = 1.5;  ///< alpha_t
  int max_evaluations = 10;        ///< evaluations per candidate at most (treatment `evaluations`)

  /// From parameters resolved against `schema()`; throws ParameterError for
  /// rules across parameters. `name` is the component, used in messages.
  static Settings from_json(const std::string& name, const nlohmann::json& p);
};

/// The schema shared by cmaes_native and uh_cmaes (defaults: cmaes_native).
Schema schema();

/// The strategy parameters derived from n and the settings.
struct Constants {
  int n = 0, lambda = 0, mu = 0;
  Eigen::VectorXd weights;  ///< mu positive weights, sum 1
  double mu_eff = 0, c_sigma = 0, d_sigma = 0, c_c = 0, c_1 = 0, c_mu = 0, chi_n = 0;
  double eigen_gap = 0;  ///< evaluations between two eigendecompositions
  // UH-CMA-ES
  double reevaluation_rate = 0, alpha_sigma = 0;

  /// Throws ParameterError when population_size is below 2 for this n.
  static Constants make(int n, const Settings& s, const std::string& name);
};

/// One CMA-ES or UH-CMA-ES instance.
class CmaEs final : public Optimizer {
 public:
  /// `name` is the component name, used in messages.
  CmaEs(const nlohmann::json& params, const std::string& name);

  /// Refuses a problem without a finite, ordered initialisation box.
  void check(const ProblemInfo& info) const override;

  OptimizerResult run(Objective& objective, RunContext& context) override;

  const Settings& settings() const noexcept { return s_; }

 private:
  std::string name_;
  Settings s_;
};

}  // namespace noisebench::cmaes
