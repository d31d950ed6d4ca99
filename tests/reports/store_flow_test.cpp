// The results layout written and read only through the store
// (core/include/noisebench/results.hpp): two shards written by ResultsStore,
// merged by StoreWriter (as `noisebench merge` does), the missing runs added
// by a resumed ResultsStore, and the report read back from it, checked
// against one store written in one go and against `noisebench merge`.
#include <noisebench/execute.hpp>
#include <noisebench/matrix.hpp>
#include <noisebench/reports/report.hpp>
#include <noisebench/results.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

#include <functional>
#include <map>
#include <set>

namespace fs = std::filesystem;
using nlohmann::json;
using namespace noisebench;

namespace {

Matrix flow_matrix() {
  const json doc = json::parse(R"({"name": "flow", "seed": 11, "runs": 3, "budget": {"evaluations": 60},
    "problems": [{"plugin": "sphere", "params": {"dimension": 2}}],
    "noise": [{"plugin": "gaussian", "sweep": {"sigma": [0, 0.5]}}],
    "optimizers": [{"plugin": "random_search"}]})");
  return Matrix::from_json(doc, "flow.json", test::bundled());
}

const json kManifest = {{"noisebench_version", "test"}, {"host", "flow-host"}, {"start_time", "then"}};

/// Executes and records, through `store`, the runs `wanted` selects; a fixed wall time so that reports compare.
void record_runs(ResultsStore& store, const Matrix& m, const std::function<bool(std::size_t, int)>& wanted) {
  for (const auto& cell : m.cells) {
    for (int run = 0; run < m.runs; ++run) {
      if (!wanted(cell.index, run) || store.has(cell.index, run)) continue;
      RunOutput out = execute_run(m, cell, run, test::bundled());
      out.record.wall_s = 0.25;
      out.record.trace = store.write_trace(cell.index, run, out.trace_csv);
      store.append(out.record);
    }
  }
}

/// What `noisebench merge` does, through the store: the valid lines of each
/// store in order, the first copy of each (cell, run) kept with its trace.
std::size_t merge_through_store(const std::vector<fs::path>& from, const fs::path& out) {
  StoreWriter writer(out, "merge");
  writer.refuse_links();
  std::vector<StoreText> texts;
  for (const auto& d : from) texts.push_back(ResultsStore::read_text(d, StoreLayout::read(d)));
  writer.begin();
  std::set<std::pair<std::size_t, int>> kept;
  for (std::size_t i = 0; i < from.size(); ++i) {
    EXPECT_TRUE(texts[i].contents.bad.empty()) << from[i];
    for (const std::string_view line : texts[i].valid_lines()) {
      const json j = json::parse(line);
      if (!kept.emplace(j.at("cell").get<std::size_t>(), j.at("run").get<int>()).second) continue;
      writer.add_line(line);
      EXPECT_TRUE(writer.copy_trace(from[i], j.at("trace").get<std::string>())) << line;
    }
  }
  writer.finish(ResultsStore::read_document(from[0], StorePart::matrix),
                ResultsStore::read_document(from[0], StorePart::cells), kManifest);
  return kept.size();
}

/// Every file under `dir`, relative, with its bytes.
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).generic_string()] = test::read_file(e.path());
  }
  return out;
}

}  // namespace

TEST(StoreFlow, ShardsMergedResumedAndReportedThroughTheStoreEqualOneStore) {
  test::TempDir dir;
  const Matrix m = flow_matrix();
  ASSERT_EQ(m.run_count(), 6u);
  {
    ResultsStore full(dir / "full", m, false, kManifest);
    record_runs(full, m, [](std::size_t, int) { return true; });
  }
  {
    // Shard a: cell 0; shard b: cell 1 run 0 and a copy of cell 0 run 0. Cell 1 runs 1 and 2 are left to resume.
    ResultsStore a(dir / "a", m, false, kManifest);
    record_runs(a, m, [](std::size_t cell, int) { return cell == 0; });
    ResultsStore b(dir / "b", m, false, kManifest);
    record_runs(b, m, [](std::size_t, int run) { return run == 0; });
  }
  EXPECT_EQ(merge_through_store({dir / "a", dir / "b"}, dir / "merged"), 4u);

  // The merged store reads as a store: 4 valid runs, and `noisebench merge` writes the same bytes.
  EXPECT_EQ(ResultsStore::read_runs(dir / "merged").size(), 4u);
  const auto cli = test::noisebench("-q merge '" + (dir / "a").string() + "' '" + (dir / "b").string() + "' --out '" +
                                    (dir / "cli").string() + "'");
  ASSERT_EQ(cli.exit_code, 0) << cli.out;
  for (const StorePart part : {StorePart::runs, StorePart::cells, StorePart::matrix}) {
    EXPECT_EQ(test::read_file(store_path(dir / "cli", part)), test::read_file(store_path(dir / "merged", part)))
        << store_part_name(part);
  }

  {
    ResultsStore resumed(dir / "merged", m, true, json{{"host", "not written: the store keeps its manifest"}});
    EXPECT_TRUE(resumed.notices().empty());
    EXPECT_EQ(resumed.size(), 4u);
    EXPECT_FALSE(resumed.has(1, 1));
    record_runs(resumed, m, [](std::size_t, int) { return true; });
    EXPECT_EQ(resumed.size(), 6u);
  }

  // The same runs, traces and cells as the store written in one go; only the store's parts are there.
  EXPECT_EQ(test::runs_without_timing(dir / "merged"), test::runs_without_timing(dir / "full"));
  const auto runs = ResultsStore::read_runs(dir / "merged", {false, nullptr, true});
  ASSERT_EQ(runs.size(), 6u);
  for (const auto& r : runs) {
    const auto trace = ResultsStore::read_trace(dir / "merged", r);
    ASSERT_TRUE(trace.has_value()) << r.trace;
    EXPECT_EQ(*trace, ResultsStore::read_trace(dir / "full", r).value_or("")) << r.trace;
  }
  EXPECT_EQ(test::read_file(store_path(dir / "merged", StorePart::cells)),
            test::read_file(store_path(dir / "full", StorePart::cells)));
  EXPECT_EQ(ResultsStore::read_document(dir / "merged", StorePart::manifest), kManifest);
  for (const auto& e : fs::directory_iterator(dir / "merged")) {
    EXPECT_TRUE(ResultsStore::is_part(fs::relative(e.path(), dir / "merged"))) << e.path();
  }

  // The reports of both stores are the same, file for file.
  reports::ReportOptions o;
  o.figures.render = false;
  o.threads = 1;
  reports::write_report(dir / "merged", dir / "merged-report", &test::bundled(), o);
  reports::write_report(dir / "full", dir / "full-report", &test::bundled(), o);
  const auto merged_report = files_of(dir / "merged-report"), full_report = files_of(dir / "full-report");
  EXPECT_GT(merged_report.size(), 5u);
  EXPECT_TRUE(merged_report.count("index.html"));
  EXPECT_EQ(merged_report, full_report);
}
