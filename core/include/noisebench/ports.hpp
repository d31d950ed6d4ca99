/// @file ports.hpp
/// The binary boundary between the host and a plugin library.
///
/// Part of the plugin ABI (see version.hpp: change it, bump kAbiVersion).
/// A plugin's `create` returns a *port*: an object of the plugin whose
/// methods are all `noexcept` and report failure as a `PortStatus`. The ports
/// are implemented by the shims in plugin/shims.hpp, which wrap an author's
/// Problem / NoiseModel / Optimizer and catch every exception; the host wraps
/// a port back into the author-facing interface and rethrows a typed error
/// of the same kind (loader.hpp): every status carries an ErrorCode saying
/// which of error.hpp's types the plugin threw. No exception ever unwinds
/// across the boundary.
///
/// The descriptor is a plain C struct whose first member is the ABI version,
/// so that the loader can refuse a mismatch before touching anything else.
#pragma once

#include <noisebench/noise.hpp>
#include <noisebench/objective.hpp>
#include <noisebench/optimizer.hpp>
#include <noisebench/problem.hpp>

#include <cstddef>
#include <cstdint>
#include <string>

namespace noisebench {

/// Component kinds, as stored in the descriptor.
enum class ComponentKind : std::uint32_t { problem = 1, noise = 2, optimizer = 3 };

/// "problem", "noise", "optimizer".
const char* to_string(ComponentKind kind) noexcept;

/// What kind of error a plugin reported; the host rethrows the matching type.
enum class ErrorCode : std::uint32_t {
  none = 0,           ///< success
  parameter = 1,      ///< ParameterError
  configuration = 2,  ///< ConfigError (other than ParameterError)
  evaluation = 3,     ///< EvaluationError
  internal = 4,       ///< any other exception (the host picks the type the call implies)
};

/// "parameter", "configuration", "evaluation", "internal", "none".
const char* to_string(ErrorCode code) noexcept;

/// Success, or the kind and message of a failure; returned by every port method.
struct PortStatus {
  ErrorCode code = ErrorCode::none;
  std::string message;
  bool ok() const noexcept { return code == ErrorCode::none; }
};

/// The problem side of the boundary.
///
/// The calls made for every batch (`evaluate`, `evaluate_true`, and the noise
/// port's `apply`) return only the ErrorCode, which travels in a register;
/// after one of them fails, `failure()` returns its code and message once.
/// The shim keeps that failure in the port, which is safe because a port is
/// called from one thread at a time: every run builds its own components.
class ProblemPort {
 public:
  virtual PortStatus info(ProblemInfo& out) noexcept = 0;
  virtual ErrorCode evaluate(const CandidatesRef& x, ValuesRef out, Rng& rng) noexcept = 0;
  virtual ErrorCode evaluate_true(const CandidatesRef& x, ValuesRef out) noexcept = 0;
  /// The failure of the last `evaluate` or `evaluate_true` that did not return ErrorCode::none.
  virtual PortStatus failure() noexcept = 0;
  virtual PortStatus record(const Eigen::Ref<const Eigen::VectorXd>& x, Rng& rng, const std::string& path) noexcept = 0;
  /// Problem::neighbourhood: `published` says whether `out` holds a graph.
  virtual PortStatus neighbourhood(NeighbourhoodGraph& out, bool& published) noexcept = 0;

 protected:
  ~ProblemPort() = default;  // destroyed only through the component's destroy()
};

/// The noise side of the boundary.
class NoisePort {
 public:
  virtual PortStatus bind(const ProblemInfo& info) noexcept = 0;
  virtual ErrorCode apply(const CandidatesRef& x, ValuesRef values, Rng& rng) noexcept = 0;
  /// The failure of the last `apply` that did not return ErrorCode::none.
  virtual PortStatus failure() noexcept = 0;

 protected:
  ~NoisePort() = default;
};

/// The optimizer side of the boundary.
class OptimizerPort {
 public:
  virtual PortStatus check(const ProblemInfo& info) noexcept = 0;
  virtual PortStatus run(Objective& objective, RunContext& context, OptimizerResult& out) noexcept = 0;

 protected:
  ~OptimizerPort() = default;
};

}  // namespace noisebench

extern "C" {

/// Factory of one component. Returns the port (a ProblemPort*, NoisePort* or
/// OptimizerPort* as void*) or null with a noisebench::ErrorCode in
/// `error_code` and a message in `error` (NUL-terminated, at most
/// `error_size` bytes). `context` is the component's own `context` field.
typedef void* (*noisebench_create_fn)(void* context, const char* params_json, std::uint32_t* error_code, char* error,
                                      std::size_t error_size);
/// Destroys a port returned by the matching create.
typedef void (*noisebench_destroy_fn)(void* context, void* port);

/// One component of a plugin library.
struct noisebench_component {
  std::uint32_t kind;       ///< a noisebench::ComponentKind
  const char* name;         ///< stable lower_snake name users type in a matrix
  const char* version;      ///< the component's own version
  const char* description;  ///< one line
  const char* schema_json;  ///< the parameter Schema as JSON text
  void* context;            ///< handed back to create and destroy
  noisebench_create_fn create;
  noisebench_destroy_fn destroy;
};

/// What a plugin library's entry symbol returns.
struct noisebench_descriptor {
  std::uint32_t abi_version;  ///< first, so a mismatch is seen before anything else
  std::uint32_t struct_size;  ///< sizeof(noisebench_descriptor) in the plugin's build
  const char* sdk_version;    ///< noisebench release the plugin was built with
  const char* toolchain;      ///< compiler, standard library ABI and Eigen version
  const char* error;          ///< non-null when the plugin could not describe itself
  std::uint32_t component_count;
  const noisebench_component* components;
};

/// The signature of the entry symbol.
typedef const noisebench_descriptor* (*noisebench_entry_fn)();

}  // extern "C"

/// The exported name of the entry symbol (an alias written by NOISEBENCH_PLUGIN).
#define NOISEBENCH_ENTRY_SYMBOL "noisebench_plugin_entry"
