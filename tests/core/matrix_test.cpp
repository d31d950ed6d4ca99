#include <noisebench/error.hpp>
#include <noisebench/matrix.hpp>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace noisebench;
using nlohmann::json;

namespace {

json base() {
  return json::parse(R"({
    "name": "t", "seed": 3, "runs": 2, "budget": {"evaluations": 100},
    "problems": [{"plugin": "sphere", "params": {"dimension": 4}}],
    "noise": [{"plugin": "gaussian", "sweep": {"sigma": [0, 0.5, 1]}}],
    "optimizers": [{"label": "RS", "plugin": "random_search"}]
  })");
}

std::string error_of(const json& doc) {
  try {
    Matrix::from_json(doc, "m.json", test::bundled());
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Matrix, ExpandsSweepsIntoCells) {
  const Matrix m = Matrix::from_json(base(), "m.json", test::bundled());
  ASSERT_EQ(m.cells.size(), 3u);
  EXPECT_EQ(m.run_count(), 6u);
  EXPECT_EQ(m.cells[1].noise.label, "gaussian(sigma=0.5)");
  EXPECT_EQ(m.cells[1].noise.layers[0].params.at("sigma"), 0.5);
  EXPECT_EQ(m.cells[2].key, "sphere|gaussian(sigma=1)|RS");
  EXPECT_EQ(m.cells[0].problem.params.at("dimension"), 4);
  EXPECT_EQ(m.cells[0].problem.params.at("lower"), -5.12);  // default filled in
  EXPECT_EQ(m.cells[0].budget, 100);
}

TEST(Matrix, ProductOfSeveralSweptParameters) {
  json d = base();
  d["problems"][0] = json::parse(R"({"plugin": "sphere", "sweep": {"dimension": [2, 3], "upper": [1, 2, 3]}})");
  const Matrix m = Matrix::from_json(d, "m.json", test::bundled());
  EXPECT_EQ(m.cells.size(), 2u * 3u * 3u);
  EXPECT_EQ(m.cells[0].problem.label, "sphere(dimension=2,upper=1)");
}

TEST(Matrix, SweepRangesExpandToEveryValue) {
  json d = base();
  d["problems"][0] = json::parse(R"({"plugin": "bbob", "sweep": {"function": {"from": 1, "to": 24},
                                      "dimension": {"from": 2, "to": 10, "step": 4}}})");
  const Matrix m = Matrix::from_json(d, "m.json", test::bundled());
  EXPECT_EQ(m.cells.size(), 24u * 3u * 3u);
  EXPECT_EQ(m.cells[0].problem.params.at("dimension"), 2);
  EXPECT_EQ(m.cells[3].problem.params.at("function"), 2);  // the last parameter (alphabetically) varies fastest
  EXPECT_EQ(m.cells[24 * 3].problem.params.at("dimension"), 6);
  EXPECT_EQ(m.cells.back().problem.params.at("function"), 24);
  EXPECT_EQ(m.cells.back().problem.params.at("dimension"), 10);
  EXPECT_EQ(m.cells[0].problem.label, "bbob(dimension=2,function=1)");

  json n = base();
  n["noise"][0]["sweep"]["sigma"] = json::parse(R"({"from": 0, "to": 1, "step": 0.25})");
  const Matrix mn = Matrix::from_json(n, "m.json", test::bundled());
  ASSERT_EQ(mn.cells.size(), 5u);
  EXPECT_EQ(mn.cells[4].noise.layers[0].params.at("sigma"), 1.0);

  // Decimal steps give the decimal values, never one above `to`.
  n["noise"][0]["sweep"]["sigma"] = json::parse(R"({"from": 0, "to": 0.3, "step": 0.1})");
  const Matrix md = Matrix::from_json(n, "m.json", test::bundled());
  ASSERT_EQ(md.cells.size(), 4u);
  EXPECT_EQ(md.cells[3].noise.layers[0].params.at("sigma").get<double>(), 0.3);
  EXPECT_EQ(md.cells[3].noise.label, "gaussian(sigma=0.3)");
  n["noise"][0]["sweep"]["sigma"] = json::parse(R"({"from": 0.05, "to": 0.35, "step": 0.15})");
  const Matrix me = Matrix::from_json(n, "m.json", test::bundled());
  ASSERT_EQ(me.cells.size(), 3u);
  EXPECT_EQ(me.cells[1].noise.label, "gaussian(sigma=0.2)");
  EXPECT_EQ(me.cells[2].noise.label, "gaussian(sigma=0.35)");
}

