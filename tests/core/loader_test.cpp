#include <noisebench/error.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/version.hpp>

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace noisebench;
namespace fs = std::filesystem;

namespace {

fs::path fixture(const std::string& name) {
  return fs::path(NOISEBENCH_TEST_FIXTURE_DIR) / name / ("lib" + name + ".so");
}

std::string load_error(const fs::path& lib) {
  Registry reg;
  try {
    reg.load_library(lib);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Loader, BundledPluginsProvideTheFirstComponents) {
  const auto& reg = test::bundled();
  for (const char* name : {"sphere", "rosenbrock", "rastrigin", "griewank"}) {
    const ComponentInfo* c = reg.find(name);
    ASSERT_NE(c, nullptr) << name;
    EXPECT_EQ(c->kind, ComponentKind::problem);
    EXPECT_NE(c->schema.find("dimension"), nullptr);
  }
  EXPECT_EQ(reg.get("gaussian", ComponentKind::noise).schema.find("sigma")->doc,
            "standard deviation of the additive noise");
  EXPECT_EQ(reg.get("random_search", ComponentKind::optimizer).kind, ComponentKind::optimizer);
}

TEST(Loader, UnknownNamesSuggestTheClosest) {
  try {
    test::bundled().get("sphre", ComponentKind::problem);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "unknown problem 'sphre'; did you mean 'sphere'?");
  }
  try {
    test::bundled().get("sphere", ComponentKind::optimizer);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "'sphere' is a problem component, expected a component of kind optimizer");
  }
}

TEST(Loader, CreatedComponentsWorkThroughTheBoundary) {
  auto p = test::bundled().make_problem("sphere", {{"dimension", 3}});
  const ProblemInfo info = p->info();
  EXPECT_EQ(info.dimension, 3);
  Eigen::MatrixXd x(3, 2);
  x << 1, 0, 2, 0, 3, 1;
  Eigen::VectorXd f(2);
  Rng rng(1);
  p->evaluate(x, f, rng);
  EXPECT_EQ(f[0], 14.0);
  EXPECT_EQ(f[1], 1.0);
}

TEST(Loader, ExceptionsInPluginsBecomeTypedErrors) {
  auto p = test::bundled().make_problem("sphere", {{"dimension", 3}});
  Eigen::MatrixXd wrong(2, 1);
  Eigen::VectorXd f(1);
  Rng rng(1);
  try {
    p->evaluate(wrong, f, rng);
    FAIL();
  } catch (const EvaluationError& e) {
    EXPECT_STREQ(e.what(), "problem 'sphere': evaluate failed: sphere: candidates have 2 rows, expected dimension 3");
  }
}

TEST(Loader, ParameterRulesOfTheComponentItself) {
  try {
    test::bundled().make_problem("sphere", {{"lower", 1.0}, {"upper", -1.0}});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "sphere: upper must be greater than lower, got lower 1 and upper -1");
  }
}

TEST(Loader, MissingEntrySymbol) {
  const auto lib = fixture("no_entry");
  EXPECT_EQ(load_error(lib), fs::weakly_canonical(lib).string() +
                                 ": not a noisebench plugin (no entry symbol 'noisebench_plugin_entry'; define one "
                                 "with NOISEBENCH_PLUGIN)");
}

TEST(Loader, AnEntrySymbolThatIsAFunctionIsNotAPlugin) {
  // Read as the alias it should be, the function's first bytes would be
  // called as a pointer: a crash. The loader checks the symbol's type first.
  const auto lib = fixture("entry_function");
  EXPECT_EQ(load_error(lib), fs::weakly_canonical(lib).string() +
                                 ": not a noisebench plugin (its entry symbol 'noisebench_plugin_entry' is a function, "
                                 "not the data alias NOISEBENCH_PLUGIN defines; define the plugin with "
                                 "NOISEBENCH_PLUGIN)");
}

TEST(Loader, WrongAbiVersionIsRefusedBeforeAnythingElse) {
  const auto lib = fs::weakly_canonical(fixture("wrong_abi"));
  const std::string msg = load_error(lib);
  EXPECT_EQ(msg, lib.string() + ": plugin ABI version 999 does not match the host's " + std::to_string(kAbiVersion) +
                     "; rebuild libwrong_abi.so against noisebench " + kSdkVersion + " (ABI " +
                     std::to_string(kAbiVersion) + ", toolchain " + host_toolchain() + ")");
  Registry reg;
  EXPECT_THROW(reg.load_library(lib), AbiMismatchError);
}

TEST(Loader, CreateFailureCarriesThePluginMessage) {
  Registry reg;
  reg.load_library(fixture("create_fails"));
  try {
    reg.make_problem("fixture_create_fails");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "create_fails: no resources for this component");
  }
}

TEST(Loader, CreateThatThrowsIsCaughtInThePlugin) {
  Registry reg;
  reg.load_library(fixture("create_throws"));
  try {
    reg.make_problem("fixture_create_throws");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "create_throws: constructor refused");
  }
}

TEST(Loader, DuplicateNamesNameBothFiles) {
  Registry reg;
  reg.load_directory(NOISEBENCH_TEST_PLUGIN_DIR);
  const auto dup = fs::weakly_canonical(fixture("duplicate"));
  try {
    reg.load_library(dup);
    FAIL();
  } catch (const PluginLoadError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("duplicate component name 'sphere': provided by ", 0), 0u) << msg;
    EXPECT_NE(msg.find("libnoisebench_functions.so and by " + dup.string()), std::string::npos) << msg;
  }
}

TEST(Loader, MissingFile) {
  EXPECT_EQ(load_error("/nonexistent/libx.so"), "/nonexistent/libx.so: no such plugin library");
}

TEST(Loader, SearchPathOrder) {
  ::setenv("NOISEBENCH_PLUGIN_PATH", "/a:/b", 1);
  const auto dirs = Registry::search_path({"/first"});
  ::unsetenv("NOISEBENCH_PLUGIN_PATH");
  ASSERT_GE(dirs.size(), 4u);
  EXPECT_EQ(dirs[0], "/first");
  EXPECT_EQ(dirs[1], "/a");
  EXPECT_EQ(dirs[2], "/b");
  EXPECT_EQ(dirs[3].filename(), "plugins");
}

TEST(Loader, ComponentsKeepTheirLibraryLoaded) {
  std::unique_ptr<Problem> p;
  {
    Registry reg;
    reg.load_directory(NOISEBENCH_TEST_PLUGIN_DIR);
    p = reg.make_problem("rastrigin", {{"dimension", 2}});
  }
  // The registry is gone; the problem still works because it holds the library.
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(2, 1);
  Eigen::VectorXd f(1);
  p->evaluate_true(x, f);
  EXPECT_EQ(f[0], 0.0);
}
