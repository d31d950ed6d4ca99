// A trajectory's motion: path length, steps forward and backward, reversals, turning.
#include <noisebench/reports/dataset.hpp>

#include <gtest/gtest.h>

#include <cmath>

using namespace noisebench::reports;
using nlohmann::json;

TEST(TrajectoryMotion, CountsStepsByDirectionReversalsAndTurning) {
  // Five steps: forward, forward, still, backward, forward; the heading
  // turns +0.5, wraps across pi (a change of 0.2, not 2 pi - 0.2), then -0.1.
  const json doc = {
      {"format", "noisebench-khepera-trajectory"},
      {"arena", {{"walls", json::array({{0, 0, 1, 0}, {1, 0, 1, 1}, {1, 1, 0, 1}, {0, 1, 0, 0}})}}},
      {"robots", json::array({{{"role", "candidate"},
                               {"x", {0.0, 0.3, 0.3, 0.3, 0.3, 0.3}},
                               {"y", {0.0, 0.0, 0.4, 0.4, 0.4, 0.4}},
                               {"heading", {0.0, 0.5, 0.5, M_PI - 0.1, -M_PI + 0.1, -M_PI}},
                               {"wheel_speeds",
                                json::array({{0.02, 0.01}, {0.01, 0.0}, {0.0, 0.0}, {-0.02, 0.01}, {0.01, 0.01}})}}})}};
  const Trajectory t = parse_trajectory(doc);
  EXPECT_TRUE(t.metres);
  ASSERT_EQ(t.motion.size(), 1U);
  const Motion& m = t.motion[0];
  EXPECT_DOUBLE_EQ(m.path, 0.7);
  EXPECT_EQ(m.forward_steps, 3);
  EXPECT_EQ(m.backward_steps, 1);
  EXPECT_EQ(m.reversals, 2);
  EXPECT_NEAR(m.turn, 0.5 + (M_PI - 0.6) + 0.2 + 0.1, 1e-12);
}

TEST(TrajectoryMotion, WithoutWheelSpeedsOrHeadingOnlyThePathIsKnown) {
  const json doc = {{"robots", json::array({{{"x", {0.0, 3.0}}, {"y", {0.0, 4.0}}}})}};
  const Trajectory t = parse_trajectory(doc);
  EXPECT_FALSE(t.metres);
  ASSERT_EQ(t.motion.size(), 1U);
  EXPECT_DOUBLE_EQ(t.motion[0].path, 5.0);
  EXPECT_EQ(t.motion[0].forward_steps, -1);
  EXPECT_EQ(t.motion[0].backward_steps, -1);
  EXPECT_EQ(t.motion[0].reversals, -1);
  EXPECT_EQ(t.motion[0].turn, -1);
}
