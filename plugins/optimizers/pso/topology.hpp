/// @file topology.hpp
/// Swarm neighbourhoods of the PSO family: who particle i listens to.
///
/// A neighbourhood is fixed for the whole run, so it is built once, before the
/// iteration loop, as a compressed table (offsets + indices); finding each
/// particle's best neighbour then walks that table without allocating.
///
///   ring         particle i sees i-k, ..., i, ..., i+k (indices modulo N);
///                when 2k + 1 >= N the ring covers the whole swarm.
///   global       every particle sees the whole swarm.
///   von_neumann  the swarm is laid out row by row on an R x C torus (R the
///                largest divisor of N with R <= sqrt(N), C = N / R) and i sees
///                itself and its four grid neighbours (fewer when the torus is
///                thin: a prime N gives a 1 x N torus, i.e. a ring with k = 1).
///   proximity    i sees itself and its neighbours in the neighbourhood graph
///                the problem published with the latest evaluations
///                (neighbourhood.hpp; the Khepera swarm scenario: the robots
///                that came within communication range of particle i's robot).
///                The graph changes every iteration: the one used for a move
///                is the graph of the previous iteration's positions, united
///                (noise-resistant variants) with that of the personal bests'
///                re-evaluation. Column c of a batch is particle c / k (k the
///                samples per position, 1 but for pso_er). Until the problem
///                has published a graph, and for problems that publish none,
///                it is the ring with k = 1, and the run's message says so
///                (docs/swarm-learning.md).
/// By default every neighbourhood includes the particle itself (`self` = true,
/// the PSO plugin's `neighbourhood_self`); without it the particle is removed
/// from its own list, unless it is alone (a swarm of one keeps itself). The
/// indices are sorted and distinct, so that ties between equal believed values
/// go to the lowest index (deterministic and independent of the topology's
/// layout).
///
/// Header-only so that tests can check the index sets directly; the
/// fixed topologies are pure functions of (i, N, k).
///
/// Example:
///   auto n = noisebench::pso::neighbours(noisebench::pso::Topology::ring, 0, 20, 1);  // {0, 1, 19}
#pragma once

#include <noisebench/neighbourhood.hpp>
#include <noisebench/objective.hpp>
#include <noisebench/types.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace noisebench::pso {

/// The neighbourhood structures the plugin offers (parameter `topology`).
enum class Topology { ring, global, von_neumann, proximity };

/// Parses the schema's choice string ("ring", "global", "von_neumann", "proximity").
inline Topology parse_topology(std::string_view s) {
  if (s == "ring") return Topology::ring;
  if (s == "global") return Topology::global;
  if (s == "von_neumann") return Topology::von_neumann;
  if (s == "proximity") return Topology::proximity;
  throw std::invalid_argument("pso: topology must be one of ring, global, von_neumann, proximity, got \"" +
                              std::string(s) + "\"");
}

/// Rows of the Von Neumann torus for n particles: the largest divisor of n
/// that does not exceed sqrt(n).
inline int von_neumann_rows(int n) {
  int rows = 1;
  for (int r = 1; static_cast<long long>(r) * r <= n; ++r) {
    if (n % r == 0) rows = r;
  }
  return rows;
}

