// noisebench merge DIR... --out DIR: one results store from several stores
// of the same matrix, typically the shards of a job array.
#pragma once

#include "commands/commands.hpp"

#include <string>
#include <vector>

namespace noisebench::cli {

/// The options of `noisebench merge`.
struct MergeOptions {
  std::vector<std::string> inputs;  ///< the stores to merge, first copy of a run kept
  std::string out;                  ///< the merged store: a new directory
  bool skip_bad = false;            ///< leave bad lines of runs.jsonl out instead of refusing
};

/// Merges the stores; warns about conflicts, missing traces and skipped
/// lines on stderr. Returns the exit code (0).
int merge_command(const MergeOptions& options, const Globals& g);

}  // namespace noisebench::cli