TEST(Matrix, SweepRangeErrors) {
  json d = base();
  auto range = [&](const char* text) {
    d["noise"][0]["sweep"]["sigma"] = json::parse(text);
    return error_of(d);
  };
  EXPECT_EQ(range(R"({"from": 0})"),
            "m.json: sweep.sigma must have 'to' (a range is {\"from\": a, \"to\": b}), got {\"from\":0} "
            "(at /noise/0/sweep/sigma)");
  EXPECT_EQ(range(R"({"from": 0, "to": 1, "step": 0})"),
            "m.json: sweep.sigma.step must be > 0, got 0 (at /noise/0/sweep/sigma/step)");
  EXPECT_EQ(range(R"({"from": 2, "to": 1})"),
            "m.json: sweep.sigma.to must be >= from (2), got 1 (at /noise/0/sweep/sigma/to)");
  EXPECT_EQ(range(R"({"from": "a", "to": 1})"),
            "m.json: sweep.sigma.from must be a number, got \"a\" (at /noise/0/sweep/sigma/from)");
  EXPECT_EQ(range(R"({"from": 0, "to": 1, "by": 1})"),
            "m.json: unknown field 'by'; did you mean 'to'? (at /noise/0/sweep/sigma/by)");
  EXPECT_EQ(range(R"({"from": -2, "to": 1})"),
            "gaussian: sigma must be a number >= 0, got -2 (at /noise/0/sweep/sigma in m.json)");
  EXPECT_NE(range(R"({"from": 0, "to": 1e9})").find("expand to at most 100000 values"), std::string::npos);
}

TEST(Matrix, IntegerRangesAreCountedExactlyNearTheEndsOfInt64) {
  // In double, 2^62, 2^62 + 1 and 2^62 + 2 are one number: the range is
  // counted in integers, and every value is one the user could have listed.
  json d = base();
  auto sigmas = [&](const char* range) {
    d["noise"][0]["sweep"]["sigma"] = json::parse(range);
    const Matrix m = Matrix::from_json(d, "m.json", test::bundled());
    std::vector<std::string> labels;
    for (const auto& c : m.cells) labels.push_back(c.noise.label);
    return labels;
  };
  EXPECT_EQ(sigmas(R"({"from": 4611686018427387904, "to": 4611686018427387906})"),
            (std::vector<std::string>{"gaussian(sigma=4611686018427387904)", "gaussian(sigma=4611686018427387905)",
                                      "gaussian(sigma=4611686018427387906)"}));
  EXPECT_EQ(sigmas(R"({"from": 9223372036854775806, "to": 9223372036854775808})"),
            (std::vector<std::string>{"gaussian(sigma=9223372036854775806)", "gaussian(sigma=9223372036854775807)",
                                      "gaussian(sigma=9223372036854775808)"}));
  EXPECT_EQ(sigmas(R"({"from": 18446744073709551610, "to": 18446744073709551615, "step": 5})"),
            (std::vector<std::string>{"gaussian(sigma=18446744073709551610)", "gaussian(sigma=18446744073709551615)"}));
  // The steps and the order are integer comparisons too.
  d["noise"][0]["sweep"]["sigma"] = json::parse(R"({"from": 4611686018427387905, "to": 4611686018427387904})");
  EXPECT_EQ(error_of(d),
            "m.json: sweep.sigma.to must be >= from (4611686018427387905), got 4611686018427387904 (at "
            "/noise/0/sweep/sigma/to)");
  d["noise"][0]["sweep"]["sigma"] = json::parse(R"({"from": -9223372036854775808, "to": 18446744073709551615})");
  EXPECT_EQ(error_of(d),
            "m.json: sweep.sigma must expand to at most 100000 values, got "
            "{\"from\":-9223372036854775808,\"to\":18446744073709551615} (at /noise/0/sweep/sigma)");
}

