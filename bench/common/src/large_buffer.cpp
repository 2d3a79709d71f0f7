#include "faultbench/common/large_buffer.h"

#include <sys/mman.h>

#include <cstdint>
#include <new>

namespace faultbench {
namespace {

constexpr std::size_t kHugePage = kLargeBufferBytes;

std::size_t RoundUp(std::size_t bytes) { return (bytes + kHugePage - 1) / kHugePage * kHugePage; }

}  // namespace

void* MapLargeBuffer(std::size_t bytes) {
  const std::size_t size = RoundUp(bytes);
  // Map one huge page more than needed, then give back the ends so that the
  // block starts on a 2 MiB boundary (mmap only promises 4 KiB).
  void* raw = ::mmap(nullptr, size + kHugePage, PROT_READ | PROT_WRITE,
                     MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const auto start = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (start + kHugePage - 1) / kHugePage * kHugePage;
  if (aligned > start) ::munmap(raw, aligned - start);
  const std::uintptr_t end = start + size + kHugePage;
  if (end > aligned + size) ::munmap(reinterpret_cast<void*>(aligned + size), end - (aligned + size));
  void* block = reinterpret_cast<void*>(aligned);
  // Advice only: without transparent huge pages the block stays 4 KiB pages.
  (void)::madvise(block, size, MADV_HUGEPAGE);
  return block;
}

void UnmapLargeBuffer(void* block, std::size_t bytes) noexcept {
  ::munmap(block, RoundUp(bytes));
}

}  // namespace faultbench
