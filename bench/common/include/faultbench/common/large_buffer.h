// An allocator for the few large buffers a run keeps for its whole life (the
// trace: 28 MB for a 40 s run). Blocks of at least kLargeBufferBytes are
// mapped on their own, 2 MiB-aligned, and marked for transparent huge pages
// (madvise MADV_HUGEPAGE): filling such a block then takes one page fault per
// 2 MiB instead of one per 4 KiB. On the 2-core virtual machines the bench is
// measured on, a 4 KiB fault costs about 9 µs, so the 7,000 faults of a 40 s
// trace cost ~60 ms of the run (bench/README.md, "Cost of a tick"). Where the
// kernel has no huge pages the advice is ignored and nothing else changes;
// the values stored are the same either way. Smaller blocks come from
// std::allocator.
#pragma once

#include <cstddef>
#include <memory>

namespace faultbench {

inline constexpr std::size_t kLargeBufferBytes = std::size_t{2} << 20;  // 2 MiB

/// Maps `bytes` (>= kLargeBufferBytes) rounded up to 2 MiB, 2 MiB-aligned,
/// with MADV_HUGEPAGE; throws std::bad_alloc when the mapping fails.
void* MapLargeBuffer(std::size_t bytes);
/// Unmaps a block from MapLargeBuffer of the same `bytes`.
void UnmapLargeBuffer(void* block, std::size_t bytes) noexcept;

template <typename T>
struct LargeBufferAllocator {
  using value_type = T;
  LargeBufferAllocator() = default;
  template <typename U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) noexcept {}  // NOLINT: allocator rebind

  T* allocate(std::size_t n) {
    if (n * sizeof(T) < kLargeBufferBytes) return std::allocator<T>().allocate(n);
    return static_cast<T*>(MapLargeBuffer(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kLargeBufferBytes) {
      std::allocator<T>().deallocate(p, n);
    } else {
      UnmapLargeBuffer(p, n * sizeof(T));
    }
  }
  template <typename U>
  bool operator==(const LargeBufferAllocator<U>&) const noexcept { return true; }
};

}  // namespace faultbench
