// noisebench bench: Google Benchmark timings of every component a matrix uses,
// through the real plugin boundary. Benchmarks are registered at run time
// (benchmark::RegisterBenchmark) with '/'-joined names, so that
// --benchmark_filter selects them:
//   problem/<name>/d:<n>/batch:<b>   cost per candidate; for the functions
//                                    plugin also the raw inline call and the
//                                    overhead ratio, measured in the same run
//   noise/<stack>                    cost per noisy value
//   optimizer/<label>/<problem>      one whole run at the cell's budget, and the
//                                    optimizer's own time per evaluation
//   khepera/scenario:<s>             one robot-task evaluation
#include "commands/bench.hpp"
#include "commands/commands.hpp"

#include <noisebench/error.hpp>
#include <noisebench/evaluation.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>
#include <noisebench/version.hpp>

#if defined(NOISEBENCH_HAVE_RAW_FUNCTIONS)
#include "functions.hpp"
#endif

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include <unistd.h>

namespace noisebench::cli {

namespace {

using Clock = std::chrono::steady_clock;

/// An Objective that times every evaluate() call of the one it wraps.
class TimedObjective final : public Objective {
 public:
  explicit TimedObjective(Objective& inner) : inner_(inner) {}
  const ProblemInfo& info() const noexcept override { return inner_.info(); }
  std::int64_t budget() const noexcept override { return inner_.budget(); }
  std::int64_t used() const noexcept override { return inner_.used(); }
  bool stopped() const noexcept override { return inner_.stopped(); }
  EvalResult evaluate(const CandidatesRef& x, ValuesRef out) noexcept override {
    const auto t0 = Clock::now();
    const auto r = inner_.evaluate(x, out);
    seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
    return r;
  }
  double seconds() const noexcept { return seconds_; }

