#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/results.hpp>
#include <noisebench/rng.hpp>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <functional>
#include <numeric>
#include <random>
#include <set>

using namespace noisebench;
using nlohmann::json;

namespace {

Matrix small(int runs = 2) {
  json d = json::parse(R"({"name": "r", "runs": 2, "budget": {"evaluations": 10},
    "problems": [{"plugin": "sphere", "params": {"dimension": 2}}],
    "optimizers": [{"plugin": "random_search"}]})");
  d["runs"] = runs;
  return Matrix::from_json(d, "m.json", test::bundled());
}

/// A record of `cell` and `run` of `small()`'s matrix, with the seed that matrix gives it.
RunRecord record(std::size_t cell, int run) {
  RunRecord r;
  r.seed = run_seed(0, "sphere|none|random_search", static_cast<std::uint64_t>(run));
  r.cell = cell;
  r.run = run;
  r.problem = "sphere";
  r.noise = "none";
  r.optimizer = "random_search";
  r.value = 1.5;
  r.believed = std::numeric_limits<double>::quiet_NaN();
  r.recommendation = {0.25, -1};
  return r;
}

}  // namespace

TEST(RunRecord, RoundTripsThroughJsonWithTheContractFields) {
  RunRecord r = record(3, 4);
  r.population_mean = 2.5;
  r.error = "boom";
  r.status = "failed";
  const json j = r.to_json();
  for (const char* f : {"problem", "noise", "optimizer", "run", "seed", "status", "evaluations", "value", "believed",
                        "recommendation", "population_mean", "wall_s", "error"}) {
    EXPECT_TRUE(j.contains(f)) << f;
  }
  EXPECT_TRUE(j.at("believed").is_null());  // NaN is stored as null
  const RunRecord back = RunRecord::from_json(j);
  EXPECT_EQ(back.cell, 3u);
  EXPECT_EQ(back.run, 4);
  EXPECT_EQ(back.value, 1.5);
  EXPECT_TRUE(std::isnan(back.believed));
  EXPECT_EQ(*back.population_mean, 2.5);
  EXPECT_EQ(back.recommendation, (std::vector<double>{0.25, -1}));
  EXPECT_EQ(back.error, "boom");
  // `selected` only where the assessment chose a population member.
  EXPECT_FALSE(j.contains("selected"));
  EXPECT_TRUE(back.selected.empty());
  r.selected = {0.5, 2};
  EXPECT_EQ(RunRecord::from_json(r.to_json()).selected, (std::vector<double>{0.5, 2}));
}

TEST(ResultsStore, WritesTheLayoutAndRefusesToOverwrite) {
  test::TempDir dir;
  const Matrix m = small();
  {
    ResultsStore store(dir.path(), m, false, json{{"noisebench_version", "x"}});
    store.append(record(0, 0));
    store.append(record(0, 0));  // a duplicate is ignored
    EXPECT_EQ(store.size(), 1u);
    EXPECT_TRUE(store.has(0, 0));
    EXPECT_FALSE(store.has(0, 1));
  }
  for (const char* f : {"matrix.json", "manifest.json", "cells.json", "runs.jsonl"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  try {
    ResultsStore again(dir.path(), m, false, json::object());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), dir.path().string() +
                                         ": output directory already holds results; pass --resume to continue them "
                                         "or choose another --out");
  }
}

TEST(ResultsStore, ResumeDropsATornLineAndKeepsWholeOnes) {
  test::TempDir dir;
  const Matrix m = small();
  {
    ResultsStore store(dir.path(), m, false, json::object());
    store.append(record(0, 0));
  }
  {
    std::ofstream out(dir / "runs.jsonl", std::ios::app);
    out << R"({"cell": 0, "run": 1, "probl)";  // killed mid-write
  }
  ResultsStore store(dir.path(), m, true, json::object());
  EXPECT_TRUE(store.has(0, 0));
  EXPECT_FALSE(store.has(0, 1));
  store.append(record(0, 1));
  const auto runs = ResultsStore::read_runs(dir.path());
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].run, 1);
}

