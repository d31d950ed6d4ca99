// one_plus_one_es: the (1+1) evolution strategy with the 1/5th success rule.
//
// I. Rechenberg, Evolutionsstrategie: Optimierung technischer Systeme nach
// Prinzipien der biologischen Evolution, Frommann-Holzboog, 1973.
//
// One parent x with step size sigma. Each iteration samples one child
//   y = x + sigma * N(0, I)
// and keeps it when it is no worse than the parent (f(y) <= f(x) when
// minimising). The step size follows the 1/5th success rule in its smooth,
// per-iteration form:
//   success: sigma <- sigma * exp(1 / (3 d))
//   failure: sigma <- sigma * exp(-1 / (12 d))
// so that sigma is stationary exactly when one child in five succeeds
// (1/3 * 1/5 = 1/12 * 4/5); d is the `damping` parameter.
//
// Departures from the textbook algorithm:
//  - sigma0 is relative: the initial step is sigma0 times the mean width of
//    the problem's initialisation box, so one default suits any scale;
//  - children outside hard bounds are clipped to the box (the problem
//    contract forbids evaluating outside it);
//  - the run also ends when sigma falls below sigma_min.
// Under noise the elitist parent keeps its luckiest observed value; that is
// the behaviour this example is meant to let a benchmark expose.
#include "components.hpp"

#include <noisebench/error.hpp>
#include <noisebench/initialisation.hpp>
#include <noisebench/optimizer.hpp>

#include <cmath>
#include <string>

namespace example {

namespace {

using noisebench::Objective;
using noisebench::OptimizerResult;
using noisebench::ProblemInfo;
using noisebench::RunContext;

class OnePlusOneEs final : public noisebench::Optimizer {
 public:
  // `p` holds every schema parameter, already checked against its range;
  // only the rule across two parameters is left to the constructor.
  explicit OnePlusOneEs(const nlohmann::json& p)
      : sigma0_(p.at("sigma0").get<double>()),
        sigma_min_(p.at("sigma_min").get<double>()),
        damping_(p.at("damping").get<double>()) {
    if (!(sigma_min_ < sigma0_)) {
      throw noisebench::ParameterError("one_plus_one_es: sigma_min must be < sigma0 (" +
                                       nlohmann::json(sigma0_).dump() + "), got " + nlohmann::json(sigma_min_).dump());
    }
  }

  // The SDK's check of the initialisation box (noisebench/initialisation.hpp);
  // the host prefixes its message with "optimizer 'one_plus_one_es': ".
  void check(const ProblemInfo& info) const override { noisebench::require_initialisation_box(info); }

  OptimizerResult run(Objective& objective, RunContext& ctx) override {
    const ProblemInfo& info = objective.info();
    const noisebench::Box& box = noisebench::require_initialisation_box(info);
    const int d = info.dimension;
    const double up = std::exp(1.0 / (3.0 * damping_));
    const double down = std::exp(-1.0 / (12.0 * damping_));

    // Everything the loop touches is allocated here, once.
    Eigen::MatrixXd parent(d, 1), child(d, 1);
    Eigen::VectorXd f_parent(1), f_child(1);
    noisebench::sample_uniform(parent, box, ctx.init);
    double sigma = sigma0_ * box.width().mean();

    OptimizerResult r;
    r.recommendation = parent.col(0);
    if (objective.evaluate(parent, f_parent).evaluated == 0) {
      r.message = "no evaluation possible";
      return r;
    }
    // Iteration 0 is the initial population: here, the starting point.
    ctx.observer.on_iteration({0, objective.used(), parent.col(0), f_parent[0], f_parent[0], f_parent[0]});
    std::string why = "budget exhausted";
    while (!objective.stopped()) {
      for (int i = 0; i < d; ++i) child(i, 0) = parent(i, 0) + sigma * ctx.algorithm.normal();
      if (info.bounds) child = child.cwiseMax(info.bounds->lower).cwiseMin(info.bounds->upper);
      const auto res = objective.evaluate(child, f_child);
      if (res.evaluated == 0) break;
      ++r.iterations;
      if (!objective.better(f_parent[0], f_child[0])) {  // the child is no worse
        parent = child;
        f_parent[0] = f_child[0];
        sigma *= up;
      } else {
        sigma *= down;
      }
      ctx.observer.on_iteration({r.iterations, objective.used(), parent.col(0), f_parent[0], f_parent[0], f_child[0]});
      if (sigma < sigma_min_) {
        why = "step size below sigma_min";
        break;
      }
    }
    r.recommendation = parent.col(0);
    r.believed = f_parent[0];
    r.population = parent;
    r.population_believed = f_parent;
    r.message = why;
    return r;
  }

 private:
  double sigma0_;
  double sigma_min_;
  double damping_;
};

noisebench::Schema schema() {
  using noisebench::Param;
  noisebench::Schema s;
  s.add(Param::number("sigma0", 0.2, "initial step size, as a fraction of the initialisation box's mean width")
            .above(0.0)
            .at_most(10.0));
  s.add(Param::number("sigma_min", 1e-12, "stop when the step size falls below this (absolute)").at_least(0.0));
  s.add(Param::number("damping", 1.0, "divides the log step-size changes; larger adapts more slowly").above(0.0));
  return s;
}

}  // namespace

void add_one_plus_one_es(noisebench::PluginBuilder& plugin) {
  plugin.optimizer<OnePlusOneEs>("one_plus_one_es", "1.0.0",
                                 "(1+1) evolution strategy with the 1/5th success rule (Rechenberg 1973)", schema());
}

}  // namespace example
