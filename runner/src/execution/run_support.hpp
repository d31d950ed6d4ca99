// Pieces of `noisebench run` shared by the single-process path (run.cpp)
// and the MPI path (distributed.cpp): options, the list of runs to do,
// recording a finished run, and the closing summary.
#pragma once

#include "commands/commands.hpp"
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

/// The options of `noisebench run`.
struct RunOptions {
  std::string matrix;
  std::string out;
  std::string shard;  ///< "K/N" or empty
  bool resume = false;
  bool isolate = false;
  bool report = false;
  int jobs = 0;         ///< 0: every core (divided among the MPI ranks of a node)
  MatrixLimits limits;  ///< --max-cells, --max-runs
};

/// Adds --max-cells and --max-runs to a command that reads a matrix.
void add_limit_options(CLI::App& cmd, MatrixLimits& limits);

/// Opens the store of a run and prints what reopening it did (bad lines moved aside).
std::unique_ptr<ResultsStore> open_store(const RunOptions& options, const Matrix& matrix,
                                         const nlohmann::json& manifest);

/// Checks an output directory a command writes files into (report, export):
/// a directory (created if missing), writable, and without symbolic links
/// inside it. ConfigError naming `command` and the path otherwise.
void check_output_dir(const std::filesystem::path& dir, const std::string& command);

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

/// After the runs: prints the summary table, writes the report (--report),
/// says how an interrupted run can continue, and sets g.exit_code (130
/// interrupted, 1 when any recorded run is not ok).
void conclude(const RunOptions& options, Globals& g, const Registry& registry, const Matrix& matrix,
              const ResultsStore& store, bool interrupted);

/// `run` in this process only (threads, or children with --isolate).
void run_single(const RunOptions& options, Globals& g);

/// `run` under MPI (distributed.cpp). Only in builds with MPI.
void run_distributed(const RunOptions& options, Globals& g);

/// True when an MPI launcher (mpirun, srun) started this process.
bool launched_by_mpi();

/// The number of processes the launcher started (0: no launcher, -1: a
/// launcher that does not say).
int launcher_world_size();

}  // namespace noisebench::cli
