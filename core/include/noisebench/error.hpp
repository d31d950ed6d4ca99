/// @file error.hpp
/// The typed error hierarchy of noisebench.
///
/// Host code throws these; plugin code may throw anything, but the plugin-side
/// shims (plugin.hpp) turn every exception into a status and the host rethrows
/// it as one of these types. Messages follow one shape:
/// `<subject>: <field> must <rule>, got <value> (at <pointer> in <file>)`.
#pragma once

#include <stdexcept>
#include <string>

namespace noisebench {

/// Base of every noisebench error.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A user error in a matrix, a parameter or a command line (exit code 2).
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// A plugin parameter that breaks its schema or the plugin's own rule.
class ParameterError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

/// A plugin library that cannot be loaded (missing file, no entry symbol,
/// duplicate component names, failing descriptor).
class PluginLoadError : public Error {
 public:
  using Error::Error;
};

/// A plugin library built against another ABI version or toolchain.
class AbiMismatchError : public PluginLoadError {
 public:
  using PluginLoadError::PluginLoadError;
};

/// A failure while a run evaluates or optimises (fails only that run).
class EvaluationError : public Error {
 public:
  using Error::Error;
};

}  // namespace noisebench
