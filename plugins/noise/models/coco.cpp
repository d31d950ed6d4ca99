// COCO's bbob-noisy noise models: coco_gaussian, coco_uniform, coco_cauchy.
//
// Reference: N. Hansen, S. Finck, R. Ros and A. Auger, "Real-parameter
// black-box optimization benchmarking 2009: noisy functions definitions",
// INRIA research report RR-6869 (2009), section "Noise models". With
// g = f - f_opt >= 0 the distance to the optimal value:
//
//   f_GN(g, beta)       = g * exp(beta * N(0,1))
//   f_UN(g, alpha, beta) = g * U1^beta * max(1, (1e9 / (g + 1e-99))^(alpha * U2))
//   f_CN(g, alpha, p)   = g + alpha * max(0, 1000 + 1{U < p} * N1 / (|N2| + 1e-199))
//
// and, for all three, the final value is f_XX(g) + 1.01e-8 when g >= 1e-8 and
// g itself (noise-free) otherwise; the testbed then adds f_opt back. U, U1, U2
// are independent U(0,1), N, N1, N2 independent N(0,1). Presets, D = dimension:
//
//   moderate: beta = 0.01 | alpha = 0.01 (0.49 + 1/D), beta = 0.01 | alpha = 0.01, p = 0.05
//   severe:   beta = 1    | alpha = 0.49 + 1/D, beta = 1          | alpha = 1,    p = 0.2
//
// Departures from the testbed, all documented in docs/noise.md:
// - f_opt is the problem's known optimum (ProblemInfo::optimum); when none
//   is known the model is applied to f directly (f_opt taken as 0).
// - For a maximisation problem with a known optimum the model is mirrored:
//   g = f_opt - f and observed = f_opt - (f_XX(g) + 1.01e-8), so the noise
//   keeps pushing values away from the optimum, as in the testbed.
// - A disabled model (beta = 0; alpha = beta = 0; alpha = 0) is the identity:
//   it returns f exactly, without the 1.01e-8 offset, and draws nothing.
// - Random numbers are drawn only when they matter (U1 only when beta > 0,
//   N1 and N2 only when U < p), so streams differ from COCO's own code; the
//   distributions are the same.
// - COCO's penalty for leaving [-5, 5]^D belongs to its functions, not to its
//   noise, and is not part of these models.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "coco_noise.hpp"
#include "models.hpp"

namespace noisebench::noise_models {

namespace {

using coco_noise::kOffset;
using coco_noise::kThreshold;

enum class Level { moderate, severe, custom };

Level parse_level(const nlohmann::json& p) {
  const std::string level = p.at("level").get<std::string>();
  if (level == "moderate") return Level::moderate;
  if (level == "severe") return Level::severe;
  return Level::custom;
}

/// Reads a preset-controlled parameter: required with level custom, refused otherwise.
std::optional<double> level_param(const nlohmann::json& p, const char* component, const char* name, Level level) {
  const auto v = optional_number(p, name);
  if (level == Level::custom && !v) {
    throw ParameterError(fmt::format("{}: {} must be given when level is custom, got nothing", component, name));
  }
  if (level != Level::custom && v) {
    throw ParameterError(fmt::format("{}: {} must be left out unless level is custom, got {} (level is {})", component,
                                     name, *v, p.at("level").get<std::string>()));
  }
  return v;
}

/// The offset handling shared by the three models. `Derived::perturb(g, rng)`
/// returns f_XX(g) for g >= 1e-8; `Derived::enabled()` says whether it draws.
template <class Derived>
class CocoModel : public NoiseModel {
 public:
  void bind(const ProblemInfo& info) override {
    f_opt_ = info.optimum.value_or(0.0);
    // Mirroring needs an optimum to mirror around; without one, f is used as is.
    mirrored_ = info.optimum.has_value() && info.sense == Sense::maximize;
    static_cast<Derived*>(this)->configure(info.dimension);
    bound_ = true;
  }

  void apply(const CandidatesRef& /*x*/, ValuesRef values, Rng& rng) override {
    if (!bound_) throw EvaluationError("bind() must be called before apply()");
    auto& self = *static_cast<Derived*>(this);
    if (!self.enabled()) return;
    for (Eigen::Index i = 0; i < values.size(); ++i) {
      const double f = values[i];
      const double g = mirrored_ ? f_opt_ - f : f - f_opt_;
      if (!(g >= kThreshold)) continue;  // at (or past) the optimum: noise-free, as in COCO
      const double noisy = self.perturb(g, rng) + kOffset;
      values[i] = mirrored_ ? f_opt_ - noisy : f_opt_ + noisy;
    }
  }

 private:
  double f_opt_ = 0.0;
  bool mirrored_ = false;
  bool bound_ = false;
};

/// f * exp(beta * N(0,1)): log-normal, scale invariant.
class CocoGaussian final : public CocoModel<CocoGaussian> {
 public:
  static constexpr const char* kName = "coco_gaussian";

