// noisebench bench: Google Benchmark timings of every component a matrix
// uses, through the real plugin boundary (see bench.cpp for the names).
#pragma once

#include "commands/commands.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace noisebench::cli {

/// The options of `noisebench bench`.
struct BenchOptions {
  std::string matrix;
  std::string out;                           ///< also write Google Benchmark JSON here
  std::vector<Eigen::Index> batches{1, 20};  ///< batch sizes of the problem benchmarks
  std::vector<std::string> benchmark_args;   ///< the arguments for Google Benchmark
};

/// Registers and runs the benchmarks. Returns the exit code (0).
int bench_command(const BenchOptions& options, const Globals& g);

}  // namespace noisebench::cli
