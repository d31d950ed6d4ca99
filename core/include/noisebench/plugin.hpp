/// @file plugin.hpp
/// What a plugin author writes: components, their schemas, and the entry macro.
///
/// A plugin library defines its components in one block:
///
///   #include <noisebench/plugin.hpp>
///   NOISEBENCH_PLUGIN(plugin) {
///     plugin.problem<Sphere>("sphere", "1.0.0", "sum of squares", sphere_schema());
///     plugin.optimizer<Pso>("pso_min", "1.0.0", "noise-resistant PSO (worst)",
///                           pso_schema().with_defaults({{"reevaluate", true}, {"aggregate", "worst"}}));
///   }
///
/// A component type T derives from Problem, NoiseModel or Optimizer and is
/// constructible from the resolved parameters (`const nlohmann::json&`, every
/// schema parameter present). Its constructor may throw ParameterError for
/// rules across parameters; the message reaches the user as it is.
///
/// The macro writes the one exported entry symbol (through BOOST_DLL_ALIAS)
/// and the descriptor. Nothing runs when the library is loaded: the block
/// above runs the first time the loader calls the entry symbol. The shims
/// below catch every exception thrown by the author's code and hand the host
/// a status instead (ports.hpp).
#pragma once

#include <noisebench/params.hpp>
#include <noisebench/ports.hpp>
#include <noisebench/version.hpp>

#include <boost/config.hpp>
#include <boost/dll/alias.hpp>
#include <nlohmann/json.hpp>

#include <cstring>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#define NOISEBENCH_STR2_(x) #x
#define NOISEBENCH_STR_(x) NOISEBENCH_STR2_(x)

#if defined(__clang__)
#define NOISEBENCH_COMPILER_TAG_ "clang-" NOISEBENCH_STR_(__clang_major__)
#elif defined(__GNUC__)
#define NOISEBENCH_COMPILER_TAG_ "gcc-" NOISEBENCH_STR_(__GNUC__)
#else
#define NOISEBENCH_COMPILER_TAG_ "unknown"
#endif

#if defined(_GLIBCXX_USE_CXX11_ABI)
#define NOISEBENCH_STDLIB_TAG_ "libstdc++-cxx11abi-" NOISEBENCH_STR_(_GLIBCXX_USE_CXX11_ABI)
#elif defined(_LIBCPP_VERSION)
#define NOISEBENCH_STDLIB_TAG_ "libc++-" NOISEBENCH_STR_(_LIBCPP_ABI_VERSION)
#else
#define NOISEBENCH_STDLIB_TAG_ "stdlib-unknown"
#endif

/// The toolchain tag: what must match between host and plugin for C++ types
/// (std::string, Eigen objects) to cross the boundary safely.
#define NOISEBENCH_TOOLCHAIN                          \
  NOISEBENCH_COMPILER_TAG_ "/" NOISEBENCH_STDLIB_TAG_ \
                           "/eigen-" NOISEBENCH_STR_(EIGEN_WORLD_VERSION) "." NOISEBENCH_STR_(EIGEN_MAJOR_VERSION)

namespace noisebench {

namespace detail {

template <class F>
PortStatus guarded(F&& f) noexcept {
  try {
    f();
    return {};
  } catch (const std::exception& e) {
    return {false, e.what()};
  } catch (...) {
    return {false, "unknown exception"};
  }
}

class ProblemShim final : public ProblemPort {
 public:
  explicit ProblemShim(std::unique_ptr<Problem> impl) : impl_(std::move(impl)) {}
  PortStatus info(ProblemInfo& out) noexcept override {
    return guarded([&] { out = impl_->info(); });
  }
  PortStatus evaluate(const CandidatesRef& x, ValuesRef out, Rng& rng) noexcept override {
    return guarded([&] { impl_->evaluate(x, out, rng); });
  }
  PortStatus evaluate_true(const CandidatesRef& x, ValuesRef out) noexcept override {
    return guarded([&] { impl_->evaluate_true(x, out); });
  }
  PortStatus record(const Eigen::Ref<const Eigen::VectorXd>& x, Rng& rng, const std::string& path) noexcept override {
    return guarded([&] { impl_->record(x, rng, path); });
  }
  PortStatus neighbourhood(NeighbourhoodGraph& out, bool& published) noexcept override {
    published = false;
    return guarded([&] { published = impl_->neighbourhood(out); });
  }

