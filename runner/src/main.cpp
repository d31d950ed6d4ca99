// noisebench: run, validate, list, describe (and more) from the command line.
// This file only parses the command line into each command's options and
// calls the command (commands/<command>.hpp, the noisebench_runner library);
// it turns the errors of the parse and those a command throws into a
// one-line message and an exit code.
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
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string_view>
#include <string>
#include <utility>
#include <vector>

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

/// A whole number in [lo, hi].
CLI::Validator whole_in(unsigned long long lo, unsigned long long hi) {
  return {[lo, hi](const std::string& s) -> std::string {
            unsigned long long v = 0;
            const char* end = s.data() + s.size();
            const auto [ptr, ec] = std::from_chars(s.data(), end, v);
            if (ec == std::errc() && ptr == end && v >= lo && v <= hi) return {};
            return fmt::format("must be a whole number in [{}, {}], got '{}'", lo, hi, s);
          },
          fmt::format("INT in [{}, {}]", lo, hi)};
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
      ->check(whole_in(10, 1000000));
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
  cmd->add_option("-o,--out", o.out,
                  "output file (default RESULTS/trajectories/cCCCC_rRRRR.trajectory.json; with --x "
                  "cCCCC_rRRRR_xHHHHHHHH.trajectory.json, HHHHHHHH a hash of the point)")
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

/// The index in argv of the command's name: the first word that is not an
/// option nor the value of --plugin-dir; argc when there is none.
int command_index(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--plugin-dir") {
      ++i;  // its value
      continue;
    }
    if (!a.starts_with("-")) return i;
  }
  return argc;
}

/// "unknown command 'valdate'; did you mean 'validate'?" when the first
/// word after the global options names no command; else "".
std::string unknown_command(CLI::App& app, int argc, char** argv) {
  std::vector<std::string> names;
  for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; })) names.push_back(sub->get_name());
  const int i = command_index(argc, argv);
  if (i == argc) return "";
  const std::string_view a = argv[i];
  if (std::find(names.begin(), names.end(), a) != names.end()) return "";
  return fmt::format("unknown command '{}'{}", noisebench::show_name(a), noisebench::did_you_mean(a, names));
}

// ---- CLI11's parse errors in one line each ----
//
// CLI11 says "The following arguments were not expected: c b" (in reverse
// order) for both a mistyped option and a word too many, and "Could not
// convert: --x = 1,a": these say which command, which option or word, and
// what it must be.

/// The command the parse reached, or nullptr.
const CLI::App* given_command(const CLI::App& app) {
  const auto subs = app.get_subcommands();
  return subs.empty() ? nullptr : subs.front();
}

/// " (see noisebench run --help)", or the main help without a command.
std::string see_help(const CLI::App* cmd) {
  return cmd == nullptr ? std::string(" (see noisebench --help)")
                        : fmt::format(" (see noisebench {} --help)", cmd->get_name());
}

/// Whether CLI11 reads `word` as an option's name: not "-" nor "--" alone,
/// nor a negative number.
bool reads_as_option(std::string_view word) {
  if (word.starts_with("--")) return word.size() > 2;
  return word.size() > 1 && word[0] == '-' && (word[1] < '0' || word[1] > '9');
}

/// The words the parse could not place, unknown options and words too many,
/// in the order given (bench's, which go to Google Benchmark, aside).
std::vector<std::string> leftover_words(const CLI::App& app) {
  std::vector<std::string> words = app.remaining();
  for (const CLI::App* sub : app.get_subcommands()) {
    if (sub->get_allow_extras()) continue;
    for (std::string& w : sub->remaining()) words.push_back(std::move(w));
  }
  return words;
}

