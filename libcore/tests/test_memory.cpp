// The huge-page allocator and the malloc setting that keeps freed memory for reuse.
#include <catch2/catch.hpp>
#include <sys/resource.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <numeric>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "hdi/core/big_vector.hpp"
#include "hdi/core/memory.hpp"

namespace {
// Called through a volatile pointer so that the compiler cannot drop a malloc / memset / free whose result is unused.
void* (*volatile fill)(void*, int, std::size_t) = std::memset;
[[maybe_unused]] long minor_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}
}  // namespace

TEST_CASE("BigVector keeps its values through growth; large buffers are 2 MiB aligned", "[core][memory]") {
  hdi::core::BigVector<double> v;
  for (int k = 0; k < 1000; ++k) v.push_back(k);  // small: the ordinary allocator
  v.resize(1u << 20);                              // 8 MiB: huge-page path
  CHECK(reinterpret_cast<std::uintptr_t>(v.data()) % (std::size_t{2} << 20) == 0);
  bool kept = true;
  for (int k = 0; k < 1000; ++k) kept = kept && v[static_cast<std::size_t>(k)] == k;
  CHECK(kept);
  CHECK(v[999999] == 0.0);  // value-initialized as std::vector does
  std::iota(v.begin(), v.end(), 0.0);
  hdi::core::BigVector<double> w = v;  // copies use the same allocator
  CHECK(w[123456] == 123456.0);
  CHECK(w.back() == double(v.size() - 1));
}

#if defined(__SANITIZE_ADDRESS__)
#define HDI_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HDI_TEST_ASAN 1
#endif
#endif

TEST_CASE("after reuse_freed_memory a freed large block comes back without new page faults", "[core][memory]") {
#if defined(HDI_TEST_ASAN)
  // AddressSanitizer brings its own allocator: glibc's settings do not apply, and the call says so.
  CHECK_FALSE(hdi::core::reuse_freed_memory());
#elif defined(__GLIBC__)
  const std::size_t bytes = std::size_t{24} << 20;  // 24 MiB: glibc maps a block of this size afresh by default
  {
    void* p = std::malloc(bytes);  // before the setting: a mapping of its own (whatever the page size)
    REQUIRE(p != nullptr);
    CHECK(mallinfo2().hblks >= 1);
    std::free(p);
  }
  REQUIRE(hdi::core::reuse_freed_memory());
  auto touch = [&] {
    char* p = static_cast<char*>(std::malloc(bytes));
    REQUIRE(p != nullptr);
    CHECK(mallinfo2().hblks == 0);  // from the heap now
    fill(p, 1, bytes);
    const long sum = p[0] + p[bytes - 1];
    std::free(p);
    return sum;
  };
  CHECK(touch() == 2);  // the first touch faults its pages in
  const long before = minor_faults();
  CHECK(touch() == 2);
  const long again = minor_faults() - before;
  // Without the setting the second block is new memory again (measured: 6144 faults of 4 KiB pages, as for the
  // first); reused heap memory takes none.
  CHECK(again < 200);
#else
  CHECK_FALSE(hdi::core::reuse_freed_memory());
#endif
}

TEST_CASE("a huge-page request too large to round up to whole pages is refused, not wrapped to a small block",
          "[core][memory][errors]") {
  hdi::core::HugePageAllocator<char> a;
  CHECK_THROWS_AS(a.allocate(SIZE_MAX - 100), std::bad_alloc);
  CHECK_THROWS_AS(hdi::core::detail::allocate_big(SIZE_MAX), std::bad_alloc);
}

TEST_CASE("a BigBuffer's resize touches no page: the elements are constructed in place by their owner",
          "[core][memory]") {
  // 128 MiB, more than any block the tests before this one freed, so that most of it is fresh memory: its first
  // touch faults (checked below, so the check of the resize cannot pass vacuously on reused memory).
  const std::size_t n = (std::size_t{128} << 20) / sizeof(double);
  hdi::core::BigBuffer<double> b;
  const long f0 = minor_faults();
  b.resize(n);
  const long on_resize = minor_faults() - f0;
  for (std::size_t k = 0; k < n; ++k) ::new (&b[k]) double(0.5 * double(k));
  const long on_fill = minor_faults() - f0 - on_resize;
#if !defined(HDI_TEST_ASAN)  // AddressSanitizer's allocator touches shadow memory of its own
  CHECK(on_fill >= 32);    // fresh memory: 64 faults of 2 MiB pages or 32768 of 4 KiB pages (more than a quarter)
  CHECK(on_resize <= 8);   // the allocator's own bookkeeping; a value-initializing resize (BigVector's) faults in
                           // every page: 64 of 2 MiB or 32768 of 4 KiB
#else
  (void)on_fill, (void)on_resize;
#endif
  CHECK(b[n - 1] == 0.5 * double(n - 1));
  const auto c = b;  // copies construct their elements as usual
  CHECK(c[12345] == 6172.5);
  CHECK(c.size() == n);
}

TEST_CASE("available memory is known on Linux and shrinks while a large block is held", "[core][memory]") {
#if defined(__linux__)
  const auto first = hdi::core::available_memory();
  REQUIRE(first.has_value());
  CHECK(*first > (std::uint64_t{64} << 20));  // a machine that runs these tests has more than 64 MiB free
  const std::size_t n = std::size_t{512} << 20;  // 512 MiB, touched so that it is resident
  if (*first < 4 * n) return;                     // too little memory to measure the difference safely
  // Other processes (the tests run in parallel) allocate and free meanwhile: the drop has to show in one of five
  // tries, not in every one.
  bool dropped = false;
  for (int attempt = 0; attempt < 5 && !dropped; ++attempt) {
    const auto before = hdi::core::available_memory();
    char* p = static_cast<char*>(std::malloc(n));
    REQUIRE(p != nullptr);
    fill(p, 1, n);
    const auto during = hdi::core::available_memory();
    std::free(p);
    REQUIRE(before.has_value());
    REQUIRE(during.has_value());
    dropped = *during + n / 2 < *before;  // at least half of the block
  }
  CHECK(dropped);
#endif
}
