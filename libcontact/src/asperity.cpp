// Greenwood-Williamson and Chang-Etsion-Bogy asperity contact; equations in asperity.hpp.
#include "hdi/contact/asperity.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "validation.hpp"

namespace hdi::contact {

namespace {
constexpr double pi = std::numbers::pi;
// Table range and step in s = h / sigma: below -10 the quadrature is used, above 30 the pressure is < 1e-190 Pa.
constexpr double table_lo = -10.0, table_hi = 30.0, table_step = 1.0 / 32.0;
constexpr std::size_t no_zone = std::numeric_limits<std::size_t>::max();
}  // namespace

const char* to_string(AsperityModel m) {
  return m == AsperityModel::GreenwoodWilliamson ? "Greenwood-Williamson" : "Chang-Etsion-Bogy";
}

const char* to_string(GlideGating g) {
  switch (g) {
    case GlideGating::Slider: return "slider";
    case GlideGating::Cell: return "cell";
    case GlideGating::None: return "none";
  }
  return "?";
}

std::vector<std::string> ContactMaterial::validate(const std::string& prefix) const {
  std::vector<std::string> p;
  if (!detail::positive(elastic_modulus))
    p.push_back(fmt::format("{}elastic_modulus = {}: must be finite and > 0 [Pa]", prefix, elastic_modulus));
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    p.push_back(fmt::format("{}poisson_ratio = {}: must be in (-1, 0.5)", prefix, poisson_ratio));
  if (!detail::positive(yield_strength))
    p.push_back(fmt::format("{}yield_strength = {}: must be finite and > 0 [Pa]", prefix, yield_strength));
  if (!(friction_coefficient >= 0.0 && std::isfinite(friction_coefficient)))
    p.push_back(fmt::format("{}friction_coefficient = {}: must be finite and >= 0", prefix, friction_coefficient));
  return p;
}

std::vector<std::string> RoughnessZone::validate(const std::string& prefix) const {
  std::vector<std::string> p;
  if (!detail::positive(sigma))
    p.push_back(fmt::format("{}sigma = {}: roughness must be finite and > 0 [m]", prefix, sigma));
  if (!detail::positive(density))
    p.push_back(fmt::format("{}density = {}: summit density must be finite and > 0 [1/m^2]", prefix, density));
  if (!detail::positive(radius))
    p.push_back(fmt::format("{}radius = {}: summit radius must be finite and > 0 [m]", prefix, radius));
  if (!(start_radius >= 0.0) || std::isinf(start_radius))
    p.push_back(fmt::format("{}start_radius = {}: must be finite and >= 0 [m]", prefix, start_radius));
  if (!(end_radius > start_radius))
    p.push_back(fmt::format("{}end_radius = {}: must be > start_radius = {} [m]", prefix, end_radius, start_radius));
  if (!(glide_height > 0.0))
    p.push_back(fmt::format("{}glide_height = {}: must be > 0 [m] (infinity: no gating)", prefix, glide_height));
  return p;
}

std::vector<std::string> AsperityContactParams::validate() const {
  auto p = material.validate("material.");
  if (zones.empty()) p.push_back("zones: at least one roughness zone is required (size >= 1)");
  for (std::size_t i = 0; i < zones.size(); ++i) {
    auto zp = zones[i].validate(fmt::format("zones[{}].", i));
    p.insert(p.end(), zp.begin(), zp.end());
  }
  for (std::size_t i = 0; i < zones.size(); ++i)
    for (std::size_t j = i + 1; j < zones.size(); ++j)
      if (zones[i].start_radius < zones[j].end_radius && zones[j].start_radius < zones[i].end_radius)
        p.push_back(fmt::format("zones[{}] and zones[{}]: radial ranges [{}, {}) and [{}, {}) overlap; must be disjoint",
                                i, j, zones[i].start_radius, zones[i].end_radius, zones[j].start_radius,
                                zones[j].end_radius));
  return p;
}

double critical_interference(double radius, const ContactMaterial& m) {
  double f = pi * m.plastic_pressure() / (2.0 * m.elastic_modulus);
  return radius * f * f;
}

double ceb_summit_force(double w, double radius, const ContactMaterial& m) {
  if (!(w > 0)) return 0.0;
  double wc = critical_interference(radius, m);
  if (w <= wc) return 4.0 / 3.0 * m.elastic_modulus * std::sqrt(radius) * std::pow(w, 1.5);
  return m.plastic_pressure() * pi * radius * (2.0 * w - wc);
}

double ceb_summit_area(double w, double radius, const ContactMaterial& m) {
  if (!(w > 0)) return 0.0;
  double wc = critical_interference(radius, m);
  return w <= wc ? pi * radius * w : pi * radius * (2.0 * w - wc);
}

namespace {
double pressure_by_quadrature(double h, AsperityModel model, const ContactMaterial& m, const RoughnessZone& z) {
  double s = h / z.sigma;
  double ce = 4.0 / 3.0 * m.elastic_modulus * std::sqrt(z.radius) * std::pow(z.sigma, 1.5);
  if (model == AsperityModel::GreenwoodWilliamson) return z.density * ce * asperity_integral(1.5, s);
  double wc = critical_interference(z.radius, m) / z.sigma;
  double cp = pi * m.plastic_pressure() * z.radius * z.sigma;
  double elastic = asperity_integral(1.5, s) - asperity_integral_tail(1.5, s, wc);
  double plastic = 2.0 * asperity_f1(s + wc) + wc * normal_tail(s + wc);
  return z.density * (ce * std::max(elastic, 0.0) + cp * plastic);
}

double area_by_closed_form(double h, AsperityModel model, const ContactMaterial& m, const RoughnessZone& z) {
  double s = h / z.sigma;
  double c = pi * z.density * z.radius * z.sigma;
  if (model == AsperityModel::GreenwoodWilliamson) return c * asperity_f1(s);
  double wc = critical_interference(z.radius, m) / z.sigma;
  return c * (asperity_f1(s) + asperity_f1(s + wc));
}
}  // namespace

double AsperityContact::pressure_accurate(double h, const RoughnessZone& z) const {
  return pressure_by_quadrature(h, params_.model, params_.material, z);
}

double AsperityContact::area_accurate(double h, const RoughnessZone& z) const {
  return area_by_closed_form(h, params_.model, params_.material, z);
}

AsperityContact::AsperityContact(AsperityContactParams params) : params_(std::move(params)) {
  detail::throw_if_invalid(params_.validate(), "AsperityContactParams");
  if (params_.accuracy == IntegralAccuracy::Accurate) return;
  const auto& m = params_.material;
  for (const auto& z : params_.zones) {
    const double ce = 4.0 / 3.0 * m.elastic_modulus * std::sqrt(z.radius) * std::pow(z.sigma, 1.5);
    const double cp = pi * m.plastic_pressure() * z.radius * z.sigma;
    const double ca = pi * z.density * z.radius * z.sigma;
    const double wc = critical_interference(z.radius, m) / z.sigma;
    const bool gw = params_.model == AsperityModel::GreenwoodWilliamson;
    // value and exact slope in s (dF_n/ds = -n F_(n-1); d/ds of the CEB pieces from Leibniz' rule)
    auto p_of_s = [&, gw, ce, cp, wc](double s) {
      double f32 = asperity_integral(1.5, s), f12 = asperity_integral(0.5, s);
      if (gw) return std::pair{z.density * ce * f32, -1.5 * z.density * ce * f12};
      double sc = s + wc;
      double el = f32 - asperity_integral_tail(1.5, s, wc);
      double del = -1.5 * (f12 - asperity_integral_tail(0.5, s, wc)) + std::pow(wc, 1.5) * normal_density(sc);
      double pl = 2.0 * asperity_f1(sc) + wc * normal_tail(sc);
      double dpl = -2.0 * normal_tail(sc) - wc * normal_density(sc);
      return std::pair{z.density * (ce * el + cp * pl), z.density * (ce * del + cp * dpl)};
    };
    auto a_of_s = [gw, ca, wc](double s) {
      if (gw) return std::pair{ca * asperity_f1(s), -ca * normal_tail(s)};
      return std::pair{ca * (asperity_f1(s) + asperity_f1(s + wc)), -ca * (normal_tail(s) + normal_tail(s + wc))};
    };
    // the fallbacks hold copies, so that the object stays copyable and movable
    pressure_table_.emplace_back(table_lo, table_hi, table_step, p_of_s, [model = params_.model, m, z](double s) {
      return pressure_by_quadrature(s * z.sigma, model, m, z);
    });
    area_table_.emplace_back(table_lo, table_hi, table_step, a_of_s, [model = params_.model, m, z](double s) {
      return area_by_closed_form(s * z.sigma, model, m, z);
    });
  }
}

double AsperityContact::pressure(double h, std::size_t zone) const {
  const auto& z = params_.zones.at(zone);
  if (params_.accuracy == IntegralAccuracy::Accurate) return pressure_accurate(h, z);
  return pressure_table_[zone](h / z.sigma);
}

double AsperityContact::area_ratio(double h, std::size_t zone) const {
  const auto& z = params_.zones.at(zone);
  if (params_.accuracy == IntegralAccuracy::Accurate) return area_accurate(h, z);
  return area_table_[zone](h / z.sigma);
}

ContactResult AsperityContact::evaluate(const ContactCells& cells, const MomentPoint& point) const {
  auto problems = cells.validate();
  const auto& zones = params_.zones;
  if (cells.radius.empty() && zones.size() > 1)
    problems.push_back(fmt::format("cells.radius: required when there is more than one roughness zone ({} zones)",
                                   zones.size()));
  detail::throw_if_invalid(problems, "AsperityContact::evaluate");

  const std::size_t n = cells.size();
  std::vector<std::size_t> zone_of(n, 0);
  if (!cells.radius.empty())
    for (std::size_t i = 0; i < n; ++i) {
      zone_of[i] = no_zone;
      for (std::size_t z = 0; z < zones.size(); ++z)
        if (cells.radius[i] >= zones[z].start_radius && cells.radius[i] < zones[z].end_radius) {
          zone_of[i] = z;
          break;
        }
    }
  // glide gating as the CML dynamic simulators: the smallest clearance of each zone against its glide height
  std::vector<double> min_h(zones.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i)
    if (zone_of[i] != no_zone) min_h[zone_of[i]] = std::min(min_h[zone_of[i]], cells.clearance[i]);
  std::vector<char> zone_on(zones.size(), 1);
  bool gated = false;
  if (params_.gating == GlideGating::Slider)
    for (std::size_t z = 0; z < zones.size(); ++z)
      if (std::isfinite(min_h[z]) && !(min_h[z] < zones[z].glide_height)) {
        zone_on[z] = 0;
        gated = true;
      }

  ContactResult r;
  r.pressure.assign(n, 0.0);
  double real_area = 0, pmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t z = zone_of[i];
    if (z == no_zone || !zone_on[z]) continue;
    double h = cells.clearance[i];
    if (params_.gating == GlideGating::Cell && !(h < zones[z].glide_height)) {
      gated = true;
      continue;
    }
    double p = pressure(h, z);
    r.pressure[i] = p;
    pmax = std::max(pmax, p);
    real_area += cells.area[i] * area_ratio(h, z);
  }
  integrate_pressure(cells, point, params_.material.friction_coefficient, r);
  r.real_area = real_area;
  r.max_pressure = pmax;
  if (r.active_cells > 0) {
    r.status = ContactStatus::Contact;
  } else if (gated) {
    r.status = ContactStatus::Gated;
    r.message = "clearance at or above the glide height: asperity contact off";
  }
  return r;
}

}  // namespace hdi::contact
