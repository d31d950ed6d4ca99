/// @file initialisation.hpp
/// What most optimizers need before their first evaluation: a checked
/// initialisation box and points drawn uniformly in it.
///
/// Used by the bundled optimizers (pso, ga, cmaes, nlopt, random_search) and
/// available to any plugin. `require_initialisation_box` is what an
/// optimizer's `check` (and its `run`, for a problem nobody checked) calls;
/// its messages name no component, since the host prefixes them once
/// ("optimizer 'pso': needs ...").
///
/// Example (inside an optimizer):
///   void check(const ProblemInfo& info) const override { require_initialisation_box(info); }
///   ...
///   const Box& box = require_initialisation_box(objective.info());
///   Eigen::MatrixXd x(info.dimension, n);
///   sample_uniform(x, box, ctx.init);
#pragma once

#include <noisebench/problem.hpp>
#include <noisebench/rng.hpp>
#include <noisebench/types.hpp>

#include <Eigen/Core>

namespace noisebench {

/// The problem's initialisation box (ProblemInfo::initialisation_box()),
/// checked: it exists, the problem has dimension >= 1, the box has that many
/// coordinates, and each is finite with lower <= upper. Throws ConfigError
/// saying what is missing or wrong.
const Box& require_initialisation_box(const ProblemInfo& info);

/// Fills every column of `x` (box.size() rows) with a point uniform in `box`:
/// column by column, coordinate by coordinate, one `rng.uniform(lo, hi)` each.
void sample_uniform(Eigen::Ref<Eigen::MatrixXd> x, const Box& box, Rng& rng) noexcept;

/// Clamps every column of `x` into `bounds` (element-wise).
void clamp_into(Eigen::Ref<Eigen::MatrixXd> x, const Box& bounds) noexcept;

}  // namespace noisebench
