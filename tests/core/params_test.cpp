#include <noisebench/error.hpp>
#include <noisebench/params.hpp>

#include <gtest/gtest.h>

using nlohmann::json;
using noisebench::Param;
using noisebench::ParameterError;
using noisebench::Schema;

namespace {

Schema demo() {
  Schema s;
  s.add(Param::integer("swarm_size", 20, "particles").at_least(1));
  s.add(Param::number("w", 0.6, "inertia").at_least(0.0).at_most(2.0));
  s.add(Param::choice("topology", "ring", {"ring", "global"}, "neighbourhood"));
  s.add(Param::boolean("reevaluate", false, "re-evaluate personal bests"));
  s.add(Param::aggregate("aggregate", "mean", "how to combine"));
  s.add(Param::number_list("weights", json::array(), "fixed weights"));
  return s;
}

std::string error_of(const json& given) {
  try {
    demo().resolve(given, "pso", "/optimizers/0/params", "m.json");
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Params, DefaultsAreFilledIn) {
  const json r = demo().resolve(json{{"w", 0.7}}, "pso", "", "");
  EXPECT_EQ(r.at("swarm_size"), 20);
  EXPECT_EQ(r.at("w"), 0.7);
  EXPECT_EQ(r.at("topology"), "ring");
  EXPECT_EQ(r.at("aggregate"), "mean");
}

TEST(Params, ErrorsNameSubjectFieldRuleValueAndPlace) {
  EXPECT_EQ(error_of({{"w", 3}}), "pso: w must be a number in [0, 2], got 3 (at /optimizers/0/params/w in m.json)");
  EXPECT_EQ(error_of({{"swarm_size", 0}}),
            "pso: swarm_size must be an integer >= 1, got 0 (at /optimizers/0/params/swarm_size in m.json)");
  EXPECT_EQ(error_of({{"swarm_size", 2.5}}),
            "pso: swarm_size must be an integer >= 1, got 2.5 (at /optimizers/0/params/swarm_size in m.json)");
  EXPECT_EQ(error_of({{"topology", "rign"}}),
            "pso: topology must be one of ring, global, got \"rign\"; did you mean 'ring'? (at "
            "/optimizers/0/params/topology in m.json)");
  EXPECT_EQ(error_of({{"swarm_sise", 10}}),
            "pso: unknown parameter 'swarm_sise'; did you mean 'swarm_size'? (at /optimizers/0/params/swarm_sise in "
            "m.json)");
  EXPECT_EQ(error_of({{"reevaluate", "yes"}}),
            "pso: reevaluate must be true or false, got \"yes\" (at /optimizers/0/params/reevaluate in m.json)");
  EXPECT_NE(error_of({{"aggregate", "avg"}}).find("aggregate must be one of worst, best, mean, median"),
            std::string::npos);
  EXPECT_NE(error_of({{"weights", {1, "x"}}}).find("weights must be a list of numbers"), std::string::npos);
  EXPECT_EQ(error_of(json::array()), "pso: params must be an object, got [] (at /optimizers/0/params in m.json)");
}

TEST(Params, IntegralFloatsBecomeIntegers) {
  const json r = demo().resolve(json{{"swarm_size", 30.0}}, "pso", "", "");
  EXPECT_TRUE(r.at("swarm_size").is_number_integer());
}

TEST(Params, SchemaRoundTripsThroughJson) {
  const Schema s = Schema::from_json(demo().to_json());
  ASSERT_EQ(s.params().size(), 6u);
  EXPECT_EQ(s.find("w")->rule(), "be a number in [0, 2]");
  EXPECT_EQ(s.find("topology")->choices.size(), 2u);
}

TEST(Params, PresetsOverrideDefaultsOnly) {
  const Schema s = demo().with_defaults({{"reevaluate", true}, {"aggregate", "worst"}});
  const json r = s.resolve(nullptr, "pso_min", "", "");
  EXPECT_EQ(r.at("reevaluate"), true);
  EXPECT_EQ(r.at("aggregate"), "worst");
  EXPECT_THROW(demo().with_defaults({{"nope", 1}}), noisebench::PluginLoadError);
}

TEST(Params, RequiredParameters) {
  Schema s;
  s.add(Param::string("algorithm", "", "which").mandatory());
  EXPECT_THROW(s.resolve(json::object(), "nlopt", "", ""), ParameterError);
  // The factory's default is dropped: a mandatory parameter has none, in
  // the schema and in the descriptor's JSON the host reads.
  EXPECT_TRUE(s.find("algorithm")->default_value.is_null());
  EXPECT_TRUE(s.to_json().at(0).at("default").is_null());
  EXPECT_TRUE(Schema::from_json(s.to_json()).find("algorithm")->required);
  EXPECT_EQ(s.resolve(json{{"algorithm", "LN_SBPLX"}}, "nlopt", "", "").at("algorithm"), "LN_SBPLX");
  // A preset that gives it a default makes it optional, in the descriptor too.
  const Schema preset = Schema::from_json(s.with_defaults({{"algorithm", "LN_COBYLA"}}).to_json());
  EXPECT_FALSE(preset.find("algorithm")->required);
  EXPECT_EQ(preset.resolve(nullptr, "nlopt_cobyla", "", "").at("algorithm"), "LN_COBYLA");
}

TEST(Params, ADefaultThatBreaksItsOwnRuleIsRefusedWhenResolved) {
  // A given value overrides it; left to the default, the component's fault
  // is reported instead of reaching its constructor.
  Schema s;
  s.add(Param::number("width", -1.0, "a default outside its own range").at_least(0.0));
  EXPECT_EQ(s.resolve(json{{"width", 2.0}}, "bad", "", "").at("width"), 2.0);
  try {
    s.resolve(json::object(), "bad", "/noise/0/params", "m.json");
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(),
                 "bad: the default of width, -1.0, breaks its own rule (must be a number >= 0): a fault of the "
                 "component; give width in the matrix (at /noise/0/params in m.json)");
  }
}

TEST(Params, AShortenedValueInAMessageIsStillValidUtf8) {
  // One ASCII letter, then 70 two-byte characters: cut at 57 bytes, the
  // text would end with the first byte of one.
  std::string text = "x";
  for (int i = 0; i < 70; ++i) text += "\xc3\xa9";  // e acute
  const std::string shown = noisebench::show_value(json(text));
  ASSERT_GT(shown.size(), 5u);
  EXPECT_EQ(shown.substr(shown.size() - 3), "...");
  const std::string body = shown.substr(0, shown.size() - 3);
  ASSERT_EQ(body.substr(0, 2), "\"x");
  const std::string chars = body.substr(2);
  ASSERT_EQ(chars.size() % 2, 0u) << "a character cut in half";
  for (std::size_t k = 0; k < chars.size(); k += 2) EXPECT_EQ(chars.substr(k, 2), "\xc3\xa9") << k;
  // Invalid bytes become U+FFFD, so the message is valid UTF-8 too.
  EXPECT_EQ(noisebench::show_value(json(std::string("a\xff"))), "\"a\xef\xbf\xbd\"");
}