TEST(Matrix, EmptySweepsSchemasAndLabelsWithOuterSpacesAreRefused) {
  json d = base();
  d["problems"][0]["sweep"] = json::object();
  EXPECT_EQ(error_of(d),
            "m.json: sweep must name at least one parameter (leave 'sweep' out to run the entry as it is), got {} "
            "(at /problems/0/sweep)");
  d = base();
  d["$schema"] = 3;
  EXPECT_EQ(error_of(d), "m.json: $schema must be a non-empty string, got 3 (at /$schema)");
  d["$schema"] = "../docs/matrix.schema.json";
  EXPECT_EQ(error_of(d), "");
  d = base();
  d["optimizers"][0]["label"] = "   ";
  EXPECT_EQ(error_of(d), "m.json: label must not begin or end with a space, got \"   \" (at /optimizers/0/label)");
  d["optimizers"][0]["label"] = "RS ";
  EXPECT_EQ(error_of(d), "m.json: label must not begin or end with a space, got \"RS \" (at /optimizers/0/label)");
  d["optimizers"][0]["label"] = "random search";
  EXPECT_EQ(error_of(d), "");
  d = base();
  d["name"] = " t";
  EXPECT_EQ(error_of(d), "m.json: name must not begin or end with a space, got \" t\" (at /name)");
}

TEST(Matrix, AComponentsOwnRefusalPointsAtTheParameterItNames) {
  json d = base();
  d["problems"][0] = json::parse(R"({"plugin": "khepera", "params": {"scenario": 3}, "sweep": {"robots": [1, 2]}})");
  EXPECT_EQ(error_of(d), "m.json: khepera: robots must be >= 2 in scenario 3, got 1 (at /problems/0/sweep/robots)");
  d = base();
  d["optimizers"][0] = json::parse(R"({"plugin": "nlopt", "params": {"algorithm": "LN_BOBYQAA"}})");
  EXPECT_NE(error_of(d).find("did you mean 'LN_BOBYQA'? (at /optimizers/0/params/algorithm)"), std::string::npos)
      << error_of(d);
}

TEST(Matrix, ASweepValueGivenTwiceIsRefusedWhereItRepeats) {
  json d = base();
  d["problems"][0]["sweep"] = json::parse(R"({"dimension": [2, 3, 2.0]})");
  d["problems"][0]["params"].erase("dimension");
  EXPECT_EQ(error_of(d),
            "m.json: sweep.dimension must hold distinct values (entry 2 repeats entry 0), got 2.0 (at "
            "/problems/0/sweep/dimension/2)");
}

TEST(Matrix, LabelTemplatesFillInParameters) {
  json d = base();
  d["problems"][0] = json::parse(R"({"plugin": "bbob", "label": "f{function:02}-i{instance:02}-d{dimension:02}",
                                      "sweep": {"function": [3, 21], "dimension": [5, 40]}})");
  const Matrix m = Matrix::from_json(d, "m.json", test::bundled());
  ASSERT_EQ(m.cells.size(), 4u * 3u);
  EXPECT_EQ(m.cells[0].problem.label, "f03-i01-d05");
  EXPECT_EQ(m.cells.back().problem.label, "f21-i01-d40");
  d["problems"][0]["label"] = "f{functoin}";
  EXPECT_EQ(error_of(d),
            "m.json: label must name a parameter in {functoin}, got \"f{functoin}\"; did you mean 'function'? "
            "(at /problems/0/label)");
  d["problems"][0]["label"] = "f{function:2}";
  EXPECT_NE(error_of(d).find("write a placeholder as {name} or {name:0W}"), std::string::npos);
  // A width too large to parse, or beyond any whole number's length.
  for (const char* label : {"d{dimension:0999999999999}", "d{dimension:021}", "d{dimension:00}"}) {
    d["problems"][0]["label"] = label;
    EXPECT_EQ(error_of(d), fmt::format("m.json: label must write a placeholder as {{name}} or {{name:0W}} (W from 1 "
                                       "to 20, zero-padded), got \"{}\" (at /problems/0/label)",
                                       label));
  }
  // Padding is for whole numbers only.
  d["problems"][0] = json::parse(R"({"plugin": "sphere", "label": "s{lower:03}", "sweep": {"lower": [-0.5, -1]}})");
  EXPECT_EQ(error_of(d),
            "m.json: label must pad only whole numbers with {lower:03}; 'lower' is -0.5, got \"s{lower:03}\" "
            "(at /problems/0/label)");
}