  explicit CocoGaussian(const nlohmann::json& p) : level_(parse_level(p)) {
    if (auto b = level_param(p, kName, "beta", level_)) beta_ = *b;
  }
  void configure(int /*dimension*/) {
    if (level_ == Level::moderate) beta_ = 0.01;
    if (level_ == Level::severe) beta_ = 1.0;
  }
  bool enabled() const noexcept { return beta_ != 0.0; }
  double perturb(double g, Rng& rng) noexcept { return coco_noise::gaussian(g, beta_, rng); }

 private:
  Level level_;
  double beta_ = 0.0;
};

/// f * U1^beta * max(1, (1e9 / (f + 1e-99))^(alpha * U2)): stronger near the optimum.
class CocoUniform final : public CocoModel<CocoUniform> {
 public:
  static constexpr const char* kName = "coco_uniform";

  explicit CocoUniform(const nlohmann::json& p) : level_(parse_level(p)) {
    if (auto a = level_param(p, kName, "alpha", level_)) alpha_ = *a;
    if (auto b = level_param(p, kName, "beta", level_)) beta_ = *b;
  }
  void configure(int dimension) {
    if (level_ == Level::custom) return;
    if (dimension < 1) {
      // Called from bind(): the host names the component in front of the message.
      throw ParameterError(fmt::format("the problem's dimension must be >= 1 for level {}, got {}",
                                       level_ == Level::moderate ? "moderate" : "severe", dimension));
    }
    alpha_ = coco_noise::uniform_alpha(level_ == Level::severe, dimension);
    beta_ = level_ == Level::moderate ? 0.01 : 1.0;
  }
  bool enabled() const noexcept { return alpha_ != 0.0 || beta_ != 0.0; }
  double perturb(double g, Rng& rng) noexcept { return coco_noise::uniform(g, alpha_, beta_, rng); }

 private:
  Level level_;
  double alpha_ = 0.0, beta_ = 0.0;
};

/// f + alpha * max(0, 1000 + 1{U < p} * N1 / (|N2| + 1e-199)): rare Cauchy outliers
/// on top of a constant shift of 1000 alpha.
class CocoCauchy final : public CocoModel<CocoCauchy> {
 public:
  static constexpr const char* kName = "coco_cauchy";

  explicit CocoCauchy(const nlohmann::json& p) : level_(parse_level(p)) {
    if (auto a = level_param(p, kName, "alpha", level_)) alpha_ = *a;
    if (auto q = level_param(p, kName, "p", level_)) p_ = *q;
  }
  void configure(int /*dimension*/) {
    if (level_ == Level::moderate) {
      alpha_ = 0.01;
      p_ = 0.05;
    } else if (level_ == Level::severe) {
      alpha_ = 1.0;
      p_ = 0.2;
    }
  }
  bool enabled() const noexcept { return alpha_ != 0.0; }
  double perturb(double g, Rng& rng) noexcept { return coco_noise::cauchy(g, alpha_, p_, rng); }

 private:
  Level level_;
  double alpha_ = 0.0, p_ = 0.0;
};

Param level_param_schema() {
  return Param::choice("level", "moderate", {"moderate", "severe", "custom"},
                       "COCO's preset (moderate, severe) or custom (give the model's parameters)");
}

}  // namespace

void add_coco(PluginBuilder& plugin) {
  {
    Schema s;
    s.add(level_param_schema());
    Param beta = optional_number_param("beta", "noise strength (level custom only); moderate 0.01, severe 1");
    s.add(beta.at_least(0.0));
    plugin.noise<CocoGaussian>("coco_gaussian", "1.0.0",
                               "COCO bbob-noisy Gaussian noise: (f - f_opt) * exp(beta N(0,1)) + 1.01e-8", s);
  }
  {
    Schema s;
    s.add(level_param_schema());
    Param alpha = optional_number_param(
        "alpha",
        "strength of the factor growing near the optimum (level custom only); moderate 0.01 (0.49 + 1/D), "
        "severe 0.49 + 1/D");
    s.add(alpha.at_least(0.0));
    Param beta = optional_number_param("beta",
                                       "exponent of the uniform factor (level custom only); moderate 0.01, "
                                       "severe 1");
    s.add(beta.at_least(0.0));
    plugin.noise<CocoUniform>(
        "coco_uniform", "1.0.0",
        "COCO bbob-noisy uniform noise: g U^beta max(1, (1e9/g)^(alpha U)) + 1.01e-8 with g = f - f_opt", s);
  }
  {
    Schema s;
    s.add(level_param_schema());
    Param alpha = optional_number_param("alpha", "noise strength (level custom only); moderate 0.01, severe 1");
    s.add(alpha.at_least(0.0));
    Param p = optional_number_param("p",
                                    "probability of a Cauchy outlier (level custom only); moderate 0.05, "
                                    "severe 0.2");
    s.add(p.at_least(0.0).at_most(1.0));
    plugin.noise<CocoCauchy>(
        "coco_cauchy", "1.0.0",
        "COCO bbob-noisy seldom Cauchy noise: g + alpha max(0, 1000 + 1{U<p} N/|N|) + 1.01e-8 with g = f - f_opt", s);
  }
}

}  // namespace noisebench::noise_models