 private:
  Objective& inner_;
  double seconds_ = 0.0;
};

/// Candidates spread over the initialisation box, deterministic.
Eigen::MatrixXd sample_batch(const ProblemInfo& info, Eigen::Index n, std::uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd x(info.dimension, n);
  const Box* box = info.initialisation_box();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (int i = 0; i < info.dimension; ++i) {
      x(i, j) = box != nullptr ? rng.uniform(box->lower[i], box->upper[i]) : rng.normal();
    }
  }
  return x;
}

#if defined(NOISEBENCH_HAVE_RAW_FUNCTIONS)
std::optional<functions::Kind> raw_kind(const std::string& plugin) {
  using functions::Kind;
  static const std::map<std::string, Kind> kinds{{"sphere", Kind::sphere},
                                                 {"rosenbrock", Kind::rosenbrock},
                                                 {"rastrigin", Kind::rastrigin},
                                                 {"griewank", Kind::griewank},
                                                 {"ackley", Kind::ackley}};
  const auto it = kinds.find(plugin);
  if (it == kinds.end()) return std::nullopt;
  return it->second;
}
#endif

void register_problem(const Registry& reg, const ComponentSpec& spec, Eigen::Index batch) {
  auto problem = std::shared_ptr<Problem>(reg.create_problem(spec.plugin, spec.params));
  const ProblemInfo info = problem->info();
  const std::string name = spec.plugin == "khepera"
                               ? fmt::format("khepera/scenario:{}", spec.params.value("scenario", 1))
                               : fmt::format("problem/{}/d:{}/batch:{}", spec.plugin, info.dimension, batch);
  const std::string plugin = spec.plugin;
  benchmark::RegisterBenchmark(name.c_str(), [problem, info, batch, plugin](benchmark::State& state) {
    const Eigen::MatrixXd x = sample_batch(info, batch, 7);
    Eigen::VectorXd f(batch);
    Rng rng(11);
    for (auto _ : state) {
      problem->evaluate(x, f, rng);
      benchmark::DoNotOptimize(f.data());
      benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * batch);
    state.counters["candidates"] = static_cast<double>(batch);
#if defined(NOISEBENCH_HAVE_RAW_FUNCTIONS)
    // The same function called inline, timed in this run for the ratio.
    if (const auto kind = raw_kind(plugin); kind && info.has_true_value) {
      const auto reps = std::max<benchmark::IterationCount>(state.iterations(), 1000);
      const auto t0 = Clock::now();
      for (benchmark::IterationCount i = 0; i < reps; ++i) {
        functions::evaluate_batch(*kind, x, f);
        benchmark::DoNotOptimize(f.data());
        benchmark::ClobberMemory();
      }
      const double raw = std::chrono::duration<double>(Clock::now() - t0).count() / static_cast<double>(reps);
      state.counters["raw_ns_per_candidate"] = raw * 1e9 / static_cast<double>(batch);
      // Boundary time: re-time as many plugin calls the same way, so that both use one clock.
      const auto t1 = Clock::now();
      for (benchmark::IterationCount i = 0; i < reps; ++i) {
        problem->evaluate(x, f, rng);
        benchmark::DoNotOptimize(f.data());
        benchmark::ClobberMemory();
      }
      const double plug = std::chrono::duration<double>(Clock::now() - t1).count() / static_cast<double>(reps);
      state.counters["overhead_ratio"] = raw > 0 ? plug / raw : 0.0;
    }
#else
    (void)plugin;
#endif
  });
}

void register_noise(const Registry& reg, const NoiseSpec& spec, const ComponentSpec& problem_spec) {
  if (spec.layers.empty()) return;
  auto problem = std::shared_ptr<Problem>(reg.create_problem(problem_spec.plugin, problem_spec.params));
  const ProblemInfo info = problem->info();
  auto stack = std::make_shared<NoiseStack>();
  for (const auto& l : spec.layers) stack->push(reg.create_noise(l.plugin, l.params), l.label, info);
  const std::string name = "noise/" + spec.label;
  benchmark::RegisterBenchmark(name.c_str(), [stack, info](benchmark::State& state) {
    constexpr Eigen::Index kValues = 1000;
    const Eigen::MatrixXd x = Eigen::MatrixXd::Zero(info.dimension, kValues);
    Eigen::VectorXd base = Eigen::VectorXd::LinSpaced(kValues, 1.0, 100.0);
    Eigen::VectorXd f(kValues);
    Rng rng(13);
    for (auto _ : state) {
      f = base;
      stack->apply(x, f, rng);
      benchmark::DoNotOptimize(f.data());
    }
    state.SetItemsProcessed(state.iterations() * kValues);
  });
}

void register_optimizer(const Registry& reg, const Matrix& m, const Cell& cell) {
  const std::string name = fmt::format("optimizer/{}/{}", cell.optimizer.label, cell.problem.label);
  const Registry* r = &reg;
  const Cell* c = &cell;
  const Matrix* mp = &m;
  benchmark::RegisterBenchmark(name.c_str(), [r, c, mp](benchmark::State& state) {
    auto problem = r->create_problem(c->problem.plugin, c->problem.params);
    const ProblemInfo info = problem->info();
    NoiseStack none;
    double eval_seconds = 0.0, total_seconds = 0.0;
    std::int64_t evaluations = 0;
    std::uint64_t run = 0;
    for (auto _ : state) {
      auto optimizer = r->create_optimizer(c->optimizer.plugin, c->optimizer.params);
      const std::uint64_t seed = mp->seed_of(*c, static_cast<int>(run++));
      Rng init(stream_seed(seed, Purpose::initialisation)), algo(stream_seed(seed, Purpose::algorithm));
      Rng prng(stream_seed(seed, Purpose::problem)), nrng(stream_seed(seed, Purpose::noise));
      BudgetedObjective objective(*problem, info, none, c->budget, prng, nrng);
      TimedObjective timed(objective);
      NullObserver observer;
      RunContext ctx{init, algo, observer};
      const auto t0 = Clock::now();
      auto result = optimizer->run(timed, ctx);
      total_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      benchmark::DoNotOptimize(result.recommendation.data());
      if (objective.failed()) {
        state.SkipWithError(objective.failure().c_str());
        break;
      }
      eval_seconds += timed.seconds();
      evaluations += objective.used();
    }
    if (evaluations > 0) {
      const double n = static_cast<double>(evaluations);
      state.counters["evaluations_per_run"] = n / static_cast<double>(state.iterations());
      state.counters["ns_per_evaluation"] = total_seconds * 1e9 / n;
      state.counters["overhead_ns_per_evaluation"] = (total_seconds - eval_seconds) * 1e9 / n;
    }
  });
}

/// Google Benchmark's command line: the program name, the arguments this
/// command does not know, and --out. Google Benchmark keeps pointers into
/// it (the program name), so the caller keeps it until the benchmarks ran.
std::vector<std::string> benchmark_arguments(const BenchOptions& o, const Globals& g, const std::string& out) {
  std::vector<std::string> args{g.argv.empty() ? "noisebench" : g.argv[0]};
  for (const auto& extra : o.benchmark_args) args.push_back(extra);
  if (!out.empty()) {
    args.push_back("--benchmark_out=" + out);
    args.push_back("--benchmark_out_format=json");
  }
  return args;
}

/// Refuses an --out that cannot be written or must not be replaced: a
/// missing folder, a directory, a symbolic link, or one of a results
/// store's own files (the timing file may live in a store, under another
/// name). The file itself is written only once the benchmarks ran.
void check_out(const std::string& given) {
  namespace fs = std::filesystem;
  const fs::path out(given);
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) {
    throw ConfigError(fmt::format("bench: --out must be in an existing directory, got '{}' (no directory '{}')", given,
                                  parent.string()));
  }
  if (fs::is_symlink(out, ec)) {
    throw ConfigError(fmt::format("bench: --out must not be a symbolic link, got '{}'", given));
  }
  if (fs::is_directory(out, ec)) {
    throw ConfigError(fmt::format("bench: --out must name a file, got the directory '{}'", given));
  }
  const bool in_store =
      fs::exists(store_path(parent, StorePart::cells), ec) || fs::exists(store_path(parent, StorePart::runs), ec);
  if (in_store && ResultsStore::is_part(out.filename())) {
    throw ConfigError(
        fmt::format("bench: --out must not replace the results store's own {}, got '{}' (name another file, e.g. '{}')",
                    out.filename().string(), given, (parent / "timing.json").string()));
  }
}

