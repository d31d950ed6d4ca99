// noisebench run: executes a matrix (or one shard of it) on a pool of threads
// or of forked children (--isolate), appending each finished run to the
// results store, and prints the summary table. Under an MPI launcher the same
// command distributes the runs over the ranks (distributed.cpp).
#include "commands.hpp"
#include "executor.hpp"
#include "interrupt.hpp"
#include "progress.hpp"
#include "run_support.hpp"

#include <noisebench/error.hpp>
#include <noisebench/execute.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/reports/report.hpp>
#include <noisebench/reports/summary.hpp>
#include <noisebench/results.hpp>
#include <noisebench/version.hpp>

#include <fmt/format.h>

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <iostream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace noisebench::cli {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

namespace {

std::string hostname() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

/// The single-process run: one driving thread hands runs to the executor,
/// collects them and writes the store, so the store has a single writer.
void run_single(const RunOptions& o, Globals& g) {
  const auto reg = g.registry();
  const Matrix m = Matrix::load(o.matrix, *reg, o.limits);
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
  conclude(o, g, *reg, m, store, interrupted);
}

json make_manifest(const Registry& reg, const Globals& g) {
  json plugins = json::object();
  for (const auto* c : reg.components()) {
    plugins[c->name] = {{"kind", to_string(c->kind)},
                        {"version", c->version},
                        {"library", c->library.filename().string()},
                        {"sdk_version", c->library_sdk_version}};
  }
  return {{"noisebench_version", kSdkVersion},
          {"abi_version", kAbiVersion},
          {"git_commit", NOISEBENCH_GIT_COMMIT},
          {"build_type", NOISEBENCH_BUILD_TYPE},
          {"host", hostname()},
          {"start_time", utc_now()},
          {"command", g.argv},
          {"plugins", plugins}};
}

void conclude(const RunOptions& o, Globals& g, const Registry& registry, const Matrix& m, const ResultsStore& store,
              bool interrupted) {
  const fs::path out = store.dir();
  if (!g.quiet) std::cerr << fmt::format("results in {}\n", out.string());
  // One pass over the store for the summary and the exit code. The records
  // are held for the summary's statistics; the recommendations are not.
  auto runs = ResultsStore::read_runs(out);
  bool any_failed = false;
  for (auto& r : runs) {
    any_failed = any_failed || r.status != "ok";
    r.recommendation = {};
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
    g.exit_code = kExitInterrupted;
    return;
  }
  if (any_failed) g.exit_code = kExitRunsFailed;
}

void add_run_command(CLI::App& app, Globals& g) {
  auto o = std::make_shared<RunOptions>();
#if NOISEBENCH_HAVE_MPI
  const char* description = "run a matrix and write its results (under mpirun or srun: distributed over the MPI ranks)";
#else
  const char* description = "run a matrix and write its results";
#endif
  auto* cmd = app.add_subcommand("run", description);
  cmd->add_option("matrix", o->matrix, "matrix file (JSON)")->required();
  cmd->add_option("-o,--out", o->out, "results directory (default: results/<matrix name>)");
  cmd->add_flag("--resume", o->resume, "continue a results directory: run exactly the missing runs");
  cmd->add_option("-j,--jobs", o->jobs,
                  "parallel runs (default: all cores; under MPI, per rank: the cores shared "
                  "among the node's ranks)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--shard", o->shard,
                  "run only slice K of N of the run list (K/N, 1 <= K <= N), for job arrays; "
                  "combine the stores with `noisebench merge`");
  cmd->add_flag("--isolate", o->isolate, "run each run in its own process: a plugin that crashes fails only its run");
  cmd->add_flag("--report", o->report, "write the report into OUT/report when the runs are done");
  add_limit_options(*cmd, o->limits);
  cmd->callback([&g, o] {
#if NOISEBENCH_HAVE_MPI
    if (launched_by_mpi()) {
      run_distributed(*o, g);
      return;
    }
#else
    if (launcher_world_size() > 1) {
      throw ConfigError(
          fmt::format("run: this noisebench was built without MPI, so under an MPI launcher each of "
                      "the {} processes would run the whole matrix; rebuild with MPI "
                      "(libopenmpi-dev), or split the work with --shard K/N",
                      launcher_world_size()));
    }
#endif
    run_single(*o, g);
  });
}

}  // namespace noisebench::cli
