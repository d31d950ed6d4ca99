// Progress on stderr: a live line on a terminal, a plain line every few
// seconds otherwise, nothing with --quiet. Thread-safe.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>

namespace noisebench::cli {

class Progress {
 public:
  /// `total` runs in the matrix, `already` recorded before this invocation.
  Progress(std::size_t total, std::size_t already, bool quiet);
  /// One run finished.
  void done(bool ok, std::int64_t evaluations);
  /// Prints the final line.
  void finish();

 private:
  void print(bool final_line);
  std::mutex mutex_;
  std::size_t total_, already_, done_ = 0, failed_ = 0;
  std::int64_t evaluations_ = 0;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace noisebench::cli
