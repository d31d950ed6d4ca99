// The anytime views written out: ERT tables (per problem: rows targets; per
// noise label: rows problems), fixed-budget tables, runtime ECDF and
// fixed-budget figures (see anytime_report.hpp, docs/reports.md).
#include "anytime_report.hpp"
#include "figure_script.hpp"
#include "text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

namespace fs = std::filesystem;

namespace noisebench::reports::detail {

namespace {

constexpr int kEcdfPoints = 160;

std::string target_text(const ProblemView& p, std::size_t k) {
  return p.delta ? fmt::format("\u0394f = {}", num(p.target_labels[k], 3))
                 : fmt::format("f = {}", num(p.targets[k], 6));
}

std::string ert_text(const ErtEstimate& e) {
  if (e.runs == 0) return "";
  if (e.successes == 0) return fmt::format("\u221e 0/{}", e.runs);
  return fmt::format("{} [{}, {}] {}/{}", num(e.ert, 3), num(e.lo, 3), num(e.hi, 3), e.successes, e.runs);
}

/// The cell of `p` run by optimizer `opt`, or null.
const CellView* cell_of(const AnytimeContent& a, const ProblemView& p, const std::string& opt) {
  for (auto k : p.cells) {
    if (a.cells[k].cell->optimizer == opt) return &a.cells[k];
  }
  return nullptr;
}

void mark_best_ert(TextTable::Row& row, const std::vector<double>& erts) {
  double best = INFINITY;
  for (double e : erts) {
    if (std::isfinite(e)) best = std::min(best, e);
  }
  if (!std::isfinite(best)) return;
  for (std::size_t i = 0; i < erts.size(); ++i) row.cells[i].best = erts[i] == best;
}

const char* kErtNote =
    "ERT: expected running time in evaluations (evaluations of all runs until they hit the target, or to their end, "
    "divided by the runs that hit it); [10 %, 90 %] quantiles of the restart-simulated runtime (1000 draws, fixed "
    "seed); successes/runs. A target counts as hit when the noise-free value of a reported recommendation reaches it. "
    "Bold: the smallest ERT of the row.";

std::string csv_header() { return "problem,noise,target,delta_f,optimizer,cell,runs,successes,ert,ert_q10,ert_q90\n"; }

std::string csv_line(const ProblemView& p, std::size_t k, const CellView& v) {
  const auto& e = v.ert[k];
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", csv_field(p.problem), csv_field(p.noise), full(p.targets[k]),
                     p.delta ? full(p.target_labels[k]) : std::string(), csv_field(v.cell->optimizer), v.cell->index,
                     e.runs, e.successes, full(e.ert), full(e.lo), full(e.hi));
}

TextTable ert_table(const AnytimeContent& a, const ProblemView& p) {
  TextTable t;
  t.id = "ert_" + p.id;
  t.title = "ERT: " + p.title;
  t.head.push_back("target");
  for (const auto& o : a.optimizers) t.head.push_back(o);
  t.note = std::string(kErtNote) +
           (p.delta ? fmt::format(" Targets f_opt {} \u0394f with f_opt = {}.", p.sense == Sense::minimize ? "+" : "-",
                                  num(*p.optimum, 10))
                    : std::string(" Absolute targets.")) +
           (p.proxy ? " Proxy: believed value of the recommendation (no noise-free value)." : "");
  t.csv = csv_header();
  for (std::size_t k = 0; k < p.targets.size(); ++k) {
    TextTable::Row row{target_text(p, k), {}};
    std::vector<double> erts;
    for (const auto& o : a.optimizers) {
      const CellView* v = cell_of(a, p, o);
      row.cells.push_back({v ? ert_text(v->ert[k]) : std::string(), false});
      erts.push_back(v ? v->ert[k].ert : INFINITY);
      if (v) t.csv += csv_line(p, k, *v);
    }
    mark_best_ert(row, erts);
    t.rows.push_back(std::move(row));
  }
  return t;
}

TextTable ert_overview(const AnytimeContent& a, const std::string& noise, bool several_noises) {
  TextTable t;
  t.id = several_noises ? "ert_overview_" + slug(noise) : "ert_overview";
  t.title = several_noises ? "ERT overview: " + noise : "ERT overview";
  t.head.push_back("problem, target");
  for (const auto& o : a.optimizers) t.head.push_back(o);
  t.note = std::string(kErtNote) +
           " Rows: each problem at the delta-f targets nearest to 10^1, 10^-1, ..., 10^-7 "
           "(or at most five of its absolute targets); every target is in the problem's own table.";
  t.csv = csv_header();
  for (const auto& p : a.problems) {
    if (p.noise != noise) continue;
    for (const std::size_t k : headline_target_indices(p)) {
      TextTable::Row row{p.problem + ", " + target_text(p, k), {}};
      std::vector<double> erts;
      for (const auto& o : a.optimizers) {
        const CellView* v = cell_of(a, p, o);
        row.cells.push_back({v ? ert_text(v->ert[k]) : std::string(), false});
        erts.push_back(v ? v->ert[k].ert : INFINITY);
        if (v) t.csv += csv_line(p, k, *v);
      }
      mark_best_ert(row, erts);
      t.rows.push_back(std::move(row));
    }
  }
  return t;
}

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

std::int64_t largest_budget(const AnytimeContent& a, const Group& g) {
  std::int64_t m = 1;
  for (auto pk : g.problems) {
    for (auto ck : a.problems[pk].cells) {
      m = std::max(m, a.cells[ck].cell->budget);
      for (const auto& c : a.cells[ck].curves) m = std::max(m, c.total);
    }
  }
  return m;
}

std::vector<std::int64_t> budgets_of(const AnytimeContent& a, const Group& g) {
  if (!a.options.budgets.empty()) return a.options.budgets;
  const std::int64_t top = largest_budget(a, g);
  std::vector<std::int64_t> b;
  for (std::int64_t x = 10; x < top; x *= 10) b.push_back(x);
  b.push_back(top);
  return b;
}

/// Fixed-budget values of one optimizer over a group at budget B: raw
/// best-so-far values (one problem) or their distance to f_opt (pooled).
std::vector<double> values_at(const AnytimeContent& a, const Group& g, const std::string& opt, std::int64_t budget) {
  std::vector<double> out;
  for (auto pk : g.problems) {
    const ProblemView& p = a.problems[pk];
    const CellView* v = cell_of(a, p, opt);
    if (!v) continue;
    for (const auto& c : v->curves) {
      if (!c.ok) continue;
      double y = value_at(c, budget);
      if (std::isnan(y)) continue;
      if (g.pooled_precision) y = std::max(0.0, p.sense == Sense::minimize ? y - *p.optimum : *p.optimum - y);
      out.push_back(y);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool group_maximises(const AnytimeContent& a, const Group& g) {
  return !g.pooled_precision && a.problems[g.problems.front()].sense == Sense::maximize;
}

std::string fixed_budget_quantity(const AnytimeContent& a, const Group& g) {
  if (g.pooled_precision) return "f - f_opt of the best-so-far recommendation";
  return a.problems[g.problems.front()].proxy ? "best-so-far believed value of the recommendation (proxy)"
                                              : "best-so-far noise-free value of the recommendation";
}

TextTable fixed_budget_table(const AnytimeContent& a, const Group& g) {
  TextTable t;
  t.id = "fixed_budget_" + g.id;
  t.title = "Fixed budget: " + g.title;
  t.head.push_back("evaluations");
  for (const auto& o : a.optimizers) t.head.push_back(o);
  t.note = "Median [25 %, 75 %] of the " + fixed_budget_quantity(a, g) +
           " after the given evaluations, over the successful runs" +
           std::string(g.problems.size() > 1 ? " of every problem of the group" : "") +
           "; a run that stopped earlier keeps its last value. Bold: the best median.";
  t.csv = "group,evaluations,optimizer,n,median,q25,q75\n";
  const bool maxi = group_maximises(a, g);
  for (const auto b : budgets_of(a, g)) {
    TextTable::Row row{fmt::format("{}", b), {}};
    std::vector<double> meds;
    for (const auto& o : a.optimizers) {
      const auto v = values_at(a, g, o, b);
      const double med = quantile(v, 0.5), q1 = quantile(v, 0.25), q3 = quantile(v, 0.75);
      row.cells.push_back(
          {v.empty() ? std::string() : fmt::format("{} [{}, {}]", num(med, 3), num(q1, 3), num(q3, 3)), false});
      meds.push_back(med);
      if (!v.empty()) {
        t.csv += fmt::format("{},{},{},{},{},{},{}\n", csv_field(g.id), b, csv_field(o), v.size(), full(med), full(q1),
                             full(q3));
      }
    }
    double best = NAN;
    for (double m : meds) {
      if (!std::isnan(m) && (std::isnan(best) || (maxi ? m > best : m < best))) best = m;
    }
    for (std::size_t i = 0; i < meds.size(); ++i) row.cells[i].best = !std::isnan(best) && meds[i] == best;
    t.rows.push_back(std::move(row));
  }
  return t;
}

bool divide_by_dimension(const AnytimeContent& a, const Group& g) {
  for (auto k : g.problems) {
    if (a.problems[k].dimension <= 0) return false;
  }
  return true;
}

/// Runtimes (evaluations, divided by dimension when known) of every (run,
/// target) pair of optimizer `opt` over the group; infinite when not hit.
std::vector<double> runtimes(const AnytimeContent& a, const Group& g, const std::string& opt, bool per_dim) {
  std::vector<double> out;
  for (auto pk : g.problems) {
    const ProblemView& p = a.problems[pk];
    const CellView* v = cell_of(a, p, opt);
    if (!v) continue;
    const double d = per_dim ? p.dimension : 1.0;
    for (const auto& c : v->curves) {
      for (double target : p.targets) {
        const auto h = hitting_time(c, target, p.sense);
        out.push_back(h ? static_cast<double>(*h) / d : INFINITY);
      }
    }
  }
  return out;
}

/// The best-of-all reference: for every problem and target, the runs of the
/// optimizer with the smallest ERT there.
std::vector<double> best_of_all(const AnytimeContent& a, const Group& g, bool per_dim) {
  std::vector<double> out;
  for (auto pk : g.problems) {
    const ProblemView& p = a.problems[pk];
    if (p.cells.empty()) continue;
    const double d = per_dim ? p.dimension : 1.0;
    for (std::size_t k = 0; k < p.targets.size(); ++k) {
      const CellView* best = &a.cells[p.cells.front()];
      for (auto ck : p.cells) {
        if (a.cells[ck].ert[k].ert < best->ert[k].ert) best = &a.cells[ck];
      }
      for (const auto& c : best->curves) {
        const auto h = hitting_time(c, p.targets[k], p.sense);
        out.push_back(h ? static_cast<double>(*h) / d : INFINITY);
      }
    }
  }
  return out;
}

Figure ecdf_figure(const AnytimeContent& a, const Group& g, const fs::path& dir, const FigureOptions& o,
                   const std::string& png, bool& any) {
  const bool per_dim = divide_by_dimension(a, g);
  std::vector<std::pair<std::string, std::vector<double>>> curves;
  for (const auto& opt : a.optimizers) {
    auto r = runtimes(a, g, opt, per_dim);
    if (!r.empty()) curves.emplace_back(opt, std::move(r));
  }
  // The reference goes first so that it is drawn under the optimizers' curves.
  if (curves.size() > 1) curves.insert(curves.begin(), {"best of all", best_of_all(a, g, per_dim)});
  double lo = INFINITY, hi = 0;
  for (const auto& [name, r] : curves) {
    for (double x : r) {
      if (std::isfinite(x)) lo = std::min(lo, x);
    }
  }
  // The x range ends at the largest budget (per dimension: of the smallest dimension).
  hi = static_cast<double>(largest_budget(a, g));
  if (per_dim) {
    double smallest_dim = INFINITY;
    for (auto pk : g.problems) smallest_dim = std::min(smallest_dim, static_cast<double>(a.problems[pk].dimension));
    hi /= smallest_dim;
  }
  if (!std::isfinite(lo)) lo = std::min(1.0, hi);
  lo = std::min(lo, hi);
  const auto grid = log_grid(std::max(lo * 0.9, 1e-12), hi, kEcdfPoints);

  PlotSpec spec;
  spec.id = "ecdf_" + g.id;
  spec.title = "runtime ECDF: " + g.title;
  spec.xlabel = per_dim ? "evaluations / dimension" : "evaluations";
  spec.ylabel = "fraction of (run, target) pairs reached";
  spec.setup = {"set logscale x", "set format x '%g'", "set yrange [0:1.02]", "set key outside right top"};
  std::string text = fmt::format("# {}\n# columns: {} fraction; one block per optimizer\n", spec.title,
                                 per_dim ? "evaluations/dimension" : "evaluations");
  int block = 0;
  for (const auto& [name, r] : curves) {
    text += fmt::format("{}# optimizer: {} ({} pairs)\n", block > 0 ? "\n\n" : "", name, r.size());
    for (const auto& pt : ecdf(r, grid)) text += fmt::format("{} {}\n", full(pt.x), full(pt.fraction));
    const bool ref = name == "best of all";
    spec.clauses.push_back(
        fmt::format("DATA index {} using 1:2 with steps lw {} {} title {}", block, ref ? 7 : 2,
                    ref ? std::string("lc rgb '#d0d0d0'") : fmt::format("lc {}", block + (curves.size() > 1 ? 0 : 1)),
                    gp_quote(name)));
    ++block;
  }
  any = block > 0;
  Figure f = write_plot(dir, spec, text, o, png);
  f.kind = "ecdf";
  std::size_t targets = 0;
  for (auto pk : g.problems) targets += a.problems[pk].targets.size();
  f.caption = fmt::format(
      "Fraction of (run, target) pairs whose target the noise-free value of a recommendation reached within the "
      "evaluations on the x axis{}, over {} problem{} and {} targets, failed runs counted as never reaching; one "
      "curve per optimizer{}.",
      per_dim ? " (divided by the problem's dimension)" : "", g.problems.size(), g.problems.size() == 1 ? "" : "s",
      targets,
      curves.size() > 1
          ? "; wide grey: best of all (per problem and target, the runs of the optimizer with the smallest ERT there)"
          : "");
  return f;
}

Figure fixed_budget_figure(const AnytimeContent& a, const Group& g, const fs::path& dir, const FigureOptions& o,
                           const std::string& png, bool& any) {
  PlotSpec spec;
  spec.id = "fixed_budget_" + g.id;
  spec.title = "fixed budget: " + g.title;
  spec.xlabel = "evaluations";
  spec.ylabel = fixed_budget_quantity(a, g);
  spec.setup = {"set logscale x", "set format x '%g'", "set key outside right top",
                "set offsets graph 0.03, graph 0.03, 0, 0"};
  std::string text =
      fmt::format("# {}\n# columns: evaluations median q25 q75 n; one block per optimizer\n", spec.title);
  const auto budgets = budgets_of(a, g);
  std::vector<double> all;
  int block = 0;
  for (std::size_t i = 0; i < a.optimizers.size(); ++i) {
    std::string body;
    for (const auto b : budgets) {
      const auto v = values_at(a, g, a.optimizers[i], b);
      if (v.empty()) continue;
      const double med = quantile(v, 0.5), q1 = quantile(v, 0.25), q3 = quantile(v, 0.75);
      all.insert(all.end(), {med, q1, q3});
      body += fmt::format("{} {} {} {} {}\n", b, full(med), full(q1), full(q3), v.size());
    }
    if (body.empty()) continue;
    text += fmt::format("{}# optimizer: {}\n", block > 0 ? "\n\n" : "", a.optimizers[i]) + body;
    spec.clauses.push_back(fmt::format("DATA index {} using 1:2:3:4 with yerrorlines lw 2 pt 7 lc {} title {}", block,
                                       block + 1, gp_quote(a.optimizers[i])));
    ++block;
  }
  any = block > 0;
  spec.logy = spans_decades(all);
  Figure f = write_plot(dir, spec, text, o, png);
  f.kind = "fixed_budget";
  f.caption = fmt::format(
      "Median (points) and interquartile range (bars) of the {} after the given evaluations, over "
      "the successful runs{}{}.",
      fixed_budget_quantity(a, g), g.problems.size() > 1 ? " of every problem of the group" : "",
      spec.logy ? "; log scale" : "");
  return f;
}

std::string row_cells(const TextTable::Row& r, const std::function<std::string(const TextTable::Cell&)>& f,
                      const char* sep) {
  std::string s;
  for (const auto& c : r.cells) s += sep + f(c);
  return s;
}

}  // namespace

std::string to_markdown(const TextTable& t) {
  std::string s = "|";
  for (const auto& h : t.head) s += " " + md_escape(h) + " |";
  s += "\n|";
  for (std::size_t i = 0; i < t.head.size(); ++i) s += i == 0 ? "---|" : "---:|";
  s += "\n";
  for (const auto& r : t.rows) {
    s += "| " + md_escape(r.label) + " |";
    for (const auto& c : r.cells) {
      s += ' ';
      if (c.best && !c.text.empty()) s += "**";
      s += md_escape(c.text);
      if (c.best && !c.text.empty()) s += "**";
      s += " |";
    }
    s += "\n";
  }
  return s + "\n" + t.note + "\n";
}

std::string to_latex(const TextTable& t) {
  std::string s = "% requires \\usepackage{booktabs}\n\\begin{table}[htbp]\n\\centering\n";
  s += fmt::format("\\caption{{{}}}\n", latex_escape(t.title));
  s += "\\begin{tabular}{l" + std::string(t.head.size() - 1, 'r') + "}\n\\toprule\n";
  for (std::size_t i = 0; i < t.head.size(); ++i) s += (i ? " & " : "") + latex_escape(t.head[i]);
  s += " \\\\\n\\midrule\n";
  auto tex = [](std::string x) {
    x = latex_escape(x);
    for (const auto& [from, to] :
         std::vector<std::pair<std::string, std::string>>{{"\u221e", "$\\infty$"}, {"\u0394", "$\\Delta$"}}) {
      for (std::size_t pos; (pos = x.find(from)) != std::string::npos;) x.replace(pos, from.size(), to);
    }
    return x;
  };
  for (const auto& r : t.rows) {
    s += tex(r.label);
    for (const auto& c : r.cells)
      s += " & " + (c.best && !c.text.empty() ? "\\textbf{" + tex(c.text) + "}" : tex(c.text));
    s += " \\\\\n";
  }
  return s + "\\bottomrule\n\\end{tabular}\n\\par\\smallskip{\\footnotesize " + tex(t.note) + "}\n\\end{table}\n";
}

std::string to_html(const TextTable& t) {
  std::string s = "<table>\n<thead><tr>";
  for (const auto& h : t.head) s += "<th>" + html_escape(h) + "</th>";
  s += "</tr></thead>\n<tbody>\n";
  for (const auto& r : t.rows) {
    s += "<tr><th>" + html_escape(r.label) + "</th>" +
         row_cells(
             r,
             [](const TextTable::Cell& c) {
               const std::string x = html_escape(c.text);
               return "<td>" + (c.best && !x.empty() ? "<strong>" + x + "</strong>" : x) + "</td>";
             },
             "") +
         "</tr>\n";
  }
  return s + "</tbody>\n</table>\n<p class=\"note\">" + html_escape(t.note) + "</p>\n";
}

void write_anytime(AnytimeContent& a, const fs::path& report_dir, const FigureOptions& o, const std::string& png) {
  std::vector<std::string> noises;
  for (const auto& p : a.problems) {
    if (std::find(noises.begin(), noises.end(), p.noise) == noises.end()) noises.push_back(p.noise);
  }
  for (const auto& n : noises) a.tables.push_back(ert_overview(a, n, noises.size() > 1));
  for (const auto& p : a.problems) a.tables.push_back(ert_table(a, p));
  std::vector<std::string> skipped;
  for (const auto& g : a.groups) {
    if (g.problems.size() > 1 && !g.pooled_precision) {
      skipped.push_back(g.title);
      continue;
    }
    a.tables.push_back(fixed_budget_table(a, g));
  }
  if (!skipped.empty()) {
    a.notes.push_back(
        fmt::format("fixed-budget views of groups whose problems have no known optimum are left out "
                    "(values of different problems do not pool): {}",
                    fmt::join(skipped, ", ")));
  }
  for (const auto& t : a.tables) {
    write_file_atomically(report_dir / "tables" / (t.id + ".md"), "## " + t.title + "\n\n" + to_markdown(t));
    write_file_atomically(report_dir / "tables" / (t.id + ".tex"), to_latex(t));
    write_file_atomically(report_dir / "tables" / (t.id + ".csv"), t.csv);
  }
  for (const auto& g : a.groups) {
    bool any = false;
    Figure f = ecdf_figure(a, g, report_dir, o, png, any);
    if (any) a.figures.push_back(std::move(f));
  }
  for (const auto& g : a.groups) {
    if (g.problems.size() > 1 && !g.pooled_precision) continue;
    bool any = false;
    Figure f = fixed_budget_figure(a, g, report_dir, o, png, any);
    if (any) a.figures.push_back(std::move(f));
  }
}

}  // namespace noisebench::reports::detail