TEST(ResultsStore, ResumeRefusesAnotherMatrix) {
  test::TempDir dir;
  { ResultsStore store(dir.path(), small(2), false, json::object()); }
  try {
    ResultsStore store(dir.path(), small(3), true, json::object());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--resume refused: the stored matrix differs from the one given"),
              std::string::npos);
  }
}

// ---- the one validating reader ----

namespace {

/// A store of `m` holding every run, written through the store itself.
void fill(const std::filesystem::path& dir, const Matrix& m) {
  ResultsStore store(dir, m, false, json::object());
  for (const auto& c : m.cells) {
    for (int r = 0; r < m.runs; ++r) {
      RunRecord rec = record(c.index, r);
      rec.seed = m.seed_of(c, r);
      rec.value = 10.0 * static_cast<double>(c.index) + r;
      store.append(rec);
    }
  }
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

std::string read_error(const std::filesystem::path& dir) {
  try {
    ResultsStore::read_runs(dir);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(StoreReader, ADamagedLineInTheMiddleIsReportedNotTruncatingTheStore) {
  test::TempDir dir;
  const Matrix m = small(20);
  fill(dir.path(), m);
  auto lines = lines_of(test::read_file(dir / "runs.jsonl"));
  lines.insert(lines.begin() + 10, "junk{");
  test::write_file(dir / "runs.jsonl", joined(lines));
  const std::string e = read_error(dir.path());
  EXPECT_EQ(e.substr(0, e.find(" (")), (dir / "runs.jsonl").string() + ":11: not valid JSON") << e;
  EXPECT_NE(e.find("pass --skip-bad"), std::string::npos) << e;
  std::vector<std::string> notes;
  EXPECT_EQ(ResultsStore::read_runs(dir.path(), {true, &notes}).size(), 20u) << "every record after the bad line";
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("skipped 1 bad lines"), std::string::npos) << notes[0];

  // Resume keeps every valid record and moves the bad line aside.
  ResultsStore store(dir.path(), m, true, json::object());
  EXPECT_EQ(store.size(), 20u);
  ASSERT_EQ(store.notices().size(), 1u);
  EXPECT_NE(store.notices()[0].find("moved 1 lines"), std::string::npos) << store.notices()[0];
  EXPECT_EQ(lines_of(test::read_file(dir / "runs.jsonl")).size(), 20u);
  const auto rejected = lines_of(test::read_file(dir / "runs.rejected.jsonl"));
  ASSERT_EQ(rejected.size(), 1u);
  EXPECT_EQ(json::parse(rejected[0]).at("line"), 11);
  EXPECT_EQ(json::parse(rejected[0]).at("text"), "junk{");
  EXPECT_EQ(ResultsStore::read_runs(dir.path()).size(), 20u);
}

TEST(StoreReader, AWronglyTypedRecordIsABadLine) {
  test::TempDir dir;
  fill(dir.path(), small(2));
  auto lines = lines_of(test::read_file(dir / "runs.jsonl"));
  json j = json::parse(lines[1]);
  j["value"] = "abc";
  lines[1] = j.dump();
  test::write_file(dir / "runs.jsonl", joined(lines));
  EXPECT_EQ(read_error(dir.path()).substr(0, read_error(dir.path()).find(';')),
            (dir / "runs.jsonl").string() + ":2: value must be a number or null, got \"abc\"");
  // Resume agrees with the readers: the line is moved aside and its run done again.
  ResultsStore store(dir.path(), small(2), true, json::object());
  EXPECT_TRUE(store.has(0, 0));
  EXPECT_FALSE(store.has(0, 1));
}

TEST(StoreReader, RecordsOutsideTheMatrixOrConflictingAreRefused) {
  test::TempDir dir;
  const Matrix m = small(2);
  fill(dir.path(), m);
  const auto good = lines_of(test::read_file(dir / "runs.jsonl"));
  const auto with = [&](const std::function<void(json&)>& change) {
    json j = json::parse(good[0]);
    change(j);
    return j.dump();
  };
  const std::vector<std::pair<std::string, std::string>> cases{
      {with([](json& j) { j["run"] = 500; }), "run must be < 2 (the matrix's runs per cell), got 500"},
      {with([](json& j) { j["run"] = -1; }), "run must be an integer >= 0, got -1"},
      {with([](json& j) { j["cell"] = 3; }), "cell must be < 1 (the matrix's cells), got 3"},
      {with([](json& j) { j["problem"] = "other"; }), "problem must be \"sphere\" (cell 0's label), got \"other\""},
      {with([](json& j) { j["seed"] = 12345; }), "seed must be "},
      {with([](json& j) { j["trace"] = "../../etc/passwd"; }),
       "trace must name a file in the store's traces/ folder, got \"../../etc/passwd\""},
      {with([](json& j) { j["trace"] = "traces/../runs.jsonl"; }),
       "trace must name a file in the store's traces/ folder, got \"traces/../runs.jsonl\""},
      {with([](json& j) { j["trace"] = "runs.jsonl"; }),
       "trace must name a file in the store's traces/ folder, got \"runs.jsonl\""},
      {with([](json& j) { j["trace"] = "traces/"; }),
       "trace must name a file in the store's traces/ folder, got \"traces/\""},
      {with([](json& j) { j["trace"] = "traces/sub/c0000_r0000.csv"; }),
       "trace must name a file in the store's traces/ folder, got \"traces/sub/c0000_r0000.csv\""},
      {with([](json& j) { j["selected"] = "best"; }), "selected must be an array of numbers, got \"best\""},
      {with([](json& j) {
         j["selected"] = json::array({1, "x"});
       }),
       "selected must be an array of numbers, got an element \"x\""},
  };
  for (const auto& [line, reason] : cases) {
    test::write_file(dir / "runs.jsonl", joined({good[0], good[1], line}));
    const std::string e = read_error(dir.path());
    EXPECT_NE(e.find((dir / "runs.jsonl").string() + ":3: " + reason), std::string::npos) << e;
  }
  // A conflicting record of run 0 placed first: both lines named, neither averaged in.
  const std::string conflict = with([](json& j) { j["value"] = 2487.0; });
  test::write_file(dir / "runs.jsonl", joined({conflict, good[0], good[1]}));
  const StoreContents c = ResultsStore::read_store(dir.path(), StoreLayout::read(dir.path()));
  ASSERT_EQ(c.bad.size(), 2u);
  EXPECT_EQ(c.bad[0].line, 1u);
  EXPECT_EQ(c.bad[1].line, 2u);
  EXPECT_EQ(c.bad[1].reason, "cell 0 run 0 is recorded twice with different values (lines 1 and 2)");
  ASSERT_EQ(c.runs.size(), 1u);
  EXPECT_EQ(c.runs[0].run, 1);
  // An identical copy is no conflict.
  test::write_file(dir / "runs.jsonl", joined({good[0], good[0], good[1]}));
  EXPECT_EQ(ResultsStore::read_runs(dir.path()).size(), 2u);
  EXPECT_LE(ResultsStore::read_runs(dir.path()).size(), m.run_count());
}

TEST(StoreReader, AnIncompleteLastLineIsNotReadWhileARunMayBeWritingIt) {
  test::TempDir dir;
  fill(dir.path(), small(2));
  test::write_file(dir / "runs.jsonl", test::read_file(dir / "runs.jsonl") + R"({"cell": 0, "run": 1, "pro)");
  std::vector<std::string> notes;
  EXPECT_EQ(ResultsStore::read_runs(dir.path(), {false, &notes}).size(), 2u);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find(":3: incomplete last line"), std::string::npos) << notes[0];
}

TEST(ResultsStore, ASecondWriterIsRefusedWithTheHoldersPid) {
  test::TempDir dir;
  const Matrix m = small(2);
  ResultsStore first(dir.path(), m, false, json::object());
  try {
    ResultsStore second(dir.path(), m, true, json::object());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir.path().string() + ": --resume refused: the store is being written by another noisebench (pid " +
                  std::to_string(::getpid()) + "); wait for it to finish or choose another output directory");
  }
}

TEST(ResultsStore, ResumeWithoutMatrixJsonIsRefusedWithTheFix) {
  test::TempDir dir;
  fill(dir.path(), small(2));
  std::filesystem::remove(dir / "matrix.json");
  try {
    ResultsStore store(dir.path(), small(2), true, json::object());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir.path().string() +
                  ": --resume refused: the store holds runs but no matrix.json, so they cannot be "
                  "checked against the matrix given; copy the matrix the runs were made with to " +
                  (dir / "matrix.json").string() + " and resume again, or choose another --out");
  }
}

