// Random search: a baseline that samples batches uniformly in the problem's
// initialisation box (its bounds, for bounded problems) and recommends the
// best observed point so far. Under noise its recommendation is the luckiest
// sample, which is exactly the failure the noise-resistant methods address.
#include <noisebench/initialisation.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/plugin.hpp>

#include <string>

namespace {

using noisebench::Objective;
using noisebench::OptimizerResult;
using noisebench::ProblemInfo;
using noisebench::RunContext;

class RandomSearch final : public noisebench::Optimizer {
 public:
  RandomSearch(const nlohmann::json& p, const std::string& /*component*/) : batch_(p.at("batch_size").get<int>()) {}

  void check(const ProblemInfo& info) const override { noisebench::require_initialisation_box(info); }

  OptimizerResult run(Objective& objective, RunContext& ctx) override {
    const ProblemInfo& info = objective.info();
    const noisebench::Box& box = noisebench::require_initialisation_box(info);
    const int d = info.dimension;
    Eigen::MatrixXd x(d, batch_);
    Eigen::VectorXd f(batch_);
    OptimizerResult r;
    r.recommendation = box.lower;
    r.believed = noisebench::worst_value(info.sense);
    bool any = false;
    while (!objective.stopped()) {
      noisebench::sample_uniform(x, box, ctx.algorithm);
      const auto res = objective.evaluate(x, f);
      if (res.evaluated == 0) break;
      for (Eigen::Index j = 0; j < res.evaluated; ++j) {
        if (!any || objective.better(f[j], r.believed)) {
          r.believed = f[j];
          r.recommendation = x.col(j);
          any = true;
        }
      }
      ++r.iterations;
      r.population = x.leftCols(res.evaluated);
      r.population_believed = f.head(res.evaluated);
      ctx.observer.on_iteration({r.iterations, objective.used(), r.recommendation, r.believed,
                                 r.population_believed.mean(), r.population_believed.mean()});
      if (!res.ok()) break;
    }
    r.message = objective.stopped() ? "budget exhausted" : "stopped";
    return r;
  }

 private:
  int batch_;
};

noisebench::Schema schema() {
  noisebench::Schema s;
  s.add(noisebench::Param::integer("batch_size", 20, "candidates sampled per iteration (one batch)")
            .at_least(1)
            .at_most(1000000));
  return s;
}

}  // namespace

NOISEBENCH_PLUGIN(plugin) {
  plugin.optimizer<RandomSearch>("random_search", "1.0.0",
                                 "uniform random sampling in the box; recommends the best observed point", schema());
}
