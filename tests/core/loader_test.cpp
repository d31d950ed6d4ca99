#include <noisebench/error.hpp>
#include <noisebench/loader.hpp>
#include <noisebench/version.hpp>

#include <gtest/gtest.h>

#include <memory>
#include <typeinfo>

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
  try {
    test::bundled().get("pso", ComponentKind::problem);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "'pso' is an optimizer component, expected a component of kind problem");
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
    EXPECT_STREQ(e.what(), "problem 'sphere': evaluate failed: candidates have 2 rows, expected dimension 3");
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

TEST(Loader, ALibraryWithoutTheEntrySymbolInADirectoryIsPassedOver) {
  // A helper library built next to a plugin is not an error when the
  // directory is scanned; asked for by name, it still is.
  Registry reg;
  reg.load_directory(fixture("no_entry").parent_path());
  EXPECT_TRUE(reg.libraries().empty());
  EXPECT_THROW(reg.load_library(fixture("no_entry")), PluginLoadError);
}

TEST(Loader, APluginBuiltAgainstAnotherStringAbiIsRefusedWhenOpened) {
  // Its calls into the SDK name symbols the SDK does not have: the loader
  // resolves them at once and refuses the library, instead of the process
  // dying at the first call (in the plugin's registration).
  const auto lib = fs::weakly_canonical(fixture("old_cxx_abi"));
  const std::string msg = load_error(lib);
  EXPECT_EQ(msg.rfind(lib.string() + ": cannot load library: " + lib.string() + ": undefined symbol: _ZN", 0), 0u)
      << msg;
  EXPECT_NE(msg.find("; it was built against another noisebench SDK or C++ standard library ABI: rebuild "
                     "libold_cxx_abi.so against noisebench"),
            std::string::npos)
      << msg;
  Registry reg;
  EXPECT_THROW(reg.load_directory(lib.parent_path()), PluginLoadError);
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

// A plugin's ParameterError, ConfigError and EvaluationError reach the host as
// the same type, wherever they are thrown; anything else becomes the type the
// call implies. The host adds the component's name once.
namespace {

const Registry& error_kinds() {
  static const std::unique_ptr<Registry> reg = [] {
    auto r = std::make_unique<Registry>();
    r->load_library(fixture("error_kinds"));
    return r;
  }();
  return *reg;
}

nlohmann::json throwing(const char* kind, const char* where) { return {{"throw", kind}, {"where", where}}; }

/// Calls f and returns the message of what it throws, failing unless that is
/// exactly an E (not a type derived from it: a ConfigError must not come
/// back as a ParameterError, nor the reverse).
template <class E, class F>
std::string caught(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    EXPECT_TRUE(typeid(e) == typeid(E)) << "threw " << typeid(e).name() << " instead of " << typeid(E).name() << ": "
                                        << e.what();
    return e.what();
  }
  ADD_FAILURE() << "did not throw";
  return "";
}

}  // namespace

TEST(LoaderErrors, CreateKeepsTheKindAndThePluginsMessage) {
  const auto& reg = error_kinds();
  const auto create = [&](const char* kind) {
    return [&reg, kind] { reg.make_problem("error_kinds_problem", throwing(kind, "create")); };
  };
  EXPECT_EQ(caught<ParameterError>(create("parameter")), "thrown in create as parameter");
  EXPECT_EQ(caught<ConfigError>(create("configuration")), "thrown in create as configuration");
  EXPECT_EQ(caught<EvaluationError>(create("evaluation")), "thrown in create as evaluation");
  // Any other exception: a create failure is a configuration error.
  EXPECT_EQ(caught<ConfigError>(create("other")), "thrown in create as other");
}

