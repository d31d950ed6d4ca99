// The conformance checker (runner/src/commands/check_plugin.cpp) in-process: every
// bundled plugin passes every check; each broken component fails the check
// that covers its fault, with a message saying what is wrong; the broken
// fixture libraries fail to load or to create as they should.
#include "commands/check_plugin.hpp"

#include <noisebench/error.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using noisebench::cli::CheckOptions;
using noisebench::cli::CheckResult;

std::vector<std::string> bundled_libraries() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(NOISEBENCH_TEST_PLUGIN_DIR)) {
    if (e.path().extension() == ".so") out.push_back(e.path().filename().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<CheckResult> check_library(const fs::path& file, const CheckOptions& options = {}) {
  noisebench::Registry reg;
  reg.load_library(file);
  return noisebench::cli::check_components(reg, options);
}

std::string failures(const std::vector<CheckResult>& results) {
  std::string s;
  for (const auto& r : results) {
    if (!r.passed) s += noisebench::cli::format_check(r) + "\n";
  }
  return s;
}

/// The result of `check` for `component`, or a failed placeholder.
CheckResult find(const std::vector<CheckResult>& results, const std::string& component, const std::string& check) {
  for (const auto& r : results) {
    if (r.component == component && r.check == check) return r;
  }
  return {false, component, check, "<no such result>"};
}

fs::path fixture(const std::string& name) {
  return fs::path(NOISEBENCH_TEST_FIXTURE_DIR) / name / ("lib" + name + ".so");
}

class BundledPlugin : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledPlugin, PassesEveryCheck) {
  const auto results = check_library(fs::path(NOISEBENCH_TEST_PLUGIN_DIR) / GetParam());
  ASSERT_FALSE(results.empty());
  EXPECT_TRUE(noisebench::cli::all_passed(results)) << failures(results);
  // Every component got past creation to its behavioural checks.
  EXPECT_TRUE(std::any_of(results.begin(), results.end(), [](const auto& r) { return r.check == "determinism"; }));
}

INSTANTIATE_TEST_SUITE_P(Sdk, BundledPlugin, ::testing::ValuesIn(bundled_libraries()), [](const auto& info) {
  std::string n = info.param.substr(0, info.param.size() - 3);
  std::replace_if(
      n.begin(), n.end(), [](char c) { return !std::isalnum(c); }, '_');
  return n;
});

TEST(Conformance, FindsEachFaultOfTheMisbehavingComponents) {
  const auto results = check_library(NOISEBENCH_TEST_MISBEHAVING);
  struct Expect {
    const char* component;
    const char* check;
    const char* detail;
  };
  const Expect expected[] = {
      {"inverted_bounds", "info", "bounds must have finite lower < upper, got [1, -1] in coordinate 0"},
      {"global_state", "determinism", "a fresh instance with the same seed gave different values"},
      {"BadName", "descriptor", "name must be lower_snake"},
      {"no_true_value", "evaluate",
       "problem 'no_true_value': evaluate_true failed: this problem has no noise-free value (its info has "
       "has_true_value, the default: implement evaluate_true, or set has_true_value = false for a problem without "
       "one)"},
      {"bad_default", "schema", "the default breaks its own rule: bad_default: sigma must be a number >= 0, got -1.0"},
      {"escapes_bounds", "bounds", "candidates outside the problem's bounds"},
      {"ignores_stop", "budget", "called evaluate 50 times after the objective stopped"},
      {"unseeded", "determinism", "two runs with the same seeds differ in the recommendation"},
  };
  for (const auto& e : expected) {
    const CheckResult r = find(results, e.component, e.check);
    EXPECT_FALSE(r.passed) << e.component << ": " << e.check << " should fail";
    EXPECT_NE(r.detail.find(e.detail), std::string::npos) << noisebench::cli::format_check(r);
  }
  // Apart from its fault each component is fine: its other checks pass.
  EXPECT_TRUE(find(results, "escapes_bounds", "determinism").passed);
  EXPECT_TRUE(find(results, "escapes_bounds", "budget").passed);
  EXPECT_TRUE(find(results, "unseeded", "bounds").passed);
  EXPECT_TRUE(find(results, "global_state", "evaluate").passed);
}

TEST(Conformance, CreateFailureIsAFailedCheckWithThePluginsMessage) {
  const auto fails = check_library(fixture("create_fails"));
  const auto r = find(fails, "fixture_create_fails", "create");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.detail, "create_fails: no resources for this component");

  const auto throws = check_library(fixture("create_throws"));
  const auto t = find(throws, "fixture_create_throws", "create");
  EXPECT_FALSE(t.passed);
  EXPECT_EQ(t.detail, "create_throws: constructor refused");
  EXPECT_FALSE(noisebench::cli::all_passed(throws));
}

TEST(Conformance, BrokenLibrariesAreRefusedByTheLoader) {
  noisebench::Registry reg;
  EXPECT_THROW(reg.load_library(fixture("no_entry")), noisebench::PluginLoadError);
  EXPECT_THROW(reg.load_library(fixture("wrong_abi")), noisebench::AbiMismatchError);
}

TEST(Conformance, FaultyProblemIsHealthyByDefaultAndCaughtWhenItThrows) {
  const auto healthy = check_library(fixture("faulty"));
  EXPECT_TRUE(noisebench::cli::all_passed(healthy)) << failures(healthy);

  CheckOptions throwing;
  throwing.params = {{"mode", "throw"}};
  const auto r = find(check_library(fixture("faulty"), throwing), "faulty", "evaluate");
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.detail, "problem 'faulty': evaluate failed: faulty: evaluate threw on purpose");

  CheckOptions nan;
  nan.params = {{"mode", "nan"}};
  const auto n = find(check_library(fixture("faulty"), nan), "faulty", "evaluate");
  EXPECT_FALSE(n.passed);
  EXPECT_NE(n.detail.find("value 0 of a batch of 5 is nan"), std::string::npos) << n.detail;
}

TEST(Conformance, ParamsAreCheckedAgainstTheSchema) {
  CheckOptions bad;
  bad.params = {{"mode", "explode"}};
  const auto r = find(check_library(fixture("faulty"), bad), "faulty", "params");
  EXPECT_FALSE(r.passed);
  EXPECT_NE(r.detail.find("faulty: mode must be one of"), std::string::npos) << r.detail;
}

TEST(Conformance, UnknownComponentIsAFailure) {
  CheckOptions only;
  only.component = "spehre";
  const auto results = check_library(fixture("faulty"), only);
  ASSERT_EQ(results.size(), 1U);
  EXPECT_FALSE(results[0].passed);
  EXPECT_EQ(results[0].detail, "the library has no component of that name (it has faulty)");
}

}  // namespace