TEST(Matrix, NoiseStacksAndNoiseFree) {
  json d = base();
  d["noise"] = json::parse(R"([[{"plugin": "gaussian", "params": {"sigma": 1}},
                                {"plugin": "gaussian", "label": "g2", "sweep": {"sigma": [2, 3]}}]])");
  Matrix m = Matrix::from_json(d, "m.json", test::bundled());
  ASSERT_EQ(m.cells.size(), 2u);
  EXPECT_EQ(m.cells[0].noise.layers.size(), 2u);
  EXPECT_EQ(m.cells[1].noise.label, "gaussian+g2(sigma=3)");
  d.erase("noise");
  m = Matrix::from_json(d, "m.json", test::bundled());
  ASSERT_EQ(m.cells.size(), 1u);
  EXPECT_EQ(m.cells[0].noise.label, "none");
  EXPECT_TRUE(m.cells[0].noise.layers.empty());
}

TEST(Matrix, MoreSpecificBudgetWins) {
  json d = base();
  d["problems"][0]["budget"] = {{"evaluations", 50}};
  d["optimizers"].push_back(
      json::parse(R"({"label": "RS2", "plugin": "random_search", "budget": {"evaluations": 7}})"));
  const Matrix m = Matrix::from_json(d, "m.json", test::bundled());
  EXPECT_EQ(m.cells[0].budget, 50);
  EXPECT_EQ(m.cells[1].budget, 7);
}

TEST(Matrix, SeedsDependOnCellAndRunOnly) {
  const Matrix a = Matrix::from_json(base(), "m.json", test::bundled());
  json d = base();
  d["optimizers"].insert(d["optimizers"].begin(), json::parse(R"({"label": "other", "plugin": "random_search"})"));
  const Matrix b = Matrix::from_json(d, "m.json", test::bundled());
  // Adding a cell does not change the seeds of the others.
  EXPECT_EQ(a.seed_of(a.cells[0], 1), b.seed_of(b.cells[1], 1));
  EXPECT_NE(a.seed_of(a.cells[0], 0), a.seed_of(a.cells[0], 1));
}

TEST(Matrix, BadInputMessages) {
  json d = base();
  d["runs"] = 0;
  EXPECT_EQ(error_of(d), "m.json: runs must be an integer >= 1, got 0 (at /runs)");
  d = base();
  d["budget"]["evaluations"] = 0;
  EXPECT_EQ(error_of(d), "m.json: budget.evaluations must be an integer >= 1, got 0 (at /budget/evaluations)");
  d = base();
  d["runs"] = "five";
  EXPECT_EQ(error_of(d), "m.json: runs must be an integer >= 1, got \"five\" (at /runs)");
  d = base();
  d["optimisers"] = d["optimizers"];
  EXPECT_EQ(error_of(d), "m.json: unknown field 'optimisers'; did you mean 'optimizers'? (at /optimisers)");
  d = base();
  d["problems"][0]["plugin"] = "sphera";
  EXPECT_EQ(error_of(d), "m.json: unknown problem 'sphera'; did you mean 'sphere'? (at /problems/0/plugin)");
  d = base();
  d["problems"][0]["params"]["dimension"] = -3;
  EXPECT_EQ(error_of(d),
            "sphere: dimension must be an integer in [1, 100000], got -3 (at /problems/0/params/dimension in m.json)");
  d = base();
  d["noise"][0]["sweep"]["sigma"] = json::array();
  EXPECT_EQ(error_of(d),
            "m.json: sweep.sigma must be a non-empty array of values or a range {\"from\": a, \"to\": b}, got [] "
            "(at /noise/0/sweep/sigma)");
  d = base();
  d["noise"][0]["sweep"]["sigma"][2] = -1;
  EXPECT_EQ(error_of(d), "gaussian: sigma must be a number >= 0, got -1 (at /noise/0/sweep/sigma/2 in m.json)");
  d = base();
  d["problems"][0]["lable"] = "x";
  EXPECT_EQ(error_of(d), "m.json: unknown field 'lable'; did you mean 'label'? (at /problems/0/lable)");
  d = base();
  d.erase("budget");
  EXPECT_EQ(error_of(d),
            "m.json: budget must be given at the top level or on every problem or optimizer, got null "
            "(at /budget)");
  d = base();
  d["optimizers"].push_back(d["optimizers"][0]);
  EXPECT_EQ(error_of(d),
            "m.json: optimizer label 'RS' is used twice (at /optimizers/0 and /optimizers/1); give one "
            "of them a 'label'");
  d = base();
  d["problems"] = json::array();
  EXPECT_EQ(error_of(d), "m.json: problems must be a non-empty array, got [] (at /problems)");
  d = base();
  d["problems"][0]["params"]["upper"] = -10;
  EXPECT_EQ(error_of(d),
            "m.json: sphere: upper must be greater than lower, got lower -5.12 and upper -10 (at "
            "/problems/0/params/upper)");
  d = base();
  d["assessment"] = {{"mode", "true-value"}};
  EXPECT_EQ(error_of(d),
            "m.json: mode must be one of auto, true_value, reevaluate, got \"true-value\"; did you mean "
            "'true_value'? (at /assessment/mode)");
}

