// Progress line: see progress.hpp. Rates count this invocation only, so a
// resumed run shows its own speed rather than a diluted average.
#include "execution/progress.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <cstdio>

namespace noisebench::cli {

namespace {
std::string duration(double s) {
  if (!(s >= 0) || s > 1e7) return "?";
  const auto t = static_cast<long>(s + 0.5);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}
}  // namespace

Progress::Progress(std::size_t total, std::size_t already, bool quiet)
    : total_(total),
      already_(already),
      quiet_(quiet),
      tty_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::done(std::string_view status, std::int64_t evaluations) {
  std::lock_guard lock(mutex_);
  ++done_;
  if (status == "crashed") {
    ++crashed_;
  } else if (status != "ok") {
    ++failed_;
  }
  evaluations_ += evaluations;
  maybe_print();
}

void Progress::tick() {
  std::lock_guard lock(mutex_);
  maybe_print();
}

void Progress::maybe_print() {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if ((tty_ && since >= 0.2) || (!tty_ && since >= 5.0)) {
    last_ = now;
    print(false);
  }
}

void Progress::finish() {
  std::lock_guard lock(mutex_);
  print(true);
}

void Progress::print(bool final_line) {
  if (quiet_) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::size_t recorded = already_ + done_;
  const double rate = elapsed > 0 ? static_cast<double>(evaluations_) / elapsed : 0.0;
  const std::size_t left = total_ > recorded ? total_ - recorded : 0;
  const double eta = done_ > 0 ? elapsed / static_cast<double>(done_) * static_cast<double>(left) : -1.0;
  // Crashed runs (--isolate) apart from failed ones, as the records say.
  const std::string crashed = crashed_ > 0 ? fmt::format("  crashed {}", crashed_) : std::string();
  const std::string line = fmt::format("runs {}/{}  failed {}{}  {:.3g} evals/s  elapsed {}  eta {}", recorded, total_,
                                       failed_, crashed, rate, duration(elapsed), final_line ? "0s" : duration(eta));
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::fflush(stderr);
}

}  // namespace noisebench::cli
