// An Observer that keeps every iteration report, for optimizer tests.
#pragma once

#include <noisebench/optimizer.hpp>

#include <cstdint>
#include <vector>

namespace noisebench::test {

/// One iteration report, with its recommendation copied out of the optimizer's view.
struct Report {
  std::int64_t iteration = 0;
  std::int64_t evaluations = 0;
  Eigen::VectorXd recommendation;
  double believed = 0.0;
  double population_mean = 0.0;
  double positions_mean = 0.0;
};

class RecordingObserver final : public Observer {
 public:
  void on_iteration(const IterationReport& r) noexcept override {
    reports.push_back({r.iteration, r.evaluations, r.recommendation, r.believed, r.population_mean, r.positions_mean});
  }
  std::vector<Report> reports;
};

}  // namespace noisebench::test
