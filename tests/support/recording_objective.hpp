// An Objective that forwards to another and keeps what each call asked and
// got, for optimizer tests.
#pragma once

#include <noisebench/objective.hpp>

#include <cstdint>
#include <vector>

namespace noisebench::test {

class RecordingObjective final : public Objective {
 public:
  explicit RecordingObjective(Objective& inner) : inner_(inner) {}
  const ProblemInfo& info() const noexcept override { return inner_.info(); }
  std::int64_t budget() const noexcept override { return inner_.budget(); }
  std::int64_t used() const noexcept override { return inner_.used(); }
  bool stopped() const noexcept override { return inner_.stopped(); }
  EvalResult evaluate(const CandidatesRef& x, ValuesRef out) noexcept override {
    const auto r = inner_.evaluate(x, out);
    calls.push_back({x.cols(), r.evaluated});
    batches.push_back(out.head(r.evaluated));
    return r;
  }
  const NeighbourhoodGraph* neighbourhood() const noexcept override { return inner_.neighbourhood(); }

  struct Call {
    Eigen::Index asked, evaluated;  ///< columns passed, columns evaluated
  };
  std::vector<Call> calls;
  std::vector<Eigen::VectorXd> batches;  ///< the values of each call's evaluated columns

 private:
  Objective& inner_;
};

}  // namespace noisebench::test
