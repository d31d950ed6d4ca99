// The runner at scale, through the real binary: identical results whatever
// the threads, processes or MPI ranks; kill -9 and Ctrl-C followed by
// --resume; shards merged back; plugins that throw, return NaN, segfault or
// abort.
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <optional>
#include <thread>

using namespace noisebench;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// 24 quick runs.
const char* kMatrix = R"({
  "name": "scale", "seed": 7, "runs": 6, "budget": {"evaluations": 400},
  "problems": [{"plugin": "sphere", "params": {"dimension": 4}},
               {"plugin": "rastrigin", "params": {"dimension": 4}}],
  "noise": [{"plugin": "gaussian", "sweep": {"sigma": [0, 1]}}],
  "optimizers": [{"label": "RS", "plugin": "random_search", "params": {"batch_size": 8}}]
})";

// 40 runs long enough (tens of milliseconds each) to be interrupted midway.
const char* kSlowMatrix = R"({
  "name": "slow", "seed": 3, "runs": 20, "budget": {"evaluations": 60000},
  "problems": [{"plugin": "rastrigin", "params": {"dimension": 10}}],
  "noise": [{"plugin": "gaussian", "sweep": {"sigma": [0, 1]}}],
  "optimizers": [{"label": "RS", "plugin": "random_search", "params": {"batch_size": 20}}]
})";

// 6 runs of a quarter of a second or more each: long enough for a second
// Ctrl-C to find runs in flight.
const char* kLongMatrix = R"({
  "name": "long", "seed": 5, "runs": 6, "budget": {"evaluations": 600000},
  "problems": [{"plugin": "rastrigin", "params": {"dimension": 10}}],
  "optimizers": [{"label": "RS", "plugin": "random_search", "params": {"batch_size": 100}}]
})";

std::string q(const fs::path& p) { return test::quoted(p); }

std::string faulty_dir() { return std::string("--plugin-dir '") + NOISEBENCH_TEST_FIXTURE_DIR + "/faulty' "; }

/// Every trace of `a` has an identical twin in `b`, and the same runs hold traces.
void expect_same_traces(const fs::path& a, const fs::path& b) {
  const auto runs = test::runs_without_timing(a);
  ASSERT_FALSE(runs.empty());
  for (const auto& j : runs) {
    const std::string t = j.value("trace", "");
    if (t.empty()) continue;
    ASSERT_TRUE(fs::exists(b / t)) << t;
    EXPECT_EQ(test::read_file(a / t), test::read_file(b / t)) << t;
  }
}

/// Lines in runs.jsonl so far.
std::size_t line_count(const fs::path& dir) {
  const std::string text = test::read_file(dir / "runs.jsonl");
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

/// Starts the runner in the background, its output to `log`. With `hold`
/// given, the runner stops once `hold->first` runs are recorded, creates the
/// file `hold->second` and waits until it is removed (NOISEBENCH_TEST_HOLD):
/// the test then acts at a known point, however loaded the machine is.
pid_t spawn_runner(const std::vector<std::string>& args, const fs::path& log,
                   const std::optional<std::pair<int, fs::path>>& hold = std::nullopt) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (hold) ::setenv("NOISEBENCH_TEST_HOLD", (std::to_string(hold->first) + ":" + hold->second.string()).c_str(), 1);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(NOISEBENCH_TEST_BINARY));
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(NOISEBENCH_TEST_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Waits until the runner holds (its hold file exists); false when it ended
/// first or five minutes passed (a failure of the runner, not of timing).
bool wait_for_hold(pid_t pid, const fs::path& file) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::exists(file)) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

/// Waits until `log` contains `text` (the runner writes it from its signal handler).
bool wait_for_log(const fs::path& log, const std::string& text) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (std::chrono::steady_clock::now() < deadline) {
    if (test::read_file(log).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// The slow matrix run once, uninterrupted, with one job.
const fs::path& slow_reference() {
  static test::TempDir dir;
  static const bool done = [] {
    test::write_file(dir / "slow.json", kSlowMatrix);
    const auto r = test::noisebench("run " + q(dir / "slow.json") + " --out " + q(dir / "ref") + " -q --jobs 1");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    return true;
  }();
  (void)done;
  static const fs::path ref = dir / "ref";
  return ref;
}

/// Every line of runs.jsonl is whole JSON and the file ends with a newline.
void expect_whole_lines(const fs::path& dir) {
  const std::string text = test::read_file(dir / "runs.jsonl");
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    EXPECT_TRUE(json::accept(line)) << line;
  }
}

}  // namespace

