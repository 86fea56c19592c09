#pragma once
/// \file Process-wide memory settings for long numerical runs.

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

}  // namespace hdi::core
