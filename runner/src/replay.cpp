// noisebench replay: re-plays one evaluation of a run's recommendation (or a
// given point) on the run's problem and writes what the problem records of it
// (for the robot task: the trajectory, sensor readings and wheel speeds per
// step). The file lands in RESULTS/trajectories/, where `noisebench report`
// draws it in the arena.
#include "commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>
#include <noisebench/rng.hpp>

#include <fmt/format.h>

#include <fstream>
#include <iostream>

namespace fs = std::filesystem;

namespace noisebench::cli {

void add_replay_command(CLI::App& app, Globals& g) {
  struct Options {
    std::string results;
    std::size_t cell = 0;
    int run = 0;
    std::vector<double> x;
    std::uint64_t seed = 0;
    std::string out;
    bool skip_bad = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("replay", "re-play one evaluation of a run's recommendation and record it");
  cmd->add_option("results", o->results, "results directory written by noisebench run")->required();
  cmd->add_option("--cell", o->cell, "cell index (cells.json)")->required();
  cmd->add_option("--run", o->run, "run index")->required();
  cmd->add_option("--x", o->x, "replay this point instead of the run's recommendation")->delimiter(',');
  cmd->add_option("--seed", o->seed, "seed of the replayed evaluation (default 0)");
  cmd->add_option("-o,--out", o->out, "output file (default RESULTS/trajectories/cCCCC_rRRRR.trajectory.json)");
  cmd->add_flag("--skip-bad", o->skip_bad, "read a store with bad lines in runs.jsonl, leaving those lines out");
  cmd->callback([&g, o] {
    const fs::path dir(o->results);
    const auto doc = ResultsStore::read_cells(dir);
    const auto& cells = doc.at("cells");
    if (o->cell >= cells.size()) {
      throw ConfigError(fmt::format("replay: --cell must be < {}, got {}", cells.size(), o->cell));
    }
    const auto& problem = cells.at(o->cell).at("problem");
    std::vector<double> x = o->x;
    if (x.empty()) {
      for (const auto& r : ResultsStore::read_runs(dir, {o->skip_bad, nullptr})) {
        if (r.cell == o->cell && r.run == o->run) x = r.recommendation;
      }
      if (x.empty()) {
        throw ConfigError(
            fmt::format("replay: no recommendation recorded for cell {} run {} in {}", o->cell, o->run, dir.string()));
      }
    }
    const auto reg = g.registry();
    auto p = reg->create_problem(problem.at("plugin").get<std::string>(), problem.at("params"));
    const ProblemInfo info = p->info();
    if (static_cast<int>(x.size()) != info.dimension) {
      throw ConfigError(fmt::format("replay: the point must have {} values, got {}", info.dimension, x.size()));
    }
    fs::path out = o->out;
    if (out.empty()) {
      out = dir / "trajectories" / fmt::format("c{:04d}_r{:04d}.trajectory.json", o->cell, o->run);
      fs::create_directories(out.parent_path());
    }
    Rng rng(o->seed);
    p->record(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())), rng, out.string());
    if (!g.quiet) std::cout << fmt::format("wrote {}\n", out.string());
  });
}

}  // namespace noisebench::cli