TEST(Scale, IdenticalResultsWhateverTheJobsProcessesAndRanks) {
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  const std::string m = q(dir / "m.json");
  // Not quiet: stderr is no terminal, so progress comes as plain lines.
  const auto one = test::noisebench("run " + m + " --out " + q(dir / "j1") + " --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.out;
  EXPECT_NE(one.out.find("runs 24/24  failed 0"), std::string::npos) << one.out;
  EXPECT_EQ(one.out.find('\r'), std::string::npos) << "no live line when stderr is a file";
  const auto two = test::noisebench("run " + m + " --out " + q(dir / "j2") + " --jobs 2 --quiet");
  ASSERT_EQ(two.exit_code, 0) << two.out;
  EXPECT_EQ(two.out.find("runs 24/24"), std::string::npos) << "--quiet silences progress";
  const auto iso = test::noisebench("run " + m + " --out " + q(dir / "iso") + " --jobs 3 --isolate -q");
  ASSERT_EQ(iso.exit_code, 0) << iso.out;

  const auto reference = test::runs_without_timing(dir / "j1");
  ASSERT_EQ(reference.size(), 24u);
  EXPECT_EQ(test::runs_without_timing(dir / "j2"), reference);
  EXPECT_EQ(test::runs_without_timing(dir / "iso"), reference);
  expect_same_traces(dir / "j1", dir / "j2");
  expect_same_traces(dir / "j1", dir / "iso");
}

TEST(Scale, ProgressIsALiveLineOnATerminal) {
  if (test::run_shell("command -v script").exit_code != 0) GTEST_SKIP() << "no script(1) to provide a terminal";
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  // script(1) runs the command on a pseudo-terminal and copies what it shows.
  const auto r = test::run_shell("script -qec \"'" NOISEBENCH_TEST_BINARY "' run " + q(dir / "m.json") + " --out " +
                                 q(dir / "out") + "\" /dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("\r\033[Kruns 24/24  failed 0"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("evals/s"), std::string::npos) << r.out;
}

TEST(Scale, IdenticalResultsUnderMpi) {
#ifndef NOISEBENCH_TEST_RUNNER_MPI
  GTEST_SKIP() << "noisebench was built without MPI";
#else
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  const std::string m = q(dir / "m.json");
  ASSERT_EQ(test::noisebench("run " + m + " --out " + q(dir / "j1") + " --jobs 1 -q").exit_code, 0);
  const std::string mpirun = "mpirun --oversubscribe --allow-run-as-root ";
  const auto r =
      test::run_shell(mpirun + "-np 3 '" NOISEBENCH_TEST_BINARY "' run " + m + " --out " + q(dir / "mpi") + " -q");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto reference = test::runs_without_timing(dir / "j1");
  EXPECT_EQ(test::runs_without_timing(dir / "mpi"), reference);
  expect_same_traces(dir / "j1", dir / "mpi");
  const json manifest = json::parse(test::read_file(dir / "mpi" / "manifest.json"));
  EXPECT_EQ(manifest.at("mpi_ranks"), 3);

  // Two ranks, two jobs each, children per run.
  const auto iso = test::run_shell(mpirun + "-np 2 '" NOISEBENCH_TEST_BINARY "' run " + m + " --out " +
                                   q(dir / "mpi_iso") + " -q --jobs 2 --isolate");
  ASSERT_EQ(iso.exit_code, 0) << iso.out;
  EXPECT_EQ(test::runs_without_timing(dir / "mpi_iso"), reference);

  // A user error ends every rank with exit code 2 and one message.
  const auto bad =
      test::run_shell(mpirun + "-np 2 '" NOISEBENCH_TEST_BINARY "' run " + m + " --out " + q(dir / "mpi") + " -q");
  EXPECT_NE(bad.exit_code, 0) << bad.out;
  EXPECT_NE(bad.out.find("already holds results"), std::string::npos) << bad.out;
#endif
}

TEST(Scale, KillNineThenResumeLosesAndDuplicatesNothing) {
  const fs::path& ref = slow_reference();
  test::TempDir dir;
  test::write_file(dir / "slow.json", kSlowMatrix);
  const pid_t pid =
      spawn_runner({"run", (dir / "slow.json").string(), "--out", (dir / "part").string(), "-q", "--jobs", "2"},
                   dir / "log", std::pair{3, dir / "held"});
  ASSERT_TRUE(wait_for_hold(pid, dir / "held")) << test::read_file(dir / "log");
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit(pid), 128 + SIGKILL);
  ASSERT_EQ(line_count(dir / "part"), 3u) << "held after three runs, killed there";

  const auto r = test::noisebench("run " + q(dir / "slow.json") + " --out " + q(dir / "part") + " -q --resume");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(test::runs_without_timing(dir / "part"), test::runs_without_timing(ref));
  expect_same_traces(ref, dir / "part");
}

TEST(Scale, CtrlCFinishesRunsInFlightExits130AndResumes) {
  const fs::path& ref = slow_reference();
  test::TempDir dir;
  test::write_file(dir / "slow.json", kSlowMatrix);
  const pid_t pid = spawn_runner({"run", (dir / "slow.json").string(), "--out", (dir / "part").string(), "--jobs", "2"},
                                 dir / "log", std::pair{3, dir / "held"});
  ASSERT_TRUE(wait_for_hold(pid, dir / "held")) << test::read_file(dir / "log");
  ::kill(pid, SIGINT);
  ASSERT_TRUE(wait_for_log(dir / "log", "finishing the runs in flight")) << test::read_file(dir / "log");
  fs::remove(dir / "held");  // let it go on: it starts nothing new and finishes what is in flight
  EXPECT_EQ(wait_exit(pid), 130) << test::read_file(dir / "log");
  const std::string log = test::read_file(dir / "log");
  EXPECT_NE(log.find("finishing the runs in flight"), std::string::npos) << log;
  EXPECT_NE(log.find("continue with --resume"), std::string::npos) << log;
  expect_whole_lines(dir / "part");
  ASSERT_GE(line_count(dir / "part"), 3u);
  ASSERT_LE(line_count(dir / "part"), 3u + 2u) << "at most the two runs in flight are added";

  const auto r = test::noisebench("run " + q(dir / "slow.json") + " --out " + q(dir / "part") + " -q --resume");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(test::runs_without_timing(dir / "part"), test::runs_without_timing(ref));
}

TEST(Scale, SecondCtrlCAbandonsRunsInFlight) {
  test::TempDir dir;
  test::write_file(dir / "long.json", kLongMatrix);
  const auto ref = test::noisebench("run " + q(dir / "long.json") + " --out " + q(dir / "ref") + " -q --jobs 2");
  ASSERT_EQ(ref.exit_code, 0) << ref.out;
  const pid_t pid = spawn_runner(
      {"run", (dir / "long.json").string(), "--out", (dir / "part").string(), "-q", "--jobs", "2", "--isolate"},
      dir / "log", std::pair{1, dir / "held"});
  // Held after the first run is recorded: the others are in flight or waiting to be collected.
  ASSERT_TRUE(wait_for_hold(pid, dir / "held")) << test::read_file(dir / "log");
  ::kill(pid, SIGINT);
  // Two signals sent before the first is delivered would merge into one.
  ASSERT_TRUE(wait_for_log(dir / "log", "finishing the runs in flight")) << test::read_file(dir / "log");
  ::kill(pid, SIGINT);
  EXPECT_EQ(wait_exit(pid), 130) << test::read_file(dir / "log");
  EXPECT_NE(test::read_file(dir / "log").find("abandoned"), std::string::npos) << test::read_file(dir / "log");
  ASSERT_EQ(line_count(dir / "part"), 1u) << "the runs in flight are abandoned, not recorded";

  const auto r = test::noisebench("run " + q(dir / "long.json") + " --out " + q(dir / "part") + " -q --resume");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(test::runs_without_timing(dir / "part"), test::runs_without_timing(dir / "ref"));
}

TEST(Scale, ResumeAgainstAChangedMatrixIsRefused) {
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  ASSERT_EQ(test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "out") + " -q").exit_code, 0);
  json changed = json::parse(kMatrix);
  changed["seed"] = 8;
  test::write_file(dir / "changed.json", changed.dump());
  const auto r = test::noisebench("run " + q(dir / "changed.json") + " --out " + q(dir / "out") + " -q --resume");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--resume refused: the stored matrix differs"), std::string::npos) << r.out;
}

