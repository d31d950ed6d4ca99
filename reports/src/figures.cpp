// The report's figures: data, scripts and rendering (see figures.hpp).
#include "figure_script.hpp"
#include "text.hpp"

#include <noisebench/reports/figures.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <atomic>
#include <map>
#include <string>
#include <string_view>
#include <thread>

namespace fs = std::filesystem;

namespace noisebench::reports {

namespace {

using detail::full;
using detail::gp_quote;
using detail::PlotSpec;

constexpr std::size_t kMaxGridPoints = 200;

/// Quantile q of sorted values, linear interpolation between order statistics.
double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

/// The cells of one (problem, noise) pair, in optimizer order.
struct Pair {
  std::string problem, noise;
  std::string id;  ///< file-name-safe and unique
  std::vector<const CellInfo*> cells;
};

std::vector<Pair> pairs_of(const ResultsData& data) {
  std::vector<Pair> out;
  for (const auto& c : data.cells) {
    auto it = std::find_if(out.begin(), out.end(),
                           [&](const Pair& p) { return p.problem == c.problem && p.noise == c.noise; });
    if (it == out.end()) {
      out.push_back({c.problem, c.noise, {}, {}});
      it = out.end() - 1;
    }
    it->cells.push_back(&c);
  }
  std::map<std::string, int> seen;
  for (auto& p : out) {
    p.id = detail::slug(p.problem + "_" + p.noise);
    if (const int k = seen[p.id]++; k > 0) p.id += fmt::format("_{}", k + 1);
  }
  return out;
}

using Traces = std::vector<std::vector<TracePoint>>;

Traces ok_traces(const ResultsData& data, const CellInfo& c) {
  Traces out;
  for (const RunRecord* r : data.runs_of(c.index)) {
    if (r->status != "ok") continue;
    auto t = data.trace(*r);
    if (!t.empty()) out.push_back(std::move(t));
  }
  return out;
}

/// Median and quartiles over runs of a step function of evaluations.
std::string convergence_block(const Traces& traces, bool use_true, std::vector<double>& all) {
  std::vector<std::int64_t> grid;
  for (const auto& t : traces) {
    for (const auto& p : t) grid.push_back(p.evaluations);
  }
  std::sort(grid.begin(), grid.end());
  grid.erase(std::unique(grid.begin(), grid.end()), grid.end());
  if (grid.size() > kMaxGridPoints) {
    std::vector<std::int64_t> thin;
    for (std::size_t k = 0; k < kMaxGridPoints; ++k) thin.push_back(grid[k * (grid.size() - 1) / (kMaxGridPoints - 1)]);
    grid = std::move(thin);
  }
  std::string s;
  std::vector<double> at;
  for (const std::int64_t e : grid) {
    at.clear();
    for (const auto& t : traces) {
      // The recommendation at e: the last trace row at or before e.
      const auto it = std::upper_bound(t.begin(), t.end(), e,
                                       [](std::int64_t v, const TracePoint& p) { return v < p.evaluations; });
      if (it == t.begin()) continue;
      const double y = use_true ? std::prev(it)->true_value : std::prev(it)->believed;
      if (std::isfinite(y)) at.push_back(y);
    }
    if (at.empty()) continue;
    std::sort(at.begin(), at.end());
    const double med = quantile(at, 0.5), q1 = quantile(at, 0.25), q3 = quantile(at, 0.75);
    all.insert(all.end(), {med, q1, q3});
    s += fmt::format("{} {} {} {} {}\n", e, full(med), full(q1), full(q3), at.size());
  }
  return s;
}

std::string pair_title(const Pair& p) { return p.noise == "none" ? p.problem : p.problem + " / " + p.noise; }

void convergence(const std::vector<Traces>& per_cell, const Pair& pair, const fs::path& dir, const FigureOptions& o,
                 const std::string& png, std::vector<Figure>& out) {
  bool any_true = false;
  for (std::size_t k = 0; k < pair.cells.size(); ++k) {
    for (const auto& t : per_cell[k]) {
      for (const auto& p : t) any_true = any_true || std::isfinite(p.true_value);
    }
  }
  PlotSpec spec;
  spec.id = "convergence_" + pair.id;
  spec.title = "convergence: " + pair_title(pair);
  spec.xlabel = "evaluations";
  spec.ylabel = any_true ? "noise-free value of the recommendation" : "believed value of the recommendation";
  std::string text =
      fmt::format("# {}\n# columns: evaluations median q25 q75 runs; one block per optimizer\n", spec.title);
  std::vector<double> all;
  int block = 0;
  for (std::size_t k = 0; k < pair.cells.size(); ++k) {
    const std::string body = convergence_block(per_cell[k], any_true, all);
    if (body.empty()) continue;
    text += fmt::format("\n\n# optimizer: {}\n", pair.cells[k]->optimizer) + body;
    const int lc = block + 1;
    spec.clauses.push_back(fmt::format(
        "DATA index {} using 1:3:4 with filledcurves fillstyle transparent solid 0.2 noborder lc {} notitle", block,
        lc));
    spec.clauses.push_back(fmt::format("DATA index {} using 1:2 with lines lw 2 lc {} title {}", block, lc,
                                       gp_quote(pair.cells[k]->optimizer)));
    ++block;
  }
  if (block == 0) return;
  // Blocks are separated by two blank lines; drop the ones before the first.
  text.replace(text.find("\n\n# optimizer"), 2, "");
  spec.logy = detail::spans_decades(all);
  Figure f = detail::write_plot(dir, spec, text, o, png);
  f.kind = "convergence";
  f.caption =
      fmt::format("{} against evaluations: median (line) and interquartile range (band) over the successful runs{}.",
                  any_true ? "Noise-free value of the recommendation"
                           : "Believed value of the recommendation (no noise-free value)",
                  spec.logy ? "; log scale" : "");
  out.push_back(std::move(f));
}

void population(const std::vector<Traces>& per_cell, const Pair& pair, const fs::path& dir, const FigureOptions& o,
                const std::string& png, std::vector<Figure>& out) {
  PlotSpec spec;
  spec.id = "population_" + pair.id;
  spec.title = "mean population performance: " + pair_title(pair);
  spec.xlabel = "iteration";
  spec.ylabel = "mean believed value of the population";
  std::string text = fmt::format("# {}\n# columns: iteration mean std runs; one block per optimizer\n", spec.title);
  std::vector<double> all;
  int block = 0;
  for (std::size_t k = 0; k < pair.cells.size(); ++k) {
    const CellInfo* c = pair.cells[k];
    std::map<std::int64_t, std::vector<double>> by_iteration;
    for (const auto& t : per_cell[k]) {
      // A trace's iterations increase: the entry after the last one used is
      // where the next one usually is.
      auto at = by_iteration.begin();
      for (const auto& p : t) {
        if (!std::isfinite(p.population_mean)) continue;
        at = by_iteration.try_emplace(at, p.iteration);
        at->second.push_back(p.population_mean);
        ++at;
      }
    }
    if (by_iteration.empty()) continue;
    text += fmt::format("{}# optimizer: {}\n", block > 0 ? "\n\n" : "", c->optimizer);
    for (const auto& [it, v] : by_iteration) {
      double sum = 0, ss = 0;
      for (double x : v) sum += x;
      const double mean = sum / static_cast<double>(v.size());
      for (double x : v) ss += (x - mean) * (x - mean);
      const double sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
      all.push_back(mean);
      text += fmt::format("{} {} {} {}\n", it, full(mean), full(sd), v.size());
    }
    spec.clauses.push_back(fmt::format("DATA index {} using 1:2 with lines lw 2 lc {} title {}", block, block + 1,
                                       gp_quote(c->optimizer)));
    ++block;
  }
  if (block == 0) return;
  spec.logy = detail::spans_decades(all);
  Figure f = detail::write_plot(dir, spec, text, o, png);
  f.kind = "population";
  f.caption = "Mean over the successful runs of the population's mean believed value, per iteration.";
  out.push_back(std::move(f));
}

void final_bars(const ComparisonTable& t, const fs::path& dir, const FigureOptions& o, const std::string& png,
                std::vector<Figure>& out) {
  PlotSpec spec;
  spec.id = "final_" + t.id;
  spec.title = "final performance: " + t.title;
  spec.xlabel = t.row_axis;
  spec.ylabel = "assessed value (mean +/- 1 s.d.)";
  std::string text = fmt::format("# {}\n# columns: {} then mean std per optimizer:", spec.title, t.row_axis);
  for (const auto& c : t.columns) text += " [" + c + "]";
  text += "\n";
  std::vector<double> all;
  bool below_zero = false;  // a mean, or a bar's lower end, at or below 0
  bool negative = false;    // a mean below 0
  for (const auto& row : t.rows) {
    std::string label = row.label;
    std::replace(label.begin(), label.end(), '"', '\'');
    text += "\"" + label + "\"";
    for (const auto& c : row.cols) {
      text += c.n > 0 ? fmt::format(" {} {}", full(c.mean), full(c.std)) : std::string(" nan nan");
      if (c.n > 0) {
        all.push_back(c.mean);
        all.push_back(c.mean + c.std);
        below_zero = below_zero || !(c.mean - c.std > 0);
        negative = negative || c.mean < 0;
      }
    }
    text += "\n";
  }
  if (all.empty()) return;
  spec.setup = {"set style data histograms",          "set style histogram errorbars gap 2 lw 1",
                "set style fill solid 0.6 border -1", "set boxwidth 0.9",
                "set xtics rotate by -30 left",       "set grid noxtics ytics"};
  for (std::size_t k = 0; k < t.columns.size(); ++k) {
    const std::size_t col = 2 + 2 * k;
    spec.clauses.push_back(
        fmt::format("DATA using {}:{}{} title {}", col, col + 1, k == 0 ? ":xtic(1)" : "", gp_quote(t.columns[k])));
  }
  spec.logy = detail::spans_decades(all);
  // Bars start at 0 on a linear axis, so that their heights compare.
  if (!spec.logy && !negative) spec.setup.emplace_back("set yrange [0:*]");
  Figure f = detail::write_plot(dir, spec, text, o, png);
  f.kind = "final";
  f.caption = "Mean assessed value per algorithm with error bars of one standard deviation either side";
  f.caption += spec.logy && below_zero ? "; log scale: a lower bar that would reach zero or below leaves the axis."
               : spec.logy             ? "; log scale."
                                       : ".";
  out.push_back(std::move(f));
}

void trajectory(const Trajectory& tr, std::size_t k, const fs::path& dir, const FigureOptions& o,
                const std::string& png, std::vector<Figure>& out) {
  PlotSpec spec;
  spec.id = fmt::format("trajectory_{:03}_{}", k, detail::slug(tr.file.stem().string()));
  std::string name = tr.file.stem().string();  // "x" of x.trajectory.json
  if (name.ends_with(".trajectory")) name.resize(name.size() - std::string_view(".trajectory").size());
  spec.title = "trajectories: " + name;
  spec.xlabel = tr.metres ? "x (m)" : "x";
  spec.ylabel = tr.metres ? "y (m)" : "y";
  spec.setup = {"set size ratio -1", "set key outside right top"};
  std::string text = "# " + spec.title + "\n# blocks: arena (closed), obstacles, one per robot; columns: x y\n";
  int block = 0;
  auto add_block = [&](const std::vector<std::pair<double, double>>& pts, bool close) {
    text += block > 0 ? "\n\n" : "";
    for (const auto& [x, y] : pts) text += full(x) + " " + full(y) + "\n";
    if (close && !pts.empty()) text += full(pts.front().first) + " " + full(pts.front().second) + "\n";
    return block++;
  };
  if (!tr.arena.empty()) {
    spec.clauses.push_back(
        fmt::format("DATA index {} using 1:2 with lines lw 2 lc rgb 'black' title 'arena'", add_block(tr.arena, true)));
  }
  for (std::size_t i = 0; i < tr.obstacles.size(); ++i) {
    spec.clauses.push_back(fmt::format("DATA index {} using 1:2 with filledcurves closed fc rgb 'gray' {}",
                                       add_block(tr.obstacles[i], true), i == 0 ? "title 'obstacles'" : "notitle"));
  }
  for (std::size_t i = 0; i < tr.robots.size(); ++i) {
    const int b = add_block(tr.robots[i], false);
    const std::string role = i < tr.roles.size() && !tr.roles[i].empty() ? " (" + tr.roles[i] + ")" : std::string();
    spec.clauses.push_back(fmt::format("DATA index {} using 1:2 with lines lw 1.5 lc {} title {}", b, i + 1,
                                       gp_quote(fmt::format("robot {}{}", i + 1, role))));
    spec.clauses.push_back(
        fmt::format("DATA index {} every ::0::0 using 1:2 with points pt 7 ps 1 lc {} notitle", b, i + 1));
    if (tr.robots[i].size() > 1) {
      spec.clauses.push_back(fmt::format("DATA index {} every ::{}::{} using 1:2 with points pt 2 ps 1.5 lc {} notitle",
                                         b, tr.robots[i].size() - 1, tr.robots[i].size() - 1, i + 1));
    }
  }
  Figure f = detail::write_plot(dir, spec, text, o, png);
  f.kind = "trajectory";
  f.caption = "Robot paths (dot: start, cross: end) in the arena, from " + tr.file.string() + ".";
  for (std::size_t i = 0; i < tr.robots.size() && i < tr.motion.size(); ++i) {
    const Motion& m = tr.motion[i];
    const std::string role = i < tr.roles.size() && !tr.roles[i].empty() ? " (" + tr.roles[i] + ")" : std::string();
    f.caption += fmt::format(" Robot {}{}: path {:.2f}{}", i + 1, role, m.path, tr.metres ? " m" : "");
    if (m.forward_steps >= 0) {
      f.caption += fmt::format(", {} steps forward and {} backward, {} reversal{}", m.forward_steps, m.backward_steps,
                               m.reversals, m.reversals == 1 ? "" : "s");
    }
    if (m.turn >= 0) f.caption += fmt::format(", turned {:.1f} rad", m.turn);
    f.caption += ".";
  }
  out.push_back(std::move(f));
}

bool non_empty(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && fs::file_size(p, ec) > 0;
}

}  // namespace

namespace detail {

std::string png_terminal(const FigureOptions& o) {
  if (!o.png_terminal.empty()) return o.png_terminal;
  return !o.render || gnuplot_has_pngcairo(o.gnuplot) ? "pngcairo" : "png";
}

unsigned gnuplot_processes(const FigureOptions& o) {
  if (o.processes > 0) return o.processes;
  return std::max(1u, std::thread::hardware_concurrency());
}

void render_figures(std::vector<Figure>& figs, const fs::path& dir, const FigureOptions& o,
                    std::vector<std::string>& notes) {
  if (figs.empty()) return;
  // Images of an earlier report must not pass for new ones.
  for (const auto& f : figs) {
    std::error_code ec;
    fs::remove(dir / f.svg, ec);
    fs::remove(dir / f.png, ec);
  }
  // The scripts in batches, one gnuplot process per batch (starting gnuplot
  // costs about as much as a small figure), taken from a shared queue by
  // `procs` threads so that a batch of slow figures does not hold the others
  // up: about four batches per process. Every script starts with `reset` and
  // names its own output files, so which process draws a figure, and after
  // which other figures, does not change a byte of it.
  const std::size_t procs = std::clamp<std::size_t>(gnuplot_processes(o), 1, figs.size());
  const std::size_t per_batch = procs == 1 ? figs.size() : std::max<std::size_t>(1, figs.size() / (4 * procs));
  std::vector<std::vector<std::string>> batches;
  for (std::size_t k = 0; k < figs.size(); ++k) {
    if (k % per_batch == 0) batches.emplace_back();
    batches.back().push_back(figs[k].script.filename().string());
  }
  std::vector<int> rcs(batches.size(), 0);
  std::vector<std::string> errors(batches.size());
  for_each_index(static_cast<unsigned>(procs), batches.size(),
                 [&](std::size_t b) { rcs[b] = run_gnuplot(o.gnuplot, dir / "figures", batches[b], errors[b]); });
  for (int rc : rcs) {
    if (rc == 127 || rc == 126) {
      notes.push_back(
          fmt::format("figures not rendered: {} could not be run; data and scripts are in figures/", o.gnuplot));
      return;
    }
  }
  for (auto& f : figs) {
    f.rendered = non_empty(dir / f.svg) && non_empty(dir / f.png);
    if (f.rendered) continue;
    // One script stopped its batch: run the rest one by one to learn which fail.
    std::string e;
    run_gnuplot(o.gnuplot, dir / "figures", {f.script.filename().string()}, e);
    f.rendered = non_empty(dir / f.svg) && non_empty(dir / f.png);
    if (!f.rendered) {
      f.error = e.empty() ? "gnuplot wrote no image" : e;
      notes.push_back(fmt::format("figure {} not rendered: {}", f.id, f.error));
    }
  }
}

}  // namespace detail

std::vector<Figure> write_figures(const ResultsData& data, const std::vector<ComparisonTable>& tables,
                                  const fs::path& report_dir, const FigureOptions& options,
                                  std::vector<std::string>& notes) {
  const std::string png = detail::png_terminal(options);
  std::vector<Figure> figs;
  const auto pairs = pairs_of(data);
  // Each pair's traces are read once for both kinds; pairs are done on
  // `processes` threads (distinct files), their figures kept in pair order.
  std::vector<std::vector<Figure>> conv(pairs.size()), pop(pairs.size());
  detail::for_each_index(detail::gnuplot_processes(options), pairs.size(), [&](std::size_t k) {
    std::vector<Traces> per_cell;
    for (const CellInfo* c : pairs[k].cells) per_cell.push_back(ok_traces(data, *c));
    convergence(per_cell, pairs[k], report_dir, options, png, conv[k]);
    population(per_cell, pairs[k], report_dir, options, png, pop[k]);
  });
  for (auto& v : conv) figs.insert(figs.end(), v.begin(), v.end());
  for (auto& v : pop) figs.insert(figs.end(), v.begin(), v.end());
  for (const auto& t : tables) final_bars(t, report_dir, options, png, figs);
  for (std::size_t k = 0; k < data.trajectories.size(); ++k) {
    trajectory(data.trajectories[k], k, report_dir, options, png, figs);
  }
  if (options.render) detail::render_figures(figs, report_dir, options, notes);
  return figs;
}

}  // namespace noisebench::reports
