#include "hdi/airbearing/geometry_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "hdi/core/error.hpp"

namespace hdi::airbearing {

GridGeometry build_grid_geometry(const SurfaceModel& surface, const core::Grid2D& grid) {
  const auto& g = surface.geometry();
  const double tol = 1e-9 * g.length;
  if (std::abs(grid.x.front()) > tol || std::abs(grid.x.back() - g.length) > tol ||
      std::abs(grid.y.front()) > tol || std::abs(grid.y.back() - g.width) > tol)
    throw ConfigError(fmt::format("grid spans [{:g}, {:g}] x [{:g}, {:g}] m but the slider is {:g} x {:g} m",
                                  grid.x.front(), grid.x.back(), grid.y.front(), grid.y.back(), g.length, g.width));
  GridGeometry out;
  out.grid = grid;
  const std::size_t nx = grid.nx(), ny = grid.ny();
  const auto ex = grid.x.dual_edges(), ey = grid.y.dual_edges();
  out.cells.resize(nx * ny);
  out.east.resize((nx - 1) * ny);
  out.north.resize(nx * (ny - 1));
  auto rows = [&](std::size_t j0, std::size_t j1) {
    for (std::size_t j = j0; j < j1; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        out.cells[i + nx * j] = surface.cell_moments({ex[i], ex[i + 1], ey[j], ey[j + 1]});
        if (i + 1 < nx) out.east[i + (nx - 1) * j] = surface.face_moments_x(ex[i + 1], ey[j], ey[j + 1]);
        if (j + 1 < ny) out.north[i + nx * j] = surface.face_moments_y(ey[j + 1], ex[i], ex[i + 1]);
      }
  };
  // Rows are independent: split them over the hardware threads (the surface queries are const and thread-safe).
  const std::size_t threads = std::clamp<std::size_t>(std::thread::hardware_concurrency(), 1, 16);
  if (threads == 1 || nx * ny < 4096) {
    rows(0, ny);
  } else {
    std::vector<std::thread> pool;
    std::exception_ptr failure;
    std::mutex m;
    for (std::size_t t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        try {
          rows(ny * t / threads, ny * (t + 1) / threads);
        } catch (...) {
          std::lock_guard<std::mutex> lock(m);
          failure = std::current_exception();
        }
      });
    for (auto& th : pool) th.join();
    if (failure) std::rethrow_exception(failure);
  }
  return out;
}

core::Field2D sample_offset(const SurfaceModel& surface, const core::Grid2D& grid) {
  core::Field2D f(grid.nx(), grid.ny());
  for (std::size_t j = 0; j < grid.ny(); ++j)
    for (std::size_t i = 0; i < grid.nx(); ++i) f(i, j) = surface.offset(grid.x[i], grid.y[j]);
  return f;
}

namespace {
std::string colour(double t) {  // t in [0, 1]: 0 shallow (yellow) .. 1 deep (dark blue)
  const double stops[5][3] = {{253, 231, 37}, {94, 201, 98}, {33, 145, 140}, {59, 82, 139}, {68, 1, 84}};
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  int k = std::min(3, static_cast<int>(t));
  double u = t - k;
  int c[3];
  for (int i = 0; i < 3; ++i) c[i] = static_cast<int>(std::lround(stops[k][i] + u * (stops[k + 1][i] - stops[k][i])));
  return fmt::format("#{:02x}{:02x}{:02x}", c[0], c[1], c[2]);
}
}  // namespace

