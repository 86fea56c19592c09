// Elastic-plastic slider-disk impact (421.40 parameters, Thornton 1997 force law); see impact.hpp.
#include "hdi/contact/impact.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "validation.hpp"

namespace hdi::contact {

namespace {
constexpr double pi = std::numbers::pi;
}

std::vector<std::string> ImpactParams::validate() const {
  std::vector<std::string> p;
  if (!detail::positive(elastic_modulus))
    p.push_back(fmt::format("elastic_modulus = {}: must be finite and > 0 [Pa] (I_ey)", elastic_modulus));
  if (!detail::positive(yield_strength))
    p.push_back(fmt::format("yield_strength = {}: must be finite and > 0 [Pa] (I_ydst)", yield_strength));
  if (!detail::positive(impact_radius))
    p.push_back(fmt::format("impact_radius = {}: must be finite and > 0 [m] (I_rad)", impact_radius));
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    p.push_back(fmt::format("poisson_ratio = {}: must be in (-1, 0.5)", poisson_ratio));
  if (!(friction_coefficient >= 0.0 && std::isfinite(friction_coefficient)))
    p.push_back(fmt::format("friction_coefficient = {}: must be finite and >= 0", friction_coefficient));
  return p;
}

ImpactModel::ImpactModel(ImpactParams params) : params_(params) {
  detail::throw_if_invalid(params_.validate(), "ImpactParams");
  const double e = params_.elastic_modulus, r = params_.impact_radius;
  limiting_pressure_ = (1.282 + 1.158 * params_.poisson_ratio) * params_.yield_strength;
  double f = pi * limiting_pressure_ / (2.0 * e);
  yield_interference_ = r * f * f;
  yield_force_ = 4.0 / 3.0 * e * std::sqrt(r) * std::pow(yield_interference_, 1.5);
}

double ImpactModel::loading_force(double d) const {
  const double e = params_.elastic_modulus, r = params_.impact_radius;
  if (d <= yield_interference_) return 4.0 / 3.0 * e * std::sqrt(r) * std::pow(d, 1.5);
  return yield_force_ + pi * limiting_pressure_ * r * (d - yield_interference_);
}

ImpactPoint ImpactModel::point(double d, const ImpactState& state) const {
  const double e = params_.elastic_modulus, r = params_.impact_radius;
  ImpactPoint out;
  const double dm = state.max_interference;
  if (d >= dm && d > 0) {  // loading on the virgin curve
    out.force = loading_force(d);
    out.contact_radius = std::sqrt(r * d);
    out.max_pressure = d <= yield_interference_ ? 2.0 * e * out.contact_radius / (pi * r) : limiting_pressure_;
    out.state.max_interference = d;
    return out;
  }
  if (dm <= 0) return out;  // no contact, virgin
  // unloading (or reloading) below the deepest point: elastic with the deformed radius R_p (Thornton eqs. 14-16)
  double fm = loading_force(dm);
  double am = std::sqrt(r * dm);
  double rp = 4.0 * e * am * am * am / (3.0 * fm);
  double dr = std::max(0.0, dm - am * am / rp);
  if (d <= dr) return out;  // separated: the next impact meets fresh disk material
  out.force = 4.0 / 3.0 * e * std::sqrt(rp) * std::pow(d - dr, 1.5);
  out.contact_radius = std::sqrt(rp * (d - dr));
  out.max_pressure = std::min(limiting_pressure_, 2.0 * e * out.contact_radius / (pi * rp));
  out.state = state;
  return out;
}

ImpactResult ImpactModel::evaluate(const ContactCells& cells, const MomentPoint& point_about,
                                   const ImpactState& state) const {
  detail::throw_if_invalid(cells.validate(), "ImpactModel::evaluate");
  const std::size_t n = cells.size();
  ImpactResult out;
  auto& r = out.contact;
  r.pressure.assign(n, 0.0);
  if (n == 0) return out;
  double hmin = *std::min_element(cells.clearance.begin(), cells.clearance.end());
  auto ip = point(-hmin, state);
  out.state = ip.state;
  if (!(ip.force > 0)) return out;
  // application point: centroid of the interfering cells weighted by d^3/2 A
  double wsum = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double d = -cells.clearance[i];
    if (d <= 0) continue;
    double w = std::pow(d, 1.5) * cells.area[i];
    wsum += w;
    cx += w * cells.x[i];
    cy += w * cells.y[i];
  }
  if (wsum > 0) {
    cx /= wsum;
    cy /= wsum;
  } else {  // force from a remembered deformation with no interference left cannot happen (d > d_r >= 0)
    auto k = static_cast<std::size_t>(std::min_element(cells.clearance.begin(), cells.clearance.end()) -
                                      cells.clearance.begin());
    cx = cells.x[k];
    cy = cells.y[k];
  }
  // pressure map: Hertz profile over the contact circle, normalized to the force; else lumped on the nearest cell
  const double a = ip.contact_radius;
  double total = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double q = 1.0 - (std::pow(cells.x[i] - cx, 2) + std::pow(cells.y[i] - cy, 2)) / (a * a);
    if (q > 0) {
      r.pressure[i] = std::sqrt(q);
      total += r.pressure[i] * cells.area[i];
    }
  }
  if (total > 0) {
    for (auto& p : r.pressure) p *= ip.force / total;
  } else {
    std::size_t best = 0;
    double dbest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      double dd = std::pow(cells.x[i] - cx, 2) + std::pow(cells.y[i] - cy, 2);
      if (dd < dbest) {
        dbest = dd;
        best = i;
      }
    }
    r.pressure[best] = ip.force / cells.area[best];
  }
  integrate_pressure(cells, point_about, params_.friction_coefficient, r);
  r.real_area = pi * a * a;
  r.max_pressure = ip.max_pressure;
  r.status = ContactStatus::Contact;
  return out;
}

}  // namespace hdi::contact
