#include "hdi/airbearing/bearing.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hdi/core/error.hpp"

namespace hdi::airbearing {

Point2 DiskMotion::spindle_centre() const { return {x_ref - radius * std::sin(skew), y_ref - radius * std::cos(skew)}; }

Point2 DiskMotion::velocity(double x, double y) const {
  const Point2 c = spindle_centre();
  return {omega * (y - c.y), -omega * (x - c.x)};
}

FilmField film_from_geometry(const GridGeometry& g, const Attitude& att, double length, double width, double hm) {
  if (!(hm > 0)) throw ConfigError(fmt::format("film scale hm must be > 0, got {:g} m", hm));
  FilmField f;
  const double i1 = 1.0 / hm, i3 = i1 * i1 * i1;
  // Every value is independent: fine grids split them over OpenMP threads (an attitude update at 385^2 evaluates
  // 450000 moment polynomials).
  const bool threaded = g.cells.size() >= 16384;
  f.cell.resize(g.cells.size());
  const auto nc = static_cast<std::ptrdiff_t>(g.cells.size());
#pragma omp parallel for schedule(static) if (threaded)
  for (std::ptrdiff_t k = 0; k < nc; ++k) {
    const auto u = static_cast<std::size_t>(k);
    f.cell[u] = g.cells[u].mean_h(1, att, length, width) * i1;
  }
  auto faces = [&](const core::BigBuffer<FaceMoments>& src, std::vector<double>& h, std::vector<double>& h3) {
    h.resize(src.size()), h3.resize(src.size());
    const auto n = static_cast<std::ptrdiff_t>(src.size());
#pragma omp parallel for schedule(static) if (threaded)
    for (std::ptrdiff_t k = 0; k < n; ++k) {
      const auto u = static_cast<std::size_t>(k);
      h[u] = src[u].mean_h(1, att, length, width) * i1;
      h3[u] = src[u].mean_h(3, att, length, width) * i3;
    }
  };
  faces(g.east, f.east_h, f.east_h3);
  faces(g.north, f.north_h, f.north_h3);
  return f;
}

std::size_t clamp_film(FilmField& f, double floor) {
  if (!(floor > 0) || !std::isfinite(floor))
    throw ConfigError(fmt::format("film floor must be finite and > 0, got {:g}", floor));
  std::size_t n = 0;
  const double floor3 = floor * floor * floor;
  auto raise = [&](std::vector<double>& v, double lo) {
    for (double& x : v)
      if (!(x >= lo)) x = lo, ++n;
  };
  raise(f.cell, floor);
  raise(f.east_h, floor);
  raise(f.east_h3, floor3);
  raise(f.north_h, floor);
  raise(f.north_h3, floor3);
  return n;
}

void set_bearing_numbers(ReynoldsProblem& p, const core::Grid2D& grid, const DiskMotion& m, const GasParams& gas,
                         double hm, double length) {
  const std::size_t nx = grid.nx(), ny = grid.ny();
  if (!(hm > 0) || !std::isfinite(hm) || !(length > 0) || !std::isfinite(length))
    throw ConfigError(fmt::format("bearing numbers: hm {:g} m and length {:g} m must be finite and > 0", hm, length));
  if (auto problems = gas.validate(); !problems.empty()) throw ConfigError("bearing numbers: " + problems.front());
  const double scale = 6.0 * gas.viscosity * length / (gas.pressure * hm * hm);
  const auto ex = grid.x.dual_edges(), ey = grid.y.dual_edges();
  p.lambda_x.resize((nx - 1) * ny);
  p.lambda_y.resize(nx * (ny - 1));
  // The rigid rotation's U_x depends on y only and U_y on x only: one value per row of east faces and per column
  // of north faces, the same arithmetic as DiskMotion::velocity (its sine and cosine once, not per face).
  const Point2 c = m.spindle_centre();
  for (std::size_t j = 0; j < ny; ++j) {
    const double lx = scale * (m.omega * (0.5 * (ey[j] + ey[j + 1]) - c.y));
    for (std::size_t i = 0; i + 1 < nx; ++i) p.lambda_x[i + (nx - 1) * j] = lx;
  }
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) p.lambda_y[i + nx * j] = scale * (-m.omega * (0.5 * (ex[i] + ex[i + 1]) - c.x));
}

ReynoldsProblem make_bearing_problem(const GridGeometry& geometry, const SliderGeometry& slider,
                                     const Attitude& attitude, const DiskMotion& motion, const GasParams& gas,
                                     FlowModel flow, double hm) {
  ReynoldsProblem p;
  std::vector<double> xs(geometry.grid.x.nodes()), ys(geometry.grid.y.nodes());
  for (auto& v : xs) v /= slider.length;
  for (auto& v : ys) v /= slider.length;
  p.grid = {core::Grid1D(xs), core::Grid1D(ys)};
  p.film = film_from_geometry(geometry, attitude, slider.length, slider.width, hm);
  set_bearing_numbers(p, geometry.grid, motion, gas, hm, slider.length);
  p.flow = FlowFactor(flow);
  p.D0 = 0.5 * std::sqrt(3.14159265358979323846) * hm / gas.mean_free_path;
  return p;
}

}  // namespace hdi::airbearing
