// Progress on stderr: a live line on a terminal, a plain line every few
// seconds otherwise, nothing with --quiet. Thread-safe.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string_view>

namespace noisebench::cli {

class Progress {
 public:
  /// `total` runs in the matrix, `already` recorded before this invocation.
  Progress(std::size_t total, std::size_t already, bool quiet);
  /// One run finished with `status` (ok, failed or crashed, as recorded).
  void done(std::string_view status, std::int64_t evaluations);
  /// Called while waiting: keeps the live line's clock and ETA moving when
  /// runs are long.
  void tick();
  /// True when stderr is a terminal (a live line) rather than a file.
  bool tty() const noexcept { return tty_; }
  /// Prints the final line.
  void finish();

 private:
  void print(bool final_line);
  void maybe_print();
  std::mutex mutex_;
  std::size_t total_, already_, done_ = 0, failed_ = 0, crashed_ = 0;
  std::int64_t evaluations_ = 0;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace noisebench::cli
