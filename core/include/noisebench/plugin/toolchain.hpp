/// @file plugin/toolchain.hpp
/// The toolchain tag a plugin carries in its descriptor.
///
/// C++ types (std::string, Eigen objects) cross the plugin boundary, so host
/// and plugin must agree on the compiler, the standard library ABI and the
/// Eigen version. NOISEBENCH_TOOLCHAIN spells those out; the loader compares
/// a plugin's tag with its own (host_toolchain() in the host) and refuses a
/// mismatch. Part of the plugin ABI (version.hpp).
#pragma once

#include <Eigen/Core>

#define NOISEBENCH_STR2_(x) #x
#define NOISEBENCH_STR_(x) NOISEBENCH_STR2_(x)

#if defined(__clang__)
#define NOISEBENCH_COMPILER_TAG_ "clang-" NOISEBENCH_STR_(__clang_major__)
#elif defined(__GNUC__)
#define NOISEBENCH_COMPILER_TAG_ "gcc-" NOISEBENCH_STR_(__GNUC__)
#else
#define NOISEBENCH_COMPILER_TAG_ "unknown"
#endif

#if defined(_GLIBCXX_USE_CXX11_ABI)
#define NOISEBENCH_STDLIB_TAG_ "libstdc++-cxx11abi-" NOISEBENCH_STR_(_GLIBCXX_USE_CXX11_ABI)
#elif defined(_LIBCPP_VERSION)
#define NOISEBENCH_STDLIB_TAG_ "libc++-" NOISEBENCH_STR_(_LIBCPP_ABI_VERSION)
#else
#define NOISEBENCH_STDLIB_TAG_ "stdlib-unknown"
#endif

/// The toolchain tag: what must match between host and plugin for C++ types
/// (std::string, Eigen objects) to cross the boundary safely.
#define NOISEBENCH_TOOLCHAIN                          \
  NOISEBENCH_COMPILER_TAG_ "/" NOISEBENCH_STDLIB_TAG_ \
                           "/eigen-" NOISEBENCH_STR_(EIGEN_WORLD_VERSION) "." NOISEBENCH_STR_(EIGEN_MAJOR_VERSION)