TEST(ResultsStore, SymbolicLinksInTheStoreAreNotFollowed) {
  test::TempDir dir;
  const Matrix m = small(2);
  fill(dir / "store", m);
  test::write_file(dir / "victim", "precious\n");
  for (const char* name : {"runs.jsonl", "traces"}) {
    const auto path = dir / "store" / name;
    std::filesystem::remove_all(path);
    std::filesystem::create_symlink(dir / "victim", path);
    try {
      ResultsStore store(dir / "store", m, true, json::object());
      FAIL() << name;
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), path.string() +
                                           ": is a symbolic link; noisebench does not write through links "
                                           "in a results or report directory: remove it or choose "
                                           "another output directory");
    }
    std::filesystem::remove(path);
    if (std::string(name) == "traces")
      std::filesystem::create_directory(path);
    else
      test::write_file(path, "");
  }
  EXPECT_EQ(test::read_file(dir / "victim"), "precious\n");
  // A trace that is a link: refused before the resume changes anything
  // (its record was moved aside first, then the rerun refused the link).
  const auto store = dir / "store2";
  {
    ResultsStore s(store, m, false, json::object());
    RunRecord rec = record(0, 0);
    rec.seed = m.seed_of(m.cells[0], 0);
    rec.trace = s.write_trace(0, 0, "iteration,evaluations\n0,1\n");
    s.append(rec);
  }
  const std::filesystem::path trace = store / "traces" / "c0000_r0000.csv";
  ASSERT_TRUE(std::filesystem::is_regular_file(trace));
  std::filesystem::rename(trace, dir / "moved.csv");
  std::filesystem::create_symlink(dir / "moved.csv", trace);
  const std::string before = test::read_file(store / "runs.jsonl");
  try {
    ResultsStore again(store, m, true, json::object());
    FAIL() << "a linked trace was accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), trace.string() +
                                         ": is a symbolic link; noisebench does not write through links in a "
                                         "results or report directory: remove it or choose another output directory");
  }
  EXPECT_EQ(test::read_file(store / "runs.jsonl"), before);
  EXPECT_FALSE(std::filesystem::exists(store / "runs.rejected.jsonl"));
}