std::string rails_svg(const SurfaceModel& surface, double ppm) {
  const auto& g = surface.geometry();
  if (!(ppm > 0)) ppm = 900.0 / g.length;
  const double margin = 40, legend = 230;
  const double W = g.length * ppm + 2 * margin + legend, H = g.width * ppm + 2 * margin + 20;
  auto X = [&](double x) { return margin + x * ppm; };
  auto Y = [&](double y) { return margin + (g.width - y) * ppm; };
  double zmin = g.base_recess, zmax = g.base_recess;
  for (const auto& r : g.rails)
    for (int k = 0; k < (r.kind == RailKind::Ramp ? 3 : 1); ++k)
      zmin = std::min(zmin, r.recess[static_cast<std::size_t>(k)]), zmax = std::max(zmax, r.recess[static_cast<std::size_t>(k)]);
  // colour by log depth so that nm-deep steps and um-deep cavities both read
  auto t_of = [&](double z) {
    double span = std::log10(1.0 + (zmax - zmin) / 1e-9);
    return span > 0 ? std::log10(1.0 + (z - zmin) / 1e-9) / span : 0.0;
  };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.0f} {:.0f}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      W, H, W, H);
  s += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"{}\" stroke=\"black\"/>\n",
                   X(0), Y(g.width), g.length * ppm, g.width * ppm, colour(t_of(g.base_recess)));
  for (std::size_t k = 0; k < g.rails.size(); ++k) {
    const auto& r = g.rails[k];
    std::string pts;
    for (const auto& p : r.vertices) pts += fmt::format("{:.2f},{:.2f} ", X(p.x), Y(p.y));
    s += fmt::format("<polygon points=\"{}\" fill=\"{}\" stroke=\"#333\" stroke-width=\"0.6\"><title>rail {}: {} "
                     "recess {:.4g} nm</title></polygon>\n",
                     pts, colour(t_of(r.recess[0])), k + 1, r.kind == RailKind::Step ? "step" : "ramp",
                     r.recess[0] / 1e-9);
  }
  for (const auto& r : g.rails)  // walls: dashed red edges
    for (std::size_t i = 0; i < r.vertices.size(); ++i)
      if (r.wall[i] > 0) {
        const auto &a = r.vertices[i], &b = r.vertices[(i + 1) % r.vertices.size()];
        s += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"#c00\" "
                         "stroke-width=\"1.2\" stroke-dasharray=\"3,2\"/>\n",
                         X(a.x), Y(a.y), X(b.x), Y(b.y));
      }
  for (std::size_t i = 0; i < g.points_of_interest.size(); ++i) {
    const auto& p = g.points_of_interest[i];
    s += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"4\" fill=\"none\" stroke=\"red\" stroke-width=\"1.5\"/>"
                     "<text x=\"{:.2f}\" y=\"{:.2f}\" fill=\"red\">{}</text>\n",
                     X(p.x), Y(p.y), X(p.x) + 5, Y(p.y) - 5, i + 1);
  }
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\">leading edge</text>\n", X(0), H - 8);
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"end\">trailing edge</text>\n", X(g.length), H - 8);
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\">outer edge (y = W) on top, inner (y = 0) at the bottom; {:.3f} x "
                   "{:.3f} mm</text>\n",
                   X(0), margin - 12, g.length * 1e3, g.width * 1e3);
  const double lx = X(g.length) + 20;
  double ly = margin + 10;
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\">levels (visible area)</text>\n", lx, ly);
  for (const auto& lvl : surface.level_areas()) {
    ly += 20;
    s += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"14\" height=\"14\" fill=\"{}\" stroke=\"#333\"/>"
                     "<text x=\"{:.2f}\" y=\"{:.2f}\">{:.1f} nm: {:.4f} mm2</text>\n",
                     lx, ly - 11, colour(t_of(lvl.recess)), lx + 20, ly, lvl.recess / 1e-9, lvl.area * 1e6);
  }
  ly += 24;
  s += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"#c00\" stroke-width=\"1.2\" "
                   "stroke-dasharray=\"3,2\"/><text x=\"{:.2f}\" y=\"{:.2f}\">edge with wall profile</text>\n",
                   lx, ly - 4, lx + 14, ly - 4, lx + 20, ly);
  s += "</svg>\n";
  return s;
}

}  // namespace hdi::airbearing
