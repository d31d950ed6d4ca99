/// @file bench_support.hpp
/// What several benchmark programs share: the registry of the build's
/// plugins, loaded once, and the calling thread's CPU clock (the figure the
/// programs compare, since wall time on a shared machine measures the load).
/// Every program built with noisebench_add_benchmark (bench/CMakeLists.txt)
/// can include it.
#pragma once

#include <noisebench/loader.hpp>

#include <ctime>
#include <memory>

namespace noisebench::bench {

/// Every plugin of this build (NOISEBENCH_BENCH_PLUGIN_DIR), loaded on first use.
inline const Registry& registry() {
  static const std::unique_ptr<Registry> reg = [] {
    auto r = std::make_unique<Registry>();
    r->load_directory(NOISEBENCH_BENCH_PLUGIN_DIR);
    return r;
  }();
  return *reg;
}

/// CPU time of the calling thread, in seconds.
inline double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace noisebench::bench
