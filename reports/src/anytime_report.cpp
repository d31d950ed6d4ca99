// Gathering the anytime views: problems and their targets, every run's curve
// (each trace read once), ERT per cell and target, and the problem groups.
#include "anytime_report.hpp"
#include "text.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>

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

/// A problem's view with its targets, or nullopt (and a note, once per
/// problem) when it has none: no absolute targets and no known optimum.
std::optional<ProblemView> problem_view(const CellInfo& c, const AnytimeOptions& options,
                                        const std::vector<double>& deltas, std::set<std::string>& left_out,
                                        std::vector<std::string>& notes) {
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
      notes.push_back(fmt::format(
          "anytime views (ERT, ECDF, fixed budget) leave out {}: {}; give absolute targets (--targets, or "
          "\"report\": {{\"targets\": {{\"values\": [...]}}}} in the matrix) to include it",
          c.problem,
          !c.sense_known ? "its plugin (" + c.problem_plugin +
                               ") could not make it (see the note on its sense), so its optimum is not known"
          : c.has_true_value ? std::string("its optimum is not known")
                             : std::string("it has no noise-free value")));
    }
    return std::nullopt;
  }
  return p;
}

/// The optimizers, the problems (problem label under a noise label, in matrix
/// order) and a view of each cell of a problem with targets.
void gather_problems(const ResultsData& data, AnytimeContent& a) {
  for (const auto& c : data.cells) {
    if (std::find(a.optimizers.begin(), a.optimizers.end(), c.optimizer) == a.optimizers.end()) {
      a.optimizers.push_back(c.optimizer);
    }
  }
  const std::vector<double> deltas = delta_grid(a.options);
  constexpr std::size_t kLeftOut = static_cast<std::size_t>(-1);
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  std::set<std::string> left_out;
  std::map<std::string, int> ids;
  for (const auto& c : data.cells) {
    const auto key = std::make_pair(c.problem, c.noise);
    auto it = index.find(key);
    if (it == index.end()) {
      std::optional<ProblemView> p = problem_view(c, a.options, deltas, left_out, a.notes);
      if (!p) {
        index[key] = kLeftOut;
        continue;
      }
      std::string id = slug(c.problem + "_" + c.noise);
      if (const int k = ids[id]++; k > 0) id += fmt::format("_{}", k + 1);
      p->id = id;
      it = index.emplace(key, a.problems.size()).first;
      a.problems.push_back(std::move(*p));
    }
    if (it->second == kLeftOut) continue;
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
}

/// Every run's curve; traces are read once, on `threads` threads.
void read_curves(const ResultsData& data, AnytimeContent& a, unsigned threads) {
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
  for_each_index(threads, jobs.size(), [&](std::size_t j) {
    CellView& v = a.cells[jobs[j].cell];
    const RunRecord& r = *jobs[j].run;
    const ProblemView& p = a.problems[v.problem];
    const bool ok = r.status == "ok";
    v.curves[slot[j]] = make_curve(ok ? data.trace(r) : std::vector<TracePoint>{}, r.evaluations, p.sense, ok, p.proxy);
  });
}

/// ERT per cell and target.
void estimate_erts(AnytimeContent& a) {
  for (auto& v : a.cells) {
    const ProblemView& p = a.problems[v.problem];
    for (std::size_t k = 0; k < p.targets.size(); ++k) {
      const std::uint64_t seed = mix(kBootstrapSeed ^ mix(v.cell->index * 1000003ULL + k));
      v.ert.push_back(estimate_ert(v.curves, p.targets[k], p.sense, seed, a.options.bootstrap_samples));
    }
  }
}

/// The problems of `members` that `keep` selects.
std::vector<std::size_t> members_where(const std::vector<std::size_t>& members,
                                       const std::function<bool(std::size_t)>& keep) {
  std::vector<std::size_t> out;
  for (auto k : members) {
    if (keep(k)) out.push_back(k);
  }
  return out;
}

/// The groups of one noise label: all problems, each dimension, each bbob group (and its dimensions).
void add_noise_groups(AnytimeContent& a, const std::string& noise, bool several_noises) {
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
  const std::string suffix = several_noises ? fmt::format(" / {}", noise) : std::string();
  const std::string id_suffix = several_noises ? fmt::format("_{}", slug(noise)) : std::string();
  auto add = [&](std::string id, std::string title, std::string kind, std::vector<std::size_t> ps) {
    if (ps.size() < 2) return;  // a group of one problem is that problem's own view
    bool precision = true;
    for (auto k : ps) precision = precision && a.problems[k].optimum.has_value() && !a.problems[k].proxy;
    a.groups.push_back(
        {std::move(id) + id_suffix, std::move(title) + suffix, std::move(kind), std::move(ps), precision});
  };
  const auto of_dimension = [&](int d) { return [&a, d](std::size_t k) { return a.problems[k].dimension == d; }; };
  add("all", "all problems", "all", members);
  if (dims.size() > 1) {
    for (int d : dims) {
      add(fmt::format("dim{}", d), fmt::format("dimension {}", d), "dimension",
          members_where(members, of_dimension(d)));
    }
  }
  for (const auto& g : bbob) {
    const std::vector<std::size_t> ps =
        members_where(members, [&](std::size_t k) { return a.problems[k].bbob_group == g; });
    add("bbob_" + slug(g), "bbob " + g + " functions", "bbob", ps);
    if (dims.size() > 1) {
      for (int d : dims) {
        add(fmt::format("bbob_{}_dim{}", slug(g), d), fmt::format("bbob {} functions, dimension {}", g, d), "bbob",
            members_where(ps, of_dimension(d)));
      }
    }
  }
}

/// Groups: each problem on its own, then the groups within each noise label.
void build_groups(AnytimeContent& a) {
  std::vector<std::string> noises;
  for (const auto& p : a.problems) {
    if (std::find(noises.begin(), noises.end(), p.noise) == noises.end()) noises.push_back(p.noise);
  }
  for (std::size_t k = 0; k < a.problems.size(); ++k) {
    const auto& p = a.problems[k];
    a.groups.push_back({p.id, p.title, "problem", {k}, false});
  }
  for (const auto& noise : noises) add_noise_groups(a, noise, noises.size() > 1);
}

}  // namespace

AnytimeContent build_anytime(const ResultsData& data, const AnytimeOptions& options, unsigned threads) {
  AnytimeContent a;
  a.options = options;
  gather_problems(data, a);
  read_curves(data, a, threads);
  estimate_erts(a);
  build_groups(a);
  return a;
}

std::vector<std::size_t> headline_target_indices(const ProblemView& p) { return headline_targets(p); }

}  // namespace noisebench::reports::detail
