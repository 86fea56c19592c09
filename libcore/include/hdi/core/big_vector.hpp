#pragma once
/// \file An allocator for large arrays (grid geometry, fields of fine grids) that asks the kernel for transparent
/// huge pages, and the vector type that uses it.
///
/// Why: the first touch of fresh memory costs one page fault per 4 KiB page, and on the virtual machines hdisim is
/// measured on a fault is expensive (several microseconds). The moments of a 385^2 grid are 47 MB, 12000 faults;
/// with 2 MiB pages they are 24. Blocks of at least `kHugeThreshold` bytes are aligned to 2 MiB and advised
/// MADV_HUGEPAGE (Linux; elsewhere, or if the kernel declines, they are ordinary memory); smaller ones come from
/// the ordinary allocator. The elements of a BigVector are initialized as std::vector always does; those of a
/// BigBuffer are not constructed by resize(n) at all: its owner constructs each one in place before any use
/// (placement new), so that the first touch of fresh pages, whose zeroing by the kernel is not cheap on a virtual
/// machine (0.1 s for the 47 MB above), happens in the threads that fill the buffer instead of in one memset.
#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace hdi::core {

namespace detail {
inline constexpr std::size_t kHugePage = std::size_t{2} << 20;
inline constexpr std::size_t kHugeThreshold = std::size_t{4} << 20;
void* allocate_big(std::size_t bytes);            ///< throws std::bad_alloc
void deallocate_big(void* p, std::size_t bytes) noexcept;
}  // namespace detail

template <class T, bool ValueInit = true>
struct HugePageAllocator {
  static_assert(alignof(T) <= alignof(std::max_align_t), "small blocks come from malloc: no over-aligned types");
  using value_type = T;
  template <class U>
  struct rebind {
    using other = HugePageAllocator<U, ValueInit>;
  };
  HugePageAllocator() noexcept = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U, ValueInit>&) noexcept {}
  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_alloc();
    return static_cast<T*>(detail::allocate_big(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { detail::deallocate_big(p, n * sizeof(T)); }
  /// Without ValueInit, construction without arguments leaves the memory untouched and begins no object (see
  /// BigBuffer); every other construction is the ordinary one.
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (!ValueInit && sizeof...(Args) == 0) {
      static_assert(std::is_trivially_destructible_v<U> && std::is_trivially_copyable_v<U>,
                    "a BigBuffer holds plain values only");
    } else {
      ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
  }
  template <class U>
  bool operator==(const HugePageAllocator<U, ValueInit>&) const noexcept {
    return true;
  }
};

/// A std::vector whose large buffers sit on huge pages where the kernel allows.
template <class T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

/// A vector of plain values on huge pages whose resize(n) constructs nothing: the owner must construct every
/// element in place (::new (&b[k]) T(...)) before it is read, copied or the buffer grows again.
template <class T>
using BigBuffer = std::vector<T, HugePageAllocator<T, false>>;

}  // namespace hdi::core
