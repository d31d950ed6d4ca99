// The rank-change measurement of UH-CMA-ES (Hansen et al. 2009, Section
// III-A) on hand-made values, worked out by hand below.
#include "uncertainty.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace {

using noisebench::cmaes::percentile_sorted;
using noisebench::cmaes::rank_change_limit;
using noisebench::cmaes::uncertainty_measure;

TEST(CmaesUncertainty, PercentileOfSortedValues) {
  const std::vector<double> v{1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(percentile_sorted(v, 50), 2.5);  // position 4 * 0.5 - 0.5 = 1.5
  EXPECT_DOUBLE_EQ(percentile_sorted(v, 10), 1.0);  // below the first order statistic
  EXPECT_DOUBLE_EQ(percentile_sorted(v, 100), 4.0);
  EXPECT_DOUBLE_EQ(percentile_sorted(v, 30), 1.7);  // position 0.7: 0.3 * 1 + 0.7 * 2
}

TEST(CmaesUncertainty, RankChangeLimit) {
  // lambda = 4: the places 1..7; from R = 5 the distances {4,3,2,1,0,1,2},
  // sorted {0,1,1,2,2,3,4}; theta = 0.2 is the 10th percentile, position
  // 7 * 0.1 - 0.5 = 0.2 between 0 and 1: 0.2.
  EXPECT_DOUBLE_EQ(rank_change_limit(5, 4, 0.2), 0.2);
  // theta = 1: the median of the distances, position 3: 2.
  EXPECT_DOUBLE_EQ(rank_change_limit(5, 4, 1.0), 2.0);
  // From R = 1 the distances {0..6}; the 50th percentile is 3.
  EXPECT_DOUBLE_EQ(rank_change_limit(1, 4, 1.0), 3.0);
}

TEST(CmaesUncertainty, MeasureOnHandMadeValues) {
  // lambda = 4, offspring 0 and 1 re-evaluated.
  //   first = 1, 2, 3, 4; second = 3.5 (offspring 0), 2.1 (offspring 1)
  //   L = 1 2 3 4 | 3.5 2.1 | 3 4 (offspring 2, 3 repeated); ranks in L:
  //   1->1, 2->2, 2.1->3, 3->4, 3->5, 3.5->6, 4->7, 4->8.
  // Offspring 0: R_old 1, R_new 6, Delta = 5 - 1 = 4; limits at R = 6 - 1 = 5
  //   and R = 1, each 0.2 (theta = 0.2): s_0 = 2 * 4 - 0.4 = 7.6.
  // Offspring 1: R_old 2, R_new 3, Delta = 0; limits at R = 2 and R = 2,
  //   distances {1,0,1,2,3,4,5}, 0.2 each: s_1 = -0.4.
  // s = (7.6 - 0.4) / 2 = 3.6.
  Eigen::VectorXd first(4), second(2);
  first << 1, 2, 3, 4;
  second << 3.5, 2.1;
  EXPECT_NEAR(uncertainty_measure(first, second, 0.2), 3.6, 1e-12);
}

TEST(CmaesUncertainty, UnchangedRanksGiveANegativeMeasure) {
  Eigen::VectorXd first(10);
  first << 5, 3, 8, 1, 9, 2, 7, 4, 6, 10;
  const Eigen::VectorXd second = first.head(2);
  // Delta = 0 for both; each limit is positive: s < 0.
  EXPECT_LT(uncertainty_measure(first, second, 0.2), 0.0);
  // A value that jumps from best to worst gives s > 0.
  Eigen::VectorXd jump(1);
  jump << 11;
  Eigen::VectorXd f2 = first;
  f2[0] = 0.5;
  EXPECT_GT(uncertainty_measure(f2, jump, 0.2), 0.0);
}

}  // namespace
