// Multiplicative Gaussian noise: observed = f * (1 + N(0, sigma^2)).
//
// Reference: K. E. Parsopoulos and M. N. Vrahatis, "Particle swarm optimizer
// in noisy and continuously changing environments", Proc. IASTED Artificial
// Intelligence and Soft Computing, 2001, where the noisy
// objective is f(x) * (1 + eta) with eta ~ N(0, sigma^2).
//
// The noise scales with |f|: a value of 0 is observed exactly, and for
// sigma > 1 the sign of f flips with a noticeable probability (as in the
// paper; nothing is clipped). sigma = 0 returns f exactly and draws nothing.
#include "models.hpp"

namespace noisebench::noise_models {

namespace {

class Multiplicative final : public NoiseModel {
 public:
  explicit Multiplicative(const nlohmann::json& p) : sigma_(p.at("sigma").get<double>()) {}

  void apply(const CandidatesRef& /*x*/, ValuesRef values, Rng& rng) override {
    if (sigma_ == 0.0) return;
    for (Eigen::Index i = 0; i < values.size(); ++i) values[i] *= 1.0 + sigma_ * rng.normal();
  }

 private:
  double sigma_;
};

}  // namespace

void add_multiplicative(PluginBuilder& plugin) {
  Schema s;
  s.add(Param::number("sigma", 0.1, "standard deviation of the relative error: f * (1 + N(0, sigma^2))").at_least(0.0));
  plugin.noise<Multiplicative>("multiplicative", "1.0.0", "multiplicative Gaussian noise: f * (1 + N(0, sigma^2))", s);
}

}  // namespace noisebench::noise_models
