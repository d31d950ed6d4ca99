// Additive Gaussian noise: observed = f + N(0, sigma^2), the noise model of
// Pugh, Zhang & Martinoli (2005). sigma = 0 returns f exactly and draws nothing.
#include <noisebench/error.hpp>
#include <noisebench/noise.hpp>
#include <noisebench/plugin.hpp>

namespace {

class Gaussian final : public noisebench::NoiseModel {
 public:
  explicit Gaussian(const nlohmann::json& p) : sigma_(p.at("sigma").get<double>()) {}

  void apply(const noisebench::CandidatesRef& /*x*/, noisebench::ValuesRef values, noisebench::Rng& rng) override {
    if (sigma_ == 0.0) return;
    // The stream and sigma as locals: a store to `values` cannot alias them,
    // so the generator's state stays in registers across the loop (the
    // stream's state is a double and integers, as the values are). The same
    // draws in the same order: the values are unchanged.
    noisebench::Rng local = rng;
    const double sigma = sigma_;
    double* v = values.data();
    for (Eigen::Index i = 0, n = values.size(); i < n; ++i) v[i] += sigma * local.normal();
    rng = local;
  }

 private:
  double sigma_;
};

noisebench::Schema schema() {
  noisebench::Schema s;
  s.add(noisebench::Param::number("sigma", 1.0, "standard deviation of the additive noise").at_least(0.0));
  return s;
}

}  // namespace

NOISEBENCH_PLUGIN(plugin) {
  plugin.noise<Gaussian>("gaussian", "1.0.0", "additive Gaussian noise: f + N(0, sigma^2)", schema());
}
