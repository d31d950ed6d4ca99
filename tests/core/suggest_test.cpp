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

TEST(Suggest, NothingFarOrEmptyIsSuggested) {
  EXPECT_EQ(closest("", kNames), "");
  EXPECT_EQ(did_you_mean("", kNames), "");
  EXPECT_EQ(closest("rastrigin", kNames), "");
}
