#include "hdi/contact/cells.hpp"

#include <fmt/core.h>

#include <cmath>
#include <limits>

namespace hdi::contact {

const char* to_string(ContactStatus s) {
  switch (s) {
    case ContactStatus::NoContact: return "no contact";
    case ContactStatus::Contact: return "contact";
    case ContactStatus::Gated: return "gated (clearance above glide height)";
    case ContactStatus::NotConverged: return "not converged";
  }
  return "?";
}

std::vector<std::string> ContactCells::validate() const {
  std::vector<std::string> problems;
  const std::size_t n = clearance.size();
  auto check_len = [&](std::span<const double> v, const char* name, bool optional) {
    if (optional && v.empty()) return;
    if (v.size() != n)
      problems.push_back(fmt::format("cells.{}: has {} values, expected {} (one per cell, as cells.clearance)", name,
                                     v.size(), n));
  };
  check_len(area, "area", false);
  check_len(x, "x", false);
  check_len(y, "y", false);
  check_len(radius, "radius", true);
  check_len(velocity_x, "velocity_x", true);
  check_len(velocity_y, "velocity_y", true);
  if (velocity_x.empty() != velocity_y.empty())
    problems.push_back("cells.velocity_x / velocity_y: give both or neither");
  if (area.size() == n) {
    for (std::size_t i = 0; i < n; ++i)
      if (!(area[i] > 0) || !std::isfinite(area[i])) {
        problems.push_back(fmt::format("cells.area[{}] = {}: must be finite and > 0 [m^2]", i, area[i]));
        break;
      }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (std::isnan(clearance[i]) || clearance[i] == -std::numeric_limits<double>::infinity()) {
      problems.push_back(fmt::format("cells.clearance[{}] = {}: must be a number > -inf [m] (+inf: far away)", i,
                                     clearance[i]));
      break;
    }
  if (!std::isfinite(uniform_velocity[0]) || !std::isfinite(uniform_velocity[1]))
    problems.push_back("cells.uniform_velocity: must be finite");
  return problems;
}

std::array<double, 2> ContactCells::direction(std::size_t i) const {
  double vx = velocity_x.empty() ? uniform_velocity[0] : velocity_x[i];
  double vy = velocity_y.empty() ? uniform_velocity[1] : velocity_y[i];
  double norm = std::hypot(vx, vy);
  if (!(norm > 0)) return {0.0, 0.0};
  return {vx / norm, vy / norm};
}

void integrate_pressure(const ContactCells& cells, const MomentPoint& point, double mu, ContactResult& r) {
  double fz = 0, fx = 0, fy = 0, mx = 0, my = 0, mz = 0;
  std::size_t active = 0;
  for (std::size_t i = 0; i < r.pressure.size(); ++i) {
    double p = r.pressure[i];
    if (p == 0.0) continue;
    ++active;
    double f = p * cells.area[i];
    double dx = cells.x[i] - point.x, dy = cells.y[i] - point.y;
    fz += f;
    mx += dy * f;
    my -= dx * f;
    if (mu > 0) {
      auto u = cells.direction(i);
      double tx = mu * f * u[0], ty = mu * f * u[1];
      fx += tx;
      fy += ty;
      mz += dx * ty - dy * tx;
    }
  }
  // friction acts in the contact plane, a height z0 below the moment point: r = (., ., -z0)
  mx += point.height * fy;
  my -= point.height * fx;
  r.force = fz;
  r.friction = {fx, fy};
  r.moment = {mx, my, mz};
  r.active_cells = active;
}

CellLayout CellLayout::node_centred(const core::Grid2D& grid) {
  auto ex = grid.x.dual_edges(), ey = grid.y.dual_edges();
  const std::size_t nx = grid.nx(), ny = grid.ny();
  CellLayout c;
  c.area.resize(nx * ny);
  c.x.resize(nx * ny);
  c.y.resize(nx * ny);
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      std::size_t k = i + nx * j;
      c.area[k] = (ex[i + 1] - ex[i]) * (ey[j + 1] - ey[j]);
      c.x[k] = 0.5 * (ex[i] + ex[i + 1]);
      c.y[k] = 0.5 * (ey[j] + ey[j + 1]);
    }
  return c;
}

ContactCells CellLayout::cells(std::span<const double> clearance) const {
  ContactCells c;
  c.clearance = clearance;
  c.area = area;
  c.x = x;
  c.y = y;
  return c;
}

}  // namespace hdi::contact
