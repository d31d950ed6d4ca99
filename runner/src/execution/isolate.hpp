// The isolated executor (--isolate): one forked child per run, so that a
// plugin that crashes fails only its run (see isolate.cpp).
#pragma once

#include "execution/executor.hpp"

#include <memory>

namespace noisebench::cli {

/// Up to `jobs` forked children at a time. `matrix` and `registry` must
/// outlive it. make_executor(..., isolate = true) returns one.
std::unique_ptr<Executor> make_isolated_executor(const Matrix& matrix, const Registry& registry, int jobs);

}  // namespace noisebench::cli