TEST(ResultsStore, AnOutputThatCannotBeAStoreIsAUserError) {
  test::TempDir dir;
  test::write_file(dir / "file", "x");
  try {
    ResultsStore store(dir / "file", small(2), false, json::object());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "file").string() + ": the output directory must be a directory, got a file");
  }
}

// The property: whatever happens to runs.jsonl — runs appended in any order,
// the writer killed at any byte (mid-line included), lines duplicated,
// reordered, foreign or corrupted — resume keeps exactly the valid records,
// accounts for every other line in runs.rejected.jsonl, and once the missing
// runs are appended the store equals the uninterrupted one.
TEST(StoreReader, PropertyResumeAlwaysEndsWithTheUninterruptedRecords) {
  json d = json::parse(R"({"name": "p", "seed": 11, "runs": 6, "budget": {"evaluations": 10},
    "problems": [{"plugin": "sphere", "params": {"dimension": 2}}],
    "noise": [{"plugin": "gaussian", "sweep": {"sigma": [0, 1]}}],
    "optimizers": [{"plugin": "random_search"}]})");
  const Matrix m = Matrix::from_json(d, "m.json", test::bundled());
  std::vector<std::string> reference;  // the uninterrupted record of each run, in (cell, run) order
  for (const auto& c : m.cells) {
    for (int r = 0; r < m.runs; ++r) {
      RunRecord rec = record(c.index, r);
      rec.noise = c.noise.label;
      rec.seed = m.seed_of(c, r);
      rec.value = static_cast<double>(c.index) * 100 + r;
      reference.push_back(rec.to_json().dump());
    }
  }
  std::mt19937_64 rng(2024);
  for (int trial = 0; trial < 100; ++trial) {
    test::TempDir dir;
    { ResultsStore s(dir.path(), m, false, json::object()); }
    // Some runs in a random order, then damage.
    std::vector<std::size_t> order(reference.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    order.resize(rng() % (order.size() + 1));
    std::vector<std::string> lines;
    for (auto i : order) lines.push_back(reference[i]);
    std::size_t damaged = 0;  // lines that must be rejected (not counting identical copies)
    const int edits = static_cast<int>(rng() % 4);
    for (int e = 0; e < edits && !lines.empty(); ++e) {
      const std::size_t at = rng() % lines.size();
      switch (rng() % 5) {
        case 0:  // an identical duplicate somewhere
          lines.insert(lines.begin() + static_cast<long>(rng() % (lines.size() + 1)), lines[at]);
          break;
        case 1:  // a foreign record
          lines.insert(lines.begin() + static_cast<long>(at), R"({"cell": 0, "run": 600, "status": "ok", "value": 1})");
          ++damaged;
          break;
        case 2:  // garbage
          lines.insert(lines.begin() + static_cast<long>(at), "x{\"cell\": 0");
          ++damaged;
          break;
        case 3:  // a blank line
          lines.insert(lines.begin() + static_cast<long>(at), "");
          ++damaged;
          break;
        default:  // reordered
          std::swap(lines[at], lines[rng() % lines.size()]);
          break;
      }
    }
    std::string text = joined(lines);
    if (!text.empty() && rng() % 2 == 0) text.resize(rng() % text.size());  // killed mid-write
    test::write_file(dir / "runs.jsonl", text);
    const std::size_t before = lines_of(text).size();

    std::size_t kept = 0;
    {
      ResultsStore store(dir.path(), m, true, json::object());
      kept = store.size();
      EXPECT_LE(kept, m.run_count());
      const auto rejected = lines_of(test::read_file(dir / "runs.rejected.jsonl"));
      EXPECT_EQ(kept + rejected.size(), before) << "trial " << trial << ": every line kept or moved aside";
      if (text.size() == joined(lines).size()) {
        EXPECT_GE(rejected.size(), damaged) << "trial " << trial;
      }
      for (const auto& c : m.cells) {
        for (int r = 0; r < m.runs; ++r) {
          if (store.has(c.index, r)) continue;
          RunRecord rec = RunRecord::from_json(json::parse(reference[c.index * 6 + static_cast<std::size_t>(r)]));
          store.append(rec);
        }
      }
    }
    const auto runs = ResultsStore::read_runs(dir.path());
    ASSERT_EQ(runs.size(), reference.size()) << "trial " << trial;
    for (std::size_t i = 0; i < runs.size(); ++i)
      EXPECT_EQ(runs[i].to_json().dump(), reference[i]) << "trial " << trial;
  }
}

