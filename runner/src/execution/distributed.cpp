// noisebench run under MPI: `mpirun -np N noisebench run MATRIX --out DIR`.
//
// Rank 0 owns the results store and the run list. It hands runs out one at a
// time on demand (so fast and slow ranks stay busy until the end), receives
// each finished run as text (encode_output: the record's JSON line, then the
// trace CSV) and records it exactly as the single-process path does. Rank 0
// also computes on its own executor; its main thread coordinates between
// runs. Every rank computes with --jobs threads (or children with
// --isolate); without --jobs, the cores of a node are shared among its ranks.
//
// Messages (MPI C API, MPI_COMM_WORLD):
//   worker -> 0   kRequest  int: how many runs it can take at once (once, at start)
//   0 -> worker   kTask     two uint64: cell index, run index
//   worker -> 0   kResult   chars: one finished run; asks for the next run
//   0 -> worker   kStop     empty: nothing left for this worker, which has nothing in flight
// Only main threads call MPI (MPI_THREAD_FUNNELED); waits poll with short
// sleeps instead of blocking calls, which many MPI libraries implement by
// spinning a core that the runs need.
#include "execution/distributed.hpp"
#include "commands/run.hpp"
#include "execution/executor.hpp"
#include "execution/interrupt.hpp"
#include "execution/run_support.hpp"

#include <noisebench/error.hpp>

#include <fmt/format.h>

#include <cstdlib>
#include <string_view>

#if NOISEBENCH_HAVE_MPI
#include <mpi.h>

#include <array>
#include <deque>
#include <memory>
#include <optional>
#endif

namespace noisebench::cli {

int launcher_world_size() {
  // OpenMPI's mpirun; PMI (MPICH, Intel MPI, srun --mpi=pmi2) give the size.
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* v = std::getenv(var)) {
      const int n = std::atoi(v);
      return n > 0 ? n : -1;
    }
  }
  // PMIx (srun --mpi=pmix) names the rank only.
  return std::getenv("PMIX_RANK") != nullptr ? -1 : 0;
}

bool launched_by_mpi() { return launcher_world_size() != 0; }

#if NOISEBENCH_HAVE_MPI

namespace {

enum Tag : int { kRequest = 1, kTask = 2, kStop = 3, kResult = 4 };
constexpr auto kPoll = std::chrono::milliseconds(1);

/// MPI_Init_thread and MPI_Finalize around one `run`.
class MpiSession {
 public:
  MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    MPI_Comm node;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &node);
    MPI_Comm_size(node, &node_size);
    MPI_Comm_free(&node);
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank = 0, size = 1, node_size = 1;
};

/// What every rank must agree on: the matrix and each cell's resolved
/// parameters (plugin defaults included). FNV-1a: the same on every node.
std::uint64_t fingerprint(const Matrix& m) {
  std::string text = m.source.dump();
  for (const auto& c : m.cells) {
    text += c.key + c.problem.params.dump() + c.optimizer.params.dump();
    for (const auto& l : c.noise.layers) text += l.params.dump();
  }
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char ch : text) h = (h ^ ch) * 1099511628211ull;
  return h;
}

/// Rank 0's loop: feeds its own executor and the other ranks from one list.
class Coordinator {
 public:
  Coordinator(const std::vector<Task>& todo, ResultsStore& store, Executor& executor, Progress& progress, int ranks)
      : todo_(todo),
        store_(store),
        executor_(executor),
        progress_(progress),
        remotes_(static_cast<std::size_t>(ranks)),
        active_(ranks - 1) {}

  void run() {
    std::vector<RunOutput> done;
    for (;;) {
      while (executor_.in_flight() < executor_.capacity()) {
        const auto t = take();
        if (!t) break;
        executor_.submit(*t->first, t->second);
      }
      // Nothing local in flight means the list is spent (or interrupted);
      // the workers get kStop only once theirs are back.
      if (executor_.in_flight() == 0 && active_ == 0) break;
      done.clear();
      executor_.collect(done, kPoll);
      for (auto& d : done) record_output(store_, d, progress_);
      receive();
      reap_sends();
      progress_.tick();
    }
    for (auto& s : sends_) MPI_Wait(&s.request, MPI_STATUS_IGNORE);
  }

