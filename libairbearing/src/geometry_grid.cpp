#include "hdi/airbearing/geometry_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "hdi/core/error.hpp"
#include "hdi/core/interrupt.hpp"

namespace hdi::airbearing {

std::string grid_coverage_problem(const core::Grid2D& grid, double length, double width) {
  if (grid.nx() < 2 || grid.ny() < 2) return fmt::format("the grid has {} x {} nodes: need at least 2 x 2", grid.nx(), grid.ny());
  const double tol = 1e-9 * std::max(length, width);
  if (std::abs(grid.x.front()) > tol || std::abs(grid.x.back() - length) > tol || std::abs(grid.y.front()) > tol ||
      std::abs(grid.y.back() - width) > tol)
    return fmt::format("the grid spans [{:g}, {:g}] x [{:g}, {:g}] m but the slider is {:g} x {:g} m (give the grid in "
                       "metres over the whole slider, not normalized by the length)",
                       grid.x.front(), grid.x.back(), grid.y.front(), grid.y.back(), length, width);
  return {};
}

GridGeometry build_grid_geometry(const SurfaceModel& surface, const core::Grid2D& grid, int threads_wanted) {
  const auto& g = surface.geometry();
  if (auto problem = grid_coverage_problem(grid, g.length, g.width); !problem.empty())
    throw ConfigError("grid geometry: " + problem);
  GridGeometry out;
  out.grid = grid;
  const std::size_t nx = grid.nx(), ny = grid.ny();
  const auto ex = grid.x.dual_edges(), ey = grid.y.dual_edges();
  // Buffers whose elements are constructed below, each by the thread that computes it (the first touch of the
  // fresh pages is spread over the threads instead of a serial memset: about 0.06 s at 385^2 on this machine).
  // If a computation throws, out is dropped unread.
  out.cells.resize(nx * ny);
  out.east.resize((nx - 1) * ny);
  out.north.resize(nx * (ny - 1));
  auto rows = [&](std::size_t j0, std::size_t j1) {
    for (std::size_t j = j0; j < j1 && !core::interrupt_requested(); ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        ::new (&out.cells[i + nx * j]) CellMoments(surface.cell_moments({ex[i], ex[i + 1], ey[j], ey[j + 1]}));
        if (i + 1 < nx)
          ::new (&out.east[i + (nx - 1) * j]) FaceMoments(surface.face_moments_x(ex[i + 1], ey[j], ey[j + 1]));
        if (j + 1 < ny)
          ::new (&out.north[i + nx * j]) FaceMoments(surface.face_moments_y(ey[j + 1], ex[i], ex[i + 1]));
      }
  };
  // Rows are independent: split them over as many threads as the solver's OpenMP would use (all cores unless
  // OMP_NUM_THREADS says less; the surface queries are const and thread-safe). Plain threads: an OpenMP loop here
  // measured no faster.
#ifdef _OPENMP
  auto wanted = static_cast<std::size_t>(std::max(omp_get_max_threads(), 1));
#else
  auto wanted = static_cast<std::size_t>(std::thread::hardware_concurrency());
#endif
  if (threads_wanted > 0) wanted = static_cast<std::size_t>(threads_wanted);
  const std::size_t threads = std::clamp<std::size_t>(wanted, 1, 16);
  if (threads == 1 || (threads_wanted == 0 && nx * ny < 4096)) {
    rows(0, ny);
  } else {
    // Rows are handed out in small chunks as threads come free: the rails and walls, which cost most, are not
    // spread evenly over the width, so equal halves left one thread idle for a good part of the build.
    std::vector<std::thread> pool;
    std::exception_ptr failure;
    std::mutex m;
    std::atomic<std::size_t> next{0};
    const std::size_t chunk = std::max<std::size_t>(1, ny / (16 * threads));
    for (std::size_t t = 0; t < threads; ++t)
      pool.emplace_back([&] {
        try {
          for (std::size_t j0; (j0 = next.fetch_add(chunk)) < ny;) rows(j0, std::min(ny, j0 + chunk));
        } catch (...) {
          std::lock_guard<std::mutex> lock(m);
          failure = std::current_exception();
          next = ny;  // the others stop at their next chunk
        }
      });
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);
  }
  core::check_interrupt();  // rows left unbuilt after a requested stop: out is dropped unread
  return out;
}

core::Field2D sample_offset(const SurfaceModel& surface, const core::Grid2D& grid) {
  core::Field2D f(grid.nx(), grid.ny());
  for (std::size_t j = 0; j < grid.ny(); ++j)
    for (std::size_t i = 0; i < grid.nx(); ++i) f(i, j) = surface.offset(grid.x[i], grid.y[j]);
  return f;
}

}  // namespace hdi::airbearing
