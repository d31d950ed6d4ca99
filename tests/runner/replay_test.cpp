// noisebench replay: a run's recommendation re-played on the robot task.
#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace noisebench;
using nlohmann::json;

TEST(Replay, WritesTheTrajectoryOfARunsRecommendation) {
  test::TempDir dir;
  test::write_file(dir / "m.json", R"({"name": "r", "runs": 1, "budget": {"evaluations": 20},
    "problems": [{"plugin": "khepera", "params": {"scenario": 2, "steps": 40}}],
    "optimizers": [{"plugin": "random_search", "params": {"batch_size": 10}}],
    "assessment": {"selection_samples": 1, "final_samples": 2}})");
  const std::string out = (dir / "out").string();
  ASSERT_EQ(test::noisebench("run '" + (dir / "m.json").string() + "' --out '" + out + "' -q").exit_code, 0);
  auto r = test::noisebench("replay '" + out + "' --cell 0 --run 0");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto file = dir / "out" / "trajectories" / "c0000_r0000.trajectory.json";
  ASSERT_TRUE(std::filesystem::exists(file)) << r.out;
  const json j = json::parse(test::read_file(file));
  EXPECT_EQ(j.at("format"), "noisebench-khepera-trajectory");
  EXPECT_EQ(j.at("robots").size(), 2u);  // the learner and the moving obstacle
  // The same seed replays the same episode.
  r = test::noisebench("replay '" + out + "' --cell 0 --run 0 --out '" + (dir / "again.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_EQ(test::read_file(dir / "again.json"), test::read_file(file));
  r = test::noisebench("replay '" + out + "' --cell 3 --run 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "noisebench: error: replay: --cell must be < 1, got 3\n");
  r = test::noisebench("replay '" + out + "' --cell 0 --run 0 --x 1,2");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "noisebench: error: replay: the point must have 22 values, got 2\n");
}
