#include "gransph/core/backend.hpp"

#include <cstdlib>
#include <sstream>

#if !defined(GRANSPH_BACKEND_CUDA)
#include <omp.h>
#endif

namespace gransph {

#if defined(GRANSPH_BACKEND_CUDA)
namespace detail {
bool sync_after_launch() {
  static const bool on = [] {
    const char* v = std::getenv("GRANSPH_SYNC_LAUNCHES");
    return v && *v && *v != '0';
  }();
  return on;
}
bool thrust_reductions() {
  static const bool on = [] {
    const char* v = std::getenv("GRANSPH_THRUST_REDUCE");
    return v && *v && *v != '0';
  }();
  return on;
}
bool two_pass_reductions() {
  static const bool on = [] {
    const char* v = std::getenv("GRANSPH_TWO_PASS_REDUCE");
    return v && *v && *v != '0';
  }();
  return on;
}
}  // namespace detail
#endif

void device_synchronize(const char* where) {
#if defined(GRANSPH_BACKEND_CUDA)
  cuda_check(cudaDeviceSynchronize(), where);
#else
  (void)where;
#endif
}

std::string device_description() {
  std::ostringstream s;
#if defined(GRANSPH_BACKEND_CUDA)
  int dev = 0;
  cuda_check(cudaGetDevice(&dev), "cudaGetDevice");
  cudaDeviceProp p{};
  cuda_check(cudaGetDeviceProperties(&p, dev), "cudaGetDeviceProperties");
  s << p.name << " (sm_" << p.major << p.minor << ", " << p.multiProcessorCount << " SMs, "
    << (p.totalGlobalMem >> 20) << " MiB)";
#else
  s << "CPU, OpenMP with " << omp_get_max_threads() << " threads";
#endif
  return s.str();
}

}  // namespace gransph

#if defined(GRANSPH_BACKEND_CUDA)
#include <map>
#include <mutex>

#include "gransph/core/algorithms.hpp"

namespace gransph::detail {

namespace {
struct TempPool {
  std::mutex mutex;
  std::multimap<std::size_t, char*> free_blocks;  // size -> block
  std::map<char*, std::size_t> used;              // block -> size
  ~TempPool() {
    // At exit the CUDA context may already be gone: release without checking.
    for (auto& b : free_blocks) cudaFree(b.second);
    for (auto& b : used) cudaFree(b.first);
  }
};
TempPool& pool() {
  static TempPool p;
  return p;
}
}  // namespace

char* TempAllocator::allocate(std::ptrdiff_t n) {
  auto& p = pool();
  std::lock_guard<std::mutex> lock(p.mutex);
  const std::size_t want = static_cast<std::size_t>(n > 0 ? n : 1);
  auto it = p.free_blocks.lower_bound(want);
  if (it != p.free_blocks.end() && it->first <= 4 * want + (1u << 20)) {  // best fit, not absurdly larger
    char* b = it->second;
    p.used[b] = it->first;
    p.free_blocks.erase(it);
    return b;
  }
  char* b = nullptr;
  cuda_check(cudaMalloc(reinterpret_cast<void**>(&b), want), "cudaMalloc (Thrust temporary storage)");
  p.used[b] = want;
  return b;
}

void TempAllocator::deallocate(char* b, std::size_t) {
  auto& p = pool();
  std::lock_guard<std::mutex> lock(p.mutex);
  auto it = p.used.find(b);
  if (it == p.used.end()) return;
  p.free_blocks.emplace(it->second, b);
  p.used.erase(it);
}

TempAllocator& temp_allocator() {
  static TempAllocator a;
  return a;
}

}  // namespace gransph::detail
#endif