TEST(StoreReader, DamagedOrMissingTracesAreFlagged) {
  test::TempDir dir;
  const Matrix m = small(2);
  {
    ResultsStore store(dir.path(), m, false, json::object());
    for (int r = 0; r < 2; ++r) {
      RunRecord rec = record(0, r);
      rec.seed = m.seed_of(m.cells[0], r);
      rec.trace = store.write_trace(0, r,
                                    "iteration,evaluations,true_value,believed,population_mean,positions_mean\n"
                                    "0,10,5,,,\n1,20,3,,,\n");
      store.append(rec);
    }
  }
  const std::string header = "iteration,evaluations,true_value,believed,population_mean,positions_mean\n";
  const auto trace_error = [&] {
    try {
      ResultsStore::read_runs(dir.path(), {false, nullptr, true});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(trace_error(), "");
  const auto t1 = dir / "traces" / "c0000_r0001.csv";
  test::write_file(t1, header + "0,10,5,,,\n1,2");  // torn
  EXPECT_EQ(trace_error(), t1.string() +
                               ": line 3: incomplete (no newline: the file was cut short) (the trace of "
                               "cell 0 run 1); pass --skip-bad to read the store without those traces");
  test::write_file(t1, header + "0,10,5,,,\n@@garbage@@\n");
  EXPECT_NE(trace_error().find(": line 3: a row must have 6 fields, got 1"), std::string::npos) << trace_error();
  test::write_file(t1, header + "0,10,5,,,\nx,20,3,,,\n");
  EXPECT_NE(trace_error().find(": line 3: field 1 must be a whole number in [0, 2^63), got \"x\""), std::string::npos)
      << trace_error();
  // Counts that no 64-bit integer holds, counts that go down, and a header
  // that names a column twice are damage too.
  for (const char* count : {"9223372036854775808", "1e20", "99999999999999999999999"}) {
    test::write_file(t1, header + "0,10,5,,,\n1," + count + ",3,,,\n");
    EXPECT_NE(trace_error().find(std::string(": line 3: field 2 must be a whole number in [0, 2^63), got \"") + count),
              std::string::npos)
        << count << ": " << trace_error();
  }
  test::write_file(t1, header + "0,10,5,,,\n1,4,3,,,\n");
  EXPECT_NE(trace_error().find(": line 3: evaluations must not decrease, got 4 after 10"), std::string::npos)
      << trace_error();
  test::write_file(t1, "iteration,evaluations,true_value,true_value\n0,10,5,4\n");
  EXPECT_NE(trace_error().find(": line 1: the header names column \"true_value\" twice"), std::string::npos)
      << trace_error();
  // What the reports could not read as a number (they use std::from_chars)
  // is damage, not a value read as missing.
  for (const char* field : {" 3", "+3", "0x1p2", "3 ", "1e400"}) {
    test::write_file(t1, header + "0,10,5,,,\n1,20," + field + ",,,\n");
    EXPECT_NE(trace_error().find(std::string(": line 3: field 3 must be a number or empty, got \"") + field + "\""),
              std::string::npos)
        << field << ": " << trace_error();
  }
  // A trace larger than any read buffer is read and checked to its end.
  std::string big = header;
  for (int i = 0; i < 200000; ++i) big += fmt::format("{},{},{},,,\n", i, 10 * (i + 1), 1.0 / (i + 1));
  test::write_file(t1, big + "200000,2000010,x,,,\n");
  EXPECT_NE(trace_error().find(": line 200002: field 3 must be a number or empty, got \"x\""), std::string::npos)
      << trace_error();
  test::write_file(t1, big);
  EXPECT_EQ(trace_error(), "");
  std::filesystem::remove_all(dir / "traces");
  EXPECT_NE(trace_error().find("c0000_r0000.csv: missing (the trace of cell 0 run 0) (and 1 more damaged traces)"),
            std::string::npos)
      << trace_error();
  std::vector<std::string> notes;
  const auto runs = ResultsStore::read_runs(dir.path(), {true, &notes, true});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_TRUE(runs[0].trace.empty()) << "a damaged trace is left out, never read as zeros";
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("left out 2 missing or damaged traces"), std::string::npos) << notes[0];
}

TEST(StoreLayoutNames, EveryPartHasOneNameAndIsKnownAsAPart) {
  const std::filesystem::path dir("store");
  EXPECT_EQ(store_path(dir, StorePart::runs), dir / "runs.jsonl");
  EXPECT_EQ(store_path(dir, StorePart::cells), dir / "cells.json");
  EXPECT_EQ(store_path(dir, StorePart::traces), dir / "traces");
  EXPECT_EQ(store_part_name(StorePart::lock), ".lock");
  std::set<std::string> names;
  for (const StorePart part : {StorePart::matrix, StorePart::manifest, StorePart::cells, StorePart::runs,
                               StorePart::traces, StorePart::rejected, StorePart::lock}) {
    EXPECT_TRUE(ResultsStore::is_part(store_part_name(part))) << store_part_name(part);
    names.insert(store_part_name(part));
  }
  EXPECT_EQ(names.size(), 7u);
  EXPECT_FALSE(ResultsStore::is_part("report"));
  EXPECT_FALSE(ResultsStore::is_part("traces/c0000_r0000.csv"));
}

TEST(StoreReader, ValidLinesAreTheKeptRecordsByteForByteInFileOrder) {
  test::TempDir dir;
  const Matrix m = small(3);
  {
    ResultsStore store(dir.path(), m, false, json::object());
    for (int run : {2, 0, 1}) store.append(record(0, run));
  }
  auto lines = lines_of(test::read_file(dir / "runs.jsonl"));
  ASSERT_EQ(lines.size(), 3u);
  const std::vector<std::string> good = lines;
  // A bad line, an identical copy and a torn last line: none of them is a valid line.
  lines.insert(lines.begin() + 1, "junk{");
  lines.push_back(good[0]);
  test::write_file(dir / "runs.jsonl", joined(lines) + R"({"cell": 0, "ru)");
  const StoreText t = ResultsStore::read_text(dir.path(), StoreLayout::of(m));
  EXPECT_EQ(t.text, test::read_file(dir / "runs.jsonl"));
  EXPECT_EQ(t.contents.bad.size(), 1u);
  EXPECT_EQ(t.contents.copies.size(), 1u);
  ASSERT_TRUE(t.contents.torn.has_value());
  const auto valid = t.valid_lines();
  ASSERT_EQ(valid.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(std::string(valid[i]), good[i]) << i;
  // The records themselves are sorted by run.
  EXPECT_EQ(t.contents.runs.front().run, 0);
}

TEST(StoreReader, CellsJsonIsReadThroughTheStoreWithItsOwnErrors) {
  test::TempDir dir;
  try {
    ResultsStore::read_cells(dir.path());
    ADD_FAILURE() << "no cells.json accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), dir.path().string() + ": no cells.json: not a results directory");
  }
  test::write_file(dir / "cells.json", R"({"cells": 3})");
  try {
    ResultsStore::read_cells(dir.path());
    ADD_FAILURE() << "cells that are not an array accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "cells.json").string() + ": cells must be an array of the store's cells, got 3 (at /cells)");
  }
  const Matrix m = small(4);
  { ResultsStore store(dir / "s", m, false, json::object()); }
  // Every field a reader takes as it is, damaged in turn: one line naming
  // the field, the rule and the pointer (report, export, replay and merge
  // read cells.json through read_cells).
  const json good = ResultsStore::cells_document(m);
  const std::vector<std::pair<std::function<void(json&)>, std::string>> damaged = {
      {[](json& c) { c.erase("runs"); }, "runs is missing (at /runs)"},
      {[](json& c) { c["runs"] = 1e12; }, "runs must be an integer in [0, 2147483647], got 1000000000000.0 (at /runs)"},
      {[](json& c) { c["cells"][0] = nullptr; }, "cells 0 must be an object (a cell), got null (at /cells/0)"},
      {[](json& c) { c["cells"][0]["cell"] = 1; }, "cell must be 0, got 1 (at /cells/0/cell)"},
      {[](json& c) { c["cells"][0]["key"] = 5; }, "key must be a string, got 5 (at /cells/0/key)"},
      {[](json& c) { c["cells"][0]["budget"] = "x"; },
       "budget must be an integer >= 1, got \"x\" (at /cells/0/budget)"},
      {[](json& c) { c["cells"][0].erase("problem"); }, "problem is missing (at /cells/0/problem)"},
      {[](json& c) { c["cells"][0]["optimizer"]["label"] = 5; },
       "label must be a string, got 5 (at /cells/0/optimizer/label)"},
      {[](json& c) { c["cells"][0]["problem"]["params"] = json::array(); },
       "params must be an object, got [] (at /cells/0/problem/params)"},
      {[](json& c) { c["cells"][0]["noise"]["layers"] = json::array({5}); },
       "layers 0 must be an object (a component: plugin, label, params), got 5 (at /cells/0/noise/layers/0)"},
      {[](json& c) { c["cells"][0]["noise"].erase("label"); }, "label is missing (at /cells/0/noise/label)"},
  };
  for (const auto& [damage, message] : damaged) {
    json c = good;
    damage(c);
    test::write_file(dir / "cells.json", c.dump());
    try {
      ResultsStore::read_cells(dir.path());
      ADD_FAILURE() << "accepted: " << message;
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), (dir / "cells.json").string() + ": " + message);
    }
  }
  const json cells = ResultsStore::read_cells(dir / "s");
  EXPECT_EQ(cells, ResultsStore::cells_document(m));
  EXPECT_EQ(cells.at("runs"), 4);
  EXPECT_EQ(test::read_file(dir / "s" / "cells.json"), ResultsStore::cells_document(m).dump(1) + "\n");
  EXPECT_TRUE(ResultsStore::read_document(dir / "s", StorePart::rejected).is_null()) << "absent: null";
}

