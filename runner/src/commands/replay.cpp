// noisebench replay: re-plays one evaluation of a run's recommendation (or a
// given point) on the run's problem and writes what the problem records of it
// (for the robot task: the trajectory, sensor readings and wheel speeds per
// step). The file lands in RESULTS/trajectories/, where `noisebench report`
// draws it in the arena.
#include "commands/replay.hpp"
#include "commands/commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>
#include <noisebench/rng.hpp>

#include <fmt/format.h>

#include <fstream>
#include <iostream>

namespace fs = std::filesystem;

namespace noisebench::cli {

int replay_command(const ReplayOptions& o, const Globals& g) {
  const fs::path dir(o.results);
  const auto doc = ResultsStore::read_cells(dir);
  const auto& cells = doc.at("cells");
  if (o.cell >= cells.size()) {
    throw ConfigError(fmt::format("replay: --cell must be < {}, got {}", cells.size(), o.cell));
  }
  const auto& problem = cells.at(o.cell).at("problem");
  std::vector<double> x = o.x;
  if (x.empty()) {
    for (const auto& r : ResultsStore::read_runs(dir, {o.skip_bad, nullptr})) {
      if (r.cell == o.cell && r.run == o.run) x = r.recommendation;
    }
    if (x.empty()) {
      throw ConfigError(
          fmt::format("replay: no recommendation recorded for cell {} run {} in {}", o.cell, o.run, dir.string()));
    }
  }
  const auto reg = g.registry();
  auto p = reg->create_problem(problem.at("plugin").get<std::string>(), problem.at("params"));
  const ProblemInfo info = p->info();
  if (static_cast<int>(x.size()) != info.dimension) {
    throw ConfigError(fmt::format("replay: the point must have {} values, got {}", info.dimension, x.size()));
  }
  fs::path out = o.out;
  if (out.empty()) {
    out = dir / "trajectories" / fmt::format("c{:04d}_r{:04d}.trajectory.json", o.cell, o.run);
    fs::create_directories(out.parent_path());
  }
  Rng rng(o.seed);
  p->record(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())), rng, out.string());
  if (!g.quiet) std::cout << fmt::format("wrote {}\n", out.string());
  return kExitOk;
}

}  // namespace noisebench::cli
