// Additive Student-t noise: observed = f + scale * T_nu, a heavy-tailed
// alternative to the Gaussian noise of Pugh, Zhang & Martinoli (2005).
//
// T_nu has nu > 0 degrees of freedom: nu -> infinity gives the Gaussian, nu = 1
// the Cauchy distribution. Its variance nu / (nu - 2) exists only for nu > 2
// and its mean only for nu > 1; every nu > 0 is accepted, since heavy tails
// without a variance are exactly what such experiments probe. With
// `unit_variance` the deviate is divided by sqrt(nu / (nu - 2)) so that
// `scale` is the noise's standard deviation, comparable with gaussian's
// sigma; that needs nu > 2. scale = 0 returns f exactly and draws nothing.
#include <fmt/format.h>

#include <cmath>

#include "models.hpp"

namespace noisebench::noise_models {

namespace {

class StudentT final : public NoiseModel {
 public:
  explicit StudentT(const nlohmann::json& p) : nu_(p.at("nu").get<double>()), scale_(p.at("scale").get<double>()) {
    if (p.at("unit_variance").get<bool>()) {
      if (!(nu_ > 2.0)) {
        throw ParameterError(fmt::format("student_t: nu must be > 2 when unit_variance is true, got {}", nu_));
      }
      scale_ /= std::sqrt(nu_ / (nu_ - 2.0));
    }
  }

  void apply(const CandidatesRef& /*x*/, ValuesRef values, Rng& rng) override {
    if (scale_ == 0.0) return;
    for (Eigen::Index i = 0; i < values.size(); ++i) values[i] += scale_ * rng.student_t(nu_);
  }

 private:
  double nu_;
  double scale_;
};

}  // namespace

void add_student_t(PluginBuilder& plugin) {
  Schema s;
  s.add(Param::number("nu", 3.0, "degrees of freedom (> 0; variance finite only for nu > 2)").above(0.0));
  s.add(
      Param::number("scale", 1.0, "scale of the t deviate (its standard deviation with unit_variance)").at_least(0.0));
  s.add(Param::boolean("unit_variance", false,
                       "rescale the t deviate to unit variance so that scale is the standard deviation (nu > 2)"));
  plugin.noise<StudentT>("student_t", "1.0.0", "additive heavy-tailed noise: f + scale * t(nu)", s);
}

}  // namespace noisebench::noise_models
