// noisebench run: a matrix (or one shard of it) executed in this process on
// threads or forked children, or distributed over MPI ranks under a launcher.
#pragma once

#include "commands/commands.hpp"

#include <noisebench/loader.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>

#include <string>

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

/// True when this build distributes `run` over MPI ranks under a launcher.
bool built_with_mpi() noexcept;

/// `noisebench run`: under an MPI launcher (in a build with MPI) the runs
/// are distributed over the ranks, else they run in this process. Returns
/// the exit code (0, 1 when a recorded run is not ok, 130 interrupted).
int run_command(const RunOptions& options, const Globals& g);

/// `run` in this process only (threads, or children with --isolate).
int run_single(const RunOptions& options, const Globals& g);

/// After the runs: prints the summary table, writes the report (--report),
/// says how an interrupted run can continue, and returns the exit code (130
/// interrupted, 1 when any recorded run is not ok).
int conclude(const RunOptions& options, const Globals& g, const Registry& registry, const Matrix& matrix,
             const ResultsStore& store, bool interrupted);

}  // namespace noisebench::cli