TEST(StoreWriter, WritesAStoreOnlyAtFinishAndRefusesOneThatHoldsResults) {
  test::TempDir dir;
  const Matrix m = small(2);
  {
    StoreWriter w(dir / "out", "merge");
    w.begin();
    w.add(record(0, 1));
    EXPECT_EQ(w.write_trace(0, 1, "iteration,evaluations\n0,1\n"), "traces/c0000_r0001.csv");
  }
  EXPECT_FALSE(ResultsStore::exists(dir / "out")) << "a writer that does not finish leaves no store";
  {
    StoreWriter w(dir / "out", "merge");
    w.begin();
    RunRecord r = record(0, 1);
    r.trace = w.write_trace(0, 1, "iteration,evaluations\n0,1\n");
    w.add(r);
    w.add_line(record(0, 0).to_json().dump());
    w.finish(m.source, ResultsStore::cells_document(m), json{{"host", "h"}});
  }
  const auto runs = ResultsStore::read_runs(dir / "out", {false, nullptr, true});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].trace, "traces/c0000_r0001.csv");
  EXPECT_EQ(ResultsStore::read_document(dir / "out", StorePart::manifest), (json{{"host", "h"}}));
  EXPECT_EQ(ResultsStore::read_document(dir / "out", StorePart::matrix), m.source);
  // The result is a store like any other: resume accepts it.
  { ResultsStore resumed(dir / "out", m, true, json::object()); }
  try {
    StoreWriter again(dir / "out", "merge");
    ADD_FAILURE() << "a store overwritten";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "merge: --out " + (dir / "out").string() + " already holds results; choose a new directory");
  }
}

