/// @file stats.hpp
/// The statistics behind the report tables: the two-sided Mann-Whitney U
/// (Wilcoxon rank-sum) test, Holm's step-down correction, and average ranks.
///
/// Mann, H. B. & Whitney, D. R. (1947), "On a test of whether one of two random
/// variables is stochastically larger than the other", Ann. Math. Statist. 18.
/// Holm, S. (1979), "A simple sequentially rejective multiple test procedure",
/// Scand. J. Statist. 6.
///
/// The exact null distribution is used when both samples are small
/// (n1, n2 <= kExactLimit) and there are no ties; it is computed by the
/// classic recurrence over the count of arrangements with a given U. Otherwise
/// the normal approximation with tie-corrected variance and a continuity
/// correction of 1/2 is used (the same choice as SciPy's `asymptotic` method).
///
/// Example:
///   auto t = noisebench::reports::mann_whitney({1, 2, 3}, {4, 5, 6});
///   // t.u == 0, t.p == 0.1, t.method == MannWhitneyMethod::exact
#pragma once

#include <string>
#include <vector>

namespace noisebench::reports {

/// How a Mann-Whitney p-value was computed.
enum class MannWhitneyMethod { exact, normal };

/// "exact" or "normal approximation".
std::string to_string(MannWhitneyMethod m);

/// Result of a two-sided Mann-Whitney U test.
struct MannWhitneyResult {
  double u = 0;  ///< U statistic of the first sample (number of pairs with x > y, ties 1/2)
  double p = 1;  ///< two-sided p-value, in [0, 1]
  MannWhitneyMethod method = MannWhitneyMethod::exact;
  bool ties = false;  ///< the pooled sample has ties
};

/// Largest sample size for which the exact null distribution is used.
inline constexpr std::size_t kExactLimit = 20;

/// Which p-value to compute: the rule above, or one method regardless.
enum class MannWhitneyMode { automatic, exact, normal };

/// Two-sided Mann-Whitney U test of `x` against `y`. An empty sample gives
/// p = 1. Throws std::invalid_argument when a value is not finite, or when
/// `mode` is exact and the samples have ties (the exact null distribution
/// computed here holds only without ties).
MannWhitneyResult mann_whitney(const std::vector<double>& x, const std::vector<double>& y,
                               MannWhitneyMode mode = MannWhitneyMode::automatic);

/// Exact two-sided p-value of U = `u` for samples of sizes n1 and n2 without
/// ties: 2 * min(P(U <= u), P(U >= u)), at most 1.
double mann_whitney_exact_p(double u, std::size_t n1, std::size_t n2);

/// Holm's step-down adjustment: adjusted p-values in the input order, each at
/// most 1 and monotone in the order of the raw p-values.
std::vector<double> holm(const std::vector<double>& p);

/// Ranks of `v` (1 = smallest), ties sharing the mean of their ranks.
std::vector<double> average_ranks(const std::vector<double>& v);

}  // namespace noisebench::reports