TEST(Scale, ShardsMergedEqualTheFullRun) {
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  const std::string m = q(dir / "m.json");
  ASSERT_EQ(test::noisebench("run " + m + " --out " + q(dir / "full") + " -q").exit_code, 0);
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const std::string out = q(dir / ("s" + std::to_string(k)));
    std::string command = "run ";
    command += m;
    command += " --out ";
    command += out;
    command += " -q --shard ";
    command += std::to_string(k);
    command += "/3";
    const auto r = test::noisebench(command);
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(test::runs_without_timing(dir / ("s" + std::to_string(k))).size(), 8u);
    shards += out;
    shards += ' ';
  }
  // Shard 1 twice: its copies are dropped.
  const auto r = test::noisebench("merge " + shards + q(dir / "s1") + " --out " + q(dir / "merged"));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("merged 24 runs from 4 stores"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("8 duplicates dropped"), std::string::npos) << r.out;
  EXPECT_EQ(test::runs_without_timing(dir / "merged"), test::runs_without_timing(dir / "full"));
  expect_same_traces(dir / "full", dir / "merged");
  EXPECT_EQ(json::parse(test::read_file(dir / "merged" / "cells.json")),
            json::parse(test::read_file(dir / "full" / "cells.json")));
  EXPECT_EQ(json::parse(test::read_file(dir / "merged" / "manifest.json")).at("merged_from").size(), 4u);
  // A valid store: resume accepts it and finds nothing to do.
  const auto again = test::noisebench("run " + m + " --out " + q(dir / "merged") + " -q --resume");
  ASSERT_EQ(again.exit_code, 0) << again.out;
  EXPECT_EQ(line_count(dir / "merged"), 24u);

  // Two of three shards merge into a partial store that resume completes.
  ASSERT_EQ(test::noisebench("merge " + q(dir / "s1") + " " + q(dir / "s3") + " --out " + q(dir / "partial")).exit_code,
            0);
  ASSERT_EQ(test::noisebench("run " + m + " --out " + q(dir / "partial") + " -q --resume").exit_code, 0);
  EXPECT_EQ(test::runs_without_timing(dir / "partial"), test::runs_without_timing(dir / "full"));
}

