// Gathering the anytime views: problems and their targets, every run's curve
// (each trace read once), ERT per cell and target, and the problem groups.
#include "anytime_report.hpp"
#include "text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <set>
#include <thread>

namespace noisebench::reports::detail {

namespace {

/// SplitMix64: one well-mixed seed per (cell, target) from a fixed constant.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

constexpr std::uint64_t kBootstrapSeed = 0x6e6f697365ULL;  // fixed: reports of one store agree

/// Delta-f values nearest to COCO's headline targets 10^1, 10^-1, ..., 10^-7.
std::vector<std::size_t> headline_targets(const ProblemView& p) {
  std::vector<std::size_t> out;
  if (!p.delta) {
    const std::size_t n = p.targets.size();
    if (n <= 6) {
      for (std::size_t k = 0; k < n; ++k) out.push_back(k);
    } else {
      for (int k = 0; k < 5; ++k) out.push_back(static_cast<std::size_t>(k) * (n - 1) / 4);
    }
    return out;
  }
  for (const double e : {1.0, -1.0, -3.0, -5.0, -7.0}) {
    std::size_t best = 0;
    double gap = INFINITY;
    for (std::size_t k = 0; k < p.target_labels.size(); ++k) {
      const double g = std::fabs(std::log10(p.target_labels[k]) - e);
      if (g < gap) {
        gap = g;
        best = k;
      }
    }
    if (gap < 0.5 && (out.empty() || out.back() != best)) out.push_back(best);
  }
  return out;
}

}  // namespace

AnytimeContent build_anytime(const ResultsData& data, const AnytimeOptions& options, unsigned threads) {
  AnytimeContent a;
  a.options = options;
  for (const auto& c : data.cells) {
    if (std::find(a.optimizers.begin(), a.optimizers.end(), c.optimizer) == a.optimizers.end()) {
      a.optimizers.push_back(c.optimizer);
    }
  }
  const std::vector<double> deltas = delta_grid(options);

  // Problems (problem label under a noise label), in matrix order.
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  std::set<std::string> left_out;
  std::map<std::string, int> ids;
  for (const auto& c : data.cells) {
    const auto key = std::make_pair(c.problem, c.noise);
    auto it = index.find(key);
    if (it == index.end()) {
      ProblemView p;
      p.problem = c.problem;
      p.noise = c.noise;
      p.title = c.noise == "none" ? c.problem : c.problem + " / " + c.noise;
      p.dimension = c.dimension;
      p.sense = c.sense;
      p.optimum = c.optimum;
      p.bbob_group = bbob_group(c);
      if (!options.absolute.empty()) {
        p.delta = false;
        p.proxy = !c.has_true_value;
        p.targets = options.absolute;
        // Easiest first: descending for minimisation, ascending for maximisation.
        std::sort(p.targets.begin(), p.targets.end());
        if (p.sense == Sense::minimize) std::reverse(p.targets.begin(), p.targets.end());
        p.targets.erase(std::unique(p.targets.begin(), p.targets.end()), p.targets.end());
        p.target_labels = p.targets;
      } else if (c.optimum && c.has_true_value) {
        for (double d : deltas) {
          p.targets.push_back(p.sense == Sense::minimize ? *c.optimum + d : *c.optimum - d);
          p.target_labels.push_back(d);
        }
      } else {
        if (left_out.insert(c.problem).second) {
          a.notes.push_back(fmt::format(
              "anytime views (ERT, ECDF, fixed budget) leave out {}: {}; give absolute targets (--targets, or "
              "\"report\": {{\"targets\": {{\"values\": [...]}}}} in the matrix) to include it",
              c.problem, c.has_true_value ? "its optimum is not known" : "it has no noise-free value"));
        }
        index[key] = static_cast<std::size_t>(-1);
        continue;
      }
      std::string id = slug(c.problem + "_" + c.noise);
      if (const int k = ids[id]++; k > 0) id += fmt::format("_{}", k + 1);
      p.id = id;
      index[key] = a.problems.size();
      a.problems.push_back(std::move(p));
      it = index.find(key);
    }
    if (it->second == static_cast<std::size_t>(-1)) continue;
    CellView v;
    v.cell = &c;
    v.problem = it->second;
    a.problems[it->second].cells.push_back(a.cells.size());
    a.cells.push_back(std::move(v));
  }
  for (const auto& p : a.problems) {
    if (p.proxy) {
      a.notes.push_back(fmt::format(
          "{}: no noise-free value; its targets are judged on the believed value of the recommendation (a proxy: "
          "the optimizer's own, noisy estimate)",
          p.problem));
    }
  }

  // Every run's curve; traces are read once, on `threads` threads.
  struct Job {
    std::size_t cell;
    const RunRecord* run;
  };
  std::vector<Job> jobs;
  for (std::size_t k = 0; k < a.cells.size(); ++k) {
    const auto runs = data.runs_of(a.cells[k].cell->index);
    a.cells[k].curves.resize(runs.size());
    for (const RunRecord* r : runs) jobs.push_back({k, r});
  }
  std::vector<std::size_t> slot(jobs.size());
  {
    std::map<std::size_t, std::size_t> next;
    for (std::size_t j = 0; j < jobs.size(); ++j) slot[j] = next[jobs[j].cell]++;
  }
  std::atomic<std::size_t> cursor{0};
  auto work = [&] {
    for (std::size_t j; (j = cursor.fetch_add(1)) < jobs.size();) {
      CellView& v = a.cells[jobs[j].cell];
      const RunRecord& r = *jobs[j].run;
      const ProblemView& p = a.problems[v.problem];
      const bool ok = r.status == "ok";
      v.curves[slot[j]] =
          make_curve(ok ? data.trace(r) : std::vector<TracePoint>{}, r.evaluations, p.sense, ok, p.proxy);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < std::max(1u, threads); ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();

  for (auto& v : a.cells) {
    const ProblemView& p = a.problems[v.problem];
    for (std::size_t k = 0; k < p.targets.size(); ++k) {
      const std::uint64_t seed = mix(kBootstrapSeed ^ mix(v.cell->index * 1000003ULL + k));
      v.ert.push_back(estimate_ert(v.curves, p.targets[k], p.sense, seed, options.bootstrap_samples));
    }
  }

  // Groups, within each noise label.
  std::vector<std::string> noises;
  for (const auto& p : a.problems) {
    if (std::find(noises.begin(), noises.end(), p.noise) == noises.end()) noises.push_back(p.noise);
  }
  const bool several_noises = noises.size() > 1;
  for (std::size_t k = 0; k < a.problems.size(); ++k) {
    const auto& p = a.problems[k];
    a.groups.push_back({p.id, p.title, "problem", {k}, false});
  }
  for (const auto& noise : noises) {
    std::vector<std::size_t> members;
    std::set<int> dims;
    std::vector<std::string> bbob;
    for (std::size_t k = 0; k < a.problems.size(); ++k) {
      const auto& p = a.problems[k];
      if (p.noise != noise) continue;
      members.push_back(k);
      if (p.dimension > 0) dims.insert(p.dimension);
      if (!p.bbob_group.empty() && std::find(bbob.begin(), bbob.end(), p.bbob_group) == bbob.end()) {
        bbob.push_back(p.bbob_group);
      }
    }
    const std::string suffix = several_noises ? " / " + noise : std::string();
    const std::string id_suffix = several_noises ? "_" + slug(noise) : std::string();
    auto add = [&](std::string id, std::string title, std::string kind, std::vector<std::size_t> ps) {
      if (ps.size() < 2) return;  // a group of one problem is that problem's own view
      bool precision = true;
      for (auto k : ps) precision = precision && a.problems[k].optimum.has_value() && !a.problems[k].proxy;
      a.groups.push_back(
          {std::move(id) + id_suffix, std::move(title) + suffix, std::move(kind), std::move(ps), precision});
    };
    add("all", "all problems", "all", members);
    if (dims.size() > 1) {
      for (int d : dims) {
        std::vector<std::size_t> ps;
        for (auto k : members) {
          if (a.problems[k].dimension == d) ps.push_back(k);
        }
        add(fmt::format("dim{}", d), fmt::format("dimension {}", d), "dimension", ps);
      }
    }
    for (const auto& g : bbob) {
      std::vector<std::size_t> ps;
      for (auto k : members) {
        if (a.problems[k].bbob_group == g) ps.push_back(k);
      }
      add("bbob_" + slug(g), "bbob " + g + " functions", "bbob", ps);
      if (dims.size() > 1) {
        for (int d : dims) {
          std::vector<std::size_t> pd;
          for (auto k : ps) {
            if (a.problems[k].dimension == d) pd.push_back(k);
          }
          add(fmt::format("bbob_{}_dim{}", slug(g), d), fmt::format("bbob {} functions, dimension {}", g, d), "bbob",
              pd);
        }
      }
    }
  }
  return a;
}

std::vector<std::size_t> headline_target_indices(const ProblemView& p) { return headline_targets(p); }

}  // namespace noisebench::reports::detail
