/// @file backend.hpp
/// @brief The executor: runs a per-particle functor as a CUDA kernel (CUDA backend) or an OpenMP loop (CPU).
///
/// A kernel is any copyable functor with `GRANSPH_HD void operator()(index_t i) const`. The same functor source
/// is compiled by nvcc or g++; only this file knows the difference.
#pragma once

#include <stdexcept>
#include <string>
#include <type_traits>

#include "gransph/core/config.hpp"
#include "gransph/core/lanes.hpp"
#include "gransph/core/profiler.hpp"

#if defined(GRANSPH_BACKEND_CUDA)
#include <cuda_runtime.h>
#endif

namespace gransph {

/// Whether this build runs its kernels on the GPU (the CUDA backend).
#if defined(GRANSPH_BACKEND_CUDA)
inline constexpr bool kBackendIsCuda = true;
#else
inline constexpr bool kBackendIsCuda = false;
#endif

/// Error raised by a failing backend call; the message names the call or kernel and the error.
class BackendError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

#if defined(GRANSPH_BACKEND_CUDA)
/// Throws BackendError if a CUDA runtime call failed; `what` names the call.
inline void cuda_check(cudaError_t err, const char* what) {
  if (err != cudaSuccess)
    throw BackendError(std::string("CUDA error in ") + what + ": " + cudaGetErrorName(err) + " (" +
                       cudaGetErrorString(err) + ")");
}
#define GRANSPH_CUDA_CHECK(call) ::gransph::cuda_check((call), #call)

namespace detail {
/// Threads per block of every launch.
constexpr int kBlock = 128;
// A functor may ask for kMinBlocksPerSM resident blocks (`static constexpr int kMinBlocksPerSM = 8;`): its kernel
// then carries __launch_bounds__(kBlock, that), which caps its registers at 65536 / (kBlock x that). More resident
// warps hide more latency where a pass is latency-bound, but a cap too low spills to local memory: measured per pass
// (docs/performance.md, session 13). GRANSPH_CUDA_MIN_BLOCKS > 0 (CMake cache) applies a cap to every kernel whose
// functor names none, for experiments.
#if defined(GRANSPH_CUDA_MIN_BLOCKS) && GRANSPH_CUDA_MIN_BLOCKS > 0
constexpr int kDefaultMinBlocks = GRANSPH_CUDA_MIN_BLOCKS;
#else
constexpr int kDefaultMinBlocks = 0;
#endif
template <class F, class = void>
struct min_blocks_of : std::integral_constant<int, kDefaultMinBlocks> {};
template <class F>
struct min_blocks_of<F, std::void_t<decltype(F::kMinBlocksPerSM)>> : std::integral_constant<int, F::kMinBlocksPerSM> {};
template <class F>
__device__ __forceinline__ void for_each_index_body(index_t n, const F& f) {
  const index_t i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) f(i);
}
// Team launch: thread t works on particle t / L as lane t % L (teams never straddle a warp: L divides 32 and the
// block size). A team is wholly in or out of range, so its lanes reach the shuffles together.
template <class F>
__device__ __forceinline__ void for_each_index_lanes_body(index_t n, int L, const F& f) {
  const unsigned long long t = static_cast<unsigned long long>(blockIdx.x) * blockDim.x + threadIdx.x;
  const unsigned long long i = t / static_cast<unsigned>(L);
  if (i >= n) return;
  Lanes lanes;
  lanes.lane = static_cast<int>(t % static_cast<unsigned>(L));
  lanes.size = L;
  const unsigned base = (threadIdx.x & 31u) & ~static_cast<unsigned>(L - 1);
  lanes.mask = L == 32 ? 0xffffffffu : (((1u << L) - 1u) << base);
  f(static_cast<index_t>(i), lanes);
}
// Internal linkage (static): every translation unit gets its own instantiation, stub and registration. With external
// linkage, a binary whose translation units instantiate the same kernel (e.g. two test files running the same
// solver) ends up with one host stub registered by several device modules, which crashed on the H100.
template <class F>
static __global__ void for_each_index_kernel(index_t n, F f) {
  for_each_index_body(n, f);
}
template <int MinBlocks, class F>
static __global__ void __launch_bounds__(kBlock, MinBlocks) for_each_index_kernel_bounded(index_t n, F f) {
  for_each_index_body(n, f);
}
template <class F>
static __global__ void for_each_index_lanes_kernel(index_t n, int L, F f) {
  for_each_index_lanes_body(n, L, f);
}
template <int MinBlocks, class F>
static __global__ void __launch_bounds__(kBlock, MinBlocks) for_each_index_lanes_kernel_bounded(index_t n, int L, F f) {
  for_each_index_lanes_body(n, L, f);
}
/// When set (GRANSPH_SYNC_LAUNCHES=1 in the environment), every launch is followed by a synchronisation so an
/// asynchronous fault is reported against the kernel that caused it.
bool sync_after_launch();
/// Throws BackendError naming the kernel if its launch (or, with GRANSPH_SYNC_LAUNCHES, its run) failed.
inline void check_launch(const char* name) {
  cudaError_t err = cudaGetLastError();
  if (err == cudaSuccess && sync_after_launch()) err = cudaDeviceSynchronize();
  if (err != cudaSuccess)
    throw BackendError(std::string("CUDA kernel '") + name + "' failed: " + cudaGetErrorName(err) + " (" +
                       cudaGetErrorString(err) + ")");
}
}  // namespace detail
#endif

