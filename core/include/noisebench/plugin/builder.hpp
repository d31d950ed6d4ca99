/// @file plugin/builder.hpp
/// PluginBuilder: what NOISEBENCH_PLUGIN hands the author to list components.
///
/// Each call registers one component: its kind, name, version, one-line
/// description, parameter schema and a factory. The factory receives the
/// parameters resolved against the schema (every parameter present). The
/// shorthands `problem<T>`, `noise<T>` and `optimizer<T>` construct T from
/// `(params, component_name)` when T has that constructor (so that presets
/// sharing one type can name themselves in messages), else from `(params)`.
/// Part of the plugin ABI (version.hpp).
#pragma once

#include <noisebench/params.hpp>
#include <noisebench/plugin/shims.hpp>
#include <noisebench/ports.hpp>

#include <nlohmann/json.hpp>

#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

namespace noisebench {

namespace detail {

class DescriptorHolder;

/// One registered component and the strings its C descriptor points into.
struct ComponentEntry {
  ComponentKind kind;
  std::string name, version, description, schema_json;
  std::function<void*(const nlohmann::json&)> make;  // returns a port
};

/// A factory of T for the component `name`: T(params, name) or T(params).
template <class Base, class T>
std::function<std::unique_ptr<Base>(const nlohmann::json&)> construct(const std::string& name) {
  if constexpr (std::is_constructible_v<T, const nlohmann::json&, const std::string&>) {
    return [name](const nlohmann::json& p) -> std::unique_ptr<Base> { return std::make_unique<T>(p, name); };
  } else {
    static_assert(std::is_constructible_v<T, const nlohmann::json&>,
                  "a component type must be constructible from (const nlohmann::json& params) or from "
                  "(const nlohmann::json& params, const std::string& component)");
    return [](const nlohmann::json& p) -> std::unique_ptr<Base> { return std::make_unique<T>(p); };
  }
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

  /// Shorthands for a type constructible from the resolved parameters (and,
  /// optionally, the component's name).
  template <class T>
  PluginBuilder& problem(std::string name, std::string version, std::string description, const Schema& schema) {
    auto factory = detail::construct<Problem, T>(name);
    return problem(std::move(name), std::move(version), std::move(description), schema, std::move(factory));
  }
  template <class T>
  PluginBuilder& noise(std::string name, std::string version, std::string description, const Schema& schema) {
    auto factory = detail::construct<NoiseModel, T>(name);
    return noise(std::move(name), std::move(version), std::move(description), schema, std::move(factory));
  }
  template <class T>
  PluginBuilder& optimizer(std::string name, std::string version, std::string description, const Schema& schema) {
    auto factory = detail::construct<Optimizer, T>(name);
    return optimizer(std::move(name), std::move(version), std::move(description), schema, std::move(factory));
  }

 private:
  friend class detail::DescriptorHolder;  // turns the entries into the C descriptor

  PluginBuilder& add(ComponentKind kind, std::string name, std::string version, std::string description,
                     const Schema& schema, std::function<void*(const nlohmann::json&)> make) {
    entries_.push_back(
        {kind, std::move(name), std::move(version), std::move(description), schema.to_json().dump(), std::move(make)});
    return *this;
  }
  std::deque<detail::ComponentEntry> entries_;  // a deque: the descriptor points into entries that never move
};

}  // namespace noisebench
