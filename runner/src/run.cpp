// noisebench run: executes a matrix on a thread pool, appending each finished
// run to the results store, and prints the summary table.
#include "commands.hpp"
#include "progress.hpp"

#include <noisebench/error.hpp>
#include <noisebench/execute.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/reports/summary.hpp>
#include <noisebench/results.hpp>
#include <noisebench/version.hpp>

#include <fmt/format.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <ctime>
#include <fstream>
#include <iostream>
#include <thread>

namespace fs = std::filesystem;
using nlohmann::json;

namespace noisebench::cli {

namespace {

std::atomic<int> g_interrupts{0};

extern "C" void on_sigint(int) {
  // First Ctrl-C: finish the runs in flight and stop. Second: abandon them.
  if (g_interrupts.fetch_add(1) >= 1) std::_Exit(kExitInterrupted);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string hostname() {
  char buf[256] = {0};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

}  // namespace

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

/// Prints the summary table of a store to stdout.
void print_summary(const fs::path& dir) {
  std::ifstream in(dir / "cells.json");
  const json cells = json::parse(in);
  const auto runs = ResultsStore::read_runs(dir);
  std::cout << reports::summary_table(reports::summarize(cells, runs));
}

void add_run_command(CLI::App& app, Globals& g) {
  struct Options {
    std::string matrix;
    std::string out;
    bool resume = false;
    int jobs = 0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("run", "run a matrix and write its results");
  cmd->add_option("matrix", o->matrix, "matrix file (JSON)")->required();
  cmd->add_option("-o,--out", o->out, "results directory (default: results/<matrix name>)");
  cmd->add_flag("--resume", o->resume, "continue a results directory: run exactly the missing runs");
  cmd->add_option("-j,--jobs", o->jobs, "parallel runs (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->callback([&g, o] {
    const auto reg = g.registry();
    const Matrix m = Matrix::load(o->matrix, *reg);
    const fs::path out = o->out.empty() ? fs::path("results") / m.name : fs::path(o->out);
    ResultsStore store(out, m, o->resume, make_manifest(*reg, g));

    std::vector<std::pair<const Cell*, int>> todo;
    for (const auto& c : m.cells) {
      for (int r = 0; r < m.runs; ++r) {
        if (!store.has(c.index, r)) todo.emplace_back(&c, r);
      }
    }
    int jobs = o->jobs > 0 ? o->jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    jobs = std::max(1, std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(1, todo.size()))));

    Progress progress(m.run_count(), store.size(), g.quiet);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> host_error{false};
    std::string host_error_text;
    std::mutex error_mutex;
    g_interrupts = 0;
    auto previous = std::signal(SIGINT, on_sigint);

    auto worker = [&] {
      for (;;) {
        if (g_interrupts.load() > 0 || host_error.load()) return;
        const std::size_t i = next.fetch_add(1);
        if (i >= todo.size()) return;
        const auto [cell, run] = todo[i];
        try {
          RunOutput r = execute_run(m, *cell, run, *reg);
          if (!r.trace_csv.empty()) r.record.trace = store.write_trace(cell->index, run, r.trace_csv);
          store.append(r.record);
          progress.done(r.record.status == "ok", r.record.evaluations);
        } catch (const std::exception& e) {
          std::lock_guard lock(error_mutex);
          host_error_text = e.what();
          host_error = true;
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < jobs; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    std::signal(SIGINT, previous);
    progress.finish();

    if (host_error) throw Error("results store: " + host_error_text);
    if (!g.quiet) std::cerr << fmt::format("results in {}\n", out.string());
    print_summary(out);
    if (g_interrupts.load() > 0) {
      std::cerr << fmt::format("interrupted: {} of {} runs recorded; continue with --resume\n", store.size(),
                               m.run_count());
      g.exit_code = kExitInterrupted;
      return;
    }
    const auto runs = ResultsStore::read_runs(out);
    for (const auto& r : runs) {
      if (r.status != "ok") {
        g.exit_code = kExitRunsFailed;
        break;
      }
    }
  });
}

}  // namespace noisebench::cli
