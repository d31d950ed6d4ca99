// Executors: where the runner's runs execute on one machine.
//
// The run loop (run.cpp, and each MPI rank in distributed.cpp) hands runs to
// an Executor and collects the finished ones; it alone writes the results
// store, so the store sees one writer whatever the executor. Two kinds:
//   threads   execute_run on a pool of threads in this process (default);
//   isolated  one forked child per run (--isolate): a plugin that segfaults
//             or aborts kills only its child, and the run is recorded as
//             "crashed" with the signal's name.
// Both execute the same execute_run on the same inputs, so the records are
// identical (timings aside) whichever executor and however many jobs.
#pragma once

#include <noisebench/execute.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/matrix.hpp>

#include <chrono>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace noisebench::cli {

/// Runs up to capacity() runs at once. Driven from one thread only.
class Executor {
 public:
  virtual ~Executor() = default;

  /// How many runs may be in flight at once (the --jobs value).
  virtual std::size_t capacity() const noexcept = 0;

  /// Runs submitted and not yet collected.
  virtual std::size_t in_flight() const noexcept = 0;

  /// Starts run `run` of `cell`. Precondition: in_flight() < capacity().
  /// `cell` must outlive the run.
  virtual void submit(const Cell& cell, int run) = 0;

  /// Appends finished runs to `out`, waiting up to `timeout` for the first
  /// one (returns early, possibly with nothing, when a signal arrives).
  /// Rethrows a host error (out of memory, no more processes) of a run.
  virtual void collect(std::vector<RunOutput>& out, std::chrono::milliseconds timeout) = 0;
};

/// A pool of `jobs` threads (isolate false) or up to `jobs` forked children
/// at a time (isolate true). `matrix` and `registry` must outlive it.
std::unique_ptr<Executor> make_executor(const Matrix& matrix, const Registry& registry, int jobs, bool isolate);

/// A finished run as text, for a pipe or an MPI message: the record as one
/// line of JSON, a newline, then the trace CSV verbatim.
std::string encode_output(const RunOutput& output);

/// Inverse of encode_output. Throws std::exception on malformed text.
RunOutput decode_output(std::string_view text);

/// The record of a run whose process died: status "crashed", no values.
RunRecord crashed_record(const Matrix& matrix, const Cell& cell, int run, std::string error, double wall_s);

/// "signal 11 (SIGSEGV)".
std::string describe_signal(int signal);

}  // namespace noisebench::cli
