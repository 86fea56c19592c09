#include "hdi/airbearing/geometry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "geometry_detail.hpp"
#include "hdi/core/error.hpp"

namespace hdi::airbearing {

double WallProfile::at(double d) const {
  if (distance.empty() || distance.size() != recess.size())
    throw ConfigError(fmt::format("wall profile: {} distances and {} recesses (it needs at least one of each, as many "
                                  "of one as of the other)", distance.size(), recess.size()));
  if (!(d > distance.front())) {
    if (std::isnan(d)) throw ConfigError("wall profile: looked up at a NaN distance (expected a number)");
    return recess.front();
  }
  if (d >= distance.back()) return recess.back();
  auto it = std::upper_bound(distance.begin(), distance.end(), d);
  std::size_t i = static_cast<std::size_t>(it - distance.begin()) - 1;
  double t = (d - distance[i]) / (distance[i + 1] - distance[i]);
  return recess[i] + t * (recess[i + 1] - recess[i]);
}

std::array<double, 3> Rail::plane() const {
  if (kind == RailKind::Step || vertices.size() < 3) return {recess[0], 0.0, 0.0};
  const Point2 &a = vertices[0], &b = vertices[1], &c = vertices[2];
  // Solve z = c0 + c1 x + c2 y through the three anchors.
  double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
  double scale = std::max({std::hypot(b.x - a.x, b.y - a.y), std::hypot(c.x - a.x, c.y - a.y), 1e-300});
  if (std::abs(det) <= 1e-10 * scale * scale)
    throw ConfigError("ramp rail: its first three vertices are collinear, so they do not define a plane");
  double dz1 = recess[1] - recess[0], dz2 = recess[2] - recess[0];
  double c1 = (dz1 * (c.y - a.y) - dz2 * (b.y - a.y)) / det;
  double c2 = ((b.x - a.x) * dz2 - (c.x - a.x) * dz1) / det;
  return {recess[0] - c1 * a.x - c2 * a.y, c1, c2};
}

double signed_area(const std::vector<Point2>& p) {
  double a = 0.0;
  for (std::size_t i = 0, n = p.size(); i < n; ++i) {
    const Point2 &q = p[i], &r = p[(i + 1) % n];
    a += q.x * r.y - r.x * q.y;
  }
  return 0.5 * a;
}

bool contains(const std::vector<Point2>& poly, Point2 p) {
  bool inside = false;
  for (std::size_t i = 0, n = poly.size(), j = n - 1; i < n; j = i++) {
    const Point2 &a = poly[i], &b = poly[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

namespace detail {
namespace {
double orient(Point2 a, Point2 b, Point2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }
bool on_segment(Point2 a, Point2 b, Point2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}
}  // namespace

bool segments_touch(Point2 a, Point2 b, Point2 c, Point2 d, double eps) {
  double scale = std::max({std::abs(b.x - a.x), std::abs(b.y - a.y), std::abs(d.x - c.x), std::abs(d.y - c.y)});
  double tol = eps * scale * scale;
  double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  auto sgn = [tol](double v) { return v > tol ? 1 : (v < -tol ? -1 : 0); };
  int s1 = sgn(o1), s2 = sgn(o2), s3 = sgn(o3), s4 = sgn(o4);
  if (s1 * s2 < 0 && s3 * s4 < 0) return true;
  if (s1 == 0 && on_segment(a, b, c)) return true;
  if (s2 == 0 && on_segment(a, b, d)) return true;
  if (s3 == 0 && on_segment(c, d, a)) return true;
  if (s4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

std::vector<std::string> polygon_problems(const std::vector<Point2>& v) {
  std::vector<std::string> out;
  const std::size_t n = v.size();
  if (n < 3) {
    out.push_back(fmt::format("has {} vertices; a rail needs at least 3", n));
    return out;
  }
  double xmin = v[0].x, xmax = v[0].x, ymin = v[0].y, ymax = v[0].y;
  for (auto& p : v) {
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  }
  double size = std::max(xmax - xmin, ymax - ymin);
  if (!(size > 0)) {
    out.push_back("is degenerate (all vertices coincide)");
    return out;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Point2 &a = v[i], &b = v[(i + 1) % n];
    if (std::hypot(b.x - a.x, b.y - a.y) <= 1e-12 * size)
      out.push_back(fmt::format("has a zero-length edge at vertex {} (repeated point)", i + 1));
  }
  if (std::abs(signed_area(v)) <= 1e-12 * size * size) {
    out.push_back("is degenerate (zero area)");
    return out;
  }
  if (!out.empty()) return out;
  // Self-intersection: non-adjacent edges must not touch; adjacent edges must not fold back onto each other.
  for (std::size_t i = 0; i < n; ++i) {
    const Point2 &a = v[i], &b = v[(i + 1) % n];
    for (std::size_t j = i + 1; j < n; ++j) {
      const Point2 &c = v[j], &d = v[(j + 1) % n];
      bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
      if (adjacent) {
        // shared vertex s; the far ends p, q must not lie on the other edge (fold-back)
        Point2 s = (j == i + 1) ? b : a, p = (j == i + 1) ? a : b, q = (j == i + 1) ? d : c;
        double cr = (p.x - s.x) * (q.y - s.y) - (p.y - s.y) * (q.x - s.x);
        double dot = (p.x - s.x) * (q.x - s.x) + (p.y - s.y) * (q.y - s.y);
        if (std::abs(cr) <= 1e-12 * size * size && dot > 0)
          out.push_back(fmt::format("folds back on itself at vertex {}", ((j == i + 1) ? j : i) + 1));
        continue;
      }
      if (segments_touch(a, b, c, d, 1e-12)) {
        out.push_back(fmt::format("self-intersects: edge {}-{} crosses edge {}-{}", i + 1, (i + 1) % n + 1, j + 1,
                                  (j + 1) % n + 1));
        if (out.size() > 3) return out;
      }
    }
  }
  return out;
}
}  // namespace detail

std::vector<std::string> SliderGeometry::validate() const {
  std::vector<std::string> out;
  auto finite_pos = [&](double v, const char* name) {
    if (!std::isfinite(v) || !(v > 0)) out.push_back(fmt::format("{} must be a positive length, got {:g} m", name, v));
  };
  finite_pos(length, "slider length");
  finite_pos(width, "slider width");
  if (!std::isfinite(thickness) || thickness < 0)
    out.push_back(fmt::format("slider thickness must be >= 0, got {:g} m", thickness));
  if (!out.empty()) return out;
  const double tol = 1e-9 * std::max(length, width);
  // Heights (recesses, wall depths, crown, camber, twist) beyond 1 mm, four times a pico slider's thickness, are no
  // slider's: most often a unit or a misplaced value. Refused rather than flown to infinite offsets and NaN loads.
  constexpr double kMaxHeight = 1e-3;
  auto height = [&](double v) { return std::isfinite(v) && std::abs(v) <= kMaxHeight; };
  for (std::size_t k = 0; k < wall_profiles.size(); ++k) {
    const auto& w = wall_profiles[k];
    if (w.distance.empty() || w.distance.size() != w.recess.size())
      out.push_back(fmt::format("wall profile {}: needs matching, non-empty distance and recess lists", k + 1));
    for (std::size_t i = 0; i < w.distance.size(); ++i) {
      if (!std::isfinite(w.distance[i]) || (i < w.recess.size() && !std::isfinite(w.recess[i])))
        out.push_back(fmt::format("wall profile {}: point {} is not finite", k + 1, i + 1));
      else if (std::abs(w.distance[i]) > std::max(length, width) || (i < w.recess.size() && !height(w.recess[i])))
        out.push_back(fmt::format("wall profile {}: point {} ({:g} m, {:g} m) lies beyond the slider's size or 1 mm "
                                  "of depth",
                                  k + 1, i + 1, w.distance[i], i < w.recess.size() ? w.recess[i] : 0.0));
      if (i > 0 && !(w.distance[i] > w.distance[i - 1]))
        out.push_back(fmt::format("wall profile {}: distances must increase strictly (point {} is {:g} m, point {} "
                                  "is {:g} m)",
                                  k + 1, i, w.distance[i - 1], i + 1, w.distance[i]));
    }
  }
  for (std::size_t r = 0; r < rails.size(); ++r) {
    const auto& rail = rails[r];
    for (auto& p : detail::polygon_problems(rail.vertices)) out.push_back(fmt::format("rail {} {}", r + 1, p));
    if (rail.wall.size() != rail.vertices.size())
      out.push_back(fmt::format("rail {}: {} wall indices for {} edges", r + 1, rail.wall.size(), rail.vertices.size()));
    for (std::size_t i = 0; i < rail.wall.size(); ++i)
      if (rail.wall[i] < 0 || rail.wall[i] > static_cast<int>(wall_profiles.size()))
        out.push_back(fmt::format("rail {} vertex {}: wall profile index {} is outside 0..{}", r + 1, i + 1,
                                  rail.wall[i], wall_profiles.size()));
    for (std::size_t i = 0; i < rail.vertices.size(); ++i) {
      const auto& p = rail.vertices[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || p.x < -tol || p.x > length + tol || p.y < -tol ||
          p.y > width + tol)
        out.push_back(fmt::format("rail {} vertex {} ({:g}, {:g}) m lies outside the slider [0, {:g}] x [0, {:g}] m",
                                  r + 1, i + 1, p.x, p.y, length, width));
    }
    for (double z : rail.recess)
      if (!std::isfinite(z)) out.push_back(fmt::format("rail {}: recess is not finite", r + 1));
      else if (!height(z)) out.push_back(fmt::format("rail {}: recess {:g} m is beyond 1 mm", r + 1, z));
    if (rail.kind == RailKind::Ramp && rail.vertices.size() >= 3) {
      try {
        (void)rail.plane();
      } catch (const ConfigError& e) {
        out.push_back(fmt::format("rail {}: {}", r + 1, e.what()));
      }
    }
  }
  if (!height(base_recess)) out.push_back(fmt::format("base recess must be finite and within 1 mm, got {:g} m", base_recess));
  if (!std::isfinite(taper_length) || taper_length < 0 || taper_length > length)
    out.push_back(fmt::format("taper length must lie in [0, {:g}] m, got {:g} m", length, taper_length));
  if (!std::isfinite(taper_angle) || taper_angle < 0 || taper_angle >= 1.5)
    out.push_back(fmt::format("taper angle must lie in [0, 1.5) rad, got {:g} rad", taper_angle));
  for (double v : {crown, camber, twist})
    if (!height(v)) {
      out.push_back(fmt::format("crown, camber and twist must be finite and within 1 mm, got {:g}, {:g}, {:g} m", crown,
                                camber, twist));
      break;
    }
  for (std::size_t i = 0; i < points_of_interest.size(); ++i) {
    const auto& p = points_of_interest[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || p.x < -tol || p.x > length + tol || p.y < -tol ||
        p.y > width + tol)
      out.push_back(fmt::format("point of interest {} ({:g}, {:g}) m lies outside the slider", i + 1, p.x, p.y));
  }
  return out;
}

}  // namespace hdi::airbearing
