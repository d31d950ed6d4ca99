// LaneSimulator's episode loop for AVX2 (8 lanes). CMakeLists.txt compiles
// this file alone with -mavx2 (never -mfma: the lanes must compute what the
// SSE2 loop computes) and the dispatch in lanes.cpp calls it only on a
// processor that has AVX2.
#include "lanes_kernel.hpp"

namespace noisebench::khepera::lanes_detail {

#if defined(__AVX2__) && !defined(__FMA__)
void run_avx2(const Job& job) noexcept { Kernel<xsimd::avx2>::run(job); }
std::size_t width_avx2() noexcept { return Kernel<xsimd::avx2>::W; }
bool built_avx2() noexcept { return true; }
#else
// Not built for AVX2 (another platform or compiler): never dispatched to.
void run_avx2(const Job& job) noexcept { run_sse2(job); }
std::size_t width_avx2() noexcept { return width_sse2(); }
bool built_avx2() noexcept { return false; }
#endif

}  // namespace noisebench::khepera::lanes_detail
