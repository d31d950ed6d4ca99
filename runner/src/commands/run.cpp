// noisebench run: executes a matrix (or one shard of it) on a pool of threads
// or of forked children (--isolate), appending each finished run to the
// results store, and prints the summary table. Under an MPI launcher the same
// command distributes the runs over the ranks (distributed.cpp).
#include "commands/run.hpp"
#include "commands/commands.hpp"
#include "execution/distributed.hpp"
#include "execution/executor.hpp"
#include "execution/interrupt.hpp"
#include "execution/progress.hpp"
#include "execution/run_support.hpp"

#include <noisebench/error.hpp>
#include <noisebench/execute.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/reports/report.hpp>
#include <noisebench/reports/summary.hpp>
#include <noisebench/results.hpp>

#include <fmt/format.h>

#include <chrono>
#include <iostream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace noisebench::cli {

/// The single-process run: one driving thread hands runs to the executor,
/// collects them and writes the store, so the store has a single writer.
int run_single(const RunOptions& o, const Globals& g) {
  const auto reg = g.registry();
  const Matrix m = load_matrix(o.matrix, *reg, o.limits);
  const Shard shard = parse_shard(o.shard);
  json manifest = make_manifest(*reg, g);
  if (!o.shard.empty()) manifest["shard"] = o.shard;
  const auto opened = open_store(o, m, manifest);
  ResultsStore& store = *opened;

  const std::vector<Task> todo = plan_runs(m, store, shard);
  int jobs = o.jobs > 0 ? o.jobs : default_jobs(1);
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(1, todo.size()))));
  const auto executor = make_executor(m, *reg, jobs, o.isolate);

  Progress progress(m.run_count(), store.size(), g.quiet);
  bool interrupted = false;
  {
    const InterruptGuard guard(progress.tty());
    std::size_t next = 0;
    std::vector<RunOutput> done;
    for (;;) {
      interrupted = interrupt_count() > 0;
      while (!interrupted && next < todo.size() && executor->in_flight() < executor->capacity()) {
        executor->submit(*todo[next].first, todo[next].second);
        ++next;
      }
      if (executor->in_flight() == 0) break;
      done.clear();
      executor->collect(done, std::chrono::milliseconds(200));
      for (auto& d : done) record_output(store, d, progress);
      progress.tick();
    }
  }
  progress.finish();
  return conclude(o, g, *reg, m, store, interrupted);
}

int conclude(const RunOptions& o, const Globals& g, const Registry& registry, const Matrix& m,
             const ResultsStore& store, bool interrupted) {
  const fs::path out = store.dir();
  if (!g.quiet) std::cerr << fmt::format("results in {}\n", out.string());
  // One pass over the store for the summary and the exit code. The records
  // are held for the summary's statistics; the recommendations are not.
  auto runs = ResultsStore::read_runs(out);
  bool any_failed = false;
  for (auto& r : runs) {
    any_failed = any_failed || r.status != "ok";
    r.recommendation = {};
    r.selected = {};
  }
  std::cout << reports::summary_table(reports::summarize(ResultsStore::read_cells(out), runs));
  runs = {};
  // --report (begin): the same report as `noisebench report OUT`.
  if (o.report) {
    const auto rs = reports::write_report(out, out / "report", &registry, {});
    if (!g.quiet) std::cerr << fmt::format("report in {}\n", (rs.dir / "index.html").string());
  }
  // --report (end)
  if (interrupted) {
    std::cerr << fmt::format("interrupted: {} of {} runs recorded; continue with --resume\n", store.size(),
                             m.run_count());
    return kExitInterrupted;
  }
  return any_failed ? kExitRunsFailed : kExitOk;
}

bool built_with_mpi() noexcept {
#if NOISEBENCH_HAVE_MPI
  return true;
#else
  return false;
#endif
}

int run_command(const RunOptions& o, const Globals& g) {
#if NOISEBENCH_HAVE_MPI
  if (launched_by_mpi()) return run_distributed(o, g);
#else
  if (launcher_world_size() > 1) {
    throw ConfigError(
        fmt::format("run: this noisebench was built without MPI, so under an MPI launcher each of "
                    "the {} processes would run the whole matrix; rebuild with MPI "
                    "(libopenmpi-dev), or split the work with --shard K/N",
                    launcher_world_size()));
  }
#endif
  return run_single(o, g);
}

}  // namespace noisebench::cli
