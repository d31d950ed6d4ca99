/// @file version.hpp
/// Version numbers of the SDK and of the plugin ABI.
///
/// `kSdkVersion` is the noisebench release. `kAbiVersion` is the version of the
/// binary contract between the host and plugin libraries (plugin.hpp and the
/// plugin/ headers, ports.hpp and every type that crosses them); the loader
/// refuses a plugin built against another ABI version. Bump it whenever one of
/// those headers changes in a way that changes layout or behaviour;
/// tests/core/abi_guard_test.cpp fails until you do.
///
/// History: 3 added the ErrorCode of PortStatus and of `create`, so that a
/// plugin's error reaches the host as the type it threw. 4 made the calls
/// made for every batch (ProblemPort::evaluate and evaluate_true,
/// NoisePort::apply) return the ErrorCode alone, the message of a failure
/// being taken afterwards with the port's `failure()`.
#pragma once

#include <cstdint>

namespace noisebench {

inline constexpr const char* kSdkVersion = "0.1.0";
inline constexpr std::uint32_t kAbiVersion = 4;

}  // namespace noisebench