/// "run: unknown option '--job'; did you mean '--jobs'?" for the first
/// leftover word that reads as an option (of the main command when it came
/// before the command's name); "" when there is none.
std::string unknown_option(const CLI::App& app, const std::vector<std::string>& leftover, int argc, char** argv) {
  const auto it =
      std::find_if(leftover.begin(), leftover.end(), [](const std::string& w) { return reads_as_option(w); });
  if (it == leftover.end()) return "";
  const std::string& word = *it;
  const CLI::App* cmd = given_command(app);
  for (int i = 1; i < command_index(argc, argv); ++i) {
    if (word == argv[i]) cmd = nullptr;
  }
  std::vector<std::string> longs;
  std::vector<std::string> shorts;
  for (const CLI::App* a : {&app, cmd}) {
    if (a == nullptr) continue;
    for (const CLI::Option* o : a->get_options()) {
      longs.insert(longs.end(), o->get_lnames().begin(), o->get_lnames().end());
      shorts.insert(shorts.end(), o->get_snames().begin(), o->get_snames().end());
    }
  }
  std::string shown = word;
  std::string suggestion;
  if (word.starts_with("--")) {
    shown = word.substr(0, word.find('='));  // --name=value
    if (const std::string c = closest(shown.substr(2), longs); !c.empty()) suggestion = "--" + c;
  } else if (word.size() == 2) {
    // One letter is close to every other: only another case of it is meant.
    for (const std::string& s : shorts) {
      if (std::tolower(static_cast<unsigned char>(s[0])) == std::tolower(static_cast<unsigned char>(word[1]))) {
        suggestion = "-" + s;
      }
    }
  } else if (const std::string c = closest(word.substr(1), longs); !c.empty()) {
    suggestion = "--" + c;  // -name for --name
  }
  return fmt::format("{}unknown option '{}'{}{}", cmd == nullptr ? "" : cmd->get_name() + ": ", show_name(shown),
                     suggestion.empty() ? "" : fmt::format("; did you mean '{}'?", suggestion), see_help(cmd));
}

/// "'a', 'b' and 'c'".
std::string quoted_list(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t k = 0; k < words.size(); ++k) {
    if (k > 0) out += k + 1 == words.size() ? " and " : ", ";
    out += "'" + show_name(words[k]) + "'";
  }
  return out;
}

/// "report: unexpected arguments 'b' and 'c' (report takes 1 argument:
/// results; see noisebench report --help)".
std::string unexpected_arguments(const CLI::App& app, const std::vector<std::string>& words) {
  const CLI::App* cmd = given_command(app);
  const char* s = words.size() > 1 ? "s" : "";
  if (cmd == nullptr) return fmt::format("unexpected argument{} {}{}", s, quoted_list(words), see_help(cmd));
  std::vector<std::string> names;
  long long least = 0;
  long long most = 0;
  for (const CLI::Option* o : cmd->get_options([](const CLI::Option* o) { return !o->nonpositional(); })) {
    names.push_back(o->get_name());
    most += o->get_items_expected_max();
    if (o->get_required()) least += o->get_items_expected_min();
  }
  const std::string& name = cmd->get_name();
  std::string takes;
  if (most == 0) {
    takes = fmt::format("{} takes no arguments", name);
  } else {
    const std::string count = least == most ? fmt::format("{}", most)
                              : least == 0  ? fmt::format("at most {}", most)
                                            : fmt::format("{} to {}", least, most);
    takes = fmt::format("{} takes {} argument{}: {}", name, count, most > 1 ? "s" : "", fmt::join(names, ", "));
  }
  return fmt::format("{}: unexpected argument{} {} ({}; see noisebench {} --help)", name, s, quoted_list(words), takes,
                     name);
}

/// The option of the command given, or of the main command, that `name`
/// ("--x", "matrix") names; nullptr if none.
const CLI::Option* named_option(const CLI::App& app, const std::string& name) {
  for (const CLI::App* sub : app.get_subcommands()) {
    if (const CLI::Option* o = sub->get_option_no_throw(name)) return o;
  }
  return app.get_option_no_throw(name);
}

