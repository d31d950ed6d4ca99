// Ctrl-C for `noisebench run`: the first SIGINT stops handing out runs and
// lets the runs in flight finish; the second abandons them and exits 130 at
// once. Nothing recorded is lost either way: a line of runs.jsonl is whole
// and fsync'd before it counts, and resume drops a torn last line.
#pragma once

namespace noisebench::cli {

/// Installs the SIGINT handler for its lifetime (and restores the previous
/// one). One at a time. `tty`: stderr is a terminal (the notice then starts
/// on a fresh line below the live progress line).
class InterruptGuard {
 public:
  explicit InterruptGuard(bool tty);
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

/// Number of SIGINTs received since the guard was installed.
int interrupt_count() noexcept;

}  // namespace noisebench::cli
