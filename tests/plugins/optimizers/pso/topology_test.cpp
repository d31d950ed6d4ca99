// Neighbourhood index sets of the PSO topologies (topology.hpp) and the
// best-neighbour search, including wrap-around and ties.
#include "topology.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

using noisebench::Sense;
using noisebench::pso::Neighbourhood;
using noisebench::pso::neighbours;
using noisebench::pso::Topology;
using V = std::vector<int>;

TEST(PsoTopology, RingWithOneNeighbourEachSideWrapsAround) {
  EXPECT_EQ(neighbours(Topology::ring, 0, 20, 1), (V{0, 1, 19}));
  EXPECT_EQ(neighbours(Topology::ring, 5, 20, 1), (V{4, 5, 6}));
  EXPECT_EQ(neighbours(Topology::ring, 19, 20, 1), (V{0, 18, 19}));
}

TEST(PsoTopology, RingWithTwoNeighboursEachSideWrapsAround) {
  EXPECT_EQ(neighbours(Topology::ring, 0, 20, 2), (V{0, 1, 2, 18, 19}));
  EXPECT_EQ(neighbours(Topology::ring, 1, 20, 2), (V{0, 1, 2, 3, 19}));
  EXPECT_EQ(neighbours(Topology::ring, 10, 20, 2), (V{8, 9, 10, 11, 12}));
  EXPECT_EQ(neighbours(Topology::ring, 18, 20, 2), (V{0, 16, 17, 18, 19}));
}

TEST(PsoTopology, RingReachingPastHalfTheSwarmCoversItOnce) {
  EXPECT_EQ(neighbours(Topology::ring, 2, 5, 7), (V{0, 1, 2, 3, 4}));
  EXPECT_EQ(neighbours(Topology::ring, 0, 4, 2), (V{0, 1, 2, 3}));
  EXPECT_EQ(neighbours(Topology::ring, 0, 2, 1), (V{0, 1}));
  EXPECT_EQ(neighbours(Topology::ring, 0, 1, 1), (V{0}));
}

TEST(PsoTopology, GlobalIsTheWholeSwarm) {
  EXPECT_EQ(neighbours(Topology::global, 3, 6, 1), (V{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(neighbours(Topology::global, 0, 1, 1), (V{0}));
}

TEST(PsoTopology, VonNeumannIsAToroidalGrid) {
  // 20 particles: a 4 x 5 torus, rows of 5.
  EXPECT_EQ(noisebench::pso::von_neumann_rows(20), 4);
  EXPECT_EQ(neighbours(Topology::von_neumann, 0, 20, 1), (V{0, 1, 4, 5, 15}));
  EXPECT_EQ(neighbours(Topology::von_neumann, 7, 20, 1), (V{2, 6, 7, 8, 12}));
  EXPECT_EQ(neighbours(Topology::von_neumann, 19, 20, 1), (V{4, 14, 15, 18, 19}));
  // A prime swarm is a 1 x N torus: the ring with k = 1.
  EXPECT_EQ(noisebench::pso::von_neumann_rows(7), 1);
  EXPECT_EQ(neighbours(Topology::von_neumann, 0, 7, 1), neighbours(Topology::ring, 0, 7, 1));
}

TEST(PsoTopology, BestNeighbourFollowsTheSenseAndBreaksTiesByIndex) {
  const std::vector<double> f = {5, 3, 9, 3, 7, 1};
  std::vector<int> best(6);
  Neighbourhood(Topology::ring, 6, 1).best(f, Sense::minimize, best);
  EXPECT_EQ(best, (V{5, 1, 1, 3, 5, 5}));  // particle 2 sees {1, 2, 3}: the tie 3 = 3 goes to 1
  Neighbourhood(Topology::ring, 6, 1).best(f, Sense::maximize, best);
  EXPECT_EQ(best, (V{0, 2, 2, 2, 4, 4}));
  Neighbourhood(Topology::global, 6, 1).best(f, Sense::minimize, best);
  EXPECT_EQ(best, (V{5, 5, 5, 5, 5, 5}));
  Neighbourhood(Topology::ring, 6, 2).best(f, Sense::maximize, best);
  EXPECT_EQ(best, (V{2, 2, 2, 2, 2, 4}));
}

TEST(PsoTopology, BestNeighbourMatchesTheIndexSets) {
  std::vector<double> f(20);
  for (int i = 0; i < 20; ++i) f[static_cast<std::size_t>(i)] = static_cast<double>((i * 7) % 11);
  for (auto t : {Topology::ring, Topology::global, Topology::von_neumann}) {
    for (int k : {1, 2, 3}) {
      std::vector<int> best(20);
      Neighbourhood(t, 20, k).best(f, Sense::minimize, best);
      for (int i = 0; i < 20; ++i) {
        int expect = -1;
        for (int j : neighbours(t, i, 20, k)) {
          if (expect < 0 || f[static_cast<std::size_t>(j)] < f[static_cast<std::size_t>(expect)]) expect = j;
        }
        EXPECT_EQ(best[static_cast<std::size_t>(i)], expect) << "particle " << i << " k " << k;
      }
    }
  }
}

}  // namespace
