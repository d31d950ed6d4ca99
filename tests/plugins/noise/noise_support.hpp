// Shared by the noise-model tests: one registry holding the built noise
// plugins and the functions library, and small statistics helpers.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <noisebench/loader.hpp>
#include <noisebench/noise.hpp>
#include <noisebench/problem.hpp>
#include <noisebench/rng.hpp>
#include <string>
#include <vector>

namespace noise_test {

/// The registry with the libraries these tests need (loaded once). Only the
/// named libraries are loaded, so that an unrelated plugin cannot break them.
inline const noisebench::Registry& registry() {
  static const auto* reg = [] {
    auto* r = new noisebench::Registry();
    const std::filesystem::path dir = NOISEBENCH_TEST_PLUGIN_DIR;
    for (const char* lib :
         {"libnoisebench_noise_models.so", "libnoisebench_gaussian.so", "libnoisebench_functions.so"}) {
      r->load_library(dir / lib);
    }
    return r;
  }();
  return *reg;
}

/// A problem description for bind(): minimisation in `dimension` D.
inline noisebench::ProblemInfo info(int dimension = 10, std::optional<double> optimum = std::nullopt,
                                    noisebench::Sense sense = noisebench::Sense::minimize) {
  noisebench::ProblemInfo i;
  i.dimension = dimension;
  i.sense = sense;
  i.optimum = optimum;
  return i;
}

/// Creates `name` with `params`, bound to `problem`.
inline std::unique_ptr<noisebench::NoiseModel> make(const std::string& name, const nlohmann::json& params,
                                                    const noisebench::ProblemInfo& problem = info()) {
  auto m = registry().make_noise(name, params);
  m->bind(problem);
  return m;
}

/// `n` observations of the constant true value `f`, drawn with seed `seed`.
inline Eigen::VectorXd observe(noisebench::NoiseModel& model, double f, Eigen::Index n = 100000,
                               std::uint64_t seed = 12345) {
  noisebench::Rng rng(seed);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(1, n);
  Eigen::VectorXd v = Eigen::VectorXd::Constant(n, f);
  model.apply(x, v, rng);
  return v;
}

inline double mean(const Eigen::VectorXd& v) { return v.mean(); }

inline double variance(const Eigen::VectorXd& v) {
  const double m = v.mean();
  return (v.array() - m).square().sum() / static_cast<double>(v.size() - 1);
}

/// The q-quantile (nearest rank) of v.
inline double quantile(const Eigen::VectorXd& v, double q) {
  std::vector<double> s(v.data(), v.data() + v.size());
  const auto k = static_cast<std::size_t>(q * static_cast<double>(s.size() - 1));
  std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(k), s.end());
  return s[k];
}

/// Fraction of entries with pred(entry) true.
template <class Pred>
double fraction(const Eigen::VectorXd& v, Pred pred) {
  Eigen::Index n = 0;
  for (Eigen::Index i = 0; i < v.size(); ++i) n += pred(v[i]) ? 1 : 0;
  return static_cast<double>(n) / static_cast<double>(v.size());
}

/// Binomial tolerance: 5 standard errors of a rate p over n trials.
inline double rate_tolerance(double p, double n = 1e5) { return 5.0 * std::sqrt(p * (1.0 - p) / n); }

}  // namespace noise_test
