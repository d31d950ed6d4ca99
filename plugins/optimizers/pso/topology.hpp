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
/// By default every neighbourhood includes the particle itself (`self` = true,
/// the PSO plugin's `neighbourhood_self`); without it the particle is removed
/// from its own list, unless it is alone (a swarm of one keeps itself). The
/// indices are sorted and distinct, so that ties between equal believed values
/// go to the lowest index (deterministic and independent of the topology's
/// layout).
///
/// Pure and header-only so that tests can check the index sets directly.
///
/// Example:
///   auto n = noisebench::pso::neighbours(noisebench::pso::Topology::ring, 0, 20, 1);  // {0, 1, 19}
#pragma once

#include <noisebench/types.hpp>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace noisebench::pso {

/// The neighbourhood structures the plugin offers (parameter `topology`).
enum class Topology { ring, global, von_neumann };

/// Parses the schema's choice string ("ring", "global", "von_neumann").
inline Topology parse_topology(std::string_view s) {
  if (s == "ring") return Topology::ring;
  if (s == "global") return Topology::global;
  if (s == "von_neumann") return Topology::von_neumann;
  throw std::invalid_argument("pso: topology must be one of ring, global, von_neumann, got \"" + std::string(s) +
                              "\"");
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
inline std::vector<int> neighbours(Topology topology, int i, int n, int k, bool self = true) {
  std::vector<int> out;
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
      out = {i,
             ((r + rows - 1) % rows) * cols + c,
             ((r + 1) % rows) * cols + c,
             r * cols + (c + cols - 1) % cols,
             r * cols + (c + 1) % cols};
      break;
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  if (!self && out.size() > 1) out.erase(std::find(out.begin(), out.end(), i));
  return out;
}

/// Every particle's neighbourhood, stored flat; built once per run.
class Neighbourhood {
 public:
  /// `self`: whether each particle belongs to its own neighbourhood.
  Neighbourhood(Topology topology, int n, int k, bool self = true)
      : topology_(topology), n_(n), whole_(topology == Topology::global && (self || n == 1)) {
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

  /// For each particle i, writes to best[i] the index of the neighbour with
  /// the best value in `values` (ties: lowest index). Allocation-free.
  template <class Values, class Out>
  void best(const Values& values, Sense sense, Out& best) const noexcept {
    if (whole_) {
      int b = 0;
      for (int j = 1; j < n_; ++j) {
        if (noisebench::better(sense, values[j], values[b])) b = j;
      }
      for (int i = 0; i < n_; ++i) best[i] = b;
      return;
    }
    for (int i = 0; i < n_; ++i) {
      const int begin = offsets_[static_cast<std::size_t>(i)];
      const int end = offsets_[static_cast<std::size_t>(i) + 1];
      int b = indices_[static_cast<std::size_t>(begin)];
      for (int e = begin + 1; e < end; ++e) {
        const int j = indices_[static_cast<std::size_t>(e)];
        if (noisebench::better(sense, values[j], values[b])) b = j;
      }
      best[i] = b;
    }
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
    const int begin = offsets_[static_cast<std::size_t>(i)];
    const int end = offsets_[static_cast<std::size_t>(i) + 1];
    int b = indices_[static_cast<std::size_t>(begin)];
    for (int e = begin + 1; e < end; ++e) {
      const int j = indices_[static_cast<std::size_t>(e)];
      if (noisebench::better(sense, values[j], values[b])) b = j;
    }
    return b;
  }

 private:
  Topology topology_;
  int n_;
  bool whole_;  ///< global with self: one best for everyone, no table
  std::vector<int> offsets_;
  std::vector<int> indices_;
};

}  // namespace noisebench::pso