/// benchmark::Initialize on `args`. ConfigError on a flag it refuses.
void initialise_benchmark(std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  int argc = static_cast<int>(argv.size());
  benchmark::Initialize(&argc, argv.data());
  // What Initialize left is not a Google Benchmark flag: one line naming it
  // (its own ReportUnrecognizedArguments would print a second).
  if (argc > 1) {
    throw ConfigError(fmt::format(
        "bench: unrecognised argument '{}' (Google Benchmark's flags are --benchmark_filter, --benchmark_min_time, "
        "--benchmark_repetitions, ...: see noisebench bench --help)",
        argv[1]));
  }
}

/// The versions, the matrix and every plugin it uses, in the benchmark context.
void add_context(const Registry& reg, const Matrix& m) {
  benchmark::AddCustomContext("noisebench_version", kSdkVersion);
  benchmark::AddCustomContext("noisebench_build_type", NOISEBENCH_BUILD_TYPE);
  benchmark::AddCustomContext("noisebench_matrix", m.name);
  std::set<std::string> used;
  for (const auto& c : m.cells) {
    used.insert(c.problem.plugin);
    used.insert(c.optimizer.plugin);
    for (const auto& l : c.noise.layers) used.insert(l.plugin);
  }
  for (const auto& name : used) {
    const ComponentInfo* info = reg.find(name);
    benchmark::AddCustomContext("plugin:" + name,
                                fmt::format("{} ({})", info->version, info->library.filename().string()));
  }
}

/// One benchmark per distinct problem instance (and batch size), noise stack and cell.
void register_all(const Registry& reg, const Matrix& m, const std::vector<Eigen::Index>& batches) {
  std::set<std::string> seen;
  for (const auto& c : m.cells) {
    const std::string key = c.problem.plugin + c.problem.params.dump();
    if (!seen.insert("p" + key).second) continue;
    if (c.problem.plugin == "khepera") {
      register_problem(reg, c.problem,
                       c.problem.params.value("scenario", 1) == 3 ? c.problem.params.value("robots", 2) : 1);
    } else {
      for (auto b : batches) register_problem(reg, c.problem, b);
    }
  }
  for (const auto& c : m.cells) {
    if (!seen.insert("n" + c.noise.label).second) continue;
    register_noise(reg, c.noise, c.problem);
  }
  for (const auto& c : m.cells) {
    if (!seen.insert("o" + c.optimizer.label + "|" + c.problem.label).second) continue;
    register_optimizer(reg, m, c);
  }
}

}  // namespace

int bench_command(const BenchOptions& o, const Globals& g) {
  namespace fs = std::filesystem;
  const auto reg = g.registry();
  const Matrix m = load_matrix(o.matrix, *reg);
  // Google Benchmark would print its own message and exit 1 after the runs,
  // and it empties the file before running: it writes a temporary file
  // beside --out instead, renamed into place once the benchmarks ran, so
  // that a failed or interrupted bench leaves the file as it was.
  std::string tmp;
  if (!o.out.empty()) {
    check_out(o.out);
    tmp = o.out + fmt::format(".tmp.{}", ::getpid());
  }
  struct RemoveTmp {
    const std::string& path;
    ~RemoveTmp() {
      std::error_code ec;
      if (!path.empty()) fs::remove(path, ec);
    }
  } remove_tmp{tmp};
  std::vector<std::string> args = benchmark_arguments(o, g, tmp);
  initialise_benchmark(args);
  for (auto b : o.batches) {
    if (b < 1) throw ConfigError(fmt::format("bench: --batch must be >= 1, got {}", b));
  }
  add_context(*reg, m);
  register_all(*reg, m, o.batches);
  const std::size_t ran = benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (ran == 0) {
    throw ConfigError(
        "bench: no benchmark ran: --benchmark_filter matched none (or is not a valid regular expression)");
  }
  if (!tmp.empty()) {
    std::error_code ec;
    if (!fs::is_regular_file(tmp, ec)) {
      throw ConfigError(fmt::format("bench: cannot write --out '{}': Google Benchmark wrote no file", o.out));
    }
    fs::rename(tmp, o.out, ec);
    if (ec) throw ConfigError(fmt::format("bench: cannot write --out '{}': {}", o.out, ec.message()));
  }
  return kExitOk;
}

}  // namespace noisebench::cli
