// Pieces of `noisebench run` shared by the single-process path
// (commands/run.cpp) and the MPI path (execution/distributed.cpp): the
// store, the list of runs to do, the manifest, and recording a finished run.
#pragma once

#include "commands/commands.hpp"
#include "commands/run.hpp"
#include "execution/progress.hpp"

#include <noisebench/execute.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace noisebench::cli {

/// Opens the store of a run and prints what reopening it did (bad lines moved aside).
std::unique_ptr<ResultsStore> open_store(const RunOptions& options, const Matrix& matrix,
                                         const nlohmann::json& manifest);

/// A test hook: with NOISEBENCH_TEST_HOLD=N:FILE in the environment, the run
/// stops once N runs are recorded in this process, creates FILE and waits
/// until FILE is removed. Lets tests interrupt a run at a known point.
void test_hold(std::size_t recorded);

/// Slice K of N of the run list (1 <= K <= N); 1/1 is the whole list.
struct Shard {
  int index = 1;
  int count = 1;
};

/// Parses "K/N". Throws ConfigError with the rule and the value seen.
Shard parse_shard(const std::string& text);

/// A run to do: run `second` of cell `first`.
using Task = std::pair<const Cell*, int>;

/// The runs of `shard` not yet in `store`, in matrix order. Shards
/// interleave: run i of the list (cell-major, i = cell * runs + run) belongs
/// to shard (i mod N) + 1, so every shard gets a share of every cell's cost.
std::vector<Task> plan_runs(const Matrix& matrix, const ResultsStore& store, const Shard& shard);

/// The results directory: --out, or results/<matrix name>.
std::filesystem::path output_dir(const RunOptions& options, const Matrix& matrix);

/// The current time, ISO 8601 in UTC ("2025-01-31T12:00:00Z").
std::string utc_now();

/// noisebench and plugin versions, git commit, host, start time, command.
nlohmann::json make_manifest(const Registry& registry, const Globals& g);

/// Parallel runs when --jobs is not given: the cores of this machine shared
/// among the `processes` of this job on it.
int default_jobs(int processes);

/// Writes a finished run's trace, then its line (which makes it count).
void record_output(ResultsStore& store, RunOutput& output, Progress& progress);

}  // namespace noisebench::cli
