// The SIGINT handler does only async-signal-safe things: a lock-free atomic
// increment, write(2) of a fixed notice, and _exit(2).
#include "execution/interrupt.hpp"

#include "commands/commands.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

namespace noisebench::cli {

namespace {

std::atomic<int> g_count{0};
static_assert(std::atomic<int>::is_always_lock_free, "the SIGINT handler needs a lock-free counter");
std::atomic<bool> g_tty{false};
struct sigaction g_previous {};

constexpr char kFirst[] = "noisebench: interrupted: finishing the runs in flight (Ctrl-C again abandons them)\n";
constexpr char kSecond[] = "noisebench: abandoned the runs in flight; continue with --resume\n";

void say(const char* text, std::size_t size) {
  if (g_tty.load()) {
    [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, "\n", 1);
  }
  [[maybe_unused]] const ssize_t n = ::write(STDERR_FILENO, text, size);
}

extern "C" void on_sigint(int) {
  const int saved = errno;
  if (g_count.fetch_add(1) >= 1) {
    say(kSecond, sizeof kSecond - 1);
    ::_exit(kExitInterrupted);
  }
  say(kFirst, sizeof kFirst - 1);
  errno = saved;
}

}  // namespace

InterruptGuard::InterruptGuard(bool tty) {
  g_count = 0;
  g_tty = tty;
  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  // SA_RESTART: file writes in flight must not fail with EINTR. The run
  // loop's waits are short (and poll returns early anyway), so it notices.
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &g_previous);
}

InterruptGuard::~InterruptGuard() { ::sigaction(SIGINT, &g_previous, nullptr); }

int interrupt_count() noexcept { return g_count.load(); }

}  // namespace noisebench::cli