 private:
  struct Remote {
    int outstanding = 0;
    bool stopped = false;
  };
  struct Send {
    std::unique_ptr<std::array<std::uint64_t, 2>> buffer;  // lives until the send completes
    MPI_Request request;
  };

  std::optional<Task> take() {
    if (interrupt_count() > 0 || next_ >= todo_.size()) return std::nullopt;
    return todo_[next_++];
  }

  void feed(int rank, int count) {
    Remote& r = remotes_[static_cast<std::size_t>(rank)];
    for (int k = 0; k < count; ++k) {
      const auto t = take();
      if (!t) break;
      auto buf = std::make_unique<std::array<std::uint64_t, 2>>(
          std::array<std::uint64_t, 2>{t->first->index, static_cast<std::uint64_t>(t->second)});
      Send s{std::move(buf), MPI_REQUEST_NULL};
      MPI_Isend(s.buffer->data(), 2, MPI_UINT64_T, rank, kTask, MPI_COMM_WORLD, &s.request);
      sends_.push_back(std::move(s));
      ++r.outstanding;
    }
    if (r.outstanding == 0 && !r.stopped) {
      Send s{nullptr, MPI_REQUEST_NULL};
      MPI_Isend(nullptr, 0, MPI_BYTE, rank, kStop, MPI_COMM_WORLD, &s.request);
      sends_.push_back(std::move(s));
      r.stopped = true;
      --active_;
    }
  }