TEST(Matrix, FileErrors) {
  test::TempDir dir;
  try {
    Matrix::load(dir / "missing.json", test::bundled());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              (dir / "missing.json").string() + ": cannot open file: no such file or not readable");
  }
  test::write_file(dir / "bad.json", "{\n  \"name\": \"x\",\n  \"runs\": 3,,\n}\n");
  try {
    Matrix::load(dir / "bad.json", test::bundled());
    FAIL();
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("bad.json: malformed JSON: parse error at line 3, column 13"), std::string::npos) << msg;
  }
}

// ---- bounded inputs ----

TEST(Matrix, ASweepProductTooLargeIsRefusedBeforeExpanding) {
  // 1000 x 1000 values of one entry: refused from the list lengths alone.
  json d = base();
  json many = json::array();
  for (int i = 1; i <= 1000; ++i) many.push_back(i);
  d["problems"][0] = {{"plugin", "sphere"}, {"sweep", {{"dimension", many}, {"lower", many}}}};
  EXPECT_EQ(error_of(d),
            "m.json: sweep must expand to at most 10000 combinations (--max-cells), got "
            "{\"dimension\":[1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,1... (1000000 combinations) "
            "(at /problems/0/sweep)");
  // One list longer than any sweep may be.
  json d2 = base();
  d2["noise"][0]["sweep"]["sigma"] = json(std::vector<double>(200000, 0.5));
  EXPECT_NE(error_of(d2).find("sweep.sigma must list at most 100000 values, got [0.5,0.5,"), std::string::npos)
      << error_of(d2);
  EXPECT_NE(error_of(d2).find("(200000 values) (at /noise/0/sweep/sigma)"), std::string::npos) << error_of(d2);
}

TEST(Matrix, CellAndRunCapsAreCheckedAndCanBeRaised) {
  json d = base();
  d["runs"] = 400000;  // 3 cells x 400000 runs
  EXPECT_EQ(error_of(d),
            "m.json: the matrix must expand to at most 1000000 runs (--max-runs), got 1200000 (3 cells x "
            "400000 runs) (at /runs)");
  MatrixLimits raised;
  raised.max_runs = 2'000'000;
  EXPECT_EQ(Matrix::from_json(d, "m.json", test::bundled(), raised).run_count(), 1'200'000u);
  MatrixLimits few;
  few.max_cells = 3;
  json two = base();
  two["noise"][0]["sweep"]["sigma"] = {0, 1};
  two["problems"].push_back({{"plugin", "rastrigin"}, {"params", {{"dimension", 4}}}});
  try {
    Matrix::from_json(two, "m.json", test::bundled(), few);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "m.json: the matrix must expand to at most 3 cells (--max-cells), got 4 (2 "
              "problems x 2 noise stacks x 1 optimizers)");
  }
}