/// What an option's values must be, by its type: "a number", "an integer",
/// "numbers separated by commas".
std::string value_kind(const CLI::Option& o) {
  const std::string type = o.get_type_name().substr(0, o.get_type_name().find(':'));
  std::string one = fmt::format("a value of type {}", type);
  std::string many = fmt::format("values of type {}", type);
  if (type == "INT") {
    one = "an integer";
    many = "integers";
  } else if (type == "UINT") {
    one = "a whole number";
    many = "whole numbers";
  } else if (type == "FLOAT" || type == "NUMBER") {
    one = "a number";
    many = "numbers";
  }
  if (o.get_items_expected_max() <= 1) return one;
  return o.get_delimiter() == ',' ? many + " separated by commas" : many;
}

/// "--x: must be numbers separated by commas, got '1,a'" for CLI11's
/// "Could not convert: --x = 1,a".
std::string conversion_message(const CLI::App& app, const CLI::ConversionError& e) {
  const std::string what = e.what();
  const std::string head = "Could not convert: ";
  const auto eq = what.find(" = ");
  const CLI::Option* o = nullptr;
  if (what.starts_with(head) && eq != std::string::npos) {
    o = named_option(app, what.substr(head.size(), eq - head.size()));
  }
  if (o == nullptr) return what + see_help(given_command(app));
  // The values as given: joined again with the option's delimiter.
  const std::string separator = o->get_delimiter() == '\0' ? std::string(" ") : std::string(1, o->get_delimiter());
  std::string value;
  for (const std::string& r : o->results()) value += (value.empty() ? "" : separator) + r;
  if (o->results().empty()) value = what.substr(eq + 3);
  const std::string rule = o->get_items_expected_max() == 0 ? "takes no value" : "must be " + value_kind(*o);
  return fmt::format("{}: {}, got '{}'{}", o->get_name(), rule, show_name(value), see_help(given_command(app)));
}

/// "--out: needs a value" and "--cell: must be given once, got '0' and '1'"
/// for CLI11's "--out: 1 required TEXT missing" and "--cell: At Most 1
/// required but received 2".
std::string mismatch_message(const CLI::App& app, const CLI::ArgumentMismatch& e) {
  const std::string what = e.what();
  const auto colon = what.find(": ");
  const CLI::Option* o = colon == std::string::npos ? nullptr : named_option(app, what.substr(0, colon));
  const std::string help = see_help(given_command(app));
  if (o == nullptr) return what + help;
  if (o->results().empty()) return fmt::format("{}: needs a value{}", o->get_name(), help);
  if (o->get_items_expected_max() == 1 && o->results().size() > 1) {
    return fmt::format("{}: must be given once, got {}{}", o->get_name(), quoted_list(o->results()), help);
  }
  return what + help;
}

/// The one line (after "noisebench: error: ") for an error of the parse.
std::string parse_error_message(const CLI::App& app, const CLI::ParseError& e, int argc, char** argv) {
  // A mistyped option explains what follows from it (a required option
  // missing, a word too many): it comes first.
  const std::vector<std::string> leftover = leftover_words(app);
  if (std::string unknown = unknown_option(app, leftover, argc, argv); !unknown.empty()) return unknown;
  const CLI::App* cmd = given_command(app);
  if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr && !leftover.empty()) {
    return unexpected_arguments(app, leftover);
  }
  if (const auto* c = dynamic_cast<const CLI::ConversionError*>(&e)) return conversion_message(app, *c);
  if (const auto* m = dynamic_cast<const CLI::ArgumentMismatch*>(&e)) return mismatch_message(app, *m);
  if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr) {
    // The main command requires nothing but a command.
    if (cmd == nullptr) return "a command is required" + see_help(cmd);
    return fmt::format("{}: {}{}", cmd->get_name(), e.what(), see_help(cmd));
  }
  return e.what() + see_help(cmd);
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
    std::fprintf(stderr, "noisebench: error: %s\n", parse_error_message(app, e, argc, argv).c_str());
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
