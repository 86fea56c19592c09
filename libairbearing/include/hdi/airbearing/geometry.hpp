#pragma once
/// \file The air bearing surface (ABS) of a slider: rails, walls, taper, crown, camber, twist.
///
/// Frame (the internal convention of hdisim, the CML Air static one): origin at the inner leading edge corner,
/// x along the length from the leading edge (x = 0) to the trailing edge (x = length), y across the width from
/// the inner edge (y = 0) to the outer edge (y = width). Heights ("recess") are measured from the zero-recess
/// plane, positive away from the disk. See docs/geometry.md for how each legacy format maps to this frame.
#include <array>
#include <string>
#include <vector>

namespace hdi::airbearing {

/// A point of the slider plane [m].
struct Point2 {
  double x = 0.0;  ///< along the length, from the leading edge [m]
  double y = 0.0;  ///< across the width, from the inner edge [m]
  friend bool operator==(const Point2&, const Point2&) = default;
};

/// A wall profile: recess as a function of the normal distance to the nominal rail edge.
struct WallProfile {
  std::vector<double> distance;  ///< normal distance to the nominal edge [m], > 0 outside the rail; increasing
  std::vector<double> recess;    ///< recess from the zero-recess plane at each distance [m]
  /// Linear interpolation; distances beyond the ends are clamped to the end values.
  double at(double d) const;
  double first_distance() const { return distance.front(); }
  double last_distance() const { return distance.back(); }
};

/// Rail type: a step has one recess; a ramp is a plane through the recesses of its first three vertices.
enum class RailKind { Ramp = 0, Step = 1 };

/// One rail: a simple polygon with a top surface and optional wall profiles along its edges.
struct Rail {
  std::vector<Point2> vertices;  ///< polygon vertices [m], either orientation, not closed explicitly
  std::vector<int> wall;         ///< wall profile per edge (edge i from vertex i to i+1): 0 vertical, k > 0 profile k
  RailKind kind = RailKind::Step;
  std::array<double, 3> recess{};  ///< step: recess[0]; ramp: recess at vertices 0, 1, 2 [m]
  /// Top-surface plane z = c[0] + c[1] x + c[2] y [m]. Throws ConfigError for a ramp with collinear anchors.
  std::array<double, 3> plane() const;
};

/// The whole air bearing surface and slider block.
struct SliderGeometry {
  double length = 0.0;     ///< slider length along x [m]
  double width = 0.0;      ///< slider width along y [m]
  double thickness = 0.0;  ///< slider thickness [m]
  std::vector<Rail> rails;  ///< later rails take precedence where rails overlap (CML Air manual 3.1.3.2.8)
  std::vector<WallProfile> wall_profiles;  ///< referenced 1-based by Rail::wall
  double base_recess = 0.0;   ///< recess where no rail is defined [m]
  double taper_length = 0.0;  ///< x at which the taper begins [m]; 0 = no taper
  double taper_angle = 0.0;   ///< taper angle [rad]: recess (taper_length - x) tan(angle) for x < taper_length
  double crown = 0.0;   ///< crown [m], positive convex: offset -4 crown (x/L)(1 - x/L)
  double camber = 0.0;  ///< camber [m], positive convex: offset -4 camber (y/W)(1 - y/W)
  double twist = 0.0;   ///< twist [m], positive raises inner-LE and outer-TE spacing: +4 twist (x/L-1/2)(y/W-1/2)
  std::vector<Point2> points_of_interest;  ///< where fly heights are reported [m]

  /// Lists every problem (empty when the geometry is usable): sizes, polygons (degenerate, self-intersecting,
  /// outside the slider), wall indices, wall profiles, ramps.
  std::vector<std::string> validate() const;
  /// Smooth part of the surface: crown, camber and twist offsets at (x, y) [m].
  double profile_offset(double x, double y) const {  // inline: evaluated at every quadrature point
    const double u = x / length, v = y / width;
    return -4.0 * crown * u * (1.0 - u) - 4.0 * camber * v * (1.0 - v) + 4.0 * twist * (u - 0.5) * (v - 0.5);
  }
};

/// Signed area of a polygon (positive counter-clockwise) [m^2].
double signed_area(const std::vector<Point2>& polygon);
/// Even-odd point-in-polygon test.
bool contains(const std::vector<Point2>& polygon, Point2 p);

}  // namespace hdi::airbearing
