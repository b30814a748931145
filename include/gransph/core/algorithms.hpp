/// @file algorithms.hpp
/// @brief Sort, scan and reduce through Thrust, on the CUDA system (GPU) or the OpenMP system (CPU).
#pragma once

#include <cstddef>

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
template <class T, class F, class Op>
T transform_reduce_index(index_t n, const F& f, T init, Op op) {
  profile::Scope prof("reduce");
  return thrust::transform_reduce(exec_policy(), thrust::counting_iterator<index_t>(0),
                                  thrust::counting_iterator<index_t>(n), f, init, op);
}

/// As transform_reduce_index, but the result goes to `out`, a pointer into device memory (host memory on the CPU
/// backend), and nothing is read back: on the GPU the call only queues the reduction, so a loop of dependent
/// kernels (e.g. conjugate-gradient iterations whose scalars stay on the device) runs without host round trips.
/// Same order of summation as transform_reduce_index on the CPU backend, hence the same bits.
template <class T, class F, class Op>
void transform_reduce_index_into(index_t n, const F& f, T init, Op op, T* out) {
  profile::Scope prof("reduce_into");
#if defined(GRANSPH_BACKEND_CUDA)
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
#else
  *out = thrust::transform_reduce(exec_policy(), thrust::counting_iterator<index_t>(0),
                                  thrust::counting_iterator<index_t>(n), f, init, op);
#endif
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
