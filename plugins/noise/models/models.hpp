/// @file models.hpp
/// Internal to the noise-models plugin: each source file adds its components
/// to the library's PluginBuilder, and shares the small helpers below.
///
/// Every model here follows the NoiseModel contract (noise.hpp): it draws only
/// from the Rng handed to apply(), draws nothing at all when disabled, and
/// never sees the problem's noise-free value (it perturbs what it is given).
#pragma once

#include <nlohmann/json.hpp>
#include <noisebench/error.hpp>
#include <noisebench/noise.hpp>
#include <noisebench/params.hpp>
#include <noisebench/plugin.hpp>
#include <optional>
#include <string>

namespace noisebench::noise_models {

/// Registers `multiplicative` (multiplicative.cpp).
void add_multiplicative(PluginBuilder& plugin);
/// Registers `coco_gaussian`, `coco_uniform`, `coco_cauchy` (coco.cpp).
void add_coco(PluginBuilder& plugin);
/// Registers `student_t` (student_t.cpp).
void add_student_t(PluginBuilder& plugin);
/// Registers `outlier` (outlier.cpp).
void add_outlier(PluginBuilder& plugin);

/// The value of an optional parameter (declared with a null default, so it is
/// absent from the resolved parameters unless the user gave it).
inline std::optional<double> optional_number(const nlohmann::json& params, const char* name) {
  if (!params.contains(name) || params.at(name).is_null()) return std::nullopt;
  return params.at(name).get<double>();
}

/// A number parameter that is absent unless given (no default value).
inline Param optional_number_param(std::string name, std::string doc) {
  Param p = Param::number(std::move(name), 0.0, std::move(doc));
  p.default_value = nullptr;
  return p;
}

}  // namespace noisebench::noise_models