TEST(LoaderErrors, EvaluateAndRunKeepTheKindWithOnePrefix) {
  const auto& reg = error_kinds();
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(1, 1);
  Eigen::VectorXd f(1);
  Rng rng(1);
  const auto evaluate = [&](const char* kind) {
    auto p = reg.make_problem("error_kinds_problem", throwing(kind, "evaluate"));
    return [p = std::shared_ptr<Problem>(std::move(p)), &x, &f, &rng] { p->evaluate(x, f, rng); };
  };
  EXPECT_EQ(caught<ParameterError>(evaluate("parameter")),
            "problem 'error_kinds_problem': evaluate failed: thrown in evaluate as parameter");
  EXPECT_EQ(caught<ConfigError>(evaluate("configuration")),
            "problem 'error_kinds_problem': evaluate failed: thrown in evaluate as configuration");
  EXPECT_EQ(caught<EvaluationError>(evaluate("evaluation")),
            "problem 'error_kinds_problem': evaluate failed: thrown in evaluate as evaluation");
  // Any other exception while evaluating fails the run: an EvaluationError.
  EXPECT_EQ(caught<EvaluationError>(evaluate("other")),
            "problem 'error_kinds_problem': evaluate failed: thrown in evaluate as other");

  // evaluate_true crosses the boundary the same way.
  const auto evaluate_true = [&](const char* kind) {
    auto p = reg.make_problem("error_kinds_problem", throwing(kind, "evaluate_true"));
    return [p = std::shared_ptr<Problem>(std::move(p)), &x, &f] { p->evaluate_true(x, f); };
  };
  EXPECT_EQ(caught<ParameterError>(evaluate_true("parameter")),
            "problem 'error_kinds_problem': evaluate_true failed: thrown in evaluate_true as parameter");
  EXPECT_EQ(caught<EvaluationError>(evaluate_true("other")),
            "problem 'error_kinds_problem': evaluate_true failed: thrown in evaluate_true as other");

  // Each failure is reported with its own message, however many came before,
  // and a call that succeeds after one reports nothing.
  {
    auto p = reg.make_problem("error_kinds_problem", throwing("evaluation", "evaluate"));
    const std::string expected = "problem 'error_kinds_problem': evaluate failed: thrown in evaluate as evaluation";
    for (int k = 0; k < 3; ++k) EXPECT_EQ(caught<EvaluationError>([&] { p->evaluate(x, f, rng); }), expected);
    x(0, 0) = 0.25;
    EXPECT_NO_THROW(p->evaluate_true(x, f));
    EXPECT_EQ(f[0], 0.25);
    EXPECT_EQ(caught<EvaluationError>([&] { p->evaluate(x, f, rng); }), expected);
  }

  // So does a noise model's apply.
  const auto apply = [&](const char* kind) {
    auto n = reg.make_noise("error_kinds_noise", throwing(kind, "apply"));
    return [n = std::shared_ptr<NoiseModel>(std::move(n)), &x, &f, &rng] { n->apply(x, f, rng); };
  };
  EXPECT_EQ(caught<ParameterError>(apply("parameter")),
            "noise 'error_kinds_noise': apply failed: thrown in apply as parameter");
  EXPECT_EQ(caught<ConfigError>(apply("configuration")),
            "noise 'error_kinds_noise': apply failed: thrown in apply as configuration");
  EXPECT_EQ(caught<EvaluationError>(apply("evaluation")),
            "noise 'error_kinds_noise': apply failed: thrown in apply as evaluation");
  EXPECT_EQ(caught<EvaluationError>(apply("other")),
            "noise 'error_kinds_noise': apply failed: thrown in apply as other");

  NullObserver observer;
  RunContext ctx{rng, rng, observer};
  const auto run = [&](const char* kind) {
    auto o = std::shared_ptr<Optimizer>(reg.make_optimizer("error_kinds_optimizer", throwing(kind, "evaluate")));
    return [o, &ctx] {
      struct Nothing final : Objective {
        ProblemInfo i;
        const ProblemInfo& info() const noexcept override { return i; }
        std::int64_t budget() const noexcept override { return 0; }
        std::int64_t used() const noexcept override { return 0; }
        bool stopped() const noexcept override { return true; }
        EvalResult evaluate(const CandidatesRef&, ValuesRef) noexcept override { return {}; }
      } objective;
      o->run(objective, ctx);
    };
  };
  EXPECT_EQ(caught<ParameterError>(run("parameter")),
            "optimizer 'error_kinds_optimizer': run failed: thrown in evaluate as parameter");
  EXPECT_EQ(caught<EvaluationError>(run("evaluation")),
            "optimizer 'error_kinds_optimizer': run failed: thrown in evaluate as evaluation");
  EXPECT_EQ(caught<EvaluationError>(run("other")),
            "optimizer 'error_kinds_optimizer': run failed: thrown in evaluate as other");
}

TEST(LoaderErrors, CheckKeepsTheKindWithOnePrefix) {
  const auto& reg = error_kinds();
  ProblemInfo info;
  info.dimension = 1;
  const auto check = [&](const char* kind) {
    auto o = std::shared_ptr<Optimizer>(reg.make_optimizer("error_kinds_optimizer", throwing(kind, "check")));
    return [o, &info] { o->check(info); };
  };
  EXPECT_EQ(caught<ParameterError>(check("parameter")),
            "optimizer 'error_kinds_optimizer': thrown in check as parameter");
  EXPECT_EQ(caught<ConfigError>(check("configuration")),
            "optimizer 'error_kinds_optimizer': thrown in check as configuration");
  EXPECT_EQ(caught<EvaluationError>(check("evaluation")),
            "optimizer 'error_kinds_optimizer': thrown in check as evaluation");
  // Any other exception: a refusal of the setup, a ConfigError.
  EXPECT_EQ(caught<ConfigError>(check("other")), "optimizer 'error_kinds_optimizer': thrown in check as other");
}
