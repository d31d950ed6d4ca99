// The per-kind checks of `noisebench check-plugin` (internal to the checker;
// the public entry point is check_plugin.hpp).
#pragma once

#include "commands/check_plugin.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace noisebench::cli {

/// Runs `body`; a noisebench::Error (a plugin failure rethrown by the host)
/// becomes a failed check with its message, any other exception a failed
/// check saying that it escaped untyped.
CheckResult guarded_check(const std::string& component, const std::string& check,
                          const std::function<CheckResult()>& body);

/// Whether `schema` has a mandatory() parameter: its defaults alone make no instance.
bool has_mandatory(const Schema& schema);

/// create, info, evaluate, batch, determinism.
void check_problem(const Registry& registry, const ComponentInfo& c, const nlohmann::json& params,
                   std::vector<CheckResult>& out);
/// create, bind, apply, determinism.
void check_noise(const Registry& registry, const ComponentInfo& c, const nlohmann::json& params,
                 std::vector<CheckResult>& out);
/// create, check, run, bounds, budget, determinism, failure.
void check_optimizer(const Registry& registry, const ComponentInfo& c, const nlohmann::json& params,
                     std::int64_t budget, std::vector<CheckResult>& out);

}  // namespace noisebench::cli