TEST(Scale, BadShardsAndMergesAreRefused) {
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  const std::string m = q(dir / "m.json");
  for (const char* bad : {"0/3", "4/3", "3", "a/b", "1/0", "-1/2", "1/2/3"}) {
    const auto r = test::noisebench("run " + m + " --out " + q(dir / "never") + " -q --shard " + bad);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.out;
    EXPECT_NE(
        r.out.find(std::string("--shard must be K/N with 1 <= K <= N (shards count from 1, e.g. 2/8), got ") + bad),
        std::string::npos)
        << r.out;
  }
  EXPECT_FALSE(fs::exists(dir / "never" / "runs.jsonl"));

  ASSERT_EQ(test::noisebench("run " + m + " --out " + q(dir / "a") + " -q --shard 1/2").exit_code, 0);
  json other = json::parse(kMatrix);
  other["runs"] = 5;
  test::write_file(dir / "other.json", other.dump());
  ASSERT_EQ(test::noisebench("run " + q(dir / "other.json") + " --out " + q(dir / "b") + " -q --shard 2/2").exit_code,
            0);
  const auto diff = test::noisebench("merge " + q(dir / "a") + " " + q(dir / "b") + " --out " + q(dir / "ab"));
  EXPECT_EQ(diff.exit_code, 2) << diff.out;
  EXPECT_NE(diff.out.find("holds results of another matrix than"), std::string::npos) << diff.out;
  EXPECT_FALSE(fs::exists(dir / "ab"));  // a refused merge leaves no directory it created

  const auto exists = test::noisebench("merge " + q(dir / "a") + " --out " + q(dir / "b"));
  EXPECT_EQ(exists.exit_code, 2) << exists.out;
  EXPECT_NE(exists.out.find("already holds results"), std::string::npos) << exists.out;
  const auto nonstore = test::noisebench("merge " + q(dir / "a") + " " + q(dir.path()) + " --out " + q(dir / "c"));
  EXPECT_EQ(nonstore.exit_code, 2) << nonstore.out;
  EXPECT_NE(nonstore.out.find("not a results directory"), std::string::npos) << nonstore.out;
  EXPECT_FALSE(fs::exists(dir / "c"));
  // An output directory that was there before stays, whatever the merge.
  fs::create_directories(dir / "mine");
  const auto into = test::noisebench("merge " + q(dir / "a") + " " + q(dir.path()) + " --out " + q(dir / "mine"));
  EXPECT_EQ(into.exit_code, 2) << into.out;
  EXPECT_TRUE(fs::is_directory(dir / "mine"));
  // A damaged manifest is refused before anything is written.
  ASSERT_EQ(test::noisebench("run " + m + " --out " + q(dir / "a2") + " -q --shard 2/2").exit_code, 0);
  test::write_file(dir / "a2" / "manifest.json", "zz");
  const auto damaged = test::noisebench("merge " + q(dir / "a") + " " + q(dir / "a2") + " --out " + q(dir / "d"));
  EXPECT_EQ(damaged.exit_code, 2) << damaged.out;
  EXPECT_NE(damaged.out.find("manifest.json"), std::string::npos) << damaged.out;
  EXPECT_FALSE(fs::exists(dir / "d")) << "nothing of a failed merge is left";
  // A trace that is a folder, cut short or missing is refused before
  // anything is written (report and export would refuse the merged store);
  // with --skip-bad the run is merged without it.
  ASSERT_EQ(test::noisebench("run " + m + " --out " + q(dir / "a3") + " -q --shard 2/2").exit_code, 0);
  std::string text = test::read_file(dir / "a3" / "runs.jsonl");
  ASSERT_FALSE(text.empty());
  const std::size_t last = text.rfind('\n', text.size() - 2) + 1;  // npos + 1 == 0: one line
  json record = json::parse(text.substr(last));
  record["trace"] = "traces/folder";
  test::write_file(dir / "a3" / "runs.jsonl", text.substr(0, last) + record.dump() + "\n");
  fs::create_directories(dir / "a3" / "traces" / "folder");
  const auto folder = test::noisebench("merge " + q(dir / "a") + " " + q(dir / "a3") + " --out " + q(dir / "e"));
  EXPECT_EQ(folder.exit_code, 2) << folder.out;
  const std::string where = "(the trace of cell " + std::to_string(record.at("cell").get<int>()) + " run " +
                            std::to_string(record.at("run").get<int>()) + ")";
  const std::string hint = "; pass --skip-bad to merge the runs without those traces\n";
  EXPECT_EQ(folder.out, "noisebench: error: merge: " + (dir / "a3" / "traces" / "folder").string() +
                            ": not a regular file " + where + hint);
  EXPECT_FALSE(fs::exists(dir / "e")) << "nothing of a failed merge is left";
  fs::remove(dir / "a3" / "traces" / "folder");
  record["trace"] = "traces/cut.csv";
  test::write_file(dir / "a3" / "runs.jsonl", text.substr(0, last) + record.dump() + "\n");
  test::write_file(dir / "a3" / "traces" / "cut.csv", "iteration,evaluations\n0,1");
  const auto cut = test::noisebench("merge " + q(dir / "a") + " " + q(dir / "a3") + " --out " + q(dir / "e"));
  EXPECT_EQ(cut.exit_code, 2) << cut.out;
  EXPECT_EQ(cut.out, "noisebench: error: merge: " + (dir / "a3" / "traces" / "cut.csv").string() +
                         ": line 2: incomplete (no newline: the file was cut short) " + where + hint);
  EXPECT_FALSE(fs::exists(dir / "e"));
  const auto skipped =
      test::noisebench("merge " + q(dir / "a") + " " + q(dir / "a3") + " --out " + q(dir / "e") + " --skip-bad");
  EXPECT_EQ(skipped.exit_code, 0) << skipped.out;
  EXPECT_NE(skipped.out.find("merge: warning: 1 run merged without its damaged trace (--skip-bad); the records are "
                             "kept"),
            std::string::npos)
      << skipped.out;
  EXPECT_FALSE(fs::exists(dir / "e" / "traces" / "cut.csv"));
  EXPECT_EQ(test::noisebench("report " + q(dir / "e") + " --no-figures --no-anytime").exit_code, 0)
      << "the merged store is read without --skip-bad";
}

