// list, describe, validate through the real binary.
#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace noisebench;

TEST(List, ShowsEveryBundledComponentWithParameterDocs) {
  const auto r = test::noisebench("list");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* s :
       {"sphere", "rosenbrock", "rastrigin", "griewank", "gaussian", "random_search", "dimension (integer, default 30",
        "sigma (number, default 1.0; must be a number >= 0): "
        "standard deviation of the additive noise"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
  }
}

TEST(List, FiltersByKindAndRefusesUnknownKinds) {
  auto r = test::noisebench("list noise --brief");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("gaussian"), std::string::npos);
  EXPECT_EQ(r.out.find("sphere"), std::string::npos);
  r = test::noisebench("list optimisers");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out,
            "noisebench: error: list: kind must be one of problems, noise, optimizers, got \"optimisers\"; "
            "did you mean 'optimizers'?\n");
}

TEST(Describe, ShowsTypeDefaultRangeAndDoc) {
  auto r = test::noisebench("describe sphere");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("dimension"), std::string::npos);
  EXPECT_NE(r.out.find("must be an integer in [1, 100000]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("number of variables n"), std::string::npos);
  r = test::noisebench("describe --json gaussian");
  ASSERT_EQ(r.exit_code, 0);
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("params").at(0).at("name"), "sigma");
  r = test::noisebench("describe rastrign");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "noisebench: error: describe: unknown component 'rastrign'; did you mean 'rastrigin'?\n");
}

TEST(Validate, ReportsCellsWithoutRunning) {
  test::TempDir dir;
  test::write_file(dir / "m.json",
                   test::read_file(std::string(NOISEBENCH_TEST_SOURCE_DIR) + "/examples/quickstart.json"));
  const auto r = test::noisebench("validate '" + (dir / "m.json").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find(": ok: 'quickstart'"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists("results/quickstart-never"));
}
