// Intermolecular (Gupta-Bogy) and electrostatic pressure; equations in surface_forces.hpp.
#include "hdi/contact/surface_forces.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "validation.hpp"

namespace hdi::contact {

std::vector<std::string> SurfaceForceParams::validate() const {
  std::vector<std::string> p;
  if (!detail::positive(hamaker_a))
    p.push_back(fmt::format("hamaker_a = {}: must be finite and > 0 [J]", hamaker_a));
  if (!(constant_b >= 0) || !std::isfinite(constant_b))
    p.push_back(fmt::format("constant_b = {}: must be finite and >= 0 [J m^6]", constant_b));
  if (!std::isfinite(potential)) p.push_back(fmt::format("potential = {}: must be finite [V]", potential));
  if (!detail::positive(permittivity))
    p.push_back(fmt::format("permittivity = {}: must be finite and > 0 [F/m]", permittivity));
  if (!detail::positive(min_clearance))
    p.push_back(fmt::format("min_clearance = {}: must be finite and > 0 [m]", min_clearance));
  return p;
}

double intermolecular_pressure(double h, double a, double b) {
  const double pi = std::numbers::pi;
  double h3 = h * h * h;
  return -a / (6.0 * pi * h3) + b / (45.0 * pi * h3 * h3 * h3);
}

double intermolecular_zero(double a, double b) { return std::pow(2.0 * b / (15.0 * a), 1.0 / 6.0); }

double electrostatic_pressure(double h, double potential, double permittivity) {
  return -permittivity * potential * potential / (2.0 * h * h);
}

SurfaceForces::SurfaceForces(SurfaceForceParams params) : params_(params) {
  detail::throw_if_invalid(params_.validate(), "SurfaceForceParams");
}

double SurfaceForces::pressure(double h) const {
  double he = std::max(h, params_.min_clearance);
  double p = 0;
  if (params_.intermolecular) p += intermolecular_pressure(he, params_.hamaker_a, params_.constant_b);
  if (params_.potential != 0.0) p += electrostatic_pressure(he, params_.potential, params_.permittivity);
  return p;
}

ContactResult SurfaceForces::evaluate(const ContactCells& cells, const MomentPoint& point) const {
  detail::throw_if_invalid(cells.validate(), "SurfaceForces::evaluate");
  ContactResult r;
  const std::size_t n = cells.size();
  r.pressure.resize(n);
  double pmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double p = pressure(cells.clearance[i]);
    r.pressure[i] = p;
    pmax = std::max(pmax, std::abs(p));
  }
  integrate_pressure(cells, point, 0.0, r);
  r.max_pressure = pmax;
  r.status = r.active_cells > 0 ? ContactStatus::Contact : ContactStatus::NoContact;
  return r;
}

}  // namespace hdi::contact