TEST(Matrix, DeepNestingIsRefusedWithoutRecursingThroughIt) {
  test::TempDir dir;
  const std::size_t depth = 100000;
  test::write_file(dir / "deep.json", std::string(depth, '[') + std::string(depth, ']'));
  try {
    read_json_file(dir / "deep.json");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "deep.json").string() +
                                         ": JSON must nest at most 64 levels deep, got more (at line 1, column 65)");
  }
  // Inside a parameter, built in memory: refused before any message shows it.
  json d = base();
  json v = json::array();
  for (int i = 0; i < 200; ++i) v = json::array({v});
  d["problems"][0]["params"]["deep"] = v;
  EXPECT_EQ(error_of(d), "m.json: JSON must nest at most 64 levels deep, got more");
  // Brackets inside strings do not count.
  EXPECT_EQ(json_depth_exceeded("[\"" + std::string(100, '[') + "\"]"), std::string::npos);
}

TEST(Matrix, LabelsCannotMakeTwoCellsShareAKey) {
  // Problem "p|x" with noise "n" and problem "p" with noise "x|n" would both be "p|x|n|RS".
  json d = base();
  d["problems"] = json::parse(R"([{"plugin": "sphere", "label": "p|x"}, {"plugin": "sphere", "label": "p"}])");
  d["noise"] = json::parse(R"([{"plugin": "gaussian", "label": "n"}, {"plugin": "gaussian", "label": "x|n"}])");
  EXPECT_EQ(error_of(d),
            "m.json: label must not contain '|' (it separates the labels in a cell's key, which seeds its "
            "runs), got \"p|x\" (at /problems/0/label)");
  json d2 = base();
  d2["optimizers"][0]["label"] = std::string(10000, 'L');
  EXPECT_NE(error_of(d2).find("m.json: label must have at most 200 bytes (UTF-8), got \"LLLL"), std::string::npos)
      << error_of(d2);
  EXPECT_NE(error_of(d2).find("(10000 bytes) (at /optimizers/0/label)"), std::string::npos) << error_of(d2);
}

TEST(Matrix, TheNameMustBeOnePathComponent) {
  for (const std::string& name :
       std::vector<std::string>{"../../somewhere/else", "/abs/path", "..", ".", std::string("a\0b", 3), "a\\b"}) {
    json d = base();
    d["name"] = name;
    const std::string e = error_of(d);
    EXPECT_NE(e.find("m.json: name must be a file name of at most 200 bytes (no '/', '\\' or control characters, "
                     "not . or ..): it names the default output directory results/<name>, got "),
              std::string::npos)
        << name << ": " << e;
    EXPECT_NE(e.find("(at /name)"), std::string::npos) << e;
  }
}

TEST(Matrix, NumbersOutOfRangeAreRefusedNotClamped) {
  json d = base();
  d["budget"]["evaluations"] = std::uint64_t{1} << 63;
  EXPECT_EQ(error_of(d),
            "m.json: budget.evaluations must be an integer < 2^63, got 9223372036854775808 (at "
            "/budget/evaluations)");
  json d2 = base();
  d2["assessment"] = {{"final_samples", 1'000'000'000'000}};
  EXPECT_EQ(error_of(d2),
            "m.json: final_samples must be an integer <= 100000, got 1000000000000 (at "
            "/assessment/final_samples)");
  json d3 = base();
  d3["runs"] = 1e30;
  EXPECT_EQ(error_of(d3), "m.json: runs must be an integer <= 1000000, got 1e+30 (at /runs)");
}

