// The `khepera` plugin library: registers the one component it provides.
#include <noisebench/khepera/problem.hpp>
#include <noisebench/plugin.hpp>

NOISEBENCH_PLUGIN(plugin) {
  plugin.problem<noisebench::khepera::Khepera>(
      "khepera", "1.0.0", "Khepera robot learning obstacle avoidance in a 2-D simulator (22-D, maximise, stochastic)",
      noisebench::khepera::khepera_schema());
}
