// noisebench: run, validate, list, describe (and more) from the command line.
// This file only parses the command line into each command's options and
// calls the command (commands/<command>.hpp, the noisebench_runner library);
// it turns the errors a command throws into a one-line message and an exit
// code.
#include "commands/bench.hpp"
#include "commands/check_plugin.hpp"
#include "commands/commands.hpp"
#include "commands/evaluate.hpp"
#include "commands/export.hpp"
#include "commands/info.hpp"
#include "commands/merge.hpp"
#include "commands/replay.hpp"
#include "commands/report.hpp"
#include "commands/run.hpp"

#include <noisebench/error.hpp>
#include <noisebench/suggest.hpp>
#include <noisebench/version.hpp>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string_view>
#include <string>

namespace {

using namespace noisebench;
using namespace noisebench::cli;

/// Every command's options, filled by the parser, and the exit code of the
/// command that ran.
struct Parsed {
  Globals g;
  RunOptions run;
  MergeOptions merge;
  ValidateOptions validate;
  ListOptions list;
  DescribeOptions describe;
  CheckPluginOptions check_plugin;
  ReportOptions report;
  ExportOptions export_;
  BenchOptions bench;
  ReplayOptions replay;
  EvaluateOptions evaluate;
  int exit_code = kExitOk;
};

/// A whole number of at least `least`, with a one-line message naming the
/// rule and the value (CLI11's own range checks print the largest double in
/// full, and an unsigned option would take "-1" as 2^64 - 1).
CLI::Validator whole_at_least(unsigned long long least) {
  return {[least](const std::string& s) -> std::string {
            unsigned long long v = 0;
            const char* end = s.data() + s.size();
            const auto [ptr, ec] = std::from_chars(s.data(), end, v);
            if (ec == std::errc() && ptr == end && v >= least) return {};
            return fmt::format("must be a whole number >= {}, got '{}'", least, s);
          },
          fmt::format("INT>={}", least)};
}

/// A number in [lo, hi] (NaN is not: CLI11's Range lets it through).
CLI::Validator number_in(double lo, double hi) {
  return {[lo, hi](const std::string& s) -> std::string {
            double v = 0;
            const char* end = s.data() + s.size();
            const auto [ptr, ec] = std::from_chars(s.data(), end, v);
            if (ec == std::errc() && ptr == end && v >= lo && v <= hi) return {};
            return fmt::format("must be a number in [{}, {}], got '{}'", lo, hi, s);
          },
          fmt::format("NUMBER in [{}, {}]", lo, hi)};
}

/// A path option given with an empty value ("--out ''") names nothing: it
/// must not fall back to the default as if it had not been given.
CLI::Validator non_empty_path() {
  return {[](const std::string& s) -> std::string { return s.empty() ? "must name a path, got ''" : std::string(); },
          "PATH"};
}

/// Adds --max-cells and --max-runs to a command that reads a matrix.
void add_limit_options(CLI::App& cmd, MatrixLimits& limits) {
  cmd.add_option("--max-cells", limits.max_cells,
                 fmt::format("largest number of cells the matrix may expand to (default {})", MatrixLimits{}.max_cells))
      ->check(whole_at_least(1));
  cmd.add_option("--max-runs", limits.max_runs,
                 fmt::format("largest number of runs (cells x runs) the matrix may expand to (default {})",
                             MatrixLimits{}.max_runs))
      ->check(whole_at_least(1));
}

void add_run(CLI::App& app, Parsed& p) {
  RunOptions& o = p.run;
  const char* description =
      built_with_mpi() ? "run a matrix and write its results (under mpirun or srun: distributed over the MPI ranks)"
                       : "run a matrix and write its results";
  auto* cmd = app.add_subcommand("run", description);
  cmd->add_option("matrix", o.matrix, "matrix file (JSON)")->required();
  cmd->add_option("-o,--out", o.out, "results directory (default: results/<matrix name>)")->check(non_empty_path());
  cmd->add_flag("--resume", o.resume, "continue a results directory: run exactly the missing runs");
  cmd->add_option("-j,--jobs", o.jobs,
                  "parallel runs (default: all cores; under MPI, per rank: the cores shared "
                  "among the node's ranks)")
      ->check(whole_at_least(0));
  cmd->add_option("--shard", o.shard,
                  "run only slice K of N of the run list (K/N, 1 <= K <= N), for job arrays; "
                  "combine the stores with `noisebench merge`");
  cmd->add_flag("--isolate", o.isolate, "run each run in its own process: a plugin that crashes fails only its run");
  cmd->add_flag("--report", o.report, "write the report into OUT/report when the runs are done");
  add_limit_options(*cmd, o.limits);
  cmd->callback([&p] { p.exit_code = run_command(p.run, p.g); });
}

void add_merge(CLI::App& app, Parsed& p) {
  MergeOptions& o = p.merge;
  auto* cmd = app.add_subcommand("merge", "merge results directories of one matrix (such as shards) into one");
  cmd->add_option("dirs", o.inputs, "results directories to merge")->required();
  cmd->add_option("-o,--out", o.out, "the merged results directory (must not hold results)")
      ->required()
      ->check(non_empty_path());
  cmd->add_flag("--skip-bad", o.skip_bad, "merge stores with bad lines in runs.jsonl, leaving those lines out");
  cmd->callback([&p] { p.exit_code = merge_command(p.merge, p.g); });
}

void add_validate(CLI::App& app, Parsed& p) {
  auto* cmd = app.add_subcommand("validate", "check a matrix without running it");
  cmd->add_option("matrix", p.validate.matrix, "matrix file (JSON)")->required();
  add_limit_options(*cmd, p.validate.limits);
  cmd->callback([&p] { p.exit_code = validate_command(p.validate, p.g); });
}

void add_list(CLI::App& app, Parsed& p) {
  auto* cmd = app.add_subcommand("list", "list every component with its description and parameters");
  cmd->add_option("kind", p.list.kind, "problems, noise or optimizers (default: all)");
  cmd->add_flag("--brief", p.list.brief, "one line per component, no parameters");
  cmd->add_flag("--json", p.list.json, "machine-readable output");
  cmd->callback([&p] { p.exit_code = list_command(p.list, p.g); });
}

void add_describe(CLI::App& app, Parsed& p) {
  auto* cmd = app.add_subcommand("describe", "show one component's parameters: type, default, range, doc");
  cmd->add_option("name", p.describe.name, "component name, e.g. pso or sphere")->required();
  cmd->add_flag("--json", p.describe.json, "machine-readable output");
  cmd->callback([&p] { p.exit_code = describe_command(p.describe, p.g); });
}

void add_check_plugin(CLI::App& app, Parsed& p) {
  CheckPluginOptions& o = p.check_plugin;
  auto* cmd = app.add_subcommand("check-plugin", "check that a plugin library's components honour the plugin contract");
  cmd->add_option("library", o.library, "the plugin library (.so) to check")->required();
  cmd->add_option("--component", o.component, "check only this component");
  cmd->add_option("--params", o.params, "parameters for the checked components, as a JSON object");
  cmd->add_option("--budget", o.budget, "evaluation budget of each optimizer run (default 300)")
      ->check(CLI::Range(static_cast<std::int64_t>(10), static_cast<std::int64_t>(1000000)));
  cmd->callback([&p] { p.exit_code = check_plugin_command(p.check_plugin, p.g.plugin_dirs); });
}

void add_report(CLI::App& app, Parsed& p) {
  ReportOptions& o = p.report;
  auto* cmd =
      app.add_subcommand("report", "write the report (HTML, Markdown, LaTeX, CSV, figures) of a results directory");
  cmd->add_option("results", o.results, "results directory written by noisebench run")->required();
  cmd->add_option("-o,--out", o.out, "report directory (default: RESULTS/report)")->check(non_empty_path());
  cmd->add_option("--rows", o.rows, "table rows: auto, noise or problem (default: auto)");
  cmd->add_option("--alpha", o.alpha, "significance level of the rank-sum marker (default: 0.05)")
      ->check(number_in(0.0, 1.0));
  cmd->add_flag("--no-figures", o.no_figures, "write figure data and scripts but do not run gnuplot");
  cmd->add_option("--gnuplot", o.gnuplot, "gnuplot executable (default: gnuplot on PATH)");
  cmd->add_option("--targets-per-decade", o.per_decade,
                  "delta-f targets per decade (default: 5, or the matrix's report.targets)");
  cmd->add_option("--target-range", o.target_range,
                  "delta-f exponents FROM,TO of the target grid (default: 2,-8, i.e. 10^2 down to 10^-8)");
  cmd->add_option("--targets", o.targets,
                  "absolute target values V1,V2,... (replace the delta-f grid on every problem)");
  cmd->add_option("--budgets", o.budgets,
                  "evaluation budgets B1,B2,... of the fixed-budget view (default: powers of ten)");
  cmd->add_flag("--no-anytime", o.no_anytime, "leave out the ERT, runtime ECDF and fixed-budget views");
  cmd->add_option("-j,--jobs", o.jobs,
                  "gnuplot processes and trace-reading threads (default: all cores); "
                  "the files are the same whatever the number");
  cmd->add_flag("--skip-bad", o.skip_bad, "report a store with bad lines in runs.jsonl, leaving those lines out");
  cmd->callback([&p] { p.exit_code = report_command(p.report, p.g); });
}

void add_export(CLI::App& app, Parsed& p) {
  ExportOptions& o = p.export_;
  auto* cmd = app.add_subcommand("export", "export a results directory as CSV or for IOHanalyzer");
  cmd->add_option("results", o.results, "results directory written by noisebench run")->required();
  cmd->add_option("-f,--format", o.format, "csv or iohprofiler (default: csv)");
  cmd->add_option("-o,--out", o.out, "output directory (default: RESULTS/export-FORMAT)")->check(non_empty_path());
  cmd->add_flag("--skip-bad", o.skip_bad, "export a store with bad lines in runs.jsonl, leaving those lines out");
  cmd->callback([&p] { p.exit_code = export_command(p.export_, p.g); });
}

void add_bench(CLI::App& app, Parsed& p) {
  BenchOptions& o = p.bench;
  auto* cmd = app.add_subcommand("bench", "time every component a matrix uses with Google Benchmark");
  cmd->add_option("matrix", o.matrix, "matrix file (JSON)")->required();
  cmd->add_option("--out", o.out, "also write Google Benchmark JSON to this file")->check(non_empty_path());
  cmd->add_option("--batch", o.batches, "batch sizes for the problem benchmarks (default 1 20)");
  // Unknown arguments belong to Google Benchmark: keep them here instead of
  // passing them up to the main command, which would refuse them.
  cmd->allow_extras();
  cmd->fallthrough(false);
  cmd->add_option("--plugin-dir", p.g.plugin_dirs, "extra directory to load plugins from (repeatable)");
  cmd->add_flag("-q,--quiet", p.g.quiet, "accepted for symmetry with run; Google Benchmark prints its own table");
  cmd->footer("Other arguments go to Google Benchmark, e.g. --benchmark_filter=optimizer/ --benchmark_min_time=0.05");
  cmd->callback([&p, cmd] {
    p.bench.benchmark_args = cmd->remaining();
    p.exit_code = bench_command(p.bench, p.g);
  });
}

void add_replay(CLI::App& app, Parsed& p) {
  ReplayOptions& o = p.replay;
  auto* cmd = app.add_subcommand("replay",
                                 "re-play one evaluation of a run's assessed point (or recommendation) and record it");
  cmd->add_option("results", o.results, "results directory written by noisebench run")->required();
  cmd->add_option("--cell", o.cell, "cell index (cells.json)")->required()->check(whole_at_least(0));
  cmd->add_option("--run", o.run, "run index")->required()->check(whole_at_least(0));
  cmd->add_option("--x", o.x, "replay this point instead of the run's own")->delimiter(',');
  cmd->add_option("--seed", o.seed, "seed of the replayed evaluation (default 0)")->check(whole_at_least(0));
  cmd->add_option("-o,--out", o.out, "output file (default RESULTS/trajectories/cCCCC_rRRRR.trajectory.json)")
      ->check(non_empty_path());
  cmd->add_flag("--skip-bad", o.skip_bad, "read a store with bad lines in runs.jsonl, leaving those lines out");
  cmd->callback([&p] { p.exit_code = replay_command(p.replay, p.g); });
}

void add_evaluate(CLI::App& app, Parsed& p) {
  EvaluateOptions& o = p.evaluate;
  auto* cmd = app.add_subcommand("evaluate", "evaluate points with a problem component, one value per line");
  cmd->add_option("component", o.component, "problem component (see noisebench list)")->required();
  cmd->add_option("--params", o.params, "the component's parameters as a JSON object (default {})");
  cmd->add_option("--points", o.points, "file of points, one per line (numbers or a JSON array); - for stdin");
  cmd->add_flag("--true", o.true_value, "print the noise-free value (evaluate_true) instead of evaluate");
  cmd->add_option("--seed", o.seed, "seed of the problem's Rng for evaluate (default 0)")->check(whole_at_least(0));
  cmd->callback([&p] { p.exit_code = evaluate_command(p.evaluate, p.g); });
}

/// A path the user gave that cannot be used (permissions, a read-only disk,
/// a name too long, a file where a directory should be) is a user error;
/// anything else stays internal.
bool is_user_path_error(const std::filesystem::filesystem_error& e) {
  const int err = e.code().value();
  if (e.code().category() != std::system_category() && e.code().category() != std::generic_category()) return false;
  return err == EACCES || err == EPERM || err == EROFS || err == ENOSPC || err == EDQUOT || err == ENAMETOOLONG ||
         err == ENOTDIR || err == EISDIR || err == EEXIST || err == ELOOP || err == ENOENT;
}

/// "unknown command 'valdate'; did you mean 'validate'?" when the first
/// word after the global options names no command; else "".
std::string unknown_command(CLI::App& app, int argc, char** argv) {
  std::vector<std::string> names;
  for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--plugin-dir") {
      ++i;  // its value
      continue;
    }
    if (a.starts_with("-")) continue;
    if (std::find(names.begin(), names.end(), a) != names.end()) return "";
    return fmt::format("unknown command '{}'{}", noisebench::show_name(a), noisebench::did_you_mean(a, names));
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  Parsed p;
  for (int i = 0; i < argc; ++i) p.g.argv.emplace_back(argv[i]);

