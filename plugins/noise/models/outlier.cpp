// Outlier noise: with probability p an evaluation comes back very bad.
//
// Models the false negatives of a robot trial that starts boxed into a
// corner (Pugh, Zhang & Martinoli 2005 discuss why such evaluations favour
// averaging re-evaluations over keeping the worst): the candidate is fine but
// this one evaluation says otherwise. Not a published noise model; the
// semantics are ours and documented in docs/noise.md:
//
//   mode replace: observed = b
//   mode shift:   observed = f + weight * (b - f)
//
// where b is the bad value (`value`). An outlier never makes a candidate look
// better than the value it was handed: when b is not worse than f (under the
// problem's sense), f is left unchanged. The default b follows the sense given
// to bind(): 0 for maximisation (fitness in [0, 1], as in the robot task) and
// 1e6 for minimisation (worse than the classic test functions anywhere in
// their usual domains). p = 0 returns f exactly and draws nothing; p = 1 hits
// every evaluation without drawing.
#include <fmt/format.h>

#include "models.hpp"

namespace noisebench::noise_models {

namespace {

constexpr double kDefaultBadMinimize = 1e6;
constexpr double kDefaultBadMaximize = 0.0;

class Outlier final : public NoiseModel {
 public:
  explicit Outlier(const nlohmann::json& p)
      : p_(p.at("p").get<double>()),
        shift_(p.at("mode").get<std::string>() == "shift"),
        value_(optional_number(p, "value")) {
    const auto w = optional_number(p, "weight");
    if (w && !shift_) {
      throw ParameterError(fmt::format("outlier: weight must be left out unless mode is shift, got {}", *w));
    }
    weight_ = w.value_or(0.5);
    bind(ProblemInfo{});
  }

  void bind(const ProblemInfo& info) override {
    sense_ = info.sense;
    bad_ = value_ ? *value_ : (sense_ == Sense::minimize ? kDefaultBadMinimize : kDefaultBadMaximize);
  }

  void apply(const CandidatesRef& /*x*/, ValuesRef values, Rng& rng) override {
    if (p_ == 0.0) return;
    const bool always = p_ >= 1.0;
    for (Eigen::Index i = 0; i < values.size(); ++i) {
      if (!always && !(rng.uniform() < p_)) continue;
      const double f = values[i];
      if (!better(sense_, f, bad_)) continue;  // already as bad: an outlier never helps
      values[i] = shift_ ? f + weight_ * (bad_ - f) : bad_;
    }
  }

 private:
  double p_;
  bool shift_;
  std::optional<double> value_;
  double weight_ = 0.5;
  Sense sense_ = Sense::minimize;
  double bad_ = kDefaultBadMinimize;
};

}  // namespace

void add_outlier(PluginBuilder& plugin) {
  Schema s;
  s.add(Param::number("p", 0.1, "probability that an evaluation is an outlier").at_least(0.0).at_most(1.0));
  s.add(Param::choice("mode", "replace", {"replace", "shift"},
                      "replace: the value becomes `value`; shift: it moves the fraction `weight` towards it"));
  s.add(optional_number_param("value", "the bad value; default 0 when maximising, 1e6 when minimising"));
  Param weight = optional_number_param("weight", "mode shift only: fraction of the way to `value` (default 0.5)");
  s.add(weight.above(0.0).at_most(1.0));
  plugin.noise<Outlier>("outlier", "1.0.0",
                        "with probability p an evaluation is replaced by (or shifted towards) a very bad value", s);
}

}  // namespace noisebench::noise_models
