// LaneSimulator's episode loop for AVX-512 (16 lanes). CMakeLists.txt
// compiles this file alone with -mavx512f (which brings AVX2 but not FMA:
// the lanes must compute what the SSE2 loop computes) and the dispatch in
// lanes.cpp calls it only on a processor that has AVX-512F.
#include "lanes_kernel.hpp"

namespace noisebench::khepera::lanes_detail {

#if defined(__AVX512F__) && !defined(__FMA__)
void run_avx512(const Job& job) noexcept { Kernel<xsimd::avx512f>::run(job); }
std::size_t width_avx512() noexcept { return Kernel<xsimd::avx512f>::W; }
bool built_avx512() noexcept { return true; }
#else
// Not built for AVX-512 (another platform or compiler): never dispatched to.
void run_avx512(const Job& job) noexcept { run_sse2(job); }
std::size_t width_avx512() noexcept { return width_sse2(); }
bool built_avx512() noexcept { return false; }
#endif

}  // namespace noisebench::khepera::lanes_detail
