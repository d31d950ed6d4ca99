// The ports behind the components the Registry creates (core only).
//
// The Registry hands out host wrappers (loader.cpp): a Problem or NoiseModel
// implemented over a plugin's port, which turns a failed port call into an
// exception. The objective's per-batch path calls the ports straight and
// reads their error codes, a call and a frame less per component and batch;
// on failure it asks the wrapper for the exception it would have thrown, so
// that the run's message is the same either way.
#pragma once

#include <noisebench/noise.hpp>
#include <noisebench/ports.hpp>
#include <noisebench/problem.hpp>

namespace noisebench::detail {

/// The port behind `problem` when the Registry created it, else null.
ProblemPort* port_of(Problem& problem) noexcept;
/// The port behind `model` when the Registry created it, else null.
NoisePort* port_of(NoiseModel& model) noexcept;

/// Throws what the wrapper throws after its port's `evaluate` (problem) or
/// `apply` (noise model) failed; call only then, and only on a component
/// port_of found a port behind.
[[noreturn]] void rethrow_evaluate_failure(Problem& problem);
[[noreturn]] void rethrow_apply_failure(NoiseModel& model);

}  // namespace noisebench::detail