 private:
  std::unique_ptr<Problem> impl_;
};

class NoiseShim final : public NoisePort {
 public:
  explicit NoiseShim(std::unique_ptr<NoiseModel> impl) : impl_(std::move(impl)) {}
  PortStatus bind(const ProblemInfo& info) noexcept override {
    return guarded([&] { impl_->bind(info); });
  }
  PortStatus apply(const CandidatesRef& x, ValuesRef values, Rng& rng) noexcept override {
    return guarded([&] { impl_->apply(x, values, rng); });
  }

 private:
  std::unique_ptr<NoiseModel> impl_;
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

/// One registered component and the strings its C descriptor points into.
struct ComponentEntry {
  ComponentKind kind;
  std::string name, version, description, schema_json;
  std::function<void*(const nlohmann::json&)> make;  // returns a port
};

inline void copy_message(char* dst, std::size_t size, const char* msg) noexcept {
  if (dst == nullptr || size == 0) return;
  std::strncpy(dst, msg, size - 1);
  dst[size - 1] = '\0';
}

}  // namespace detail

/// Collects a library's components inside NOISEBENCH_PLUGIN.
class PluginBuilder {
 public:
  using ProblemFactory = std::function<std::unique_ptr<Problem>(const nlohmann::json&)>;
  using NoiseFactory = std::function<std::unique_ptr<NoiseModel>(const nlohmann::json&)>;
  using OptimizerFactory = std::function<std::unique_ptr<Optimizer>(const nlohmann::json&)>;

  PluginBuilder& problem(std::string name, std::string version, std::string description, const Schema& schema,
                         ProblemFactory factory) {
    return add(ComponentKind::problem, std::move(name), std::move(version), std::move(description), schema,
               [f = std::move(factory)](const nlohmann::json& p) -> void* {
                 return static_cast<ProblemPort*>(new detail::ProblemShim(f(p)));
               });
  }
  PluginBuilder& noise(std::string name, std::string version, std::string description, const Schema& schema,
                       NoiseFactory factory) {
    return add(ComponentKind::noise, std::move(name), std::move(version), std::move(description), schema,
               [f = std::move(factory)](const nlohmann::json& p) -> void* {
                 return static_cast<NoisePort*>(new detail::NoiseShim(f(p)));
               });
  }
  PluginBuilder& optimizer(std::string name, std::string version, std::string description, const Schema& schema,
                           OptimizerFactory factory) {
    return add(ComponentKind::optimizer, std::move(name), std::move(version), std::move(description), schema,
               [f = std::move(factory)](const nlohmann::json& p) -> void* {
                 return static_cast<OptimizerPort*>(new detail::OptimizerShim(f(p)));
               });
  }

  /// Shorthands for a type constructible from the resolved parameters.
  template <class T>
  PluginBuilder& problem(std::string name, std::string version, std::string description, const Schema& schema) {
    return problem(std::move(name), std::move(version), std::move(description), schema,
                   [](const nlohmann::json& p) { return std::make_unique<T>(p); });
  }
  template <class T>
  PluginBuilder& noise(std::string name, std::string version, std::string description, const Schema& schema) {
    return noise(std::move(name), std::move(version), std::move(description), schema,
                 [](const nlohmann::json& p) { return std::make_unique<T>(p); });
  }
  template <class T>
  PluginBuilder& optimizer(std::string name, std::string version, std::string description, const Schema& schema) {
    return optimizer(std::move(name), std::move(version), std::move(description), schema,
                     [](const nlohmann::json& p) { return std::make_unique<T>(p); });
  }

