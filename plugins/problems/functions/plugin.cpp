// The functions plugin: one library, one component per test function.
#include "functions.hpp"

#include <noisebench/plugin.hpp>

using noisebench::functions::Kind;

NOISEBENCH_PLUGIN(plugin) {
  const struct {
    Kind kind;
    const char* description;
  } all[] = {
      {Kind::sphere, "sphere: sum x_i^2, unimodal, optimum 0 at the origin"},
      {Kind::rosenbrock, "rosenbrock: sum 100 (x_i^2 - x_{i+1})^2 + (1 - x_i)^2, a curved valley, optimum 0 at (1..1)"},
      {Kind::rastrigin, "rastrigin: sum x_i^2 - 10 cos(2 pi x_i) + 10, highly multimodal, optimum 0 at the origin"},
      {Kind::griewank, "griewank: 1 + sum x_i^2 / 4000 - prod cos(x_i / sqrt(i)), multimodal, optimum 0 at the origin"},
      {Kind::ackley, "ackley: -20 exp(-0.2 sqrt(mean x^2)) - exp(mean cos 2 pi x) + 20 + e, optimum 0 at the origin"},
  };
  for (const auto& f : all) {
    const Kind kind = f.kind;
    plugin.problem(
        noisebench::functions::name_of(kind), "1.0.0", f.description, noisebench::functions::schema(kind),
        [kind](const nlohmann::json& p) { return std::make_unique<noisebench::functions::TestFunction>(kind, p); });
  }
}
