// The thread-pool executor, and the text form of a finished run shared by
// the isolated executor's pipes and the MPI messages.
#include "execution/executor.hpp"
#include "execution/isolate.hpp"

#include <fmt/format.h>

#include <condition_variable>
#include <csignal>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>

namespace noisebench::cli {

namespace {

/// `jobs` threads taking runs from a queue. The queue never holds more than
/// capacity() runs, so every submitted run starts at once and a Ctrl-C that
/// stops the submitting leaves nothing queued behind the runs in flight.
class ThreadExecutor final : public Executor {
 public:
  ThreadExecutor(const Matrix& matrix, const Registry& registry, int jobs) : matrix_(matrix), registry_(registry) {
    threads_.reserve(static_cast<std::size_t>(jobs));
    for (int t = 0; t < jobs; ++t) threads_.emplace_back([this] { work(); });
  }

  ~ThreadExecutor() override {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
      queue_.clear();
    }
    task_cv_.notify_all();
    // Runs in flight finish first: a run cannot be cancelled from outside.
    for (auto& t : threads_) t.join();
  }

  std::size_t capacity() const noexcept override { return threads_.size(); }
  std::size_t in_flight() const noexcept override { return in_flight_; }

  void submit(const Cell& cell, int run) override {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back({&cell, run});
    }
    ++in_flight_;
    task_cv_.notify_one();
  }

  void collect(std::vector<RunOutput>& out, std::chrono::milliseconds timeout) override {
    std::unique_lock lock(mutex_);
    done_cv_.wait_for(lock, timeout, [this] { return !done_.empty() || error_; });
    if (error_) std::rethrow_exception(error_);
    for (auto& d : done_) out.push_back(std::move(d));
    in_flight_ -= done_.size();
    done_.clear();
  }

 private:
  struct Task {
    const Cell* cell;
    int run;
  };

  void work() {
    for (;;) {
      Task task{};
      {
        std::unique_lock lock(mutex_);
        task_cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
        if (stop_) return;
        task = queue_.front();
        queue_.pop_front();
      }
      try {
        RunOutput r = execute_run(matrix_, *task.cell, task.run, registry_);
        std::lock_guard lock(mutex_);
        done_.push_back(std::move(r));
      } catch (...) {
        std::lock_guard lock(mutex_);
        if (!error_) error_ = std::current_exception();
      }
      done_cv_.notify_one();
    }
  }

  const Matrix& matrix_;
  const Registry& registry_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable task_cv_, done_cv_;
  std::deque<Task> queue_;
  std::vector<RunOutput> done_;
  std::exception_ptr error_;
  bool stop_ = false;
  std::size_t in_flight_ = 0;  // touched by the driving thread only
};

}  // namespace

std::unique_ptr<Executor> make_executor(const Matrix& matrix, const Registry& registry, int jobs, bool isolate) {
  if (isolate) return make_isolated_executor(matrix, registry, jobs);
  return std::make_unique<ThreadExecutor>(matrix, registry, jobs);
}

std::string encode_output(const RunOutput& output) {
  // dump() escapes newlines inside strings, so the record is exactly one line.
  std::string text = output.record.to_json().dump();
  text += '\n';
  text += output.trace_csv;
  return text;
}

RunOutput decode_output(std::string_view text) {
  const std::size_t nl = text.find('\n');
  if (nl == std::string_view::npos) throw std::runtime_error("run output: no record line");
  RunOutput out;
  out.record = RunRecord::from_json(nlohmann::json::parse(text.substr(0, nl)));
  out.trace_csv.assign(text.substr(nl + 1));
  return out;
}

RunRecord crashed_record(const Matrix& matrix, const Cell& cell, int run, std::string error, double wall_s) {
  RunRecord rec = start_record(matrix, cell, run);
  rec.status = "crashed";
  rec.wall_s = wall_s;
  rec.error = std::move(error);
  return rec;
}

std::string describe_signal(int signal) {
  // Names spelled out: sigabbrev_np is glibc-only and recent.
  static constexpr struct {
    int number;
    const char* name;
  } kNames[] = {{SIGSEGV, "SIGSEGV"}, {SIGABRT, "SIGABRT"}, {SIGBUS, "SIGBUS"},   {SIGFPE, "SIGFPE"},
                {SIGILL, "SIGILL"},   {SIGKILL, "SIGKILL"}, {SIGTERM, "SIGTERM"}, {SIGINT, "SIGINT"},
                {SIGPIPE, "SIGPIPE"}, {SIGTRAP, "SIGTRAP"}, {SIGSYS, "SIGSYS"},   {SIGXCPU, "SIGXCPU"},
                {SIGXFSZ, "SIGXFSZ"}, {SIGHUP, "SIGHUP"},   {SIGQUIT, "SIGQUIT"}, {SIGALRM, "SIGALRM"},
                {SIGUSR1, "SIGUSR1"}, {SIGUSR2, "SIGUSR2"}};
  for (const auto& n : kNames) {
    if (n.number == signal) return fmt::format("signal {} ({})", signal, n.name);
  }
  return fmt::format("signal {}", signal);
}

}  // namespace noisebench::cli
