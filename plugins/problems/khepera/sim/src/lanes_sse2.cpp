// LaneSimulator's episode loop for the baseline vectors: SSE2 on x86-64
// (4 lanes), the platform's default vectors elsewhere.
#include "lanes_kernel.hpp"

namespace noisebench::khepera::lanes_detail {

namespace {
#if defined(__x86_64__) || defined(_M_X64) || defined(__i386__)
using Baseline = xsimd::sse2;
#else
using Baseline = xsimd::default_arch;
#endif
static_assert(Kernel<Baseline>::W <= kMaxLanes, "kMaxLanes is the widest vector");
}  // namespace

void run_sse2(const Job& job) noexcept { Kernel<Baseline>::run(job); }
std::size_t width_sse2() noexcept { return Kernel<Baseline>::W; }

}  // namespace noisebench::khepera::lanes_detail
