// Comparison tables from hand-made data: sense-aware best, the marker, missing runs, ranks.
#include <noisebench/reports/tables.hpp>

#include <gtest/gtest.h>

using namespace noisebench;
using namespace noisebench::reports;

namespace {

/// Two noise levels x three optimizers on one problem, 6 runs per cell.
ResultsData make_data(Sense sense) {
  ResultsData d;
  d.runs_expected = 6;
  const std::vector<std::string> noises{"none", "gaussian(sigma=1)"};
  const std::vector<std::string> opts{"A", "B", "C"};
  std::size_t index = 0;
  for (const auto& n : noises) {
    for (const auto& o : opts) {
      CellInfo c;
      c.index = index++;
      c.problem = "task";
      c.noise = n;
      c.optimizer = o;
      c.sense = sense;
      c.sense_known = true;
      d.cells.push_back(c);
      for (int r = 0; r < 6; ++r) {
        RunRecord rec;
        rec.cell = c.index;
        rec.run = r;
        // A: 10 + r, B: 100 + r, C: 10.6 + r (close to A).
        rec.value = (o == "A" ? 10.0 : o == "B" ? 100.0 : 10.6) + r;
        if (c.index == 5 && r == 5) {  // one failed run in (gaussian, C)
          rec.status = "failed";
          rec.error = "boom";
        }
        if (c.index == 4 && r == 4) continue;  // one missing run in (gaussian, B)
        d.runs.push_back(rec);
      }
    }
  }
  return d;
}

}  // namespace

TEST(Tables, MinimisationBestAndMarker) {
  const auto tables = build_tables(make_data(Sense::minimize), RowAxis::automatic, 0.05);
  ASSERT_EQ(tables.size(), 1u);
  const auto& t = tables[0];
  EXPECT_EQ(t.row_axis, "noise");
  ASSERT_EQ(t.rows.size(), 2u);
  const auto& row = t.rows[0];
  EXPECT_TRUE(row.cols[0].best);
  EXPECT_FALSE(row.cols[1].best);
  EXPECT_DOUBLE_EQ(row.cols[0].mean, 12.5);
  // B is far worse in every run: exact p = 2 / C(12, 6) = 0.0021645..., Holm over 2 tests.
  EXPECT_TRUE(row.cols[1].significant);
  EXPECT_NEAR(row.cols[1].p, 2.0 / 924.0, 1e-12);
  // C overlaps A: not significant.
  EXPECT_FALSE(row.cols[2].significant);
  EXPECT_GE(row.cols[2].p_holm, row.cols[2].p);
  const std::string md = to_markdown(t);
  EXPECT_NE(md.find("**12.5/1.871**"), std::string::npos) << md;
  EXPECT_NE(md.find("\u2020"), std::string::npos);
}

TEST(Tables, MaximisationFlipsTheBest) {
  const auto t = build_tables(make_data(Sense::maximize), RowAxis::noise, 0.05).at(0);
  EXPECT_TRUE(t.rows[0].cols[1].best);
  EXPECT_TRUE(t.rows[0].cols[0].significant);
  EXPECT_NE(table_note(t).find("highest"), std::string::npos);
}

TEST(Tables, MissingAndFailedRunsAreMarkedNotAveraged) {
  const auto t = build_tables(make_data(Sense::minimize), RowAxis::automatic, 0.05).at(0);
  const auto& row = t.rows[1];
  EXPECT_EQ(row.cols[1].n, 5);  // missing run
  EXPECT_EQ(row.cols[2].n, 5);  // failed run
  EXPECT_EQ(row.cols[2].failed, 1);
  EXPECT_DOUBLE_EQ(row.cols[2].mean, 10.6 + 2.0);  // mean of runs 0..4
  EXPECT_TRUE(t.incomplete);
  EXPECT_NE(to_markdown(t).find("(5/6)"), std::string::npos);
  EXPECT_NE(to_latex(t).find("(5/6)"), std::string::npos);
  EXPECT_NE(to_html(t).find("(5/6)"), std::string::npos);
}

TEST(Tables, RowsByProblemWhenOnlyProblemsVary) {
  ResultsData d = make_data(Sense::minimize);
  for (auto& c : d.cells) {
    if (c.noise != "none") c.problem = "task2";
    c.noise = "none";
  }
  const auto tables = build_tables(d, RowAxis::automatic, 0.05);
  ASSERT_EQ(tables.size(), 1u);
  EXPECT_EQ(tables[0].row_axis, "problem");
  EXPECT_EQ(tables[0].rows.size(), 2u);
}

TEST(Tables, LatexUsesBooktabsAndCsvHasEveryCell) {
  const auto t = build_tables(make_data(Sense::minimize), RowAxis::automatic, 0.05).at(0);
  const std::string tex = to_latex(t);
  for (const char* rule : {"\\toprule", "\\midrule", "\\bottomrule", "\\textbf{12.5/1.871}", "$^\\dagger$"}) {
    EXPECT_NE(tex.find(rule), std::string::npos) << rule;
  }
  const std::string csv = to_csv(t);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);  // header + 6 cells
}

TEST(Ranks, AverageOverCompleteRows) {
  const auto tables = build_tables(make_data(Sense::minimize), RowAxis::automatic, 0.05);
  const RankTable r = build_ranks(tables);
  ASSERT_EQ(r.columns.size(), 3u);
  EXPECT_EQ(r.rows_used, 2);
  EXPECT_DOUBLE_EQ(r.mean_rank[0], 1.0);
  EXPECT_DOUBLE_EQ(r.mean_rank[1], 3.0);
  EXPECT_DOUBLE_EQ(r.mean_rank[2], 2.0);
}
