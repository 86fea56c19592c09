#pragma once
/// \file Process-wide memory settings for long numerical runs.
#include <cstdint>
#include <optional>

namespace hdi::core {

/// Has glibc's malloc serve large blocks from its heap and keep freed memory for reuse instead of returning it to
/// the system (M_MMAP_THRESHOLD 32 MiB, glibc's largest, and M_TRIM_THRESHOLD 1 GiB). Each attitude update of a steady or dynamic solve
/// frees and allocates the same grid-sized arrays (film data, pressures, multigrid levels); by default each of
/// them comes back as fresh pages, and each fresh 4 KiB page costs a page fault (several microseconds on virtual
/// machines). On tfc3 at 385^2 adaptive this took 25900 faults to 7700 and the run from 1.47 to 1.14 s
/// (docs/design.md). The process's resident size then stays at its peak until exit. The hdi tool and the benchmarks
/// call it at start; a program that links the libraries decides for itself. Returns false where it has no effect
/// (not glibc).
bool reuse_freed_memory();

/// Makes the OpenMP threads of this process sleep instead of spin while they wait at a barrier: sets
/// OMP_WAIT_POLICY=PASSIVE and re-executes the program (/proc/self/exe, same arguments), since libgomp reads the
/// variable once, when it is loaded, before main. Does nothing when OMP_WAIT_POLICY or GOMP_SPINCOUNT is already
/// set (the user's choice, or the re-executed process itself), or where re-executing fails (the run goes on with
/// the default). Why: with the default spinning, a barrier whose partner thread is descheduled wastes its core. On
/// this 2-core machine, with another process busy on one core, tfc3 385^2 adaptive took 1.35-1.87 s passive against
/// 2.02-2.52 s with libgomp's default; two `hdi fly` runs of tfc3 side by side 1.06 s against 1.98 s; alone within
/// the noise (docs/design.md). `hdi fly` and the solver benchmarks (not bench_geometry) call it first thing in main.
void prefer_passive_openmp_wait(char** argv);

/// The memory the system can give a new allocation without swapping [bytes]: MemAvailable of /proc/meminfo;
/// nothing where that is not known (not Linux, or a kernel without the field).
std::optional<std::uint64_t> available_memory();

}  // namespace hdi::core