  std::deque<detail::ComponentEntry>& entries() noexcept { return entries_; }

 private:
  PluginBuilder& add(ComponentKind kind, std::string name, std::string version, std::string description,
                     const Schema& schema, std::function<void*(const nlohmann::json&)> make) {
    entries_.push_back(
        {kind, std::move(name), std::move(version), std::move(description), schema.to_json().dump(), std::move(make)});
    return *this;
  }
  std::deque<detail::ComponentEntry> entries_;
};

namespace detail {

inline void* create_component(void* context, const char* params_json, char* error, std::size_t error_size) noexcept {
  try {
    auto* entry = static_cast<ComponentEntry*>(context);
    return entry->make(nlohmann::json::parse(params_json));
  } catch (const std::exception& e) {
    copy_message(error, error_size, e.what());
  } catch (...) {
    copy_message(error, error_size, "unknown exception");
  }
  return nullptr;
}

inline void destroy_component(void* context, void* port) noexcept {
  if (port == nullptr) return;
  switch (static_cast<ComponentEntry*>(context)->kind) {
    case ComponentKind::problem:
      delete static_cast<ProblemShim*>(static_cast<ProblemPort*>(port));
      break;
    case ComponentKind::noise:
      delete static_cast<NoiseShim*>(static_cast<NoisePort*>(port));
      break;
    case ComponentKind::optimizer:
      delete static_cast<OptimizerShim*>(static_cast<OptimizerPort*>(port));
      break;
  }
}

/// Builds the descriptor once, the first time the entry symbol is called.
class DescriptorHolder {
 public:
  explicit DescriptorHolder(void (*define)(PluginBuilder&)) noexcept {
    descriptor_.abi_version = kAbiVersion;
    descriptor_.struct_size = sizeof(noisebench_descriptor);
    descriptor_.sdk_version = kSdkVersion;
    descriptor_.toolchain = NOISEBENCH_TOOLCHAIN;
    descriptor_.error = nullptr;
    descriptor_.component_count = 0;
    descriptor_.components = nullptr;
    try {
      define(builder_);
      for (auto& e : builder_.entries()) {
        components_.push_back({static_cast<std::uint32_t>(e.kind), e.name.c_str(), e.version.c_str(),
                               e.description.c_str(), e.schema_json.c_str(), &e, &create_component,
                               &destroy_component});
      }
      descriptor_.component_count = static_cast<std::uint32_t>(components_.size());
      descriptor_.components = components_.data();
    } catch (const std::exception& e) {
      error_ = e.what();
      descriptor_.error = error_.c_str();
    } catch (...) {
      error_ = "unknown exception while describing the plugin";
      descriptor_.error = error_.c_str();
    }
  }
  const noisebench_descriptor* get() const noexcept { return &descriptor_; }

 private:
  PluginBuilder builder_;
  std::vector<noisebench_component> components_;
  std::string error_;
  noisebench_descriptor descriptor_{};
};

}  // namespace detail
}  // namespace noisebench

/// Defines the plugin's components and writes its single exported entry
/// symbol. Use once per library; the block that follows receives a
/// PluginBuilder named by the argument.
#define NOISEBENCH_PLUGIN(builder)                                                          \
  static void noisebench_define_plugin_(::noisebench::PluginBuilder& builder);              \
  static const noisebench_descriptor* noisebench_plugin_entry_impl_() {                     \
    static const ::noisebench::detail::DescriptorHolder holder(&noisebench_define_plugin_); \
    return holder.get();                                                                    \
  }                                                                                         \
  BOOST_DLL_ALIAS(noisebench_plugin_entry_impl_, noisebench_plugin_entry)                   \
  static void noisebench_define_plugin_(::noisebench::PluginBuilder& builder)
