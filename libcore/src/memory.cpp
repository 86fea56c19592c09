#include "hdi/core/memory.hpp"

#include <cstdlib>  // defines __GLIBC__ where glibc is the C library
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#if defined(__linux__)
#include <unistd.h>
#endif

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace hdi::core {

bool reuse_freed_memory() {
#if defined(__GLIBC__)
  const bool a = mallopt(M_MMAP_THRESHOLD, 32 << 20) == 1;
  const bool b = mallopt(M_TRIM_THRESHOLD, 1 << 30) == 1;
  return a && b;
#else
  return false;
#endif
}

void prefer_passive_openmp_wait(char** argv) {
#if defined(__linux__)
  if (argv == nullptr || argv[0] == nullptr) return;
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
  // Run through a loader or an emulator (`ld.so ./hdi`, qemu-user, valgrind), /proc/self/exe is that program, which
  // would take hdi's arguments for its own: no re-execution then.
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return;
  exe[n] = '\0';
  const std::string_view path(exe), base = path.substr(path.rfind('/') + 1);
  if (base.starts_with("ld-") || base.starts_with("ld.so") || base.find("qemu") != std::string_view::npos ||
      base.find("valgrind") != std::string_view::npos || base.find("memcheck") != std::string_view::npos)
    return;
  if (setenv("OMP_WAIT_POLICY", "PASSIVE", 1) != 0) return;
  execv("/proc/self/exe", argv);  // returns only if it failed
  unsetenv("OMP_WAIT_POLICY");    // this process keeps libgomp's default; say so to no child either
#else
  (void)argv;
#endif
}

std::optional<std::uint64_t> available_memory() {
  std::ifstream in("/proc/meminfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream s(line.substr(13));
    std::uint64_t kb = 0;
    std::string unit;
    if (s >> kb >> unit && unit == "kB") return kb * 1024;
    return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace hdi::core
