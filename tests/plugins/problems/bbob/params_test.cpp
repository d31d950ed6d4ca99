// Parameter errors are refused before any evaluation, in one line that gives
// the allowed range: through the loader (schema) and the constructors.
#include "problems.hpp"
#include "test_support.hpp"

#include <noisebench/error.hpp>

#include <gtest/gtest.h>

namespace {

std::string error_of(const char* component, const nlohmann::json& params) {
  try {
    noisebench::test::bundled().make_problem(component, params);
  } catch (const noisebench::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(BbobParams, OutOfRangeValuesAreRefusedWithTheAllowedRange) {
  const struct {
    const char* component;
    nlohmann::json params;
    const char* message;
  } cases[] = {
      {"bbob", {{"function", 0}}, "bbob: function must be an integer in [1, 24], got 0"},
      {"bbob", {{"function", 25}}, "bbob: function must be an integer in [1, 24], got 25"},
      {"bbob_noisy", {{"function", 100}}, "bbob_noisy: function must be an integer in [101, 130], got 100"},
      {"bbob_noisy", {{"function", 131}}, "bbob_noisy: function must be an integer in [101, 130], got 131"},
      {"bbob", {{"function", 3}, {"instance", 0}}, "bbob: instance must be an integer in [1, 100000], got 0"},
      // Not wrapped to 32 bits (2^32 + 1 would be instance 1).
      {"bbob",
       {{"function", 3}, {"instance", 4294967297LL}},
       "bbob: instance must be an integer in [1, 100000], got 4294967297"},
      {"bbob_noisy",
       {{"function", 101}, {"instance", 100001}},
       "bbob_noisy: instance must be an integer in [1, 100000], got 100001"},
      {"bbob", {{"function", 3}, {"dimension", 1}}, "bbob: dimension must be an integer in [2, 1000], got 1"},
      {"bbob_noisy",
       {{"function", 122}, {"dimension", 1}},
       "bbob_noisy: dimension must be an integer in [2, 1000], got 1"},
      {"bbob", {{"function", 21}, {"dimension", 1001}}, "bbob: dimension must be an integer in [2, 1000], got 1001"},
      {"bbob_noisy", {{"function", 101}, {"rule", "2010"}}, "bbob_noisy: rule must be one of coco, 2009"},
  };
  for (const auto& c : cases) {
    const std::string msg = error_of(c.component, c.params);
    EXPECT_NE(msg.find(c.message), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
  EXPECT_EQ(error_of("bbob", nlohmann::json::object()), "(no error)") << "function defaults to 1";
}

TEST(BbobParams, TheConstructorsRefuseTheSameValues) {
  using noisebench::bbob::BbobNoisyProblem;
  using noisebench::bbob::BbobProblem;
  auto message = [](auto make) -> std::string {
    try {
      make();
    } catch (const noisebench::ParameterError& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(message([] { BbobProblem(0, 1, 10); }), "bbob: function must be an integer in [1, 24], got 0");
  EXPECT_EQ(message([] { BbobProblem(24, 0, 10); }), "bbob: instance must be an integer in [1, 100000], got 0");
  EXPECT_EQ(message([] { BbobProblem(24, 100001, 10); }),
            "bbob: instance must be an integer in [1, 100000], got 100001");
  EXPECT_EQ(message([] { BbobProblem(24, 1, 1); }),
            "bbob: dimension must be an integer in [2, 1000] (every bbob function needs D >= 2), got 1");
  EXPECT_EQ(message([] { BbobNoisyProblem(24, 1, 10); }),
            "bbob_noisy: function must be an integer in [101, 130], got 24");
  EXPECT_EQ(message([] { BbobNoisyProblem(131, 1, 10); }),
            "bbob_noisy: function must be an integer in [101, 130], got 131");
}

}  // namespace