/// Runs f(i) for i in [0, n). `name` identifies the kernel in error messages.
template <class F>
void parallel_for(const char* name, index_t n, const F& f) {
  if (n == 0) return;
  profile::Scope prof(name);  // times the launch only when profiling is on
#if defined(GRANSPH_BACKEND_CUDA)
  constexpr int block = detail::kBlock;
  const unsigned grid = (n + block - 1) / block;
  if constexpr (detail::min_blocks_of<F>::value > 0)
    detail::for_each_index_kernel_bounded<detail::min_blocks_of<F>::value><<<grid, block>>>(n, f);
  else
    detail::for_each_index_kernel<<<grid, block>>>(n, f);
  detail::check_launch(name);
#else
  (void)name;
  const long long nn = static_cast<long long>(n);
#pragma omp parallel for schedule(static)
  for (long long i = 0; i < nn; ++i) f(static_cast<index_t>(i));
#endif
}

/// Runs f(i, lanes) for i in [0, n) with a team of `lanes` threads per i (see lanes.hpp): every lane of the team
/// calls f with the same i. On the CPU backend `lanes` is ignored (one lane).
template <class F>
void parallel_for_lanes(const char* name, index_t n, int lanes, const F& f) {
  if (n == 0) return;
#if defined(GRANSPH_BACKEND_CUDA)
  profile::Scope prof(name);
  if (!valid_lane_count(lanes))
    throw BackendError(std::string("kernel '") + name + "': " + std::to_string(lanes) +
                       " lanes per particle; a team must be a power of two from 1 to 32");
  constexpr int block = detail::kBlock;
  const unsigned long long threads = static_cast<unsigned long long>(n) * static_cast<unsigned>(lanes);
  const unsigned grid = static_cast<unsigned>((threads + block - 1) / block);
  if constexpr (detail::min_blocks_of<F>::value > 0)
    detail::for_each_index_lanes_kernel_bounded<detail::min_blocks_of<F>::value><<<grid, block>>>(n, lanes, f);
  else
    detail::for_each_index_lanes_kernel<<<grid, block>>>(n, lanes, f);
  detail::check_launch(name);
#else
  (void)lanes;
  parallel_for(name, n, [&f](index_t i) { f(i, Lanes{}); });
#endif
}

/// Waits for all queued device work (no-op on the CPU backend).
void device_synchronize(const char* where);

/// Human-readable description of the compute device (GPU name and memory, or CPU thread count).
std::string device_description();

}  // namespace gransph
