/// @file buffer.hpp
/// @brief Device buffers (structure-of-arrays storage) and host <-> device copies.
#pragma once

#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

#include "gransph/core/backend.hpp"

namespace gransph {

/// A contiguous array in device memory (GPU global memory, or host memory on the CPU backend).
/// Move-only. An unallocated buffer (size 0, null data) stands for a field the scene does not use.
template <class T>
class DeviceBuffer {
 public:
  DeviceBuffer() = default;
  explicit DeviceBuffer(std::size_t n) { resize(n); }
  DeviceBuffer(const DeviceBuffer&) = delete;
  DeviceBuffer& operator=(const DeviceBuffer&) = delete;
  DeviceBuffer(DeviceBuffer&& o) noexcept { swap(o); }
  DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
    swap(o);
    return *this;
  }
  ~DeviceBuffer() { release(); }

  /// Reallocates to n elements; contents are not preserved.
  void resize(std::size_t n) {
    if (n == size_) return;
    release();
    if (n == 0) return;
#if defined(GRANSPH_BACKEND_CUDA)
    GRANSPH_CUDA_CHECK(cudaMalloc(reinterpret_cast<void**>(&data_), n * sizeof(T)));
#else
    data_ = static_cast<T*>(::operator new[](n * sizeof(T), std::align_val_t(64)));
#endif
    size_ = n;
  }
  void release() noexcept {
    if (data_) {
#if defined(GRANSPH_BACKEND_CUDA)
      cudaFree(data_);
#else
      ::operator delete[](data_, std::align_val_t(64));
#endif
    }
    data_ = nullptr;
    size_ = 0;
  }
  void swap(DeviceBuffer& o) noexcept {
    std::swap(data_, o.data_);
    std::swap(size_, o.size_);
  }

  T* data() { return data_; }
  const T* data() const { return data_; }
  std::size_t size() const { return size_; }
  bool allocated() const { return data_ != nullptr; }

  /// Copies host data in (resizing to match).
  void upload(const std::vector<T>& host) {
    resize(host.size());
    copy_in(host.data(), host.size());
  }
  void copy_in(const T* host, std::size_t n) {
    if (n == 0) return;
#if defined(GRANSPH_BACKEND_CUDA)
    GRANSPH_CUDA_CHECK(cudaMemcpy(data_, host, n * sizeof(T), cudaMemcpyHostToDevice));
#else
    std::memcpy(static_cast<void*>(data_), host, n * sizeof(T));
#endif
  }
  /// Copies the whole buffer to a host vector.
  std::vector<T> download() const {
    std::vector<T> host(size_);
    if (size_ == 0) return host;
#if defined(GRANSPH_BACKEND_CUDA)
    GRANSPH_CUDA_CHECK(cudaMemcpy(host.data(), data_, size_ * sizeof(T), cudaMemcpyDeviceToHost));
#else
    std::memcpy(static_cast<void*>(host.data()), data_, size_ * sizeof(T));
#endif
    return host;
  }
  /// Copies elements [offset, offset + n) to host memory (a small read, e.g. one scalar of a device-side loop;
  /// on the GPU it waits for the work queued before it).
  void copy_out(T* host, std::size_t offset, std::size_t n) const {
    if (n == 0) return;
    if (offset + n > size_) throw std::out_of_range("DeviceBuffer::copy_out past the end of the buffer");
#if defined(GRANSPH_BACKEND_CUDA)
    GRANSPH_CUDA_CHECK(cudaMemcpy(host, data_ + offset, n * sizeof(T), cudaMemcpyDeviceToHost));
#else
    std::memcpy(static_cast<void*>(host), data_ + offset, n * sizeof(T));
#endif
  }
  /// Device-to-device copy from another buffer of the same size.
  void copy_from(const DeviceBuffer& src) {
    resize(src.size());
    if (size_ == 0) return;
#if defined(GRANSPH_BACKEND_CUDA)
    GRANSPH_CUDA_CHECK(cudaMemcpy(data_, src.data_, size_ * sizeof(T), cudaMemcpyDeviceToDevice));
#else
    std::memcpy(static_cast<void*>(data_), src.data_, size_ * sizeof(T));
#endif
  }

 private:
  T* data_ = nullptr;
  std::size_t size_ = 0;
};

/// Fills a device buffer with a value (a kernel; works on both backends).
template <class T>
void fill(DeviceBuffer<T>& b, T value) {
  T* p = b.data();
  parallel_for("fill", static_cast<index_t>(b.size()), [=] GRANSPH_HD(index_t i) { p[i] = value; });
}

}  // namespace gransph
