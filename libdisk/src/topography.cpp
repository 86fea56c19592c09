#include "hdi/disk/topography.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hdi/core/error.hpp"

namespace hdi::disk {
namespace {
constexpr double kPi = std::numbers::pi;

bool finite(double v) { return std::isfinite(v); }

// Nearest lattice offset: v - L round(v / L); L = 0 means no repetition.
double lattice_offset(double v, double period) {
  if (period <= 0.0) return v;
  return v - period * std::round(v / period);
}
}  // namespace

const char* to_string(FeatureShape shape) {
  switch (shape) {
    case FeatureShape::Sinusoidal: return "sinusoidal";
    case FeatureShape::Ellipsoidal: return "ellipsoidal";
    case FeatureShape::Cylindrical: return "cylindrical";
    case FeatureShape::Rectangular: return "rectangular";
    case FeatureShape::Profile: return "profile";
  }
  return "?";
}

FeatureShape feature_shape_from_code(long code, const std::string& field) {
  if (code < 0 || code > 4)
    throw ConfigError(fmt::format("{} = {}: expected a type code 0 (sinusoidal), 1 (ellipsoidal), 2 (cylindrical), "
                                  "3 (rectangular) or 4 (profile file)",
                                  field, code));
  return static_cast<FeatureShape>(code);
}

std::vector<std::string> RadialProfile::validate(const std::string& name) const {
  std::vector<std::string> p;
  if (radius.size() != height.size())
    p.push_back(fmt::format("{}: {} radii but {} heights", name, radius.size(), height.size()));
  if (radius.size() < 2) p.push_back(fmt::format("{}: {} point(s), at least 2 are needed", name, radius.size()));
  for (std::size_t i = 0; i < radius.size(); ++i) {
    if (!finite(radius[i]) || radius[i] < 0)
      p.push_back(fmt::format("{}: radius {} = {:g} m (allowed: finite, >= 0)", name, i + 1, radius[i]));
    if (i > 0 && !(radius[i] > radius[i - 1]))
      p.push_back(fmt::format("{}: radius {} = {:g} m does not exceed radius {} = {:g} m (must increase strictly)",
                              name, i + 1, radius[i], i, radius[i - 1]));
  }
  for (std::size_t i = 0; i < height.size(); ++i)
    if (!finite(height[i])) p.push_back(fmt::format("{}: height {} is not finite", name, i + 1));
  return p;
}

double RadialProfile::operator()(double r) const {
  if (radius.empty()) return 0.0;
  if (r <= radius.front()) return height.front();
  if (r > radius.back()) return 0.0;
  auto it = std::upper_bound(radius.begin(), radius.end(), r);
  std::size_t i = static_cast<std::size_t>(it - radius.begin());
  if (i >= radius.size()) return height.back();
  const double w = (r - radius[i - 1]) / (radius[i] - radius[i - 1]);
  return height[i - 1] + w * (height[i] - height[i - 1]);
}

double feature_shape(FeatureShape shape, double size_x, double size_y, const RadialProfile* profile, double xi,
                     double eta) {
  // Normalized coordinates: the footprint edge is at |q| = 1; an infinite size gives q = 0.
  const double qx = size_x > 0 ? 2.0 * xi / size_x : 0.0;
  const double qy = size_y > 0 ? 2.0 * eta / size_y : 0.0;
  switch (shape) {
    case FeatureShape::Sinusoidal:
      if (std::abs(qx) > 1 || std::abs(qy) > 1) return 0.0;
      return 0.25 * (1.0 + std::cos(kPi * qx)) * (1.0 + std::cos(kPi * qy));
    case FeatureShape::Ellipsoidal: {
      const double s = qx * qx + qy * qy;
      return s <= 1.0 ? std::sqrt(1.0 - s) : 0.0;
    }
    case FeatureShape::Cylindrical: return qx * qx + qy * qy <= 1.0 ? 1.0 : 0.0;
    case FeatureShape::Rectangular: return std::abs(qx) <= 1 && std::abs(qy) <= 1 ? 1.0 : 0.0;
    case FeatureShape::Profile: return profile ? (*profile)(std::hypot(xi, eta)) : 0.0;
  }
  return 0.0;
}

std::vector<std::string> AsperityParams::validate(const std::string& name) const {
  std::vector<std::string> p;
  auto nonneg = [&](double v, const char* field) {
    if (!finite(v) || v < 0)
      p.push_back(fmt::format("{}: {} = {:g} m (allowed: finite, >= 0; 0 = infinite)", name, field, v));
  };
  if (!finite(height)) p.push_back(fmt::format("{}: height is not finite", name));
  if (!finite(angle)) p.push_back(fmt::format("{}: angle is not finite", name));
  if (!finite(x) || !finite(y)) p.push_back(fmt::format("{}: location is not finite", name));
  nonneg(size_x, "size_x");
  nonneg(size_y, "size_y");
  if (shape == FeatureShape::Profile) {
    auto q = profile.validate(name + " profile");
    p.insert(p.end(), q.begin(), q.end());
  }
  return p;
}

double AsperityParams::local_height(double along, double across) const {
  const double c = std::cos(angle), s = std::sin(angle);
  const double xi = along * c + across * s;
  const double eta = -along * s + across * c;
  if (shape == FeatureShape::Profile) return feature_shape(shape, 0, 0, &profile, xi, eta);
  return height * feature_shape(shape, size_x, size_y, nullptr, xi, eta);
}

double AsperityParams::reach() const {
  if (shape == FeatureShape::Profile) return profile.empty() ? 0.0 : profile.radius.back();
  if (size_x <= 0 || size_y <= 0) return -1.0;
  return 0.5 * std::hypot(size_x, size_y);
}

std::vector<std::string> WavinessParams::validate(const std::string& name, bool on_disk) const {
  std::vector<std::string> p;
  auto nonneg = [&](double v, const char* field) {
    if (!finite(v) || v < 0)
      p.push_back(fmt::format("{}: {} = {:g} m (allowed: finite, >= 0; 0 = infinite)", name, field, v));
  };
  if (!finite(amplitude)) p.push_back(fmt::format("{}: amplitude is not finite", name));
  if (!finite(angle)) p.push_back(fmt::format("{}: angle is not finite", name));
  nonneg(wavelength_x, "wavelength_x");
  nonneg(wavelength_y, "wavelength_y");
  nonneg(pulse_x, "pulse_x");
  nonneg(pulse_y, "pulse_y");
  if (shape != FeatureShape::Sinusoidal && shape != FeatureShape::Profile) {
    if (wavelength_x > 0 && pulse_x > wavelength_x)
      p.push_back(fmt::format("{}: pulse_x = {:g} m exceeds wavelength_x = {:g} m (pulses would overlap)", name,
                              pulse_x, wavelength_x));
    if (wavelength_y > 0 && pulse_y > wavelength_y)
      p.push_back(fmt::format("{}: pulse_y = {:g} m exceeds wavelength_y = {:g} m (pulses would overlap)", name,
                              pulse_y, wavelength_y));
  }
  if (shape == FeatureShape::Profile) {
    if (!on_disk) p.push_back(fmt::format("{}: profile waviness (type 4) exists only on the disk", name));
    auto q = profile.validate(name + " profile");
    p.insert(p.end(), q.begin(), q.end());
  }
  if (on_disk) {
    if (!finite(start_radius) || start_radius < 0)
      p.push_back(fmt::format("{}: start_radius = {:g} m (allowed: >= 0)", name, start_radius));
    if (!finite(end_radius) || !(end_radius > start_radius))
      p.push_back(fmt::format("{}: end_radius = {:g} m (allowed: > start_radius = {:g} m)", name, end_radius,
                              start_radius));
  }
  return p;
}

double WavinessParams::local_height(double along, double across) const {
  const double c = std::cos(angle), s = std::sin(angle);
  const double xi = along * c + across * s;
  const double eta = -along * s + across * c;
  if (shape == FeatureShape::Sinusoidal) {
    const double fx = wavelength_x > 0 ? std::cos(2 * kPi * xi / wavelength_x) : 1.0;
    const double fy = wavelength_y > 0 ? std::cos(2 * kPi * eta / wavelength_y) : 1.0;
    return amplitude * fx * fy;
  }
  const double lx = lattice_offset(xi, wavelength_x), ly = lattice_offset(eta, wavelength_y);
  if (shape == FeatureShape::Profile) return profile(std::hypot(lx, ly));
  return amplitude * feature_shape(shape, pulse_x, pulse_y, nullptr, lx, ly);
}

std::vector<std::string> ZoneParams::validate(const std::string& name) const {
  std::vector<std::string> p;
  for (double v : {r1, h1, r2, h2, r3, h3})
    if (!finite(v)) {
      p.push_back(fmt::format("{}: a radius or height is not finite", name));
      break;
    }
  if (!(r1 >= 0)) p.push_back(fmt::format("{}: r1 = {:g} m (allowed: >= 0)", name, r1));
  if (!(r1 < r2 && r2 < r3))
    p.push_back(fmt::format("{}: radii r1 = {:g}, r2 = {:g}, r3 = {:g} m (must increase strictly: r1 < r2 < r3)",
                            name, r1, r2, r3));
  return p;
}

double ZoneParams::height(double r) const {
  if (r < r1 || r > r3) return 0.0;
  return h1 * (r - r2) * (r - r3) / ((r1 - r2) * (r1 - r3)) + h2 * (r - r1) * (r - r3) / ((r2 - r1) * (r2 - r3)) +
         h3 * (r - r1) * (r - r2) / ((r3 - r1) * (r3 - r2));
}

std::vector<std::string> FlutterParams::validate() const {
  std::vector<std::string> p;
  if (!enabled) return p;
  if (!finite(start_time) || !finite(end_time) || end_time < start_time)
    p.push_back(fmt::format("flutter: end_time = {:g} s (allowed: >= start_time = {:g} s)", end_time, start_time));
  if (!finite(frequency) || frequency < 0)
    p.push_back(fmt::format("flutter: frequency = {:g} Hz (allowed: >= 0)", frequency));
  if (!finite(amplitude)) p.push_back("flutter: amplitude is not finite");
  return p;
}

double FlutterParams::height(double t) const {
  if (!enabled || t < start_time || t > end_time) return 0.0;
  return amplitude * std::sin(2 * kPi * frequency * (t - start_time));
}

}  // namespace hdi::disk
