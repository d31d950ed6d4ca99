// The isolated executor (--isolate): one forked child per run.
//
// The child executes the run exactly as a thread would and writes
// encode_output() to a pipe; the parent reads it, reaps the child, and turns
// a child that died (a plugin that segfaults, aborts or calls exit) into a
// "crashed" record naming the signal. Forking per run rather than keeping a
// pool of workers means every run starts from the same process state, so a
// run cannot be perturbed by what an earlier run left behind in a plugin.
//
// Fork safety: the parent forks from the thread that drives the executor and
// runs no computing threads of its own in this mode, so the child starts
// with no lock of ours held by a vanished thread. Under MPI the library may
// run threads of its own; the child never calls MPI and leaves with _exit.
#include "execution/isolate.hpp"
#include "execution/executor.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include <pthread.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace noisebench::cli {

namespace {

void write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;  // the parent is gone: nothing left to tell
    }
    done += static_cast<std::size_t>(n);
  }
}

[[noreturn]] void child_main(const Matrix& matrix, const Cell& cell, int run, const Registry& registry, int fd,
                             pid_t parent) {
  // SIGINT is ignored (set by the caller): the first Ctrl-C lets runs in
  // flight finish, and the terminal sends it to the whole process group.
#ifdef __linux__
  // A parent killed with SIGKILL takes its children along.
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);
#else
  (void)parent;
#endif
  int code = 0;
  try {
    write_all(fd, encode_output(execute_run(matrix, cell, run, registry)));
  } catch (const std::exception& e) {
    // A host error (out of memory): say so, and let the parent record it.
    std::fprintf(stderr, "noisebench: run %d of cell %zu: %s\n", run, cell.index, e.what());
    code = 3;
  }
  ::close(fd);
  // _exit: no atexit handlers or stdio buffers copied from the parent.
  ::_exit(code);
}

class IsolatedExecutor final : public Executor {
 public:
  IsolatedExecutor(const Matrix& matrix, const Registry& registry, int jobs)
      : matrix_(matrix), registry_(registry), jobs_(static_cast<std::size_t>(jobs)) {}

  ~IsolatedExecutor() override {
    // Only reached early on a host error: do not leave children computing.
    for (auto& c : children_) {
      ::kill(c.pid, SIGKILL);
      ::close(c.fd);
      int status = 0;
      while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
      }
    }
  }

  std::size_t capacity() const noexcept override { return jobs_; }
  std::size_t in_flight() const noexcept override { return children_.size() + finished_.size(); }

  void submit(const Cell& cell, int run) override {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(fmt::format("pipe: {}", std::strerror(errno)));
    const pid_t parent = ::getpid();
    std::fflush(nullptr);  // the child must not flush the parent's pending output
    // SIGINT blocked across fork: the child must not run the parent's
    // handler before it has set its own disposition.
    sigset_t block, previous;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    ::pthread_sigmask(SIG_BLOCK, &block, &previous);
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::close(fds[0]);
      std::signal(SIGINT, SIG_IGN);
      ::pthread_sigmask(SIG_SETMASK, &previous, nullptr);
      child_main(matrix_, cell, run, registry_, fds[1], parent);
    }
    ::pthread_sigmask(SIG_SETMASK, &previous, nullptr);
    if (pid < 0) {
      const int err = errno;
      ::close(fds[0]);
      ::close(fds[1]);
      throw std::runtime_error(fmt::format("fork: {}", std::strerror(err)));
    }
    ::close(fds[1]);
    ::fcntl(fds[0], F_SETFL, O_NONBLOCK);  // drain() reads what is there, never waits
    children_.push_back({pid, fds[0], {}, &cell, run, std::chrono::steady_clock::now()});
  }

  void collect(std::vector<RunOutput>& out, std::chrono::milliseconds timeout) override {
    if (finished_.empty() && !children_.empty()) {
      wait_readable(timeout);
    } else if (finished_.empty()) {
      std::this_thread::sleep_for(timeout);  // an MPI loop polls through here: do not spin
    }
    for (auto& f : finished_) out.push_back(std::move(f));
    finished_.clear();
  }

 private:
  struct Child {
    pid_t pid;
    int fd;
    std::string text;
    const Cell* cell;
    int run;
    std::chrono::steady_clock::time_point start;
  };

  void wait_readable(std::chrono::milliseconds timeout) {
    std::vector<pollfd> fds;
    fds.reserve(children_.size());
    for (const auto& c : children_) fds.push_back({c.fd, POLLIN, 0});
    const int n = ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
    if (n <= 0) return;  // timeout, or EINTR from Ctrl-C: the caller looks again
    std::vector<Child> still;
    still.reserve(children_.size());
    for (std::size_t i = 0; i < children_.size(); ++i) {
      Child& c = children_[i];
      if (fds[i].revents == 0 || !drain(c)) {
        still.push_back(std::move(c));
        continue;
      }
      finished_.push_back(reap(c));
    }
    children_ = std::move(still);
  }

  /// Reads what is available; true at end of file.
  static bool drain(Child& c) {
    char buf[65536];
    for (;;) {
      const ssize_t n = ::read(c.fd, buf, sizeof buf);
      if (n > 0) {
        c.text.append(buf, static_cast<std::size_t>(n));
        continue;
      }
      if (n == 0) return true;
      if (errno == EINTR) continue;
      return errno != EAGAIN;  // a broken pipe counts as the end
    }
  }

  RunOutput reap(Child& c) {
    ::close(c.fd);
    int status = 0;
    while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - c.start).count();
    std::string error;
    if (WIFSIGNALED(status)) {
      error = "crashed: " + describe_signal(WTERMSIG(status));
    } else if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
      error = fmt::format("crashed: the run's process exited with status {}", WEXITSTATUS(status));
    } else {
      try {
        return decode_output(c.text);
      } catch (const std::exception& e) {
        error = fmt::format("crashed: unreadable output from the run's process ({})", e.what());
      }
    }
    RunOutput out;
    out.record = crashed_record(matrix_, *c.cell, c.run, std::move(error), wall);
    return out;
  }

  const Matrix& matrix_;
  const Registry& registry_;
  std::size_t jobs_;
  std::vector<Child> children_;
  std::vector<RunOutput> finished_;
};

}  // namespace

std::unique_ptr<Executor> make_isolated_executor(const Matrix& matrix, const Registry& registry, int jobs) {
  return std::make_unique<IsolatedExecutor>(matrix, registry, jobs);
}

}  // namespace noisebench::cli
