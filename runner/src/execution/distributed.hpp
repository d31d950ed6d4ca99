// noisebench run under an MPI launcher (mpirun, srun): rank 0 owns the
// store and hands out runs; every rank computes (see distributed.cpp).
#pragma once

#include "commands/commands.hpp"
#include "commands/run.hpp"

namespace noisebench::cli {

/// `run` under MPI. Only in builds with MPI. Returns rank 0's exit code on
/// every rank.
int run_distributed(const RunOptions& options, const Globals& g);

/// True when an MPI launcher (mpirun, srun) started this process.
bool launched_by_mpi();

/// The number of processes the launcher started (0: no launcher, -1: a
/// launcher that does not say).
int launcher_world_size();

}  // namespace noisebench::cli
