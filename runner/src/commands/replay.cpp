// noisebench replay: re-plays one evaluation of a run's assessed point (its
// `selected` field, else its recommendation; or a given point) on the run's problem and writes what the problem records
// of it (for the robot task: the trajectory, sensor readings and wheel speeds per step). The file lands in
// RESULTS/trajectories/ (a point given with --x under a name of its own), where `noisebench report` draws it in
// the arena.
#include "commands/replay.hpp"
#include "commands/commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>
#include <noisebench/rng.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <string>

namespace fs = std::filesystem;

namespace noisebench::cli {

namespace {

/// The file name of a recording without -o: cCCCC_rRRRR.trajectory.json for
/// the run's own point; for a point given with --x,
/// cCCCC_rRRRR_xHHHHHHHH.trajectory.json, HHHHHHHH a hash of the point's
/// values, so that it never replaces the recording of the run's own point
/// (and the same point gives the same name).
std::string default_name(const ReplayOptions& o) {
  if (o.x.empty()) return fmt::format("c{:04d}_r{:04d}.trajectory.json", o.cell, o.run);
  const std::uint64_t h = mix64(hash_string(fmt::format("{}", fmt::join(o.x, ","))));
  return fmt::format("c{:04d}_r{:04d}_x{:08x}.trajectory.json", o.cell, o.run, h >> 32);
}

/// Where the recording goes: -o, or RESULTS/trajectories/ under the
/// default name. Inside the results directory only its trajectories/
/// folder may be written (the store's own files are never replaced), and
/// never through a symbolic link.
fs::path output_path(const ReplayOptions& o, const fs::path& dir) {
  std::error_code ec;
  const fs::path trajectories = dir / "trajectories";
  fs::path out = o.out.empty() ? trajectories / default_name(o) : fs::path(o.out);
  if (o.out.empty()) {
    refuse_symlinks(dir, trajectories);
    fs::create_directories(trajectories);
  }
  if (fs::is_directory(out, ec) && !fs::is_symlink(out, ec)) {
    throw ConfigError(fmt::format("replay: -o must name a file, got the directory '{}'", out.string()));
  }
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  if (!fs::is_directory(parent, ec)) {
    throw ConfigError(fmt::format("replay: -o must be in an existing directory, got '{}' (no directory '{}')",
                                  out.string(), parent.string()));
  }
  // Compare real locations: the results directory and the output's folder.
  const fs::path real_dir = fs::weakly_canonical(dir, ec);
  const fs::path real_parent = fs::weakly_canonical(parent, ec);
  const auto inside = [](const fs::path& p, const fs::path& root) {
    const auto rel = p.lexically_relative(root);
    return !rel.empty() && *rel.begin() != "..";
  };
  // And the paths as written, so that a link inside the store is seen as one.
  const fs::path abs_dir = fs::absolute(dir).lexically_normal();
  const fs::path abs_out = fs::absolute(out).lexically_normal();
  if (inside(abs_out.parent_path(), abs_dir) || inside(real_parent, real_dir)) {
    if (inside(abs_out.parent_path(), abs_dir)) refuse_symlinks(abs_dir, abs_out);
    if (!inside(abs_out.parent_path(), abs_dir / "trajectories") || !inside(real_parent, real_dir / "trajectories")) {
      throw ConfigError(fmt::format(
          "replay: -o inside the results directory must be under its trajectories/ folder (the store's own files "
          "are not replaced), got '{}'",
          out.string()));
    }
  }
  if (fs::is_symlink(out, ec)) {
    throw ConfigError(fmt::format("replay: -o must not be a symbolic link, got '{}'", out.string()));
  }
  return out;
}

}  // namespace

int replay_command(const ReplayOptions& o, const Globals& g) {
  const fs::path dir(o.results);
  const auto doc = ResultsStore::read_cells(dir);
  const auto& cells = doc.at("cells");
  if (o.cell >= cells.size()) {
    throw ConfigError(fmt::format("replay: --cell must be < {}, got {}", cells.size(), o.cell));
  }
  const auto& problem = cells.at(o.cell).at("problem");
  std::vector<double> x = o.x;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (!std::isfinite(x[k])) {
      throw ConfigError(fmt::format("replay: --x must hold finite numbers, got {} at position {}", x[k], k + 1));
    }
  }
  if (x.empty() && doc.contains("runs") && doc.at("runs").is_number_integer() &&
      o.run >= doc.at("runs").get<std::int64_t>()) {
    throw ConfigError(fmt::format("replay: --run must be < {} (the runs per cell), got {}",
                                  doc.at("runs").get<std::int64_t>(), o.run));
  }
  if (x.empty()) {
    for (const auto& r : ResultsStore::read_runs(dir, {o.skip_bad, nullptr})) {
      // The controller the run's assessed value belongs to, where the
      // assessment selected one; else the recommendation.
      if (r.cell == o.cell && r.run == o.run) x = r.selected.empty() ? r.recommendation : r.selected;
    }
    if (x.empty()) {
      throw ConfigError(
          fmt::format("replay: no recommendation recorded for cell {} run {} in {}", o.cell, o.run, dir.string()));
    }
  }
  const auto reg = g.registry();
  // Resolved again against the schema: a stored parameter out of its range
  // is refused before the plugin sees it.
  std::unique_ptr<Problem> p;
  try {
    p = reg->make_problem(problem.at("plugin").get<std::string>(), problem.at("params"));
  } catch (const ConfigError& e) {
    throw ConfigError(
        fmt::format("replay: cell {} of {}: {}", o.cell, store_path(dir, StorePart::cells).string(), e.what()));
  }
  const ProblemInfo info = p->info();
  if (static_cast<int>(x.size()) != info.dimension) {
    throw ConfigError(fmt::format("replay: the point must have {} values, got {}", info.dimension, x.size()));
  }
  const fs::path out = output_path(o, dir);
  // The problem writes a temporary file, renamed over `out` when it is
  // whole: an existing file is replaced, never written through a link, and
  // a failed recording leaves it as it was.
  const fs::path tmp = out.string() + ".tmp";
  std::error_code ec;
  if (fs::is_symlink(tmp, ec)) {
    throw ConfigError(fmt::format("replay: {} is a symbolic link; remove it first", tmp.string()));
  }
  fs::remove(tmp, ec);
  Rng rng(o.seed);
  try {
    p->record(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(x.size())), rng, tmp.string());
  } catch (const std::exception& e) {
    fs::remove(tmp, ec);
    // The problem refused (it cannot record, the point is not valid for it,
    // the file cannot be written): the command's input is at fault.
    throw ConfigError(fmt::format("replay: cell {} run {}: {}", o.cell, o.run, e.what()));
  }
  fs::rename(tmp, out, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw ConfigError(fmt::format("replay: cannot write {}: {}", out.string(), ec.message()));
  }
  if (!g.quiet) std::cout << fmt::format("wrote {}\n", out.string());
  return kExitOk;
}

}  // namespace noisebench::cli
