// Parameters of the nlopt component: every refusal with its exact message,
// the algorithm table against the linked NLopt, and `noisebench describe`.
#include "nlopt_harness.hpp"

#include <nlopt.hpp>

#include <array>
#include <cstdio>

namespace {

using nbtest::make;
using nbtest::make_error;
using ::testing::HasSubstr;

TEST(NloptParams, DefaultsResolveToSbplx) {
  const auto& info = nbtest::registry().get("nlopt", noisebench::ComponentKind::optimizer);
  const auto p = info.schema.resolve(nullptr, "nlopt", "", "");
  EXPECT_EQ(p.at("algorithm"), "LN_SBPLX");
  EXPECT_EQ(p.at("start"), "center");
  EXPECT_NO_THROW(make(nullptr));
}

TEST(NloptParams, UnknownAlgorithmSuggestsTheClosest) {
  const std::string m = make_error({{"algorithm", "LN_SBPLEX"}});
  EXPECT_THAT(m, HasSubstr("nlopt: algorithm must be one of GN_DIRECT, GN_DIRECT_L,"));
  EXPECT_THAT(m, HasSubstr("got \"LN_SBPLEX\""));
  EXPECT_THAT(m, HasSubstr("; did you mean 'LN_SBPLX'?"));
  EXPECT_THAT(make_error({{"algorithm", "GN_CRS2LM"}}), HasSubstr("did you mean 'GN_CRS2_LM'?"));
  EXPECT_THAT(make_error({{"algorithm", "banana"}}), HasSubstr("got \"banana\""));
}

TEST(NloptParams, NamesAreCaseSensitiveWithAHint) {
  EXPECT_THAT(make_error({{"algorithm", "ln_sbplx"}}), HasSubstr("got \"ln_sbplx\"; did you mean 'LN_SBPLX'?"));
  EXPECT_THAT(make_error({{"algorithm", "NLOPT_GN_ISRES"}}), HasSubstr("did you mean 'GN_ISRES'?"));
}

TEST(NloptParams, GradientBasedAlgorithmsAreRefused) {
  for (const char* name : {"LD_LBFGS", "LD_MMA", "LD_SLSQP", "GD_STOGO", "GD_MLSL", "LD_TNEWTON"}) {
    const std::string m = make_error({{"algorithm", name}});
    EXPECT_THAT(m, HasSubstr(std::string("nlopt: algorithm must be derivative-free (GN_* or LN_*), got \"") + name))
        << m;
    EXPECT_THAT(m, HasSubstr("it needs gradients")) << m;
  }
}

TEST(NloptParams, GenericWrappersPointToTheDerivativeFreeVariant) {
  EXPECT_THAT(make_error({{"algorithm", "G_MLSL"}}),
              HasSubstr("nlopt: algorithm must name the derivative-free variant, got \"G_MLSL\"; use GN_MLSL with "
                        "local_algorithm"));
  EXPECT_THAT(make_error({{"algorithm", "AUGLAG"}}), HasSubstr("use LN_AUGLAG with local_algorithm"));
}

TEST(NloptParams, BadLocalAlgorithms) {
  EXPECT_THAT(make_error({{"algorithm", "GN_MLSL"}, {"local_algorithm", "GN_CRS2_LM"}}),
              HasSubstr("nlopt: local_algorithm must be a local algorithm that needs no local optimizer itself (one "
                        "of LN_PRAXIS,"));
  EXPECT_THAT(make_error({{"algorithm", "GN_MLSL"}, {"local_algorithm", "LN_AUGLAG"}}), HasSubstr("got \"LN_AUGLAG\""));
  EXPECT_THAT(make_error({{"algorithm", "GN_MLSL"}, {"local_algorithm", "LD_LBFGS"}}),
              HasSubstr("nlopt: local_algorithm must be derivative-free (GN_* or LN_*), got \"LD_LBFGS\""));
  EXPECT_THAT(make_error({{"algorithm", "GN_MLSL"}, {"local_algorithm", "LN_COBYL"}}),
              HasSubstr("did you mean 'LN_COBYLA'?"));
  EXPECT_THAT(make_error({{"algorithm", "LN_SBPLX"}, {"local_algorithm", "LN_COBYLA"}}),
              HasSubstr("nlopt: local_algorithm must be empty for LN_SBPLX, which takes no local optimizer"));
  EXPECT_NO_THROW(make({{"algorithm", "GN_MLSL_LDS"}, {"local_algorithm", "LN_SBPLX"}}));
}

TEST(NloptParams, NloptParamsMustMapNamesToNumbers) {
  EXPECT_THAT(make_error({{"nlopt_params", {{"magic_eps", "big"}}}}),
              HasSubstr("nlopt: nlopt_params.magic_eps must be a finite number, got \"big\""));
  EXPECT_THAT(make_error({{"nlopt_params", 3}}),
              HasSubstr("nlopt: nlopt_params must be an object of name -> number, got 3"));
  EXPECT_NO_THROW(make({{"algorithm", "GN_DIRECT_L"}, {"nlopt_params", {{"magic_eps", 1e-4}}}}));
}

TEST(NloptParams, SchemaRangesAndChoices) {
  EXPECT_THAT(make_error({{"start", "centre"}}),
              HasSubstr("nlopt: start must be one of center, random, got \"centre\"; did you mean 'center'?"));
  EXPECT_THAT(make_error({{"population", -1}}),
              HasSubstr("nlopt: population must be an integer in [0, 1000000], got -1"));
  EXPECT_THAT(make_error({{"xtol_rel", -1e-3}}), HasSubstr("nlopt: xtol_rel must be a number >= 0, got -0.001"));
  EXPECT_THAT(make_error({{"report_every", 0}}), HasSubstr("nlopt: report_every must be an integer >= 1, got 0"));
  EXPECT_THAT(make_error({{"algoritm", "LN_SBPLX"}}), HasSubstr("did you mean 'algorithm'?"));
}

TEST(NloptParams, PresetsNameThemselvesInMessages) {
  EXPECT_THAT(make_error({{"algorithm", "LD_LBFGS"}}, "nlopt_sbplx"), HasSubstr("nlopt_sbplx: algorithm must"));
  EXPECT_NO_THROW(make(nullptr, "nlopt_crs2"));
}

TEST(NloptParams, ProblemWithoutAnyBoxIsRefused) {
  nbtest::Boxless p;
  for (const char* a : {"LN_SBPLX", "GN_CRS2_LM"}) {
    const auto opt = make({{"algorithm", a}});
    try {
      opt->check(p.info());
      ADD_FAILURE() << "accepted a problem without bounds or initialisation box";
    } catch (const noisebench::Error& e) {
      EXPECT_THAT(std::string(e.what()),
                  HasSubstr("optimizer 'nlopt': needs a bounded problem or an initialisation box,"))
          << a;
    }
  }
}

// The accepted names are exactly NLopt's derivative-free, compiled algorithms.
TEST(NloptParams, TableMatchesTheLinkedNlopt) {
  const auto& info = nbtest::registry().get("nlopt", noisebench::ComponentKind::optimizer);
  const std::string doc = info.schema.find("algorithm")->doc;
  int accepted = 0;
  for (int i = 0; i < NLOPT_NUM_ALGORITHMS; ++i) {
    const auto a = static_cast<nlopt_algorithm>(i);
    const std::string name = nlopt_algorithm_to_string(a);
    const std::string title = nlopt_algorithm_name(a);
    const bool free = name.rfind("GN_", 0) == 0 || name.rfind("LN_", 0) == 0;
    const bool built = title.find("NOT COMPILED") == std::string::npos;
    if (free && built) {
      ++accepted;
      EXPECT_THAT(doc, HasSubstr(name + std::string(name.size() < 24 ? 24 - name.size() : 1, ' ') + title));
      EXPECT_NO_THROW(make({{"algorithm", name}})) << name;
    } else {
      EXPECT_THROW(make({{"algorithm", name}}), noisebench::ConfigError) << name;
    }
  }
  EXPECT_GE(accepted, 20);
}

TEST(NloptParams, DescribeListsEveryAlgorithm) {
  const std::string cmd =
      std::string(NOISEBENCH_TEST_BINARY) + " --plugin-dir " + NOISEBENCH_TEST_PLUGIN_DIR + " describe nlopt 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), pipe) != nullptr) out += buf.data();
  const int rc = pclose(pipe);
  ASSERT_EQ(rc, 0) << out;
  for (const char* name : {"GN_CRS2_LM", "GN_ISRES", "GN_ESCH", "GN_DIRECT_L", "GN_MLSL_LDS", "LN_SBPLX",
                           "LN_NELDERMEAD", "LN_BOBYQA", "LN_COBYLA", "LN_NEWUOA_BOUND", "LN_PRAXIS"}) {
    EXPECT_THAT(out, HasSubstr(name));
  }
  EXPECT_THAT(out, HasSubstr("Controlled random search (CRS2) with local mutation (global, no-derivative)"));
}

}  // namespace
