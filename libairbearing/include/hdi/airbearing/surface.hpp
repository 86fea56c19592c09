#pragma once
/// \file Exact evaluation of the slider surface: point values, and integrals over rectangular cells and along
/// cell faces computed from the rail polygons (not by sampling at nodes).
///
/// The surface offset g(x, y) [m] is the distance of the air bearing surface from the zero-recess plane of the
/// un-tilted slider, positive away from the disk: base recess, rails (later rails win where they overlap), wall
/// profiles, taper, and the crown / camber / twist offsets. The spacing at an attitude is
///     h(x, y) = hm + pitch (L - x) + roll (W/2 - y) + g(x, y)
/// (hm at the nominal trailing-edge centre, positive pitch raises the leading edge, positive roll raises the
/// inner edge y = 0: the CML Air static convention, see docs/geometry.md).
///
/// Method: a vertical-slab trapezoidal decomposition of the rail arrangement (slab breaks at every vertex, edge
/// intersection and the taper start) gives pieces on which the top surface is one plane. A cell is clipped
/// against the pieces and each convex clip is integrated by a Gauss rule exact for polynomials of degree 6
/// (so every moment below is exact for step and ramp rails, taper, crown, camber and twist). Pieces that a
/// wall profile can reach are cut until each part has one plane (or one profile in the distance to a vertex,
/// integrated in polar coordinates about it): SurfaceParams::exact_walls.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hdi/airbearing/geometry.hpp"
#include "hdi/airbearing/models.hpp"

namespace hdi::airbearing {

/// Slider attitude: nominal trailing-edge-centre spacing and two small angles.
struct Attitude {
  double hm = 0.0;     ///< spacing at the nominal trailing-edge centre (x = L, y = W/2, zero recess) [m]
  double pitch = 0.0;  ///< [rad], positive: leading edge spacing larger
  double roll = 0.0;   ///< [rad], positive: inner edge (y = 0) spacing larger
  bool finite() const;  ///< all three values finite
};
/// "hm ... m, pitch ... rad, roll ... rad", for messages.
std::string to_string(const Attitude& a);
/// Throws ConfigError "<who>: the attitude is not finite (...)" unless a.finite().
void require_finite(const Attitude& a, const char* who);

/// An axis-aligned rectangle [x0, x1] x [y0, y1] [m].
struct Rect {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  double area() const { return (x1 - x0) * (y1 - y0); }
};

/// Normalized moments of g over a rectangle: m(i,j,k) = (1/A) integral xi^i eta^j g^k dA for i + j + k <= 3,
/// with xi = (x - xc)/a, eta = (y - yc)/b the coordinates scaled to [-1, 1] on the rectangle.
struct CellMoments {
  Rect rect;
  std::array<double, 20> m{};
  static int index(int i, int j, int k);
  double operator()(int i, int j, int k) const { return m[static_cast<std::size_t>(index(i, j, k))]; }
  /// Mean of g^k over the cell [m^k].
  double mean_g(int k) const { return (*this)(0, 0, k); }
  /// Exact mean of h^n (n = 0..3) over the cell at an attitude, for a slider of the given length and width.
  double mean_h(int n, const Attitude& att, double length, double width) const;
};

/// Normalized moments of g along a face segment: m(i,k) = (1/len) integral tau^i g^k ds for i + k <= 3,
/// tau the coordinate along the face scaled to [-1, 1].
struct FaceMoments {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< end points (the face is vertical or horizontal)
  std::array<double, 10> m{};
  static int index(int i, int k);
  double operator()(int i, int k) const { return m[static_cast<std::size_t>(index(i, k))]; }
  double mean_g(int k) const { return (*this)(0, k); }
  /// Exact mean of h^n (n = 0..3) along the face at an attitude.
  double mean_h(int n, const Attitude& att, double length, double width) const;
};

/// Numerical parameters of the surface evaluator, and what rail.dat's walls mean (docs/geometry.md, "Walls").
struct SurfaceParams {
  /// The zone a wall covers next to its edge's vertices. Reference (default: the reference's rule, which defines
  /// what a wall in rail.dat means): each walled edge's zone is the quadrilateral bounded by the edge and the
  /// crossings of its neighbours' offset lines (each edge offset by its own wall's reach, 0 without a wall); the
  /// profile at the normal distance beside the edge, at the distance to the nearer vertex beyond its ends (rounded
  /// convex corners; a wall beside an unwalled edge ends on that edge's line; concave corners split along the line
  /// to the crossing). Strip: the edge's perpendicular strip only (convex wedges unfilled). Round: the distance to
  /// the edge segment (round caps also beside unwalled edges).
  WallCorners wall_corners = WallCorners::Reference;
  /// Which walls show where rails touch or overlap. Reference (default): the tops are painted first (the last rail
  /// containing a point gives its top), then every step rail's walls stand on the finished surface outside that
  /// rail's polygon (the shallower of the two; a ramp's walls are not applied). RailOrder: a later rail's polygon
  /// removes the walls of earlier rails inside it (and ramps' walls apply like step rails').
  WallVisibility wall_visibility = WallVisibility::Reference;
  /// Accuracy of the adaptive quadrature near walls (used with exact_walls = false only, or as the fallback below),
  /// relative to the largest recess, per unit area. Kinks in wall
  /// profiles converge slowly; tighten it (and raise wall_max_depth) for reference computations. On tfc3 3e-4
  /// leaves the grid-summed mean offset as close to the tight value as 1e-4 did (within 0.0023 nm of 723.677 nm at
  /// 193^2 and 385^2) and builds the adapted 385^2 grid's moments about 30 % faster (docs/geometry.md).
  double wall_tolerance = 3e-4;
  /// Maximum adaptive subdivision depth (4^depth triangles per starting triangle; the adaptive rule only). On tfc3 (tfc3 mean offset
  /// 723.677 nm with tolerance 1e-9 and depth 8), depth 2 and depth 4 both leave the grid-summed mean offset within
  /// 0.0025 nm at 193^2 and 385^2. The flying attitudes at 193^2, 385^2 and 769^2 adaptive agree to 2e-5, and
  /// depth 2 builds the geometry about 40 % faster at 193^2 (docs/geometry.md).
  int wall_max_depth = 2;
  /// true (default): a piece that walls reach is cut along their zones' boundaries, their edges' lines, their
  /// profiles' points and the crossings of the planes that meet there, and integrated exactly; where a wall's
  /// profile runs in the distance to a vertex (rounded corners), the part is integrated in polar coordinates about
  /// that vertex, exactly in the radius and by Gauss rules split at every breakpoint in the angle (docs/geometry.md).
  /// false: the adaptive rule (wall_tolerance, wall_max_depth), for checking one rule against the other; it is also
  /// the fallback for a piece with more walls near it than the exact rule's stack holds (64), whose cuts would
  /// exceed 32 vertices, or where rounded corners of two different vertices overlap (none happens on tfc3).
  bool exact_walls = true;
  std::vector<std::string> validate() const;
};

/// Area of the slider at one top-surface level (a step recess, a ramp, or the base).
struct LevelArea {
  std::string label;  ///< "base", "rail 3 (ramp)", or "recess 1.000e-07 m"
  double recess = 0;  ///< the level's recess (ramps: at their first vertex) [m]
  double area = 0;    ///< visible area of that level (walls not counted) [m^2]
};

/// The evaluator. Construction validates the geometry (ConfigError listing every problem) and builds the
/// decomposition; afterwards every query is const and thread-safe.
class SurfaceModel {
 public:
  explicit SurfaceModel(SliderGeometry geometry, SurfaceParams params = {});
  ~SurfaceModel();
  SurfaceModel(SurfaceModel&&) noexcept;
  SurfaceModel& operator=(SurfaceModel&&) noexcept;

