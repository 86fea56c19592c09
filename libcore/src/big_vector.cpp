#include "hdi/core/big_vector.hpp"

#include <cstdlib>
#include <limits>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace hdi::core::detail {

void* allocate_big(std::size_t bytes) {
  if (bytes == 0) bytes = 1;
  if (bytes < kHugeThreshold) {
    void* p = std::malloc(bytes);
    if (!p) throw std::bad_alloc();
    return p;
  }
  if (bytes > std::numeric_limits<std::size_t>::max() - kHugePage) throw std::bad_alloc();  // rounding would wrap
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  (void)madvise(p, rounded, MADV_HUGEPAGE);  // advice only: ordinary pages if the kernel declines
#endif
  return p;
}

void deallocate_big(void* p, std::size_t) noexcept { std::free(p); }

}  // namespace hdi::core::detail
