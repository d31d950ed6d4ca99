// Components that each break one rule of the plugin contract, so that the
// conformance checker's tests see every check fail for the right reason.
// Apart from its one fault each component is well formed.
#include <noisebench/error.hpp>
#include <noisebench/plugin.hpp>

#include <cstdint>

namespace {

using noisebench::CandidatesRef;
using noisebench::ProblemInfo;
using noisebench::ValuesRef;

/// A 2-d sphere on [-1, 1]^2; subclasses break one thing.
class SphereBase : public noisebench::Problem {
 public:
  explicit SphereBase(const nlohmann::json&) {}
  ProblemInfo info() const override {
    ProblemInfo i;
    i.dimension = 2;
    i.bounds = noisebench::Box::uniform(2, -1.0, 1.0);
    i.init_box = i.bounds;
    return i;
  }
  void evaluate(const CandidatesRef& x, ValuesRef out, noisebench::Rng&) override { evaluate_true(x, out); }
  void evaluate_true(const CandidatesRef& x, ValuesRef out) override {
    for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = x.col(j).squaredNorm();
  }
};

/// Fault: lower > upper in its bounds.
class InvertedBounds final : public SphereBase {
 public:
  using SphereBase::SphereBase;
  ProblemInfo info() const override {
    ProblemInfo i = SphereBase::info();
    i.bounds = noisebench::Box{Eigen::Vector2d(1.0, -1.0), Eigen::Vector2d(-1.0, 1.0)};
    i.init_box = i.bounds;
    return i;
  }
};

/// Fault: a stochastic problem drawing from process-wide state, not its Rng.
class GlobalState final : public SphereBase {
 public:
  using SphereBase::SphereBase;
  ProblemInfo info() const override {
    ProblemInfo i = SphereBase::info();
    i.stochastic = true;
    i.has_true_value = false;
    return i;
  }
  void evaluate(const CandidatesRef& x, ValuesRef out, noisebench::Rng&) override {
    static std::uint64_t calls = 0;
    SphereBase::evaluate_true(x, out);
    out.array() += static_cast<double>(++calls);
  }
};

/// Fault: deterministic (has_true_value, the default) without evaluate_true.
class NoTrueValue final : public noisebench::Problem {
 public:
  explicit NoTrueValue(const nlohmann::json&) {}
  ProblemInfo info() const override { return SphereBase(nullptr).info(); }
  void evaluate(const CandidatesRef& x, ValuesRef out, noisebench::Rng&) override {
    for (Eigen::Index j = 0; j < x.cols(); ++j) out[j] = x.col(j).squaredNorm();
  }
};

/// Fault: its name is not lower_snake.
class BadName final : public SphereBase {
 public:
  using SphereBase::SphereBase;
};

/// Fault: the default of `sigma` breaks its own range (see schema below).
class BadDefault final : public noisebench::NoiseModel {
 public:
  explicit BadDefault(const nlohmann::json&) {}
  void apply(const CandidatesRef&, ValuesRef, noisebench::Rng&) override {}
};

/// Random sampling in a box; the subclasses break one rule each.
class Sampler : public noisebench::Optimizer {
 public:
  explicit Sampler(const nlohmann::json&) {}
  noisebench::OptimizerResult run(noisebench::Objective& objective, noisebench::RunContext& ctx) override {
    const ProblemInfo& info = objective.info();
    const noisebench::Box& box = *info.initialisation_box();
    Eigen::MatrixXd x(info.dimension, 1);
    Eigen::VectorXd f(1);
    noisebench::OptimizerResult r;
    r.recommendation = box.lower;
    for (std::int64_t k = 0; k < evaluations(objective); ++k) {
      for (int i = 0; i < info.dimension; ++i) x(i, 0) = draw(ctx.algorithm, box.lower[i], box.upper[i]);
      if (objective.evaluate(x, f).evaluated == 0 && honours_stop()) break;
      if (f[0] < r.believed || k == 0) {
        r.believed = f[0];
        r.recommendation = x.col(0);
      }
      ++r.iterations;
      ctx.observer.on_iteration({r.iterations, objective.used(), r.recommendation, r.believed, r.believed, f[0]});
    }
    return r;
  }

 protected:
  virtual double draw(noisebench::Rng& rng, double lo, double hi) { return rng.uniform(lo, hi); }
  virtual std::int64_t evaluations(const noisebench::Objective& o) const { return o.budget(); }
  virtual bool honours_stop() const { return true; }
};

/// Fault: samples in a box twice as wide as the bounds.
class EscapesBounds final : public Sampler {
 public:
  using Sampler::Sampler;

 protected:
  double draw(noisebench::Rng& rng, double lo, double hi) override { return rng.uniform(2 * lo, 2 * hi); }
};

/// Fault: keeps calling evaluate for 50 evaluations past the budget.
class IgnoresStop final : public Sampler {
 public:
  using Sampler::Sampler;

 protected:
  std::int64_t evaluations(const noisebench::Objective& o) const override { return o.budget() + 50; }
  bool honours_stop() const override { return false; }
};

/// Fault: draws from a process-wide generator instead of the RunContext's.
class Unseeded final : public Sampler {
 public:
  using Sampler::Sampler;

 protected:
  double draw(noisebench::Rng&, double lo, double hi) override {
    static noisebench::Rng global(12345);
    return global.uniform(lo, hi);
  }
};

}  // namespace

NOISEBENCH_PLUGIN(plugin) {
  const noisebench::Schema none;
  plugin.problem<InvertedBounds>("inverted_bounds", "1.0.0", "bounds with lower > upper", none);
  plugin.problem<GlobalState>("global_state", "1.0.0", "draws from process-wide state", none);
  plugin.problem<NoTrueValue>("no_true_value", "1.0.0", "deterministic without evaluate_true", none);
  plugin.problem<BadName>("BadName", "1.0.0", "a name that is not lower_snake", none);
  noisebench::Schema bad;
  bad.add(noisebench::Param::number("sigma", -1.0, "a default outside its own range").at_least(0.0));
  plugin.noise<BadDefault>("bad_default", "1.0.0", "a default that breaks its rule", bad);
  plugin.optimizer<EscapesBounds>("escapes_bounds", "1.0.0", "samples outside the bounds", none);
  plugin.optimizer<IgnoresStop>("ignores_stop", "1.0.0", "keeps evaluating after the budget", none);
  plugin.optimizer<Unseeded>("unseeded", "1.0.0", "draws from a process-wide generator", none);
}