TEST(Matrix, FilesThatAreNotJsonDocumentsGetAOneLineError) {
  test::TempDir dir;
  test::write_file(dir / "big.json", "{\"name\": \"x\",\n \"seed\": 1e400}");
  const auto message = [](const std::filesystem::path& p) {
    try {
      read_json_file(p);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(dir / "big.json"), (dir / "big.json").string() +
                                           ": malformed JSON: number overflow parsing '1e400': numbers must fit a "
                                           "double (at line 2, column 10)");
  EXPECT_EQ(message(dir.path()), dir.path().string() + ": must be a JSON file, got a directory");
  EXPECT_EQ(message("/dev/zero"), "/dev/zero: must be a JSON file of at most 64 MiB, got more");
}

TEST(Matrix, EveryProductVariesItsLastListFastest) {
  json d = base();
  d["problems"] = json::parse(R"([{"plugin": "sphere", "label": "p", "sweep": {"dimension": [2, 3], "upper": [1, 2]}},
                                  {"plugin": "rastrigin", "params": {"dimension": 2}}])");
  d["noise"] = json::parse(R"([[{"plugin": "gaussian", "label": "a", "sweep": {"sigma": [1, 2]}},
                                {"plugin": "gaussian", "label": "b", "sweep": {"sigma": [3, 4]}}]])");
  d["optimizers"] = json::parse(R"([{"label": "RS", "plugin": "random_search"},
                                     {"label": "RS2", "plugin": "random_search"}])");
  const Matrix m = Matrix::from_json(d, "m.json", test::bundled());
  // 5 problems (2 x 2 swept, and one) x 4 noise stacks (2 x 2 layers) x 2 optimizers.
  ASSERT_EQ(m.cells.size(), 5u * 4u * 2u);
  std::vector<std::string> problems, noises;
  for (std::size_t i = 0; i < m.cells.size(); ++i) {
    EXPECT_EQ(m.cells[i].index, i);
    EXPECT_EQ(m.cells[i].optimizer.label, i % 2 == 0 ? "RS" : "RS2") << i;
    if (i % 8 == 0) problems.push_back(m.cells[i].problem.label);
    if (i < 8 && i % 2 == 0) noises.push_back(m.cells[i].noise.label);
  }
  EXPECT_EQ(problems, (std::vector<std::string>{"p(dimension=2,upper=1)", "p(dimension=2,upper=2)",
                                                "p(dimension=3,upper=1)", "p(dimension=3,upper=2)", "rastrigin"}));
  EXPECT_EQ(noises, (std::vector<std::string>{"a(sigma=1)+b(sigma=3)", "a(sigma=1)+b(sigma=4)", "a(sigma=2)+b(sigma=3)",
                                              "a(sigma=2)+b(sigma=4)"}));
  EXPECT_EQ(m.cells[9].key, "p(dimension=2,upper=2)|a(sigma=1)+b(sigma=3)|RS2");
}

TEST(Matrix, NamesFromTheInputAreShownOnOneLineCutAndInPointerForm) {
  // Control characters in a key or a plugin name are escaped: one line.
  json d = base();
  d["seed\n"] = 1;
  EXPECT_EQ(error_of(d), "m.json: unknown field 'seed\\n'; did you mean 'seed'? (at /seed\\n)");
  d = base();
  d["problems"][0]["plugin"] = std::string("sphere\0", 7);
  EXPECT_EQ(error_of(d), "m.json: unknown problem 'sphere\\u0000'; did you mean 'sphere'? (at /problems/0/plugin)");
  d = base();
  d["problems"][0]["params"]["dim\x1b[31m"] = 2;
  EXPECT_EQ(error_of(d), "sphere: unknown parameter 'dim\\u001b[31m' (at /problems/0/params/dim\\u001b[31m in m.json)");
  // A long name is cut, with its length.
  d = base();
  d["problems"][0]["plugin"] = std::string(100000, 'q');
  const auto problems = test::bundled().components(ComponentKind::problem).size();
  EXPECT_EQ(error_of(d), "m.json: unknown problem '" + std::string(56, 'q') + "... (100000 bytes)': not among the " +
                             std::to_string(problems) +
                             " loaded problems (noisebench list); a plugin of your own needs --plugin-dir or "
                             "NOISEBENCH_PLUGIN_PATH (at /problems/0/plugin)");
  d = base();
  d[std::string(1000, 'k')] = 1;
  EXPECT_EQ(error_of(d), "m.json: unknown field '" + std::string(56, 'k') + "... (1000 bytes)' (at /" +
                             std::string(56, 'k') + "... (1000 bytes))");
  // Pointers escape '~' and '/' (RFC 6901).
  d = base();
  d["a/b~c"] = 1;
  EXPECT_EQ(error_of(d), "m.json: unknown field 'a/b~c' (at /a~1b~0c)");
  d = base();
  d["problems"][0]["params"]["di/m"] = 2;
  EXPECT_EQ(error_of(d), "sphere: unknown parameter 'di/m' (at /problems/0/params/di~1m in m.json)");
}
