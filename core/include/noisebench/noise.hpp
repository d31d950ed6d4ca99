/// @file noise.hpp
/// The NoiseModel interface: how true values become observed values.
///
/// Implemented by noise plugins (gaussian, multiplicative, the COCO models,
/// ...); called by the Objective after the problem has evaluated a batch.
/// Models compose: a matrix may give a list, applied in order (NoiseStack in
/// objective.hpp). A model draws every random number from the `Rng` it is
/// handed and never touches the problem's noise-free value.
#pragma once

#include <noisebench/problem.hpp>
#include <noisebench/rng.hpp>
#include <noisebench/types.hpp>

namespace noisebench {

/// A noise model. Implementations may throw: from `bind` the matrix is
/// refused (it is called during validation), from `apply` the run fails.
class NoiseModel {
 public:
  virtual ~NoiseModel() = default;

  /// Called once with the problem the model will perturb (dimension-dependent
  /// models such as COCO's read `info.dimension`; sense-aware ones `info.sense`).
  virtual void bind(const ProblemInfo& /*info*/) {}

  /// Replaces each entry of `values` (the current value of column i of `x`)
  /// with its observed value. Must draw nothing when the model is disabled
  /// (sigma = 0, p = 0).
  virtual void apply(const CandidatesRef& x, ValuesRef values, Rng& rng) = 0;
};

}  // namespace noisebench
