// Runs: quality on sphere-10, determinism, unbounded problems, and the real
// runner with --jobs 2 against --jobs 1.
#include "pagmo_harness.hpp"
#include "test_support.hpp"

#include <thread>

namespace pgtest {
namespace {

using nlohmann::json;
namespace test = noisebench::test;

TEST(PagmoRun, QualityOnNoiseFreeSphere10) {
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const Outcome c = run(json{{"algorithm", "cmaes"}}, 5000, seed, 10);
    EXPECT_LT(sphere_value(c.result.recommendation), 1e-8) << "cmaes seed " << seed;
    const Outcome d = run(json{{"algorithm", "de"}}, 5000, seed, 10);
    EXPECT_LT(sphere_value(d.result.recommendation), 1e-2) << "de seed " << seed;
  }
}

TEST(PagmoRun, SameSeedBitIdenticalAlsoInParallelThreads) {
  const json p = {{"algorithm", "sade"}};
  const Outcome a = run(p, 777, 3, 6, 0.5);
  Outcome b, c;
  std::thread t1([&] { b = run(p, 777, 3, 6, 0.5); });
  std::thread t2([&] { c = run(json{{"algorithm", "cmaes"}}, 777, 4, 6, 0.5); });
  t1.join();
  t2.join();
  EXPECT_TRUE(same_bits(a.result.recommendation, b.result.recommendation));
  EXPECT_EQ(a.result.believed, b.result.believed);
  EXPECT_TRUE(same_bits(Eigen::Map<const Eigen::VectorXd>(a.result.population.data(), a.result.population.size()),
                        Eigen::Map<const Eigen::VectorXd>(b.result.population.data(), b.result.population.size())));
  const Outcome other = run(p, 777, 4, 6, 0.5);
  EXPECT_FALSE(same_bits(a.result.recommendation, other.result.recommendation));
}

TEST(PagmoRun, UnboundedProblemsSearchInsideTheInitialisationBox) {
  for (const char* a : {"de", "pso", "gwo", "pso_gen"}) {
    const Outcome o = run(json{{"algorithm", a}}, 600, 0, 3, 0.0, Sphere::Kind::unbounded);
    EXPECT_EQ(o.used, 600);
    EXPECT_LE(o.max_abs, 2.0 + 1e-12) << a;
  }
  // cmaes and xnes leave the box unless force_bounds is given.
  const Outcome free =
      run(json{{"algorithm", "cmaes"}, {"options", {{"sigma0", 1.0}}}}, 600, 0, 3, 0.0, Sphere::Kind::unbounded);
  EXPECT_GT(free.max_abs, 2.0);
}

TEST(PagmoRun, JobsTwoEqualsJobsOneThroughTheRunner) {
  test::TempDir dir;
  const json matrix = {{"name", "pagmo-jobs"},
                       {"seed", 11},
                       {"runs", 3},
                       {"budget", {{"evaluations", 450}}},
                       {"problems",
                        {{{"plugin", "sphere"}, {"params", {{"dimension", 5}}}},
                         {{"plugin", "rastrigin"}, {"params", {{"dimension", 5}}}}}},
                       {"noise", {{{"plugin", "gaussian"}, {"params", {{"sigma", 0.5}}}}}},
                       {"optimizers",
                        {{{"plugin", "cmaes"}},
                         {{"plugin", "de"}},
                         {{"plugin", "pagmo_pso"}},
                         {{"label", "CS"}, {"plugin", "pagmo"}, {"params", {{"algorithm", "compass_search"}}}}}}};
  test::write_file(dir / "m.json", matrix.dump(2));
  const auto q = [](const std::filesystem::path& p) { return test::quoted(p); };
  const auto one = test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "j1") + " --jobs 1 -q");
  ASSERT_EQ(one.exit_code, 0) << one.out;
  const auto two = test::noisebench("run " + q(dir / "m.json") + " --out " + q(dir / "j2") + " --jobs 2 -q");
  ASSERT_EQ(two.exit_code, 0) << two.out;
  const auto a = test::runs_without_timing(dir / "j1");
  const auto b = test::runs_without_timing(dir / "j2");
  ASSERT_EQ(a.size(), 24u);
  EXPECT_EQ(a, b);
  for (const auto& r : a) {
    EXPECT_EQ(r.at("status"), "ok") << r.dump();
    EXPECT_EQ(r.at("evaluations"), 450);
  }
}

TEST(PagmoRun, BadOptionsFailTheMatrixWithExitTwo) {
  test::TempDir dir;
  const json matrix = {{"name", "bad"},
                       {"runs", 1},
                       {"budget", {{"evaluations", 100}}},
                       {"problems", {{{"plugin", "sphere"}}}},
                       {"optimizers", {{{"plugin", "cmaes"}, {"params", {{"options", {{"sigma", 2}}}}}}}}};
  test::write_file(dir / "m.json", matrix.dump());
  const auto r = test::noisebench("run '" + (dir / "m.json").string() + "' --out '" + (dir / "o").string() + "' -q");
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("options.sigma must be an option of cmaes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("did you mean 'sigma0'?"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace pgtest
