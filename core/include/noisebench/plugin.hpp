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
/// schema parameter present), optionally followed by the component's name
/// (`const std::string&`, for types registered under several names). Its
/// constructor may throw ParameterError for rules across parameters; the
/// message reaches the user as it is. Every other method may throw any of
/// error.hpp's types: the host rethrows the same type, its message prefixed
/// once with the component ("optimizer 'pso': ...").
///
/// This header gathers the pieces, each of which is part of the plugin ABI:
///   plugin/toolchain.hpp  NOISEBENCH_TOOLCHAIN, the tag host and plugin compare
///   plugin/shims.hpp      the ports over an author's component, catching every exception
///   plugin/builder.hpp    PluginBuilder, the list of components
///   plugin/entry.hpp      the C descriptor, create/destroy, NOISEBENCH_PLUGIN
#pragma once

#include <noisebench/error.hpp>
#include <noisebench/params.hpp>
#include <noisebench/plugin/builder.hpp>
#include <noisebench/plugin/entry.hpp>
#include <noisebench/plugin/shims.hpp>
#include <noisebench/plugin/toolchain.hpp>
#include <noisebench/ports.hpp>
#include <noisebench/version.hpp>