/// The neighbourhood of particle `i` in a swarm of `n` (self included unless
/// `self` is false and i has another neighbour), sorted ascending without
/// duplicates. `k` is the ring's reach on each side (ignored by the other
/// topologies). Requires 0 <= i < n and k >= 1.
/// `proximity` has no fixed neighbourhood: this gives its fallback, the ring
/// with k = 1.
inline std::vector<int> neighbours(Topology topology, int i, int n, int k, bool self = true) {
  std::vector<int> out;
  if (topology == Topology::proximity) {
    topology = Topology::ring;
    k = 1;
  }
  switch (topology) {
    case Topology::global:
      out.resize(static_cast<std::size_t>(n));
      for (int j = 0; j < n; ++j) out[static_cast<std::size_t>(j)] = j;
      break;
    case Topology::ring: {
      // Reaching further than half the swarm would only repeat indices.
      const long long reach = std::min<long long>(k, n / 2);
      for (long long d = -reach; d <= reach; ++d) {
        out.push_back(static_cast<int>(((i + d) % n + n) % n));
      }
      break;
    }
    case Topology::von_neumann: {
      const int rows = von_neumann_rows(n);
      const int cols = n / rows;
      const int r = i / cols;
      const int c = i % cols;
      out = {i, ((r + rows - 1) % rows) * cols + c, ((r + 1) % rows) * cols + c, r * cols + (c + cols - 1) % cols,
             r * cols + (c + 1) % cols};
      break;
    }
    case Topology::proximity:
      break;  // mapped to the ring above
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (!self && out.size() > 1) out.erase(std::find(out.begin(), out.end(), i));
  return out;
}

/// Every particle's neighbourhood, stored flat; built once per run. With
/// `proximity` it also holds the latest graph (observe()) and counts, for the
/// run's message, the distinct neighbours each particle had at each move.
class Neighbourhood {
 public:
  /// How observe() combines a newly published graph with the held one.
  enum class Update {
    replace,  ///< a new iteration: the published graph replaces the held one
    unite,    ///< the same iteration: its edges are added to the held one
  };

  /// `self`: whether each particle belongs to its own neighbourhood.
  Neighbourhood(Topology topology, int n, int k, bool self = true)
      : topology_(topology), n_(n), self_(self || n == 1), whole_(topology == Topology::global && (self || n == 1)) {
    offsets_.reserve(static_cast<std::size_t>(n) + 1);
    offsets_.push_back(0);
    if (!whole_) {
      for (int i = 0; i < n; ++i) {
        const auto nb = neighbours(topology, i, n, k, self);
        indices_.insert(indices_.end(), nb.begin(), nb.end());
        offsets_.push_back(static_cast<int>(indices_.size()));
      }
    }
  }

  int size() const noexcept { return n_; }
  Topology topology() const noexcept { return topology_; }

  /// Proximity only (otherwise does nothing): takes the graph `objective`
  /// published with its latest evaluation, if any, mapping column c to
  /// particle c / samples (edges between a particle's own samples and to
  /// columns beyond the swarm are dropped). When nothing was published the
  /// held graph stays as it was.
  void observe(const Objective& objective, int samples, Update how) {
    if (topology_ != Topology::proximity) return;
    const NeighbourhoodGraph* published = objective.neighbourhood();
    if (published == nullptr) return;
    if (how == Update::replace || !has_graph_) graph_.reset(static_cast<std::size_t>(n_));
    has_graph_ = true;
    const auto k = static_cast<std::size_t>(std::max(1, samples));
    const auto n = static_cast<std::size_t>(n_);
    for (std::size_t c = 0; c < published->size(); ++c) {
      const std::size_t a = c / k;
      if (a >= n) break;
      for (int d : published->neighbours(c)) {
        const std::size_t b = static_cast<std::size_t>(d) / k;
        if (b < n) graph_.connect(a, b);
      }
    }
  }

  /// True once a proximity neighbourhood has a published graph.
  bool has_graph() const noexcept { return has_graph_; }
  /// The held graph (proximity; empty before the first publication).
  const NeighbourhoodGraph& graph() const noexcept { return graph_; }

  /// Proximity only: appends to a run's `message` what the neighbourhoods
  /// were ("; topology proximity: ..."), the fallback included.
  void annotate(std::string& message) const {
    if (topology_ != Topology::proximity) return;
    if (graph_moves_ == 0) {
      message +=
          "; topology proximity: the problem published no neighbourhood graph, so every move used the "
          "fallback ring with one neighbour on each side";
      return;
    }
    message += fmt::format(
        "; topology proximity: {:.4f} distinct neighbours per particle per move on average (self excluded), "
        "from the problem's graph in {} of {} moves",
        static_cast<double>(degree_sum_) / (static_cast<double>(graph_moves_) * n_), graph_moves_, moves_);
    if (graph_moves_ < moves_) {
      message += fmt::format(", the fallback ring with one neighbour on each side in {}", moves_ - graph_moves_);
    }
  }

  /// Moves made so far (best() calls) and, of those, the ones that used a
  /// published graph; the sum over those moves and particles of the number
  /// of neighbours (self excluded).
  std::int64_t moves() const noexcept { return moves_; }
  std::int64_t graph_moves() const noexcept { return graph_moves_; }
  std::int64_t degree_sum() const noexcept { return degree_sum_; }

  /// For each particle i, writes to best[i] the index of the neighbour with
  /// the best value in `values` (ties: lowest index). Allocation-free.
  template <class Values, class Out>
  void best(const Values& values, Sense sense, Out& best) const noexcept {
    if (topology_ == Topology::proximity) {
      ++moves_;
      if (has_graph_) {
        ++graph_moves_;
        best_in_graph(values, sense, best);
        return;
      }
    }
    if (whole_) {
      int b = 0;
      for (int j = 1; j < n_; ++j) {
        if (noisebench::better(sense, values[j], values[b])) b = j;
      }
      for (int i = 0; i < n_; ++i) best[i] = b;
      return;
    }
    for (int i = 0; i < n_; ++i) best[i] = best_in_table(i, values, sense);
  }

  /// The best neighbour of particle i alone (ties: lowest index), from the
  /// values as they are now: asynchronous updates call it particle by particle
  /// while the values change.
  template <class Values>
  int best_of(int i, const Values& values, Sense sense) const noexcept {
    if (whole_) {
      int b = 0;
      for (int j = 1; j < n_; ++j) {
        if (noisebench::better(sense, values[j], values[b])) b = j;
      }
      return b;
    }
    return best_in_table(i, values, sense);
  }

 private:
  // Particle i's best neighbour in the fixed table (ties: lowest index).
  template <class Values>
  int best_in_table(int i, const Values& values, Sense sense) const noexcept {
    const int begin = offsets_[static_cast<std::size_t>(i)];
    const int end = offsets_[static_cast<std::size_t>(i) + 1];
    int b = indices_[static_cast<std::size_t>(begin)];
    for (int e = begin + 1; e < end; ++e) {
      const int j = indices_[static_cast<std::size_t>(e)];
      if (noisebench::better(sense, values[j], values[b])) b = j;
    }
    return b;
  }

  // Self and the graph's neighbours in ascending order, strictly better wins:
  // the same order and tie rule as the fixed tables, so a complete graph
  // gives exactly `global` and a ring graph exactly `ring`.
  template <class Values, class Out>
  void best_in_graph(const Values& values, Sense sense, Out& best) const noexcept {
    for (int i = 0; i < n_; ++i) {
      const auto list = graph_.neighbours(static_cast<std::size_t>(i));
      degree_sum_ += static_cast<std::int64_t>(list.size());
      int b = -1;
      auto consider = [&](int j) {
        if (b < 0 || noisebench::better(sense, values[j], values[b])) b = j;
      };
      // Without `self`, a particle with graph neighbours leaves itself out;
      // one the graph left alone still follows itself.
      bool self_seen = !(self_ || list.empty());
      for (int j : list) {
        if (!self_seen && j > i) {
          consider(i);
          self_seen = true;
        }
        consider(j);
      }
      if (!self_seen) consider(i);
      best[i] = b;
    }
  }

  Topology topology_;
  int n_;
  bool self_;   ///< each particle belongs to its own neighbourhood
  bool whole_;  ///< global with self: one best for everyone, no table
  std::vector<int> offsets_;
  std::vector<int> indices_;
  // proximity
  NeighbourhoodGraph graph_;
  bool has_graph_ = false;
  mutable std::int64_t moves_ = 0;
  mutable std::int64_t graph_moves_ = 0;
  mutable std::int64_t degree_sum_ = 0;
};

}  // namespace noisebench::pso
