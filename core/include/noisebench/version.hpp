/// @file version.hpp
/// Version numbers of the SDK and of the plugin ABI.
///
/// `kSdkVersion` is the noisebench release. `kAbiVersion` is the version of the
/// binary contract between the host and plugin libraries (plugin.hpp, ports.hpp
/// and every type that crosses them); the loader refuses a plugin built
/// against another ABI version. Bump it whenever one of those headers changes
/// in a way that changes layout or behaviour; tests/core/abi_guard_test.cpp
/// fails until you do.
#pragma once

#include <cstdint>

namespace noisebench {

inline constexpr const char* kSdkVersion = "0.1.0";
inline constexpr std::uint32_t kAbiVersion = 2;

}  // namespace noisebench
