// "did you mean": the closest name within a typo's distance.
#include <noisebench/suggest.hpp>

#include <gtest/gtest.h>

#include <string>
#include <vector>

using noisebench::closest;
using noisebench::did_you_mean;

namespace {
const std::vector<std::string> kNames{"pso", "pso_min", "pso_avg", "de", "sphere"};
}

TEST(Suggest, ATypoFindsTheClosestName) {
  EXPECT_EQ(closest("pso_mni", kNames), "pso_min");
  EXPECT_EQ(closest("sphre", kNames), "sphere");
  EXPECT_EQ(did_you_mean("nosie", {"auto", "noise", "problem"}), "; did you mean 'noise'?");
}

TEST(Suggest, LetterCaseDoesNotCount) {
  EXPECT_EQ(closest("PSO", kNames), "pso");
  EXPECT_EQ(closest("Sphere", kNames), "sphere");
}

TEST(Suggest, APartOfOneLongerNameFindsIt) {
  const std::vector<std::string> names{"gaussian",     "coco_gaussian",    "nlopt_bobyqa",
                                       "nlopt_cobyla", "nlopt_neldermead", "swarm_size"};
  EXPECT_EQ(closest("gauss", names), "gaussian");  // the one that starts with it
  EXPECT_EQ(closest("bobyqa", names), "nlopt_bobyqa");
  EXPECT_EQ(closest("nelder_mead", names), "nlopt_neldermead");
  EXPECT_EQ(closest("swarm", names), "swarm_size");
  // Two that start with it, or contain it: no guess.
  EXPECT_EQ(closest("nlopt", names), "");
  EXPECT_EQ(closest("ussia", names), "");
  // Too short to be a part.
  EXPECT_EQ(closest("co", {"coco_gaussian"}), "");
}

TEST(Suggest, NothingFarOrEmptyIsSuggested) {
  EXPECT_EQ(closest("", kNames), "");
  EXPECT_EQ(did_you_mean("", kNames), "");
  EXPECT_EQ(closest("rastrigin", kNames), "");
}
