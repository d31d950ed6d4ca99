// Counts the allocations of a stretch of code by interposing malloc, calloc
// and realloc (glibc only, and not under a sanitizer, which interposes them
// itself). Include it in exactly one file of a test binary of its own:
// interposing malloc concerns the whole process.
//
//   #include "count_allocations.hpp"
//   #ifdef NOISEBENCH_COUNT_ALLOCATIONS
//   test::g_allocations = 0;
//   test::g_counting = true;
//   ... code under test ...
//   test::g_counting = false;
//   EXPECT_EQ(test::g_allocations, 0);
//   #endif
#pragma once

#include <cstddef>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define NOISEBENCH_COUNT_ALLOCATIONS 1

namespace noisebench::test {
/// While true, every malloc, calloc and realloc adds one to g_allocations.
inline bool g_counting = false;
inline long g_allocations = 0;
}  // namespace noisebench::test

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  if (noisebench::test::g_counting) ++noisebench::test::g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  if (noisebench::test::g_counting) ++noisebench::test::g_allocations;
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (noisebench::test::g_counting) ++noisebench::test::g_allocations;
  return __libc_realloc(p, n);
}
#endif
