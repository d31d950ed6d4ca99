/// @file operators.hpp
/// Variation and survival operators of the GA family (ga.cpp); included by
/// the tests to check survival directly. Header-only, allocation-free.
///
/// Crossover combines two parents a, b into two children c1, c2:
///   one_point   a cut c uniform in {1, ..., D-1}: c1 = (a_1..a_c, b_c+1..b_D),
///               c2 = (b_1..b_c, a_c+1..a_D). With D = 1 there is no cut and
///               the children are copies of the parents.
///   uniform     each gene of c1 comes from a or b with probability 1/2, c2
///               takes the other parent's gene.
///   arithmetic  alpha ~ U[0, 1) once per pair: c1 = alpha a + (1 - alpha) b,
///               c2 = (1 - alpha) a + alpha b.
/// Mutation adds U[-r, r) to each gene independently with probability pm
/// (default `per_gene`; `per_individual` and `one_gene` see MutationScheme).
/// Survival keeps the best `keep` of a pool of parents and children.
#pragma once

#include <noisebench/rng.hpp>
#include <noisebench/types.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace noisebench::ga {

/// Crossover operators (the `crossover` parameter).
enum class Crossover { one_point, uniform, arithmetic };

using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;
using VectorRef = Eigen::Ref<Eigen::VectorXd>;

/// Writes the two children of `a` and `b` into `c1` and `c2` (which must not
/// alias the parents).
inline void crossover(Crossover kind, const ConstVectorRef& a, const ConstVectorRef& b, VectorRef c1, VectorRef c2,
                      Rng& rng) noexcept {
  const Eigen::Index d = a.size();
  switch (kind) {
    case Crossover::one_point: {
      if (d < 2) {
        c1 = a;
        c2 = b;
        return;
      }
      const auto cut = 1 + static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(d - 1)));
      c1.head(cut) = a.head(cut);
      c1.tail(d - cut) = b.tail(d - cut);
      c2.head(cut) = b.head(cut);
      c2.tail(d - cut) = a.tail(d - cut);
      return;
    }
    case Crossover::uniform:
      for (Eigen::Index i = 0; i < d; ++i) {
        const bool swap = rng.bernoulli(0.5);
        c1[i] = swap ? b[i] : a[i];
        c2[i] = swap ? a[i] : b[i];
      }
      return;
    case Crossover::arithmetic: {
      const double alpha = rng.uniform();
      c1 = alpha * a + (1.0 - alpha) * b;
      c2 = (1.0 - alpha) * a + alpha * b;
      return;
    }
  }
}

/// Where the mutation probability applies (the `mutation` parameter).
enum class MutationScheme {
  per_gene,        ///< each gene independently with probability pm
  per_individual,  ///< with probability pm the child is mutated, then every gene
  one_gene,        ///< with probability pm one gene, chosen uniformly, is mutated
};

/// Mutation: add U[-range, range) to the genes the scheme picks.
struct Mutation {
  Mutation(double probability, double range, MutationScheme scheme = MutationScheme::per_gene)
      : probability(probability), range(range), log_q(std::log1p(-probability)), scheme(scheme) {}
  double probability;
  double range;
  double log_q;  ///< log(1 - probability); -inf when probability = 1
  MutationScheme scheme;
};

/// Mutates each gene of `x` independently by `m`. Rather than one Bernoulli
/// draw per gene, it draws the gap to the next mutated gene, which is
/// geometric with parameter pm: the same distribution for a fraction of the
/// draws (about 1 + D pm per child instead of D).
///
/// `per_individual` draws one uniform deviate per child (mutated when it is
/// below pm), then one perturbation per gene; `one_gene` draws the same
/// deviate, then the gene's index and its perturbation.
inline void mutate(VectorRef x, const Mutation& m, Rng& rng) noexcept {
  if (m.probability <= 0.0) return;
  const Eigen::Index d = x.size();
  if (m.scheme != MutationScheme::per_gene) {
    if (!(rng.uniform() < m.probability)) return;
    if (m.scheme == MutationScheme::per_individual) {
      for (Eigen::Index i = 0; i < d; ++i) x[i] += rng.uniform(-m.range, m.range);
    } else {
      const auto i = static_cast<Eigen::Index>(rng.below(static_cast<std::uint64_t>(d)));
      x[i] += rng.uniform(-m.range, m.range);
    }
    return;
  }
  for (Eigen::Index i = 0;; ++i) {
    // P(gap >= g) = (1 - pm)^g; 1 - u lies in (0, 1], so the log is finite,
    // and with pm = 1 every gap is 0.
    const double gap = std::floor(std::log1p(-rng.uniform()) / m.log_q);
    if (!(gap < static_cast<double>(d - i))) return;
    i += static_cast<Eigen::Index>(gap);
    x[i] += rng.uniform(-m.range, m.range);
  }
}

/// Moves `x` onto the nearest point of `box` (per coordinate).
inline void clamp_to(VectorRef x, const Box& box) noexcept { x = x.cwiseMax(box.lower).cwiseMin(box.upper); }

/// Survival: sorts the first `keep` entries of `order` (which must hold room
/// for `values.size()` indices) to the indices of the best `keep` of `values`,
/// best first. Ties go to the larger index: in the GA's pool the children
/// follow the parents, so a child equal to a parent replaces it, which lets the
/// population drift across plateaus. The order is a strict total order, so
/// the result does not depend on the sorting algorithm. No allocation.
inline void rank_best(const ConstValuesRef& values, Sense sense, Eigen::Index keep, std::vector<Eigen::Index>& order) {
  const Eigen::Index n = values.size();
  keep = std::min(keep, n);
  std::iota(order.begin(), order.begin() + n, Eigen::Index{0});
  std::partial_sort(order.begin(), order.begin() + keep, order.begin() + n, [&](Eigen::Index i, Eigen::Index j) {
    if (values[i] != values[j]) return better(sense, values[i], values[j]);
    return i > j;
  });
}

}  // namespace noisebench::ga