TEST(WriteFile, CreatesItsDirectoryReplacesWholeAndRefusesALink) {
  test::TempDir dir;
  const auto file = dir / "a" / "b" / "f.txt";
  write_file_atomically(file, "one\n");
  write_file_atomically(file, "two\n", true);
  EXPECT_EQ(test::read_file(file), "two\n");
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
  std::filesystem::create_symlink(file, dir / "link");
  EXPECT_THROW(write_file_atomically(dir / "link", "three\n"), ConfigError);
  EXPECT_EQ(test::read_file(file), "two\n");
}

TEST(StoreReader, PartsThatAreNotFilesOrFoldersAreNamed) {
  test::TempDir dir;
  const Matrix m = small(2);
  {
    ResultsStore store(dir / "s", m, false, json::object());
    RunRecord rec = record(0, 0);
    rec.trace = store.write_trace(0, 0, "iteration,evaluations\n0,1\n");
    store.append(rec);
  }
  // runs.jsonl a folder: not "no runs.jsonl".
  std::filesystem::rename(dir / "s" / "runs.jsonl", dir / "runs.jsonl");
  std::filesystem::create_directory(dir / "s" / "runs.jsonl");
  try {
    ResultsStore::read_runs(dir / "s", {false, nullptr, true});
    ADD_FAILURE() << "a folder read as runs.jsonl";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "s" / "runs.jsonl").string() + ": must be a regular file");
  }
  std::filesystem::remove(dir / "s" / "runs.jsonl");
  std::filesystem::rename(dir / "runs.jsonl", dir / "s" / "runs.jsonl");
  // traces a file: the trace is missing because of it, and says so.
  std::filesystem::remove_all(dir / "s" / "traces");
  test::write_file(dir / "s" / "traces", "x");
  try {
    ResultsStore::read_runs(dir / "s", {false, nullptr, true});
    ADD_FAILURE() << "a trace read from under a file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("c0000_r0000.csv: missing: the store's traces is not a directory (the trace "
                                         "of cell 0 run 0)"),
              std::string::npos)
        << e.what();
  }
}
