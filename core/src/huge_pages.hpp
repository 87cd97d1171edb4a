// Large buffers on transparent huge pages where the kernel offers them on request (madvise mode).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace connect2d::detail {

// Reserves room for `count` elements in the empty vector `v` and, for tens of megabytes, asks the
// kernel to back it with 2 MiB pages before anything touches it. Memory that fresh costs a page
// fault per 4 KiB page at first touch, and under a hypervisor each fault costs microseconds: the
// 56 MB sort buffer of BC0 at a million points took 130 ms to fault in. A hint only; without
// support it does nothing.
template <typename T>
void reserve_on_huge_pages(std::vector<T>& v, std::size_t count) {
  v.reserve(count);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = std::uintptr_t{1} << 21;
  const std::size_t bytes = count * sizeof(T);
  if (bytes < 16 * huge) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(v.data()) + huge - 1) & ~(huge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(v.data()) + bytes) & ~(huge - 1);
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

}  // namespace connect2d::detail