TEST(Scale, PluginFaultsFailOnlyTheirRuns) {
  test::TempDir dir;
  const std::string problems = R"([{"label": "good", "plugin": "faulty"},
      {"label": "throws", "plugin": "faulty", "params": {"mode": "throw", "after": 20}},
      {"label": "nan", "plugin": "faulty", "params": {"mode": "nan", "after": 20}})";
  const std::string crashing = R"(,
      {"label": "segfault", "plugin": "faulty", "params": {"mode": "segfault", "after": 20}},
      {"label": "abort", "plugin": "faulty", "params": {"mode": "abort", "after": 20}})";
  const auto matrix = [&](const std::string& p) {
    return R"({"name": "faults", "runs": 2, "budget": {"evaluations": 50}, "problems": )" + p +
           R"(, "optimizers": [{"plugin": "random_search", "params": {"batch_size": 10}}]})";
  };
  test::write_file(dir / "soft.json", matrix(problems + "]"));
  test::write_file(dir / "hard.json", matrix(problems + crashing + "]"));

  const auto soft =
      test::noisebench(faulty_dir() + "run " + q(dir / "soft.json") + " --out " + q(dir / "soft") + " -q --jobs 2");
  EXPECT_EQ(soft.exit_code, 1) << soft.out;
  const auto hard = test::noisebench(faulty_dir() + "run " + q(dir / "hard.json") + " --out " + q(dir / "hard") +
                                     " -q --jobs 2 --isolate");
  EXPECT_EQ(hard.exit_code, 1) << hard.out;
  // The progress line counts the crashed runs apart from the failed ones.
  const auto shown = test::noisebench(faulty_dir() + "run " + q(dir / "hard.json") + " --out " + q(dir / "shown") +
                                      " --jobs 2 --isolate");
  EXPECT_NE(shown.out.find("runs 10/10  failed 4  crashed 4  "), std::string::npos) << shown.out;

  const auto soft_runs = test::runs_without_timing(dir / "soft");
  const auto hard_runs = test::runs_without_timing(dir / "hard");
  ASSERT_EQ(soft_runs.size(), 6u);
  ASSERT_EQ(hard_runs.size(), 10u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(soft_runs[i], hard_runs[i]) << "isolation changes no value";
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // The sanitizer catches the fault, reports it and aborts (scripts/sanitize
  // sets abort_on_error): the child dies of SIGABRT.
  const std::string segfault = "crashed: signal 6 (SIGABRT)";
#else
  const std::string segfault = "crashed: signal 11 (SIGSEGV)";
#endif
  const std::map<std::string, std::pair<std::string, std::string>> expected{
      {"good", {"ok", ""}},
      {"throws", {"failed", "problem 'faulty': evaluate failed: faulty: evaluate threw on purpose"}},
      {"nan", {"failed", "problem returned nan for candidate 0 of the batch"}},
      {"segfault", {"crashed", segfault}},
      {"abort", {"crashed", "crashed: signal 6 (SIGABRT)"}}};
  for (const auto& j : hard_runs) {
    const auto& [status, error] = expected.at(j.at("problem").get<std::string>());
    EXPECT_EQ(j.at("status"), status) << j.dump();
    EXPECT_EQ(j.value("error", ""), error) << j.dump();
    if (status == "ok") {
      EXPECT_EQ(j.at("evaluations"), 50);
    }
  }
}

