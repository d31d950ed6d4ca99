// `noisebench check-plugin` as a user runs it: one line per check, exit 0
// when all pass, 1 when a check fails, 2 when the library cannot be loaded
// (with the loader's message saying what to rebuild).
#include <gtest/gtest.h>

#include "test_support.hpp"

#include <string>

namespace {

using noisebench::test::noisebench;

std::string fixture(const std::string& name) {
  return std::string("'") + NOISEBENCH_TEST_FIXTURE_DIR + "/" + name + "/lib" + name + ".so'";
}

TEST(CheckPluginCommand, BundledFunctionsPass) {
  const auto r =
      noisebench(std::string("check-plugin '") + NOISEBENCH_TEST_PLUGIN_DIR + "/libnoisebench_functions.so'");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("PASS sphere: determinism: same seed, bit-identical values"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("FAIL"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" failed\n"), std::string::npos) << r.out;
}

TEST(CheckPluginCommand, NoEntrySymbolIsALoadError) {
  const auto r = noisebench("check-plugin " + fixture("no_entry"));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("not a noisebench plugin (no entry symbol 'noisebench_plugin_entry'"), std::string::npos)
      << r.out;
}

TEST(CheckPluginCommand, WrongAbiSaysWhatToRebuild) {
  const auto r = noisebench("check-plugin " + fixture("wrong_abi"));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("plugin ABI version 999 does not match the host's"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rebuild libwrong_abi.so against noisebench"), std::string::npos) << r.out;
}

TEST(CheckPluginCommand, CreateFailuresFailTheCheck) {
  const auto fails = noisebench("check-plugin " + fixture("create_fails"));
  EXPECT_EQ(fails.exit_code, 1) << fails.out;
  EXPECT_NE(fails.out.find("FAIL fixture_create_fails: create: create_fails: no resources for this component\n"),
            std::string::npos)
      << fails.out;
  const auto throws = noisebench("check-plugin " + fixture("create_throws"));
  EXPECT_EQ(throws.exit_code, 1) << throws.out;
  EXPECT_NE(throws.out.find("FAIL fixture_create_throws: create: create_throws: constructor refused\n"),
            std::string::npos)
      << throws.out;
}

TEST(CheckPluginCommand, ParamsSelectAFaultyMode) {
  const auto ok = noisebench("check-plugin " + fixture("faulty"));
  EXPECT_EQ(ok.exit_code, 0) << ok.out;
  const auto bad =
      noisebench("check-plugin " + fixture("faulty") + " --component faulty --params '{\"mode\": \"throw\"}'");
  EXPECT_EQ(bad.exit_code, 1) << bad.out;
  EXPECT_NE(bad.out.find("FAIL faulty: evaluate: problem 'faulty': evaluate failed: faulty: evaluate threw on purpose"),
            std::string::npos)
      << bad.out;
  // The create line says which parameters the instance was made with.
  EXPECT_NE(ok.out.find("faulty: create: created with the default parameters and destroyed\n"), std::string::npos)
      << ok.out;
  EXPECT_NE(bad.out.find("faulty: create: created with the parameters given and destroyed\n"), std::string::npos)
      << bad.out;
}

TEST(CheckPluginCommand, AMandatoryParameterIsGivenWithParams) {
  // Without a default there is nothing to instantiate: the params line says
  // what to give; with --params every check passes.
  const auto bare = noisebench("check-plugin " + fixture("mandatory"));
  EXPECT_EQ(bare.exit_code, 1) << bare.out;
  EXPECT_NE(bare.out.find("PASS fixture_mandatory: schema: 1 parameter, defaults valid, offset mandatory\n"),
            std::string::npos)
      << bare.out;
  EXPECT_NE(bare.out.find("FAIL fixture_mandatory: params: fixture_mandatory: offset is required (added to every "
                          "value); give the mandatory parameters with --params\n"),
            std::string::npos)
      << bare.out;
  const auto given = noisebench("check-plugin " + fixture("mandatory") + " --params '{\"offset\": 1}'");
  EXPECT_EQ(given.exit_code, 0) << given.out;
  EXPECT_EQ(given.out.find("FAIL"), std::string::npos) << given.out;
  // describe says so instead of showing the factory's default.
  const auto described = noisebench(std::string("--plugin-dir '") + NOISEBENCH_TEST_FIXTURE_DIR +
                                    "/mandatory' describe fixture_mandatory");
  EXPECT_EQ(described.exit_code, 0) << described.out;
  EXPECT_NE(described.out.find("offset                 number      mandatory\n"), std::string::npos) << described.out;
  // And list.
  const auto listed = noisebench(std::string("--plugin-dir '") + NOISEBENCH_TEST_FIXTURE_DIR + "/mandatory' list");
  EXPECT_EQ(listed.exit_code, 0) << listed.out;
  EXPECT_NE(listed.out.find("offset (number, mandatory; must be a number >= 0): added to every value\n"),
            std::string::npos)
      << listed.out;
}

TEST(CheckPluginCommand, UsageErrors) {
  const auto missing = noisebench("check-plugin /nonexistent/libnothing.so");
  EXPECT_EQ(missing.exit_code, 2) << missing.out;
  EXPECT_NE(missing.out.find("/nonexistent/libnothing.so: no such plugin library"), std::string::npos) << missing.out;
  const auto params = noisebench("check-plugin " + fixture("faulty") + " --params '[1]'");
  EXPECT_EQ(params.exit_code, 2) << params.out;
  EXPECT_NE(params.out.find("check-plugin: --params must be a JSON object, got [1]"), std::string::npos) << params.out;
  // A key given twice is refused, as in a matrix, not the last one kept.
  const auto twice = noisebench("check-plugin " + fixture("faulty") + R"( --params '{"mode": "ok", "mode": "throw"}')");
  EXPECT_EQ(twice.exit_code, 2) << twice.out;
  EXPECT_EQ(twice.out,
            "noisebench: error: check-plugin: --params: key 'mode' must appear once in an object, got it twice (at "
            "/mode)\n");
}

}  // namespace

TEST(CheckPluginCommand, ANameAnotherLibraryOnThePluginPathProvidesFails) {
  // The fixture's "sphere" is also the bundled functions plugin's: the
  // runner would refuse to load both, so check-plugin says so.
  const auto r = noisebench::test::noisebench("check-plugin " + fixture("duplicate"));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_NE(r.out.find("FAIL sphere: name: 'sphere' is also provided by "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("libnoisebench_functions.so on the plugin path: the runner refuses both together"),
            std::string::npos)
      << r.out;
  // A library checked while it is on the plugin path itself is no duplicate.
  const auto own = noisebench::test::noisebench(std::string("--plugin-dir '") + NOISEBENCH_TEST_FIXTURE_DIR +
                                                "/faulty' check-plugin " + fixture("faulty"));
  EXPECT_NE(own.out.find("PASS faulty: name: no other library on the plugin path provides it"), std::string::npos)
      << own.out;
}
