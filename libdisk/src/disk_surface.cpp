#include "hdi/disk/disk_surface.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "fast_math.hpp"
#include "hdi/core/error.hpp"
#include "util.hpp"

namespace hdi::disk {
using detail::atan2_small;
using detail::cos_turns;
using detail::wrap_pi;

// ---------------------------------------------------------------- TrackProfile

TrackProfile TrackProfile::along_track(std::vector<double> position, std::vector<double> height) {
  if (position.size() < 2 || position.size() != height.size())
    throw ConfigError(fmt::format("TrackProfile: {} positions and {} heights (need at least 2 of each, equal counts)",
                                  position.size(), height.size()));
  for (std::size_t i = 1; i < position.size(); ++i)
    if (!(position[i] > position[i - 1]))
      throw ConfigError(fmt::format("TrackProfile: position {} = {:g} m does not exceed position {} = {:g} m (must "
                                    "increase strictly)",
                                    i + 1, position[i], i, position[i - 1]));
  TrackProfile t;
  t.kind_ = Kind::OneD;
  t.line_ = core::LinearTable(std::move(position), std::move(height));
  return t;
}

TrackProfile TrackProfile::two_dimensional(core::Grid1D position, core::Grid1D radius, core::Field2D height) {
  if (position.size() < 2 || radius.size() < 2 || height.nx() != position.size() || height.ny() != radius.size())
    throw ConfigError(fmt::format("TrackProfile: a {} x {} height table for {} positions and {} radii (need at least "
                                  "2 of each and matching sizes)",
                                  height.nx(), height.ny(), position.size(), radius.size()));
  TrackProfile t;
  t.kind_ = Kind::TwoD;
  t.grid_ = core::Grid2D{std::move(position), std::move(radius)};
  t.field_ = std::move(height);
  return t;
}

double TrackProfile::first_position() const {
  switch (kind_) {
    case Kind::OneD: return line_.x().front();
    case Kind::TwoD: return grid_.x.front();
    case Kind::None: break;
  }
  return 0.0;
}

double TrackProfile::height(double position, double radius) const {
  switch (kind_) {
    case Kind::OneD: return line_(position);
    case Kind::TwoD: return core::interpolate_bilinear(grid_, field_, position, radius);
    case Kind::None: break;
  }
  return 0.0;
}

// ---------------------------------------------------------------- DiskSurface

std::vector<std::string> DiskSurfaceParams::validate() const {
  std::vector<std::string> p;
  if (!std::isfinite(reference_radius) || reference_radius <= 0)
    p.push_back(fmt::format("disk surface: reference_radius = {:g} m (allowed: > 0)", reference_radius));
  auto add = [&](std::vector<std::string> q) { p.insert(p.end(), q.begin(), q.end()); };
  for (std::size_t k = 0; k < waves.size(); ++k) add(waves[k].validate(fmt::format("disk wave {}", k + 1), true));
  for (std::size_t k = 0; k < zones.size(); ++k) add(zones[k].validate(fmt::format("disk zone {}", k + 1)));
  for (std::size_t k = 0; k < asperities.size(); ++k)
    add(asperities[k].validate(fmt::format("disk asperity {}", k + 1)));
  if (!std::isfinite(track_profile_offset)) p.push_back("disk surface: track_profile_offset is not finite");
  add(flutter.validate());
  for (std::size_t k = 0; k < snapshot_times.size(); ++k)
    if (!std::isfinite(snapshot_times[k]) || snapshot_times[k] < 0)
      p.push_back(fmt::format("disk surface: snapshot time {} = {:g} s (allowed: >= 0)", k + 1, snapshot_times[k]));
  return p;
}

DiskSurface::DiskSurface(DiskSurfaceParams params) : p_(std::move(params)) {
  detail::throw_if_problems("DiskSurfaceParams", p_.validate());
  for (const auto& a : p_.asperities) {
    // Centre: alocy off the reference track, alocx of arc length along its own track, ahead of the slider.
    const double r = p_.reference_radius + a.y;
    if (!(r > 0))
      throw ConfigError(fmt::format("DiskSurfaceParams: an asperity at y = {:g} m lies at radius {:g} m (allowed: "
                                    "> 0)",
                                    a.y, r));
    asp_.push_back({r, -a.x / r, a.reach()});
  }
}

DiskPoint DiskSurface::locate(const SliderPose& pose, double x, double y) {
  const double dx = x - pose.centre_x, dy = y - pose.centre_y;
  const double cs = std::cos(pose.skew), sn = std::sin(pose.skew);
  const double a = dx * cs + dy * sn;                 // along the disk velocity at the gravity centre
  const double b = -dx * sn + dy * cs + pose.radius;  // along the outward radius of the gravity centre
  return {std::hypot(a, b), pose.polar_angle + std::atan2(a, b) - pose.disk_angle};
}

double DiskSurface::asperity_height(std::size_t k, const DiskPoint& q) const {
  const auto& c = asp_[k];
  const double along = q.radius * wrap_pi(q.angle - c.angle);
  return p_.asperities[k].local_height(along, q.radius - c.radius);
}

double DiskSurface::height_at(const DiskPoint& q, double t) const {
  const double r0 = p_.reference_radius;
  double h = p_.flutter.height(t);
  for (const auto& z : p_.zones) h += z.height(q.radius);
  const double X = r0 * q.angle, Y = q.radius - r0;
  for (const auto& w : p_.waves)
    if (q.radius >= w.start_radius && q.radius <= w.end_radius) h += w.local_height(X, Y);
  if (!p_.track_profile.empty())
    h += p_.track_profile.height(p_.track_profile.first_position() + p_.track_profile_offset - X, q.radius);
  for (std::size_t k = 0; k < asp_.size(); ++k) h += asperity_height(k, q);
  return h;
}

double DiskSurface::height(const SliderPose& pose, double x, double y) const {
  return height_at(locate(pose, x, y), pose.time);
}

namespace {

// One wave with its invariants hoisted.
struct FastWave {
  const WavinessParams* w;
  double c, s, kx, ky, lx, ly;
  explicit FastWave(const WavinessParams& wave)
      : w(&wave), c(std::cos(wave.angle)), s(std::sin(wave.angle)),
        kx(wave.wavelength_x > 0 ? 1.0 / wave.wavelength_x : 0.0),
        ky(wave.wavelength_y > 0 ? 1.0 / wave.wavelength_y : 0.0), lx(wave.wavelength_x), ly(wave.wavelength_y) {}
};

template <class F>
void for_nodes_in_band(const std::vector<double>& rho, double lo, double hi, F&& f) {
  const std::size_t n = rho.size();
  for (std::size_t k = 0; k < n; ++k)
    if (rho[k] >= lo && rho[k] <= hi) f(k);
}

}  // namespace

void DiskSurface::evaluate(const SliderPose& pose, const core::Grid2D& grid, core::Field2D& out) const {
  const std::size_t nx = grid.nx(), ny = grid.ny(), n = nx * ny;
  if (out.nx() != nx || out.ny() != ny) out = core::Field2D(nx, ny);
  const double r0 = p_.reference_radius, R = pose.radius;
  const double cs = std::cos(pose.skew), sn = std::sin(pose.skew);
  const double base = pose.polar_angle - pose.disk_angle;
  // Per-thread scratch reused across calls: a fresh 2 x n allocation costs page faults every step.
  thread_local std::vector<double> rho, psi;
  rho.resize(n);
  psi.resize(n);
  const auto& xs = grid.x.nodes();
  const auto& ys = grid.y.nodes();
  for (std::size_t j = 0; j < ny; ++j) {
    const double dy = ys[j] - pose.centre_y;
    for (std::size_t i = 0; i < nx; ++i) {
      const double dx = xs[i] - pose.centre_x;
      const double a = dx * cs + dy * sn, b = -dx * sn + dy * cs + R;
      rho[i + nx * j] = std::sqrt(a * a + b * b);
      psi[i + nx * j] = base + atan2_small(a, b);
    }
  }
  double* h = out.data();
  std::fill(h, h + n, p_.flutter.height(pose.time));
  for (const auto& z : p_.zones) for_nodes_in_band(rho, z.r1, z.r3, [&](std::size_t k) { h[k] += z.height(rho[k]); });

  for (const auto& wave : p_.waves) {
    const FastWave fw(wave);
    const double A = wave.amplitude;
    switch (wave.shape) {
      case FeatureShape::Sinusoidal:
        for_nodes_in_band(rho, wave.start_radius, wave.end_radius, [&](std::size_t k) {
          const double X = r0 * psi[k], Y = rho[k] - r0;
          const double xi = X * fw.c + Y * fw.s, eta = -X * fw.s + Y * fw.c;
          const double fx = fw.kx > 0 ? cos_turns(xi * fw.kx) : 1.0;
          const double fy = fw.ky > 0 ? cos_turns(eta * fw.ky) : 1.0;
          h[k] += A * fx * fy;
        });
        break;
      default:
        for_nodes_in_band(rho, wave.start_radius, wave.end_radius, [&](std::size_t k) {
          const double X = r0 * psi[k], Y = rho[k] - r0;
          double xi = X * fw.c + Y * fw.s, eta = -X * fw.s + Y * fw.c;
          if (fw.lx > 0) xi -= fw.lx * detail::round_nearest(xi * fw.kx);
          if (fw.ly > 0) eta -= fw.ly * detail::round_nearest(eta * fw.ky);
          if (wave.shape == FeatureShape::Profile)
            h[k] += wave.profile(std::hypot(xi, eta));
          else
            h[k] += A * feature_shape(wave.shape, wave.pulse_x, wave.pulse_y, nullptr, xi, eta);
        });
        break;
    }
  }

  if (!p_.track_profile.empty()) {
    const double p0 = p_.track_profile.first_position() + p_.track_profile_offset;
    for (std::size_t k = 0; k < n; ++k) h[k] += p_.track_profile.height(p0 - r0 * psi[k], rho[k]);
  }

  for (std::size_t a = 0; a < asp_.size(); ++a) {
    const auto& c = asp_[a];
    std::size_t i0 = 0, i1 = nx, j0 = 0, j1 = ny;  // index box [i0, i1) x [j0, j1)
    if (c.reach >= 0) {
      const double d = wrap_pi(c.angle - base);  // lab angle of the centre from the gravity centre
      if (std::cos(d) <= 0) continue;            // other side of the disk
      const double along = c.radius * std::sin(d), radial = c.radius * std::cos(d) - R;
      const double cx = pose.centre_x + along * cs - radial * sn, cy = pose.centre_y + along * sn + radial * cs;
      const double m = c.reach * (1.0 + c.reach / c.radius) * (1 + 1e-9) + 1e-15;
      i0 = static_cast<std::size_t>(std::lower_bound(xs.begin(), xs.end(), cx - m) - xs.begin());
      i1 = static_cast<std::size_t>(std::upper_bound(xs.begin(), xs.end(), cx + m) - xs.begin());
      j0 = static_cast<std::size_t>(std::lower_bound(ys.begin(), ys.end(), cy - m) - ys.begin());
      j1 = static_cast<std::size_t>(std::upper_bound(ys.begin(), ys.end(), cy + m) - ys.begin());
    }
    for (std::size_t j = j0; j < j1; ++j)
      for (std::size_t i = i0; i < i1; ++i) {
        const std::size_t k = i + nx * j;
        h[k] += asperity_height(a, DiskPoint{rho[k], psi[k]});
      }
  }
}

core::Field2D DiskSurface::snapshot(const SliderPose& pose, const core::Grid2D& grid) const {
  core::Field2D f;
  evaluate(pose, grid, f);
  return f;
}

std::vector<std::size_t> DiskSurface::snapshots_due(double t0, double t1) const {
  std::vector<std::size_t> due;
  for (std::size_t k = 0; k < p_.snapshot_times.size(); ++k)
    if (p_.snapshot_times[k] > t0 && p_.snapshot_times[k] <= t1) due.push_back(k);
  return due;
}

// ---------------------------------------------------------------- SliderTopography

std::vector<std::string> SliderTopographyParams::validate() const {
  std::vector<std::string> p;
  auto add = [&](std::vector<std::string> q) { p.insert(p.end(), q.begin(), q.end()); };
  for (std::size_t k = 0; k < waves.size(); ++k) add(waves[k].validate(fmt::format("slider wave {}", k + 1), false));
  for (std::size_t k = 0; k < asperities.size(); ++k) {
    const std::string name = fmt::format("slider asperity {}", k + 1);
    add(asperities[k].validate(name));
    if (asperities[k].shape == FeatureShape::Profile)
      p.push_back(name + ": profile asperities (type 4) exist only on the disk");
  }
  return p;
}

SliderTopography::SliderTopography(SliderTopographyParams params) : p_(std::move(params)) {
  detail::throw_if_problems("SliderTopographyParams", p_.validate());
}

double SliderTopography::height(double x, double y) const {
  double h = 0.0;
  for (const auto& w : p_.waves) h += w.local_height(x, y);
  for (const auto& a : p_.asperities) h += a.local_height(x - a.x, y - a.y);
  return h;
}

void SliderTopography::evaluate(const core::Grid2D& grid, core::Field2D& out) const {
  if (out.nx() != grid.nx() || out.ny() != grid.ny()) out = core::Field2D(grid.nx(), grid.ny());
  for (std::size_t j = 0; j < grid.ny(); ++j)
    for (std::size_t i = 0; i < grid.nx(); ++i) out(i, j) = height(grid.x[i], grid.y[j]);
}

void write_disk_topography(const std::string& path, const core::Grid2D& grid, const core::Field2D& height) {
  if (height.nx() != grid.nx() || height.ny() != grid.ny())
    throw ConfigError(fmt::format("write_disk_topography: a {} x {} field for a {} x {} grid", height.nx(),
                                  height.ny(), grid.nx(), grid.ny()));
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw InputError(path, 0, "disk topography", "cannot open the file for writing");
  for (std::size_t j = 0; j < grid.ny(); ++j)
    for (std::size_t i = 0; i < grid.nx(); ++i)
      fmt::print(f.get(), "{:.9e} {:.9e} {:.9e}\n", grid.x[i], grid.y[j], height(i, j));
}

}  // namespace hdi::disk
