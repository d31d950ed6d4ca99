// noisebench replay: one evaluation of a run's recommendation (or a given
// point) re-played on the run's problem, and what the problem records of it.
#pragma once

#include "commands/commands.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace noisebench::cli {

/// The options of `noisebench replay`.
struct ReplayOptions {
  std::string results;    ///< the results directory
  std::size_t cell = 0;   ///< cell index (cells.json)
  int run = 0;            ///< run index
  std::vector<double> x;  ///< the point; empty: the run's recommendation
  std::uint64_t seed = 0;
  std::string out;  ///< empty: RESULTS/trajectories/cCCCC_rRRRR[_xHHHHHHHH].trajectory.json
  bool skip_bad = false;
};

/// Writes the recording and says where on stdout. Returns the exit code (0).
int replay_command(const ReplayOptions& options, const Globals& g);

}  // namespace noisebench::cli