  const SliderGeometry& geometry() const;
  /// Index of the rail whose top surface is visible at (x, y), or -1 for the base.
  int owner(double x, double y) const;
  /// Recess of rails, walls, base and taper at (x, y) [m] (no crown, camber or twist).
  double recess(double x, double y) const;
  /// The full surface offset g(x, y) [m].
  double offset(double x, double y) const;
  /// Spacing h(x, y) at an attitude [m].
  double spacing(const Attitude& att, double x, double y) const;

  /// Moments of g over a rectangle inside the slider (clamped to it).
  CellMoments cell_moments(const Rect& rect) const;
  /// Moments of g along the vertical face x = const, y in [y0, y1]. A face lying on a rail edge takes the
  /// mean of the two sides.
  FaceMoments face_moments_x(double x, double y0, double y1) const;
  /// Moments of g along the horizontal face y = const, x in [x0, x1].
  FaceMoments face_moments_y(double y, double x0, double x1) const;
  /// Mean over a rectangle of any function f(x, y, g); exact for polynomials of degree <= 6 in (x, y) on
  /// wall-free pieces.
  double cell_average(const Rect& rect, const std::function<double(double, double, double)>& f) const;

  /// Smallest spacing over the whole slider at an attitude, from the exact surface (not only at grid nodes).
  struct MinSpacing {
    double h = 0, x = 0, y = 0;  ///< spacing [m] and where [m]
  };
  /// Checks, on every piece of the decomposition, its corners, the stationary points of the quadratic surface
  /// along its sides and inside it (crown, camber and twist make the surface quadratic).
  MinSpacing min_spacing(const Attitude& attitude) const;

  /// Visible area per top-surface level.
  std::vector<LevelArea> level_areas() const;
  /// Number of trapezoids of the decomposition (a size figure for reports).
  std::size_t piece_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hdi::airbearing
