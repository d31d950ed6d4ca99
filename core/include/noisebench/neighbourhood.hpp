/// @file neighbourhood.hpp
/// NeighbourhoodGraph: which candidates of a batch are neighbours.
///
/// An optional output of a problem's evaluation (docs/swarm-learning.md). A
/// problem that simulates several candidates together (robots sharing an
/// arena) may publish, with the values of a batch, an undirected graph whose
/// nodes are the batch's columns: column i and column j are neighbours when
/// the problem says the two could exchange information during that
/// evaluation (the Khepera swarm scenario: the two robots came within
/// communication range). The host keeps the graph of the latest batch and the
/// Objective hands it to the optimizer (Objective::neighbourhood); an
/// optimizer that never asks is unaffected, and a problem that publishes
/// nothing needs no code at all (Problem::neighbourhood returns false).
///
/// Nodes are 0 .. size() - 1; there are no self-loops; each node's neighbour
/// list is kept sorted and free of duplicates, so two graphs with the same
/// edges compare equal whatever order the edges were added in.
///
/// Example:
///   noisebench::NeighbourhoodGraph g(4);
///   g.connect(0, 2);
///   g.connect(2, 3);
///   g.neighbours(2);   // {0, 3}
///   g.edge_count();    // 2
#pragma once

#include <algorithm>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace noisebench {

/// An undirected graph over the columns of one evaluated batch.
class NeighbourhoodGraph {
 public:
  NeighbourhoodGraph() = default;
  /// A graph of `nodes` nodes and no edges.
  explicit NeighbourhoodGraph(std::size_t nodes) : adjacency_(nodes) {}

  /// Drops every edge and resizes to `nodes` nodes (keeps the capacity of
  /// the neighbour lists, so a problem that reuses one graph does not
  /// allocate once they have grown).
  void reset(std::size_t nodes) {
    for (auto& list : adjacency_) list.clear();
    adjacency_.resize(nodes);
  }

  /// Number of nodes (the batch's columns).
  std::size_t size() const noexcept { return adjacency_.size(); }

  /// Adds the edge {i, j}. A self-loop (i == j) or an edge already present
  /// changes nothing. Throws std::out_of_range when a node is not < size().
  void connect(std::size_t i, std::size_t j) {
    check(i);
    check(j);
    if (i == j) return;
    insert(adjacency_[i], static_cast<int>(j));
    insert(adjacency_[j], static_cast<int>(i));
  }

  /// True when {i, j} is an edge (false for i == j and for nodes out of range).
  bool connected(std::size_t i, std::size_t j) const noexcept {
    if (i >= size() || j >= size() || i == j) return false;
    const auto& list = adjacency_[i];
    return std::binary_search(list.begin(), list.end(), static_cast<int>(j));
  }

  /// The neighbours of node i, ascending, i itself excluded. Throws
  /// std::out_of_range when i is not < size().
  std::span<const int> neighbours(std::size_t i) const {
    check(i);
    return adjacency_[i];
  }

  /// Number of neighbours of node i.
  std::size_t degree(std::size_t i) const { return neighbours(i).size(); }

  /// Number of edges.
  std::size_t edge_count() const noexcept {
    std::size_t twice = 0;
    for (const auto& list : adjacency_) twice += list.size();
    return twice / 2;
  }

  /// Adds every edge of `other` whose nodes are both < size() (the graphs of
  /// several batches of one iteration, united).
  void unite(const NeighbourhoodGraph& other) {
    const std::size_t n = std::min(size(), other.size());
    for (std::size_t i = 0; i < n; ++i) {
      for (int j : other.adjacency_[i]) {
        if (static_cast<std::size_t>(j) < n) connect(i, static_cast<std::size_t>(j));
      }
    }
  }

  /// Every node connected to every other.
  static NeighbourhoodGraph complete(std::size_t nodes) {
    NeighbourhoodGraph g(nodes);
    for (std::size_t i = 0; i < nodes; ++i) {
      for (std::size_t j = i + 1; j < nodes; ++j) g.connect(i, j);
    }
    return g;
  }

  /// Node i connected to i - k .. i + k (indices modulo `nodes`).
  static NeighbourhoodGraph ring(std::size_t nodes, std::size_t k) {
    NeighbourhoodGraph g(nodes);
    for (std::size_t i = 0; i < nodes; ++i) {
      for (std::size_t d = 1; d <= k; ++d) g.connect(i, (i + d) % nodes);
    }
    return g;
  }

  friend bool operator==(const NeighbourhoodGraph& a, const NeighbourhoodGraph& b) {
    return a.adjacency_ == b.adjacency_;
  }

 private:
  void check(std::size_t i) const {
    if (i >= size()) {
      throw std::out_of_range("neighbourhood graph: node must be < " + std::to_string(size()) + ", got " +
                              std::to_string(i));
    }
  }
  static void insert(std::vector<int>& list, int j) {
    const auto at = std::lower_bound(list.begin(), list.end(), j);
    if (at == list.end() || *at != j) list.insert(at, j);
  }

  std::vector<std::vector<int>> adjacency_;
};

}  // namespace noisebench