TEST(Scale, ASecondWriterIsRefusedWhileReadersStillWork) {
  test::TempDir dir;
  test::write_file(dir / "m.json", kMatrix);
  const pid_t pid =
      spawn_runner({"run", (dir / "m.json").string(), "--out", (dir / "out").string(), "-q", "--jobs", "2"},
                   dir / "log", std::pair{5, dir / "held"});
  ASSERT_TRUE(wait_for_hold(pid, dir / "held")) << test::read_file(dir / "log");
  const auto second = test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "out") + " -q --resume");
  EXPECT_EQ(second.exit_code, 2) << second.out;
  EXPECT_EQ(second.out, "noisebench: error: " + (dir / "out").string() +
                            ": --resume refused: the store is being written by another noisebench (pid " +
                            std::to_string(pid) + "); wait for it to finish or choose another output directory\n");
  const auto merge = test::noisebench("merge " + q(dir / "out") + " --out " + q(dir / "out") + " -q");
  EXPECT_EQ(merge.exit_code, 2) << merge.out;
  EXPECT_NE(merge.out.find("being written by another noisebench (pid " + std::to_string(pid) + ")"), std::string::npos)
      << merge.out;
  // A reader reads the complete lines written so far.
  const auto exported = test::noisebench("export " + q(dir / "out") + " --out " + q(dir / "csv") + " -q");
  EXPECT_EQ(exported.exit_code, 0) << exported.out;
  fs::remove(dir / "held");
  EXPECT_EQ(wait_exit(pid), 0) << test::read_file(dir / "log");
  EXPECT_EQ(line_count(dir / "out"), 24u) << "one writer: no duplicates";
}
