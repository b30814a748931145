/// @file algorithms.hpp
/// @brief Sort, scan and reduce through Thrust, on the CUDA system (GPU) or the OpenMP system (CPU).
#pragma once

#include <cstddef>
#include <type_traits>

#include <thrust/copy.h>
#include <thrust/execution_policy.h>
#include <thrust/functional.h>
#include <thrust/reduce.h>
#include <thrust/sequence.h>
#include <thrust/sort.h>
#include <thrust/transform_reduce.h>
#include <thrust/iterator/counting_iterator.h>

#if defined(GRANSPH_BACKEND_CUDA)
#include <cub/device/device_reduce.cuh>
#include <thrust/iterator/transform_iterator.h>
#include <thrust/system/cuda/execution_policy.h>
#else
#include <thrust/system/omp/execution_policy.h>
#endif

#include "gransph/core/backend.hpp"
#include "gransph/core/buffer.hpp"
#include "gransph/core/profiler.hpp"

namespace gransph {

#if defined(GRANSPH_BACKEND_CUDA)
namespace detail {
/// Temporary storage for Thrust's algorithms, kept between calls. Without it every sort and every reduction
/// calls cudaMalloc and cudaFree (the free synchronises the device), which cost more than the reductions
/// themselves at the sizes of a step. Blocks are reused best-fit and released at exit.
class TempAllocator {
 public:
  using value_type = char;
  char* allocate(std::ptrdiff_t n);
  void deallocate(char* p, std::size_t n);
};
TempAllocator& temp_allocator();
}  // namespace detail
#endif

/// What a reduction into device memory runs after it has written its result: nothing, or a functor called once as
/// f(0) (on the GPU by the thread that wrote the result, inside the reduction's kernel; on the CPU on the host), e.g.
/// the time-step choice from the reduced maxima. One launch less than a separate one-thread kernel.
struct NoEpilogue {
  GRANSPH_HD void operator()(index_t) const {}
};

#if defined(GRANSPH_BACKEND_CUDA)
namespace detail {
// A reduction of our own: per-block partials, and the block that finishes last reduces them (one launch, nothing
// else on the host). Thrust's and CUB's dispatch (a size query, then the reduction, plus device and occupancy
// queries) cost tens of microseconds of host time per call, which at the sizes of a step is more than the reduction
// (docs/performance.md, session 9). Fixed block count for a given n and a fixed order over the partials, so the
// result is deterministic, and the same bits as the two-kernel form (GRANSPH_TWO_PASS_REDUCE=1, for A/B).
constexpr int kReduceBlock = 256;
constexpr int kReduceMaxBlocks = 1024;
inline int reduce_blocks(index_t n) {
  const long long b = (static_cast<long long>(n) + kReduceBlock - 1) / kReduceBlock;
  return static_cast<int>(b < 1 ? 1 : (b > kReduceMaxBlocks ? kReduceMaxBlocks : b));
}
constexpr int kReduceWarps = kReduceBlock / 32;
static_assert(kReduceBlock % 32 == 0 && kReduceWarps <= 32 && (kReduceWarps & (kReduceWarps - 1)) == 0,
              "reduce_block: whole warps, a power of two of them, at most 32 (one warp reduces their results)");
/// v of the lane `delta` above (warp shuffles, word by word: T is any record of 4-byte words, e.g. Maxima<8>).
template <class T>
__device__ T shuffle_down_words(const T& v, int delta) {
  static_assert(sizeof(T) % sizeof(unsigned) == 0 && alignof(T) >= alignof(unsigned), "word-sized records only");
  T r;
  const unsigned* src = reinterpret_cast<const unsigned*>(&v);
  unsigned* d = reinterpret_cast<unsigned*>(&r);
  for (unsigned k = 0; k < sizeof(T) / sizeof(unsigned); ++k) d[k] = __shfl_down_sync(0xffffffffu, src[k], delta);
  return r;
}
/// The block's reduction of every thread's `acc`, in a fixed order: a shuffle tree in each warp, then one over the
/// warps' results (s: kReduceWarps entries). The result is thread 0's. Replaces a tree in shared memory over all
/// threads, whose records of 8 doubles (64 B per thread) hit the same banks 16 times over at every level and made
/// the 108 k-particle reduction take 20 us (docs/performance.md, session 29).
template <class T, class Op>
__device__ T reduce_block(T acc, T init, Op op, T* s) {
  for (int d = 16; d > 0; d >>= 1) acc = op(acc, shuffle_down_words(acc, d));
  const unsigned lane = threadIdx.x & 31u, warp = threadIdx.x >> 5;
  if (lane == 0) s[warp] = acc;
  __syncthreads();
  if (warp == 0) {
    acc = lane < kReduceWarps ? s[lane] : init;
    for (int d = kReduceWarps / 2; d > 0; d >>= 1) acc = op(acc, shuffle_down_words(acc, d));
  }
  return acc;
}
/// The blocks of a one-pass reduction that have written their partial; the last one resets it. Per translation
/// unit (static), like the kernels; the reductions run one after another on one stream.
static __device__ unsigned reduce_ticket = 0;
/// A partial written by another block of the running kernel: read from L2 (the L1 caches are not coherent).
template <class T>
__device__ T load_from_l2(const T* p) {
  static_assert(sizeof(T) % sizeof(unsigned) == 0 && alignof(T) >= alignof(unsigned), "word-sized records only");
  T r;
  unsigned* d = reinterpret_cast<unsigned*>(&r);
  const unsigned* src = reinterpret_cast<const unsigned*>(p);
  for (unsigned k = 0; k < sizeof(T) / sizeof(unsigned); ++k) d[k] = __ldcg(src + k);
  return r;
}
template <class T, class F, class Op>
__device__ T reduce_this_blocks_share(index_t n, const F& f, T init, Op op, T* s) {
  T acc = init;
  const unsigned long long stride = static_cast<unsigned long long>(gridDim.x) * kReduceBlock;  // 64-bit: no wrap
  for (unsigned long long i = static_cast<unsigned long long>(blockIdx.x) * kReduceBlock + threadIdx.x; i < n;
       i += stride)
    acc = op(acc, f(static_cast<index_t>(i)));
  return reduce_block(acc, init, op, s);
}
template <class T, class F, class Op>
static __global__ void __launch_bounds__(kReduceBlock) reduce_partials_kernel(index_t n, F f, T init, Op op,
                                                                              T* partial) {
  __shared__ T s[kReduceWarps];
  const T mine = reduce_this_blocks_share(n, f, init, op, s);
  if (threadIdx.x == 0) partial[blockIdx.x] = mine;
}
/// The block's final step, shared by both forms: the m partials combined in a fixed order (thread i takes i,
/// i + kReduceBlock, ..., then reduce_block), written to *out by thread 0, which then runs the
/// epilogue. The partials are read from L2: in the one-pass form other blocks of the running kernel wrote them.
template <class T, class Op, class E>
__device__ void combine_partials(int m, const T* partial, T init, Op op, T* s, T* out, const E& epilogue) {
  T acc = init;
  for (int i = threadIdx.x; i < m; i += kReduceBlock) acc = op(acc, load_from_l2(partial + i));
  acc = reduce_block(acc, init, op, s);
  if (threadIdx.x == 0) {
    *out = acc;
    epilogue(0);
  }
}
template <class T, class Op, class E>
static __global__ void __launch_bounds__(kReduceBlock) reduce_final_kernel(int m, const T* partial, T init, Op op,
                                                                           T* out, E epilogue) {
  __shared__ T s[kReduceWarps];
  combine_partials(m, partial, init, op, s, out, epilogue);
}
template <class T, class F, class Op, class E>
static __global__ void __launch_bounds__(kReduceBlock) reduce_one_pass_kernel(index_t n, F f, T init, Op op,
                                                                              T* partial, T* out, E epilogue) {
  __shared__ T s[kReduceWarps];
  __shared__ bool last;
  const T mine = reduce_this_blocks_share(n, f, init, op, s);
  if (threadIdx.x == 0) {
    partial[blockIdx.x] = mine;
    __threadfence();  // the partial is visible device-wide before the ticket says so
    last = atomicAdd(&reduce_ticket, 1u) == gridDim.x - 1;
  }
  __syncthreads();  // also: warp 0 has read s in reduce_block before combine_partials reuses it
  if (!last) return;
  if (threadIdx.x == 0) reduce_ticket = 0;  // every block has taken its ticket; the next reduction starts after
  combine_partials(static_cast<int>(gridDim.x), partial, init, op, s, out, epilogue);
}
template <class E>
static __global__ void epilogue_kernel(E epilogue) {
  epilogue(0);
}
/// Whether the reductions use Thrust (GRANSPH_THRUST_REDUCE=1 in the environment: for A/B measurements) instead of
/// the kernels above.
bool thrust_reductions();
/// Whether they use two kernels, partials then one block over them (GRANSPH_TWO_PASS_REDUCE=1: for A/B).
bool two_pass_reductions();
/// Queues the reduction of f over [0, n) into *out (device memory), then epilogue(0). init must be an identity of
/// op (it is combined once per thread).
template <class T, class F, class Op, class E = NoEpilogue>
void own_reduce_into(index_t n, const F& f, T init, Op op, T* out, const E& epilogue = E{}) {
  const int blocks = reduce_blocks(n);
  auto& alloc = temp_allocator();
  T* partial = reinterpret_cast<T*>(alloc.allocate(static_cast<std::ptrdiff_t>(blocks * sizeof(T))));
  if (two_pass_reductions()) {
    reduce_partials_kernel<<<blocks, kReduceBlock>>>(n, f, init, op, partial);
    reduce_final_kernel<<<1, kReduceBlock>>>(blocks, partial, init, op, out, epilogue);
  } else {
    reduce_one_pass_kernel<<<blocks, kReduceBlock>>>(n, f, init, op, partial, out, epilogue);
  }
  // Back to the pool at once: its next user is queued on the same (default) stream, after these kernels.
  alloc.deallocate(reinterpret_cast<char*>(partial), blocks * sizeof(T));
  check_launch("reduction");
}
}  // namespace detail
#endif

/// The Thrust execution policy of this backend.
inline auto exec_policy() {
#if defined(GRANSPH_BACKEND_CUDA)
  return thrust::cuda::par(detail::temp_allocator());
#else
  return thrust::omp::par;
#endif
}

/// Sorts keys ascending and applies the same permutation to values (radix sort on the GPU for integral keys).
template <class K, class V>
void sort_by_key(K* keys, V* values, index_t n) {
  profile::Scope prof("sort_by_key");
  thrust::sort_by_key(exec_policy(), keys, keys + n, values);
#if defined(GRANSPH_BACKEND_CUDA)
  cuda_check(cudaGetLastError(), "thrust::sort_by_key");
#endif
}

/// Fills v[i] = i.
template <class T>
void iota(T* v, index_t n) {
  thrust::sequence(exec_policy(), v, v + n);
}

/// Writes the indices i in [0, n) for which pred(i) holds to out, in increasing order; returns how many (a host read:
/// call it outside the step, e.g. after a neighbour rebuild).
template <class Pred>
index_t copy_indices_if(index_t n, const Pred& pred, index_t* out) {
  profile::Scope prof("copy_indices_if");
  index_t* end = thrust::copy_if(exec_policy(), thrust::counting_iterator<index_t>(0),
                                 thrust::counting_iterator<index_t>(n), out, pred);
  return static_cast<index_t>(end - out);
}

/// op-reduction over i in [0, n) of f(i), starting from init; T may be a struct (e.g. several maxima at once, one
/// pass and one device-to-host copy). op must be associative and commutative.
/// On the GPU init must be an identity of op (0 for sums, the lowest value for maxima), as at every call here.
template <class T, class F, class Op>
T transform_reduce_index(index_t n, const F& f, T init, Op op) {
  profile::Scope prof("reduce");
#if defined(GRANSPH_BACKEND_CUDA)
  if (!detail::thrust_reductions()) {
    auto& alloc = detail::temp_allocator();
    T* d = reinterpret_cast<T*>(alloc.allocate(static_cast<std::ptrdiff_t>(sizeof(T))));
    detail::own_reduce_into(n, f, init, op, d);
    T r;
    const cudaError_t err = cudaMemcpy(&r, d, sizeof(T), cudaMemcpyDeviceToHost);
    alloc.deallocate(reinterpret_cast<char*>(d), sizeof(T));
    cuda_check(err, "cudaMemcpy (reduction result)");
    return r;
  }
#endif
  return thrust::transform_reduce(exec_policy(), thrust::counting_iterator<index_t>(0),
                                  thrust::counting_iterator<index_t>(n), f, init, op);
}

/// As transform_reduce_index, but the result goes to `out`, a pointer into device memory (host memory on the CPU
/// backend), and nothing is read back: on the GPU the call only queues the reduction, so a loop of dependent
/// kernels (e.g. conjugate-gradient iterations whose scalars stay on the device) runs without host round trips.
/// Same order of summation as transform_reduce_index on the CPU backend, hence the same bits. `epilogue` (NoEpilogue
/// above) runs once after the result is written, on the device in the same kernel.
template <class T, class F, class Op, class E = NoEpilogue>
void transform_reduce_index_into(index_t n, const F& f, T init, Op op, T* out, const E& epilogue = E{}) {
  profile::Scope prof("reduce_into");
#if defined(GRANSPH_BACKEND_CUDA)
  if (!detail::thrust_reductions()) {
    detail::own_reduce_into(n, f, init, op, out, epilogue);
    return;
  }
  auto in = thrust::make_transform_iterator(thrust::counting_iterator<index_t>(0), f);
  std::size_t bytes = 0;
  cuda_check(cub::DeviceReduce::Reduce(nullptr, bytes, in, out, static_cast<int>(n), op, init),
             "cub::DeviceReduce::Reduce (size query)");
  auto& alloc = detail::temp_allocator();
  char* tmp = alloc.allocate(static_cast<std::ptrdiff_t>(bytes));
  // Returned to the pool at once: the next user of the block is queued on the same (default) stream, after this.
  const cudaError_t err = cub::DeviceReduce::Reduce(tmp, bytes, in, out, static_cast<int>(n), op, init);
  alloc.deallocate(tmp, bytes);
  cuda_check(err, "cub::DeviceReduce::Reduce");
  detail::check_launch("transform_reduce_index_into");
  if constexpr (!std::is_same_v<E, NoEpilogue>) {
    detail::epilogue_kernel<<<1, 1>>>(epilogue);
    detail::check_launch("reduction epilogue");
  }
#else
  *out = thrust::transform_reduce(exec_policy(), thrust::counting_iterator<index_t>(0),
                                  thrust::counting_iterator<index_t>(n), f, init, op);
  epilogue(0);
#endif
}

namespace detail {
/// update(i), then f(i) of what it left: one index's share of update_and_reduce_into.
template <class U, class F>
struct UpdateThenReduce {
  U update;
  F f;
  GRANSPH_HD auto operator()(index_t i) const {
    update(i);
    return f(i);
  }
};
}  // namespace detail

/// parallel_for(name, n, update) followed by transform_reduce_index_into(n, f, ...): the same results, and on the GPU
/// in one kernel, where the thread that updates index i then reduces f(i) (our reduction visits each index once).
/// So f(i) may read what update(i) wrote, but nothing that the update of another index writes. One pass over the
/// particles less (e.g. the end-of-step watchdog fused into the time integration). With Thrust's reductions
/// (GRANSPH_THRUST_REDUCE=1), whose transform may be evaluated more than once, and on the CPU, it is the two calls.
template <class T, class U, class F, class Op, class E = NoEpilogue>
void update_and_reduce_into(const char* name, index_t n, const U& update, const F& f, T init, Op op, T* out,
                            const E& epilogue = E{}) {
#if defined(GRANSPH_BACKEND_CUDA)
  if (!detail::thrust_reductions()) {
    profile::Scope prof(name);
    detail::own_reduce_into(n, detail::UpdateThenReduce<U, F>{update, f}, init, op, out, epilogue);
    return;
  }
#endif
  parallel_for(name, n, update);
  transform_reduce_index_into(n, f, init, op, out, epilogue);
}

/// Max over i in [0, n) of f(i) (returns init when n == 0).
template <class T, class F>
T reduce_max(index_t n, const F& f, T init) {
  return transform_reduce_index(n, f, init, thrust::maximum<T>());
}

/// Sum over i in [0, n) of f(i), accumulated in T (use double for conservation checks).
template <class T, class F>
T reduce_sum(index_t n, const F& f, T init) {
  return transform_reduce_index(n, f, init, thrust::plus<T>());
}

}  // namespace gransph