  void receive() {
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (flag == 0) return;
      const int rank = st.MPI_SOURCE;
      if (st.MPI_TAG == kRequest) {
        int count = 0;
        MPI_Recv(&count, 1, MPI_INT, rank, kRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        feed(rank, count);
      } else if (st.MPI_TAG == kResult) {
        int size = 0;
        MPI_Get_count(&st, MPI_CHAR, &size);
        std::string text(static_cast<std::size_t>(size), '\0');
        MPI_Recv(text.data(), size, MPI_CHAR, rank, kResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        RunOutput out = decode_output(text);
        record_output(store_, out, progress_);
        --remotes_[static_cast<std::size_t>(rank)].outstanding;
        feed(rank, 1);
      } else {
        throw Error(fmt::format("unexpected MPI message (tag {}) from rank {}", st.MPI_TAG, rank));
      }
    }
  }

  void reap_sends() {
    std::erase_if(sends_, [](Send& s) {
      int flag = 0;
      MPI_Test(&s.request, &flag, MPI_STATUS_IGNORE);
      return flag != 0;
    });
  }

  const std::vector<Task>& todo_;
  ResultsStore& store_;
  Executor& executor_;
  Progress& progress_;
  std::vector<Remote> remotes_;  // by rank; [0] unused
  int active_;                   // workers not yet stopped
  std::size_t next_ = 0;
  std::deque<Send> sends_;
};

/// A worker rank's loop: runs what rank 0 sends, sends back what finishes.
void work(const Matrix& m, Executor& executor) {
  int capacity = static_cast<int>(executor.capacity());
  MPI_Send(&capacity, 1, MPI_INT, 0, kRequest, MPI_COMM_WORLD);
  std::deque<std::array<std::uint64_t, 2>> pending;
  std::vector<RunOutput> done;
  bool stop = false;
  for (;;) {
    while (!pending.empty() && executor.in_flight() < executor.capacity()) {
      executor.submit(m.cells.at(pending.front()[0]), static_cast<int>(pending.front()[1]));
      pending.pop_front();
    }
    if (stop && pending.empty() && executor.in_flight() == 0) return;
    done.clear();
    executor.collect(done, kPoll);
    for (const auto& d : done) {
      const std::string text = encode_output(d);
      MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kResult, MPI_COMM_WORLD);
    }
    for (;;) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (flag == 0) break;
      if (st.MPI_TAG == kTask) {
        std::array<std::uint64_t, 2> task{};
        MPI_Recv(task.data(), 2, MPI_UINT64_T, 0, kTask, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        pending.push_back(task);
      } else {
        MPI_Recv(nullptr, 0, MPI_BYTE, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        stop = true;
      }
    }
  }
}

/// What the set-up made on this rank: every rank loads the plugins and the
/// matrix; rank 0 alone opens the store and plans the runs. A failure is
/// kept for agree() rather than thrown, so that every rank learns of it.
/// Filled in place: the store and the run list point into the matrix.
struct Setup {
  std::unique_ptr<Registry> reg;
  std::optional<Matrix> m;
  std::unique_ptr<ResultsStore> store;
  std::vector<Task> todo;
  std::exception_ptr error;
};

void set_up(Setup& s, const RunOptions& o, const Globals& g, const MpiSession& mpi) {
  try {
    s.reg = g.registry();
    s.m.emplace(load_matrix(o.matrix, *s.reg, o.limits));
    const Shard shard = parse_shard(o.shard);
    if (mpi.rank == 0) {
      auto manifest = make_manifest(*s.reg, g);
      manifest["mpi_ranks"] = mpi.size;
      if (!o.shard.empty()) manifest["shard"] = o.shard;
      s.store = open_store(o, *s.m, manifest);
      s.todo = plan_runs(*s.m, *s.store, shard);
    }
  } catch (...) {
    s.error = std::current_exception();
  }
}

/// True when every rank set up and resolved the matrix as rank 0 did. Else
/// the lowest failing rank throws why and the others return false: a user
/// error anywhere ends every rank, with one message.
bool agree(const Setup& s, const RunOptions& o, const MpiSession& mpi) {
  const std::uint64_t mine = s.m ? fingerprint(*s.m) : 0;
  std::uint64_t theirs = mine;
  MPI_Bcast(&theirs, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  const bool differs = !s.error && mine != theirs;
  const int bad = (s.error || differs) ? mpi.rank : mpi.size;
  int first_bad = mpi.size;
  MPI_Allreduce(&bad, &first_bad, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (first_bad == mpi.size) return true;
  if (mpi.rank != first_bad) return false;
  if (s.error) std::rethrow_exception(s.error);
  throw ConfigError(
      fmt::format("run: rank {} resolved {} differently from rank 0; every rank must see the same "
                  "matrix and plugins",
                  mpi.rank, o.matrix));
}

/// Rank 0: feeds its executor and the workers, then concludes as the
/// single-process path does. Returns the exit code.
int coordinate(const RunOptions& o, const Globals& g, Setup& s, const MpiSession& mpi, int jobs) {
  bool interrupted = false;
  {
    const auto executor = make_executor(*s.m, *s.reg, jobs, o.isolate);
    Progress progress(s.m->run_count(), s.store->size(), g.quiet);
    {
      const InterruptGuard guard(progress.tty());
      Coordinator(s.todo, *s.store, *executor, progress, mpi.size).run();
      interrupted = interrupt_count() > 0;
    }
    progress.finish();
  }
  return conclude(o, g, *s.reg, *s.m, *s.store, interrupted);
}

}  // namespace

int run_distributed(const RunOptions& o, const Globals& g) {
  MpiSession mpi;
  if (mpi.size == 1) return run_single(o, g);
  Setup s;
  set_up(s, o, g, mpi);
  if (!agree(s, o, mpi)) return kExitUsage;

  const int jobs = o.jobs > 0 ? o.jobs : default_jobs(mpi.node_size);
  int code = kExitOk;
  try {
    if (mpi.rank == 0) {
      code = coordinate(o, g, s, mpi, jobs);
    } else {
      const auto executor = make_executor(*s.m, *s.reg, jobs, o.isolate);
      work(*s.m, *executor);
    }
  } catch (const std::exception& e) {
    // The other ranks wait on this one: end them all.
    std::fprintf(stderr, "noisebench: error: rank %d: %s\n", mpi.rank, e.what());
    MPI_Abort(MPI_COMM_WORLD, 3);
  }
  // Every rank ends with rank 0's exit code, whichever the launcher reports.
  MPI_Bcast(&code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return code;
}

#endif  // NOISEBENCH_HAVE_MPI

}  // namespace noisebench::cli
