/// @file plugin/shims.hpp
/// The plugin side of the boundary: an author's component behind a port.
///
/// Each shim implements a port of ports.hpp over an author's Problem,
/// NoiseModel or Optimizer. Every call runs through `guarded`, which catches
/// whatever the author's code throws and returns a PortStatus whose code
/// says which error.hpp type it was (ParameterError, ConfigError,
/// EvaluationError, anything else), so that the host can rethrow the same
/// type. Part of the plugin ABI (version.hpp).
#pragma once

#include <noisebench/error.hpp>
#include <noisebench/ports.hpp>

#include <exception>
#include <memory>
#include <string>
#include <utility>

namespace noisebench::detail {

/// The code of the exception being handled (call inside a catch block).
inline ErrorCode current_error_code() noexcept {
  try {
    throw;
  } catch (const ParameterError&) {
    return ErrorCode::parameter;
  } catch (const ConfigError&) {
    return ErrorCode::configuration;
  } catch (const EvaluationError&) {
    return ErrorCode::evaluation;
  } catch (...) {
    return ErrorCode::internal;
  }
}

/// The message of the exception being handled (call inside a catch block).
inline std::string current_error_message() noexcept {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "unknown exception";
  }
}

/// Runs f, turning any exception into a failure of its kind: returns the
/// code, and on failure leaves the code and the message in `failure` (the
/// calls made for every batch return only the code; the host takes the
/// message later).
template <class F>
ErrorCode guarded_code(PortStatus& failure, F&& f) noexcept {
  try {
    f();
    return ErrorCode::none;
  } catch (...) {
    failure = {current_error_code(), current_error_message()};
    return failure.code;
  }
}

/// Runs f, returning success or the failed status of its kind.
template <class F>
PortStatus guarded(F&& f) noexcept {
  PortStatus status;
  guarded_code(status, std::forward<F>(f));
  return status;
}

class ProblemShim final : public ProblemPort {
 public:
  explicit ProblemShim(std::unique_ptr<Problem> impl) : impl_(std::move(impl)) {}
  PortStatus info(ProblemInfo& out) noexcept override {
    return guarded([&] { out = impl_->info(); });
  }
  ErrorCode evaluate(const CandidatesRef& x, ValuesRef out, Rng& rng) noexcept override {
    return guarded_code(failure_, [&] { impl_->evaluate(x, out, rng); });
  }
  ErrorCode evaluate_true(const CandidatesRef& x, ValuesRef out) noexcept override {
    return guarded_code(failure_, [&] { impl_->evaluate_true(x, out); });
  }
  PortStatus failure() noexcept override { return std::exchange(failure_, {}); }
  PortStatus record(const Eigen::Ref<const Eigen::VectorXd>& x, Rng& rng, const std::string& path) noexcept override {
    return guarded([&] { impl_->record(x, rng, path); });
  }
  PortStatus neighbourhood(NeighbourhoodGraph& out, bool& published) noexcept override {
    published = false;
    return guarded([&] { published = impl_->neighbourhood(out); });
  }

 private:
  std::unique_ptr<Problem> impl_;
  PortStatus failure_;
};

class NoiseShim final : public NoisePort {
 public:
  explicit NoiseShim(std::unique_ptr<NoiseModel> impl) : impl_(std::move(impl)) {}
  PortStatus bind(const ProblemInfo& info) noexcept override {
    return guarded([&] { impl_->bind(info); });
  }
  ErrorCode apply(const CandidatesRef& x, ValuesRef values, Rng& rng) noexcept override {
    return guarded_code(failure_, [&] { impl_->apply(x, values, rng); });
  }
  PortStatus failure() noexcept override { return std::exchange(failure_, {}); }

 private:
  std::unique_ptr<NoiseModel> impl_;
  PortStatus failure_;
};

class OptimizerShim final : public OptimizerPort {
 public:
  explicit OptimizerShim(std::unique_ptr<Optimizer> impl) : impl_(std::move(impl)) {}
  PortStatus check(const ProblemInfo& info) noexcept override {
    return guarded([&] { impl_->check(info); });
  }
  PortStatus run(Objective& objective, RunContext& context, OptimizerResult& out) noexcept override {
    return guarded([&] { out = impl_->run(objective, context); });
  }

 private:
  std::unique_ptr<Optimizer> impl_;
};

}  // namespace noisebench::detail