  CLI::App app{"noisebench: benchmark optimizers under noisy evaluations", "noisebench"};
  app.set_version_flag("--version", std::string(noisebench::kSdkVersion));
  app.require_subcommand(1);
  app.fallthrough();
  app.add_option("--plugin-dir", p.g.plugin_dirs, "extra directory to load plugins from (repeatable)");
  app.add_flag("-q,--quiet", p.g.quiet, "no progress output");
  for (const auto add : {add_run, add_merge, add_validate, add_list, add_describe, add_check_plugin, add_report,
                         add_export, add_bench, add_replay, add_evaluate}) {
    add(app, p);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (const std::string unknown = unknown_command(app, argc, argv); !unknown.empty()) {
      std::fprintf(stderr, "noisebench: error: %s (see noisebench --help)\n", unknown.c_str());
      return kExitUsage;
    }
    std::fprintf(stderr, "noisebench: error: %s (see noisebench --help)\n", e.what());
    return kExitUsage;
  } catch (const noisebench::ConfigError& e) {
    std::fprintf(stderr, "noisebench: error: %s\n", e.what());
    return kExitUsage;
  } catch (const noisebench::PluginLoadError& e) {
    std::fprintf(stderr, "noisebench: error: %s\n", e.what());
    return kExitUsage;
  } catch (const std::filesystem::filesystem_error& e) {
    if (is_user_path_error(e)) {
      std::fprintf(stderr, "noisebench: error: %s\n", e.what());
      return kExitUsage;
    }
    std::fprintf(stderr, "noisebench: internal error: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "noisebench: internal error: %s\n", e.what());
    return 3;
  }
  return p.exit_code;
}
