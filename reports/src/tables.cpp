// Building the comparison and rank tables (see tables.hpp).
#include "text.hpp"

#include <noisebench/error.hpp>
#include <noisebench/suggest.hpp>
#include <noisebench/reports/summary.hpp>
#include <noisebench/reports/tables.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace noisebench::reports {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Labels in order of first appearance.
void push_unique(std::vector<std::string>& v, const std::string& s) {
  if (std::find(v.begin(), v.end(), s) == v.end()) v.push_back(s);
}

std::size_t index_of(const std::vector<std::string>& v, const std::string& s) {
  return static_cast<std::size_t>(std::find(v.begin(), v.end(), s) - v.begin());
}

void fill_cell(const ResultsData& data, const CellInfo& ci, TableCell& tc) {
  tc.present = true;
  tc.cell = ci.index;
  tc.expected = data.runs_expected;
  for (const RunRecord* r : data.runs_of(ci.index)) {
    if (r->status == "ok" && std::isfinite(r->value))
      tc.values.push_back(r->value);
    else
      ++tc.failed;
  }
  tc.n = static_cast<int>(tc.values.size());
  mean_std(tc.values, tc.mean, tc.std);
}

/// Marks the best mean of a row and tests every other cell against it.
void compare_row(TableRow& row, ComparisonTable& t) {
  int best = -1;
  for (std::size_t c = 0; c < row.cols.size(); ++c) {
    const auto& tc = row.cols[c];
    if (tc.n == 0) continue;
    if (best < 0 || better(row.sense, tc.mean, row.cols[best].mean)) best = static_cast<int>(c);
  }
  if (best < 0) return;
  const TableCell& ref = row.cols[best];
  std::vector<std::size_t> tested;
  std::vector<double> p;
  for (std::size_t c = 0; c < row.cols.size(); ++c) {
    auto& tc = row.cols[c];
    if (tc.n == 0) continue;
    if (tc.mean == ref.mean) {
      tc.best = true;  // equal means share the bold
      if (static_cast<int>(c) == best) continue;
    }
    const MannWhitneyResult mw = mann_whitney(ref.values, tc.values);
    tc.p = mw.p;
    tc.tested = true;
    t.methods.insert(mw.method);
    tested.push_back(c);
    p.push_back(mw.p);
  }
  const std::vector<double> adj = holm(p);
  for (std::size_t k = 0; k < tested.size(); ++k) {
    auto& tc = row.cols[tested[k]];
    tc.p_holm = adj[k];
    tc.significant = adj[k] < t.alpha;
  }
}

}  // namespace

RowAxis parse_row_axis(const std::string& s) {
  if (s == "auto") return RowAxis::automatic;
  if (s == "noise") return RowAxis::noise;
  if (s == "problem") return RowAxis::problem;
  throw ConfigError(fmt::format("--rows: must be one of auto, noise, problem, got {}{}", s,
                                did_you_mean(s, {"auto", "noise", "problem"})));
}

std::vector<ComparisonTable> build_tables(const ResultsData& data, RowAxis axis, double alpha) {
  std::vector<std::string> problems, noises, optimizers;
  for (const auto& c : data.cells) {
    push_unique(problems, c.problem);
    push_unique(noises, c.noise);
    push_unique(optimizers, c.optimizer);
  }
  if (axis == RowAxis::automatic) {
    axis = (noises.size() == 1 && problems.size() > 1) ? RowAxis::problem : RowAxis::noise;
  }
  const bool by_noise = axis == RowAxis::noise;
  const auto& groups = by_noise ? problems : noises;
  const auto& rows = by_noise ? noises : problems;

  std::vector<ComparisonTable> out;
  for (const auto& g : groups) {
    ComparisonTable t;
    t.title = g;
    t.id = detail::slug(g);
    t.row_axis = by_noise ? "noise" : "problem";
    t.columns = optimizers;
    t.alpha = alpha;
    for (const auto& rl : rows) {
      TableRow row;
      row.label = rl;
      row.cols.resize(optimizers.size());
      bool any = false;
      for (const auto& ci : data.cells) {
        const std::string& group_label = by_noise ? ci.problem : ci.noise;
        const std::string& row_label = by_noise ? ci.noise : ci.problem;
        if (group_label != g || row_label != rl) continue;
        TableCell& tc = row.cols[index_of(optimizers, ci.optimizer)];
        if (tc.present) continue;  // duplicate labels: the first cell wins
        fill_cell(data, ci, tc);
        if (!any) {
          row.sense = ci.sense;
          row.sense_known = ci.sense_known;
        }
        any = true;
        if (tc.n < tc.expected) t.incomplete = true;
      }
      if (any) t.rows.push_back(std::move(row));
    }
    for (auto& row : t.rows) compare_row(row, t);
    if (!t.rows.empty()) out.push_back(std::move(t));
  }
  // Ids must be unique file names even when two labels slug alike.
  std::map<std::string, int> seen;
  for (auto& t : out) {
    const int k = seen[t.id]++;
    if (k > 0) t.id += fmt::format("_{}", k + 1);
  }
  return out;
}

RankTable build_ranks(const std::vector<ComparisonTable>& tables) {
  RankTable r;
  for (const auto& t : tables) {
    for (const auto& c : t.columns) push_unique(r.columns, c);
  }
  std::vector<double> sum(r.columns.size(), 0.0);
  for (const auto& t : tables) {
    for (const auto& row : t.rows) {
      ++r.rows_total;
      if (t.columns.size() != r.columns.size()) continue;
      bool complete = true;
      std::vector<double> key;
      for (const auto& tc : row.cols) {
        if (tc.n == 0) complete = false;
        key.push_back(row.sense == Sense::minimize ? tc.mean : -tc.mean);
      }
      if (!complete) continue;
      const auto ranks = average_ranks(key);
      for (std::size_t c = 0; c < ranks.size(); ++c) sum[index_of(r.columns, t.columns[c])] += ranks[c];
      ++r.rows_used;
    }
  }
  for (double s : sum) r.mean_rank.push_back(r.rows_used > 0 ? s / r.rows_used : kNaN);
  return r;
}

std::string table_note(const ComparisonTable& t) {
  std::string methods;
  if (t.methods.empty()) {
    methods = "no test was needed";
  } else {
    std::vector<std::string> m;
    if (t.methods.count(MannWhitneyMethod::exact)) {
      m.push_back(fmt::format("exact null distribution (no ties, both samples <= {})", kExactLimit));
    }
    if (t.methods.count(MannWhitneyMethod::normal)) {
      m.push_back("normal approximation with tie correction and continuity correction");
    }
    methods = fmt::format("p-values by the {}", fmt::join(m, " and by the "));
  }
  std::string sense;
  bool all_min = true, all_max = true, unknown = false;
  for (const auto& row : t.rows) {
    all_min = all_min && row.sense == Sense::minimize;
    all_max = all_max && row.sense == Sense::maximize;
    unknown = unknown || !row.sense_known;
  }
  sense = all_min ? "lowest" : all_max ? "highest" : "best (per the row's sense)";
  std::string s = fmt::format(
      "Mean/std of the assessed value over successful runs. Bold: the {} mean of the row. "
      "\u2020: differs from the row's best by a two-sided Mann-Whitney U test, Holm-corrected over the row, "
      "at alpha = {}; {}.",
      sense, t.alpha, methods);
  if (t.incomplete) s += " (n/N): only n of the N runs succeeded; the mean is over those n.";
  if (unknown) s += " The problem's sense could not be read (plugin unavailable): taken as minimised.";
  return s;
}

}  // namespace noisebench::reports
