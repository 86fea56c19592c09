#include "hdi/airbearing/surface.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>

#include "geometry_detail.hpp"
#include "hdi/core/error.hpp"

namespace hdi::airbearing {

// ---------------------------------------------------------------------------------------------------------------
// Moment bookkeeping
namespace {
struct MomentIndex {
  int cell[4][4][4];
  int face[4][4];
  MomentIndex() {
    int n = 0;
    for (int d = 0; d <= 3; ++d)  // by total degree
      for (int i = 0; i <= d; ++i)
        for (int j = 0; i + j <= d; ++j) cell[i][j][d - i - j] = n++;
    n = 0;
    for (int d = 0; d <= 3; ++d)
      for (int i = 0; i <= d; ++i) face[i][d - i] = n++;
  }
};
const MomentIndex& moment_index() {
  static const MomentIndex idx;
  return idx;
}
}  // namespace

bool Attitude::finite() const { return std::isfinite(hm) && std::isfinite(pitch) && std::isfinite(roll); }

std::string to_string(const Attitude& a) {
  return fmt::format("hm {:g} m, pitch {:g} rad, roll {:g} rad", a.hm, a.pitch, a.roll);
}

void require_finite(const Attitude& a, const char* who) {
  if (!a.finite()) throw ConfigError(fmt::format("{}: the attitude is not finite ({})", who, to_string(a)));
}

int CellMoments::index(int i, int j, int k) {
  if (i < 0 || j < 0 || k < 0 || i + j + k > 3)
    throw ConfigError(fmt::format("cell moment ({}, {}, {}): the orders must be >= 0 with i + j + k <= 3", i, j, k));
  return moment_index().cell[i][j][k];
}
int FaceMoments::index(int i, int k) {
  if (i < 0 || k < 0 || i + k > 3)
    throw ConfigError(fmt::format("face moment ({}, {}): the orders must be >= 0 with i + k <= 3", i, k));
  return moment_index().face[i][k];
}

namespace {
constexpr double kFact[4] = {1, 1, 2, 6};
}  // namespace

double CellMoments::mean_h(int n, const Attitude& att, double length, double width) const {
  if (n < 0 || n > 3) throw ConfigError(fmt::format("cell mean of h^{}: the moments give n = 0..3 only", n));
  // h = A + B xi + C eta + g in the cell's scaled coordinates; multinomial expansion with powers by products.
  const double xc = 0.5 * (rect.x0 + rect.x1), yc = 0.5 * (rect.y0 + rect.y1);
  const double a = 0.5 * (rect.x1 - rect.x0), b = 0.5 * (rect.y1 - rect.y0);
  const double A = att.hm + att.pitch * (length - xc) + att.roll * (0.5 * width - yc);
  const double B = -att.pitch * a, C = -att.roll * b;
  const double pA[4] = {1, A, A * A, A * A * A}, pB[4] = {1, B, B * B, B * B * B}, pC[4] = {1, C, C * C, C * C * C};
  const auto& idx = moment_index().cell;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j)
      for (int k = 0; i + j + k <= n; ++k) {
        const int l = n - i - j - k;
        const double coef = kFact[n] / (kFact[i] * kFact[j] * kFact[k] * kFact[l]);
        sum += coef * pA[l] * pB[i] * pC[j] * m[static_cast<std::size_t>(idx[i][j][k])];
      }
  return sum;
}

double FaceMoments::mean_h(int n, const Attitude& att, double length, double width) const {
  if (n < 0 || n > 3) throw ConfigError(fmt::format("face mean of h^{}: the moments give n = 0..3 only", n));
  const double xc = 0.5 * (x0 + x1), yc = 0.5 * (y0 + y1);
  const double A = att.hm + att.pitch * (length - xc) + att.roll * (0.5 * width - yc);
  // tau runs along the face: along x for horizontal faces, along y for vertical ones.
  const double B = (y0 == y1) ? -att.pitch * 0.5 * (x1 - x0) : -att.roll * 0.5 * (y1 - y0);
  const double pA[4] = {1, A, A * A, A * A * A}, pB[4] = {1, B, B * B, B * B * B};
  const auto& idx = moment_index().face;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i)
    for (int k = 0; i + k <= n; ++k) {
      const int l = n - i - k;
      const double coef = kFact[n] / (kFact[i] * kFact[k] * kFact[l]);
      sum += coef * pA[l] * pB[i] * m[static_cast<std::size_t>(idx[i][k])];
    }
  return sum;
}

std::vector<std::string> SurfaceParams::validate() const {
  std::vector<std::string> out;
  if (!(wall_tolerance > 0) || !(wall_tolerance < 1))
    out.push_back(fmt::format("wall_tolerance must lie in (0, 1), got {:g}", wall_tolerance));
  if (wall_max_depth < 0 || wall_max_depth > 12)
    out.push_back(fmt::format("wall_max_depth must lie in [0, 12], got {}", wall_max_depth));
  return out;
}

// ---------------------------------------------------------------------------------------------------------------
// Quadrature rules
namespace {
// 4-point Gauss-Legendre on [0, 1]: exact for degree 7.
constexpr double kGLx[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281, 0.9305681557970263};
constexpr double kGLw[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731, 0.1739274225687269};

// Radon's 7-point degree-5 rule on a triangle (barycentric coordinates, weights sum to 1).
struct TriRule {
  double l[7][3];
  double w[7];
  TriRule() {
    const double s15 = std::sqrt(15.0);
    const double a = (6.0 - s15) / 21.0, b = (6.0 + s15) / 21.0;
    const double wa = (155.0 - s15) / 1200.0, wb = (155.0 + s15) / 1200.0;
    double pts[7][3] = {{1.0 / 3, 1.0 / 3, 1.0 / 3}, {a, a, 1 - 2 * a}, {a, 1 - 2 * a, a}, {1 - 2 * a, a, a},
                        {b, b, 1 - 2 * b},           {b, 1 - 2 * b, b}, {1 - 2 * b, b, b}};
    double ws[7] = {9.0 / 40, wa, wa, wa, wb, wb, wb};
    for (int q = 0; q < 7; ++q) {
      for (int c = 0; c < 3; ++c) l[q][c] = pts[q][c];
      w[q] = ws[q];
    }
  }
};
const TriRule& tri_rule() {
  static const TriRule r;
  return r;
}

// Dunavant's 12-point degree-6 rule on a triangle (barycentric coordinates, positive weights summing to 1): exact
// for the moments x^i y^j g^k (i + j + k <= 3) where g is a plane plus the quadratic crown, camber and twist.
struct FlatRule {
  double l[12][3];
  double w[12];
  FlatRule() {
    int n = 0;
    auto orbit3 = [&](double wt, double a) {
      const double b = 1 - 2 * a;
      const double p[3][3] = {{a, a, b}, {a, b, a}, {b, a, a}};
      for (const auto& q : p) l[n][0] = q[0], l[n][1] = q[1], l[n][2] = q[2], w[n++] = wt;
    };
    auto orbit6 = [&](double wt, double a, double b) {
      const double c = 1 - a - b;
      const double p[6][3] = {{a, b, c}, {a, c, b}, {b, a, c}, {b, c, a}, {c, a, b}, {c, b, a}};
      for (const auto& q : p) l[n][0] = q[0], l[n][1] = q[1], l[n][2] = q[2], w[n++] = wt;
    };
    orbit3(0.116786275726379, 0.249286745170910);
    orbit3(0.050844906370207, 0.063089014491502);
    orbit6(0.082851075618374, 0.053145049844817, 0.310352451033784);
  }
};
const FlatRule& flat_rule() {
  static const FlatRule r;
  return r;
}

struct Poly {
  std::array<Point2, 32> v;  // a convex polygon gains at most one vertex per clip
  int n = 0;
};

double poly_area(const Poly& p) {
  double a = 0;
  for (int i = 0; i < p.n; ++i) {
    const Point2 &q = p.v[static_cast<std::size_t>(i)], &r = p.v[static_cast<std::size_t>((i + 1) % p.n)];
    a += q.x * r.y - r.x * q.y;
  }
  return 0.5 * a;
}

// Thrown by clip when a polygon would outgrow Poly (the exact wall rule then gives the region to the adaptive one).
struct PolyOverflow {};

// Keeps the part of a convex polygon where s(P) = c0 + cx x + cy y >= 0.
Poly clip(const Poly& in, double c0, double cx, double cy) {
  Poly out;
  constexpr int cap = static_cast<int>(std::tuple_size_v<decltype(out.v)>);
  for (int i = 0; i < in.n; ++i) {
    if (out.n + 2 > cap) throw PolyOverflow{};  // each clip of a convex polygon adds at most one vertex
    const Point2& p = in.v[static_cast<std::size_t>(i)];
    const Point2& q = in.v[static_cast<std::size_t>((i + 1) % in.n)];
    double sp = c0 + cx * p.x + cy * p.y, sq = c0 + cx * q.x + cy * q.y;
    if (sp >= 0) out.v[static_cast<std::size_t>(out.n++)] = p;
    if ((sp > 0 && sq < 0) || (sp < 0 && sq > 0)) {  // a proper crossing (a vertex on the line is kept once)
      double t = sp / (sp - sq);
      out.v[static_cast<std::size_t>(out.n++)] = {p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)};
    }
  }
  return out;
}

// A segment region; `ok` false when empty.
struct Seg {
  Point2 a, b;
  bool ok = true;
};
Seg clip(const Seg& in, double c0, double cx, double cy) {
  if (!in.ok) return in;
  const double fa = c0 + cx * in.a.x + cy * in.a.y, fb = c0 + cx * in.b.x + cy * in.b.y;
  if (fa >= 0 && fb >= 0) return in;
  Seg out = in;
  if (fa < 0 && fb < 0) {
    out.ok = false;
    return out;
  }
  const double u = fa / (fa - fb);
  const Point2 m{in.a.x + u * (in.b.x - in.a.x), in.a.y + u * (in.b.y - in.a.y)};
  if (fa < 0) out.a = m;
  else out.b = m;
  out.ok = out.a.x != out.b.x || out.a.y != out.b.y;
  return out;
}
bool has_measure(const Poly& r) { return r.n >= 3 && std::abs(poly_area(r)) > 0; }
bool has_measure(const Seg& r) { return r.ok; }
void value_range(const Poly& r, double c0, double cx, double cy, double& lo, double& hi) {
  lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i < r.n; ++i) {
    const Point2& v = r.v[static_cast<std::size_t>(i)];
    const double f = c0 + cx * v.x + cy * v.y;
    lo = std::min(lo, f), hi = std::max(hi, f);
  }
}
void value_range(const Seg& r, double c0, double cx, double cy, double& lo, double& hi) {
  const double fa = c0 + cx * r.a.x + cy * r.a.y, fb = c0 + cx * r.b.x + cy * r.b.y;
  lo = std::min(fa, fb), hi = std::max(fa, fb);
}
struct Edge {
  Point2 a, b;
  int rail = 0;
  int profile = -1;  // 0-based wall profile, -1 vertical
  double reach_out = 0, reach_in = 0;
  double feature = 0;  // smallest wall feature the quadrature must resolve (a quarter of the profile's extent)
  // frame of the edge: unit direction (ux, uy) and length; along-edge coordinate u = ux x + uy y - cu in [0, len]
  // on the strip, normal coordinate s = ux y - uy x - nc (its sign tells the side of the edge's line)
  double ux = 0, uy = 0, len = 0, cu = 0, nc = 0;
  double xmin = 0, xmax = 0, ymin = 0, ymax = 0;
  // the reference's zone (WallCorners::Reference): s_out = out_sign s is the distance outside the rail's polygon; the
  // zone of the side over a lower surface is 0 <= s_out <= reach_out, u >= a_out s_out / reach_out and
  // u <= len + (b_out - len) s_out / reach_out (the lines from the edge's ends to the crossings of the neighbours'
  // offset lines, at u = a_out and u = b_out on the edge's own offset line); into the own rail likewise with
  // s_in = -s_out, reach_in, a_in, b_in
  double out_sign = 1;
  double a_out = 0, b_out = 0, a_in = 0, b_in = 0;
  bool step = true;  // the edge belongs to a step rail (WallVisibility::Reference applies only step rails' walls)
};

struct Trap {
  double xa, xb;    // slab
  double ba, bb;    // bottom y at xa, xb
  double ta, tb;    // top y at xa, xb
  int owner;        // rail index or -1
  std::uint32_t wbeg = 0, wend = 0;  // wall edge references
  double bottom(double x) const { return xb > xa ? ba + (x - xa) * (bb - ba) / (xb - xa) : ba; }
  double top(double x) const { return xb > xa ? ta + (x - xa) * (tb - ta) / (xb - xa) : ta; }
};

// The walls that can reach one small region (a triangle or a segment being integrated).
struct NearWalls {
  static constexpr int kCapacity = 24;
  std::uint32_t edge[kCapacity];
  int n = 0;
};

double segment_distance(const Edge& e, double x, double y) {
  const double dx = e.b.x - e.a.x, dy = e.b.y - e.a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((x - e.a.x) * dx + (y - e.a.y) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double px = e.a.x + t * dx - x, py = e.a.y + t * dy - y;
  return std::sqrt(px * px + py * py);
}

// Normal distance to the edge's line for points whose foot lies on the edge; infinity elsewhere (the wall of an
// edge covers only the strip beside it, so convex corners are not filled).
double strip_distance(const Edge& e, double x, double y) {
  const double dx = e.b.x - e.a.x, dy = e.b.y - e.a.y;
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? ((x - e.a.x) * dx + (y - e.a.y) * dy) / len2 : -1.0;
  if (t < 0.0 || t > 1.0) return std::numeric_limits<double>::infinity();
  const double px = e.a.x + t * dx - x, py = e.a.y + t * dy - y;
  return std::sqrt(px * px + py * py);
}

// Distance from c to a convex polygon (0 inside) or a segment.
double min_distance(const Poly& r, Point2 c) {
  bool inside = true;
  const double o = poly_area(r) > 0 ? 1.0 : -1.0;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < r.n; ++i) {
    const Point2 a = r.v[static_cast<std::size_t>(i)], b = r.v[static_cast<std::size_t>((i + 1) % r.n)];
    if (o * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)) < 0) inside = false;
    const double dx = b.x - a.x, dy = b.y - a.y, l2 = dx * dx + dy * dy;
    const double t = l2 > 0 ? std::clamp(((c.x - a.x) * dx + (c.y - a.y) * dy) / l2, 0.0, 1.0) : 0.0;
    best = std::min(best, std::hypot(a.x + t * dx - c.x, a.y + t * dy - c.y));
  }
  return inside ? 0.0 : best;
}
double min_distance(const Seg& r, Point2 c) {
  const double dx = r.b.x - r.a.x, dy = r.b.y - r.a.y, l2 = dx * dx + dy * dy;
  const double t = l2 > 0 ? std::clamp(((c.x - r.a.x) * dx + (c.y - r.a.y) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(r.a.x + t * dx - c.x, r.a.y + t * dy - c.y);
}

// The outward normals of the octagon circumscribing a circle (its sides at the radius from the centre; the factor
// keeps them a rounding error outside).
constexpr double kOctagon[8][2] = {{1, 0},
                                   {0.70710678118654752, 0.70710678118654752},
                                   {0, 1},
                                   {-0.70710678118654752, 0.70710678118654752},
                                   {-1, 0},
                                   {-0.70710678118654752, -0.70710678118654752},
                                   {0, -1},
                                   {0.70710678118654752, -0.70710678118654752}};
constexpr double kOctagonApothem = 1.0 + 1e-9;

// Thrown when rounded corners of two different vertices meet on one part (the exact rule then gives the region to
// the adaptive one: along a ray from one vertex the distance to another is not linear).
struct RadialOverlap {};

// Gauss-Legendre rules on [0, 1] with n = 6, 8 or 12 points (degree 2n - 1), for the angle and along segments in
// the polar rule.
struct GaussRule {
  int n = 0;
  double x[12]{}, w[12]{};
  explicit GaussRule(int points) : n(points) {
    for (int i = 0; i < n / 2; ++i) {
      double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
      auto legendre = [&](double& pn, double& dp) {  // P_n(z) and P_n'(z)
        double p0 = 1, p1 = z;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1, p1 = p2;
        }
        pn = p1, dp = n * (z * p1 - p0) / (z * z - 1);
      };
      double pn = 0, dp = 0;
      for (int it = 0; it < 100; ++it) {
        legendre(pn, dp);
        const double dz = pn / dp;
        z -= dz;
        if (std::abs(dz) < 1e-17) break;
      }
      legendre(pn, dp);
      const double wt = 1.0 / ((1 - z * z) * dp * dp);  // weight on [-1, 1] is 2 / ((1 - z^2) P'^2), halved for [0, 1]
      x[i] = 0.5 * (1 - z), x[n - 1 - i] = 0.5 * (1 + z);
      w[i] = w[n - 1 - i] = wt;
    }
  }
};
const GaussRule& gauss_rule(int n) {
  static const GaussRule r6(6), r8(8), r12(12);
  return n <= 6 ? r6 : n <= 8 ? r8 : r12;
}
// The fewest points (6, 8 or 12) for an angular interval of length len whose integrand is, but for the lines that
// bound the rays (poles at distance `pole` from the interval), a trigonometric polynomial of degree <= 8 (x^i y^j
// g^k, i + j + k <= 3, with crown, camber and twist quadratic): Gauss-Legendre's error for an entire function,
// (8 len / 2)^(2n) / (2n)!, and for a pole at relative distance a = 1 + 2 pole / len, (a + sqrt(a^2 - 1))^(-2n),
// both below 1e-16.
int angular_points(double len, double pole) {
  const double a = 1 + 2 * pole / len, rho = a + std::sqrt(std::max(0.0, a * a - 1));
  for (int n : {6, 8}) {
    double fact = 1;
    for (int k = 2; k <= 2 * n; ++k) fact *= k;
    if (std::pow(4 * len, 2 * n) / fact < 1e-16 && std::pow(rho, -2 * n) < 1e-16) return n;
  }
  return 12;
}

// Accumulators receive quadrature points (x, y, g, weight).
struct CellAcc {
  double xc, yc, ia, ib;
  std::array<double, 20> s{};
  void operator()(double x, double y, double g, double w) {
    double xi = (x - xc) * ia, eta = (y - yc) * ib;
    double px[4] = {1, xi, xi * xi, xi * xi * xi}, py[4] = {1, eta, eta * eta, eta * eta * eta},
           pg[4] = {1, g, g * g, g * g * g};
    const auto& idx = moment_index().cell;
    for (int i = 0; i <= 3; ++i)
      for (int j = 0; i + j <= 3; ++j) {
        double wij = w * px[i] * py[j];
        for (int k = 0; i + j + k <= 3; ++k) s[static_cast<std::size_t>(idx[i][j][k])] += wij * pg[k];
      }
  }
};
struct FaceAcc {
  double tc, ia;
  bool along_x;
  std::array<double, 10> s{};
  void operator()(double x, double y, double g, double w) {
    double tau = ((along_x ? x : y) - tc) * ia;
    double pt[4] = {1, tau, tau * tau, tau * tau * tau}, pg[4] = {1, g, g * g, g * g * g};
    const auto& idx = moment_index().face;
    for (int i = 0; i <= 3; ++i)
      for (int k = 0; i + k <= 3; ++k) s[static_cast<std::size_t>(idx[i][k])] += w * pt[i] * pg[k];
  }
};
struct FuncAcc {
  const std::function<double(double, double, double)>* f;
  double sum = 0;
  void operator()(double x, double y, double g, double w) { sum += w * (*f)(x, y, g); }
};

}  // namespace

// ---------------------------------------------------------------------------------------------------------------
struct SurfaceModel::Impl {
  SliderGeometry g;
  SurfaceParams p;
  std::vector<std::array<double, 3>> planes;
  std::vector<Edge> edges;
  std::vector<double> breaks;
  std::vector<std::uint32_t> slab_begin;
  std::vector<Trap> traps;
  std::vector<std::uint32_t> wall_refs;
  double gscale = 1e-9;
  double tan_taper = 0.0;
  double xt = 0.0;

  void build();
  std::size_t slab_count() const { return breaks.size() - 1; }
  std::size_t slab_of(double x) const {
    auto it = std::upper_bound(breaks.begin(), breaks.end(), x);
    std::ptrdiff_t s = (it - breaks.begin()) - 1;
    return static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(s, 0, static_cast<std::ptrdiff_t>(slab_count()) - 1));
  }
  const Trap& trap_at(std::size_t s, double x, double y) const {
    // first trap whose top at x lies above y (the last one if none does)
    std::uint32_t a = slab_begin[s], b = slab_begin[s + 1] - 1;
    while (a < b) {
      std::uint32_t m = a + (b - a) / 2;
      if (traps[m].top(x) > y) b = m;
      else a = m + 1;
    }
    return traps[a];
  }
  std::array<double, 3> plane_of(int owner) const {
    return owner < 0 ? std::array<double, 3>{g.base_recess, 0.0, 0.0} : planes[static_cast<std::size_t>(owner)];
  }
  // The argument of wall e's profile at (x, y): the distance to the edge (>= 0 over a lower surface, negated into
  // the own rail), by the corner rule in force; NaN where the wall's zone does not reach (x, y).
  double wall_arg(const Edge& e, bool own, double x, double y) const {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    double d;
    if (p.wall_corners == WallCorners::Round) {
      d = segment_distance(e, x, y);
    } else if (p.wall_corners == WallCorners::Strip) {
      d = strip_distance(e, x, y);
      if (!std::isfinite(d)) return nan;
    } else {
      const double r = own ? e.reach_in : e.reach_out;
      if (!(e.len > 0) || !(r > 0)) return nan;
      const double sg = own ? -e.out_sign : e.out_sign;
      const double u = e.ux * x + e.uy * y - e.cu, so = sg * (e.ux * y - e.uy * x - e.nc);
      const double ap = own ? e.a_in : e.a_out, bp = own ? e.b_in : e.b_out;
      if (so < 0 || so > r || u - ap * so / r < 0 || e.len + (bp - e.len) * so / r - u < 0) return nan;
      d = u < 0 ? std::hypot(x - e.a.x, y - e.a.y) : u > e.len ? std::hypot(x - e.b.x, y - e.b.y) : so;
    }
    return own ? -d : d;
  }
  // Recess at (x, y) in trap t, with the walls of the list (edge indices) applied.
  template <class EdgeList>
  double z_with(const Trap& t, const EdgeList& list, int count, double x, double y) const {
    auto pl = plane_of(t.owner);
    double z = pl[0] + pl[1] * x + pl[2] * y;
    for (int r = 0; r < count; ++r) {  // walls cutting into the visible rail
      const Edge& e = edges[list[r]];
      if (e.rail != t.owner) continue;
      const WallProfile& w = g.wall_profiles[static_cast<std::size_t>(e.profile)];
      const double d = wall_arg(e, true, x, y);
      if (d >= w.first_distance()) z = std::max(z, w.at(d));
    }
    for (int r = 0; r < count; ++r) {  // walls of other rails standing on this surface
      const Edge& e = edges[list[r]];
      if (e.rail == t.owner) continue;
      const WallProfile& w = g.wall_profiles[static_cast<std::size_t>(e.profile)];
      const double d = wall_arg(e, false, x, y);
      if (d <= w.last_distance()) z = std::min(z, w.at(d));
    }
    if (tan_taper > 0 && x < xt) z = std::max(z, (xt - x) * tan_taper);
    return z;
  }
  double z_point(const Trap& t, double x, double y) const {
    return z_with(t, wall_refs.data() + t.wbeg, static_cast<int>(t.wend - t.wbeg), x, y);
  }
  double z_near(const Trap& t, const NearWalls& nw, double x, double y) const { return z_with(t, nw.edge, nw.n, x, y); }

  // Integrate over a convex polygon on which z is the plane zc0 + zcx x + zcy y: a fan of triangles, each with
  // the 12-point rule (exact for the moments).
  template <class Acc>
  void integrate_flat(const Poly& poly, double zc0, double zcx, double zcy, Acc& acc) const {
    const auto& R = flat_rule();
    const Point2 A = poly.v[0];
    for (int i = 1; i + 1 < poly.n; ++i) {
      const Point2 B = poly.v[static_cast<std::size_t>(i)], C = poly.v[static_cast<std::size_t>(i + 1)];
      const double area = 0.5 * std::abs((B.x - A.x) * (C.y - A.y) - (C.x - A.x) * (B.y - A.y));
      if (area <= 0) continue;
      for (int q = 0; q < 12; ++q) {
        const double x = R.l[q][0] * A.x + R.l[q][1] * B.x + R.l[q][2] * C.x;
        const double y = R.l[q][0] * A.y + R.l[q][1] * B.y + R.l[q][2] * C.y;
        acc(x, y, zc0 + zcx * x + zcy * y + g.profile_offset(x, y), area * R.w[q]);
      }
    }
  }

  // Integrate over the rectangle [x0, x1] x [y0, y1] on which z is a plane: 4 x 4 Gauss-Legendre, exact for the
  // moments (degree <= 7 in each variable).
  template <class Acc>
  void integrate_flat_rect(double x0, double x1, double y0, double y1, double zc0, double zcx, double zcy,
                           Acc& acc) const {
    const double area = (x1 - x0) * (y1 - y0);
    for (int a = 0; a < 4; ++a) {
      const double x = x0 + kGLx[a] * (x1 - x0);
      for (int b = 0; b < 4; ++b) {
        const double y = y0 + kGLx[b] * (y1 - y0);
        acc(x, y, zc0 + zcx * x + zcy * y + g.profile_offset(x, y), area * kGLw[a] * kGLw[b]);
      }
    }
  }

  struct TriEst {
    double x[7], y[7], gv[7];
    double i1 = 0, i3 = 0, area = 0;
  };
  void estimate(const Trap& t, const NearWalls& nw, Point2 A, Point2 B, Point2 C, TriEst& e) const {
    const auto& R = tri_rule();
    e.area = 0.5 * std::abs((B.x - A.x) * (C.y - A.y) - (C.x - A.x) * (B.y - A.y));
    e.i1 = e.i3 = 0;
    for (int q = 0; q < 7; ++q) {
      e.x[q] = R.l[q][0] * A.x + R.l[q][1] * B.x + R.l[q][2] * C.x;
      e.y[q] = R.l[q][0] * A.y + R.l[q][1] * B.y + R.l[q][2] * C.y;
      e.gv[q] = z_list(t, nw, e.x[q], e.y[q]) + g.profile_offset(e.x[q], e.y[q]);
      e.i1 += R.w[q] * e.gv[q];
      e.i3 += R.w[q] * e.gv[q] * e.gv[q] * e.gv[q];
    }
    e.i1 *= e.area, e.i3 *= e.area;
  }
  template <class Acc>
  void adapt(const Trap& t, const NearWalls& nw, Point2 A, Point2 B, Point2 C, const TriEst& parent, int depth,
             Acc& acc) const {
    const Point2 ab{0.5 * (A.x + B.x), 0.5 * (A.y + B.y)}, bc{0.5 * (B.x + C.x), 0.5 * (B.y + C.y)},
        ca{0.5 * (C.x + A.x), 0.5 * (C.y + A.y)};
    const Point2 tri[4][3] = {{A, ab, ca}, {ab, B, bc}, {ca, bc, C}, {ab, bc, ca}};
    TriEst kids[4];
    double s1 = 0, s3 = 0;
    for (int c = 0; c < 4; ++c) {
      estimate(t, nw, tri[c][0], tri[c][1], tri[c][2], kids[c]);
      s1 += kids[c].i1, s3 += kids[c].i3;
    }
    const double tol = p.wall_tolerance * parent.area;
    const bool ok = std::abs(s1 - parent.i1) <= tol * gscale &&
                    std::abs(s3 - parent.i3) <= tol * gscale * gscale * gscale;
    if (ok || depth >= p.wall_max_depth) {
      const auto& R = tri_rule();
      for (const auto& k : kids)
        for (int q = 0; q < 7; ++q) acc(k.x[q], k.y[q], k.gv[q], R.w[q] * k.area);
      return;
    }
    for (int c = 0; c < 4; ++c) adapt(t, nw, tri[c][0], tri[c][1], tri[c][2], kids[c], depth + 1, acc);
  }

  // Collects the walls of trap t that reach the disc of radius rad around (cx, cy), and returns the smallest
  // feature size among them (infinity if none reaches). If more walls reach than the list holds, the list is
  // left empty with n = -1 and the caller falls back to all walls of the trap.
  double walls_near(const Trap& t, double cx, double cy, double rad, NearWalls& nw) const {
    double need = std::numeric_limits<double>::infinity();
    nw.n = 0;
    for (std::uint32_t r = t.wbeg; r < t.wend; ++r) {
      const Edge& e = edges[wall_refs[r]];
      const double reach = e.rail == t.owner ? e.reach_in : e.reach_out;
      if (segment_distance(e, cx, cy) <= reach + rad) {
        need = std::min(need, e.feature);
        if (nw.n >= 0 && nw.n < NearWalls::kCapacity) nw.edge[nw.n++] = wall_refs[r];
        else nw.n = -1;
      }
    }
    return need;
  }
  double z_list(const Trap& t, const NearWalls& nw, double x, double y) const {
    return nw.n >= 0 ? z_near(t, nw, x, y) : z_point(t, x, y);
  }

  // Exact integration of the walls. Under the strip rule an edge's wall shapes the surface only on its zone: the
  // strip of points whose foot lies on the edge, within the profile's reach of the edge's line (reach_in into the
  // wall's own rail, reach_out over a lower surface); under the reference's rule the zone is its quadrilateral
  // (integrate_zone), under the round rule the strip and the half discs beyond the edge's ends. On the part of a region inside a zone and on one side of the edge's line
  // the profile's argument is linear (d = k s, the normal distance, negative into the own rail), and on each of the
  // profile's linear pieces the wall is a plane. So every wall reduces, region part by region part, to a plane or
  // to nothing, and the surface to z = min(max(rail, own walls...), other walls...) (then max with the taper): a
  // composition of planes, split along their crossings into parts with one plane each, integrated by the flat
  // rules exactly. No adaptive subdivision, and the thin wedges the strip rule leaves unfilled at convex corners
  // are integrated as they are (an adaptive rule can step over them).
  bool exact_here() const { return p.exact_walls; }
  struct PlaneZ {
    double c0, cx, cy;
  };
  template <class Acc>
  void integrate_plane(const Poly& r, const PlaneZ& z, Acc& acc) const {
    integrate_flat(r, z.c0, z.cx, z.cy, acc);
  }
  template <class Acc>
  void integrate_plane(const Seg& r, const PlaneZ& z, Acc& acc) const {
    const double l = std::hypot(r.b.x - r.a.x, r.b.y - r.a.y);
    for (int q = 0; q < 4; ++q) {
      const double x = r.a.x + kGLx[q] * (r.b.x - r.a.x), y = r.a.y + kGLx[q] * (r.b.y - r.a.y);
      acc(x, y, z.c0 + z.cx * x + z.cy * y + g.profile_offset(x, y), kGLw[q] * l);
    }
  }
  // A wall whose profile runs in the distance to a vertex on a region part (a rounded corner).
  struct Radial {
    Point2 c;     // the vertex
    int profile;  // 0-based wall profile
    bool own;     // into the own rail (argument minus the distance, taken by max), else over a lower surface (min)
  };
  // The planes of one region part: the walls over the own rail (taken by max) and over a lower surface (by min),
  // and the radial walls.
  struct PlaneStack {
    static constexpr int kCapacity = 64;  // walls per region (a longer list takes the adaptive rule)
    static constexpr int kRadial = 8;
    PlaneZ up[kCapacity], down[kCapacity];
    Radial rad[kRadial];
  };
  struct Counts {
    int nu = 0, nd = 0, nr = 0;  // planes taken by max, by min, radial walls
  };
  // z = max(min(max(cur, up[0..nu)), down[0..nd)), taper) on the region, split where the planes cross; stage
  // counts the planes applied so far (the ups, then the downs, then the taper plane if there is one).
  template <class Region, class Acc>
  void integrate_composed(const Region& r, const PlaneZ& cur, const PlaneZ* up, int nu, const PlaneZ* down, int nd,
                          bool taper, int stage, Acc& acc) const {
    if (!has_measure(r)) return;
    if (stage >= nu + nd + (taper ? 1 : 0)) return integrate_plane(r, cur, acc);
    const PlaneZ tp{xt * tan_taper, -tan_taper, 0.0};
    const PlaneZ& other = stage < nu ? up[stage] : stage < nu + nd ? down[stage - nu] : tp;
    const bool take_above = stage < nu || stage >= nu + nd;  // max for the ups and the taper, min for the downs
    const double d0 = other.c0 - cur.c0, dx = other.cx - cur.cx, dy = other.cy - cur.cy;  // other - cur
    double lo, hi;
    value_range(r, d0, dx, dy, lo, hi);
    const PlaneZ& where_above = take_above ? other : cur;  // the plane that z follows where other >= cur
    const PlaneZ& where_below = take_above ? cur : other;
    if (lo >= 0) return integrate_composed(r, where_above, up, nu, down, nd, taper, stage + 1, acc);
    if (hi <= 0) return integrate_composed(r, where_below, up, nu, down, nd, taper, stage + 1, acc);
    integrate_composed(clip(r, d0, dx, dy), where_above, up, nu, down, nd, taper, stage + 1, acc);
    integrate_composed(clip(r, -d0, -dx, -dy), where_below, up, nu, down, nd, taper, stage + 1, acc);
  }
  // The region on trap t's rail (its plane, max with the taper in the taper's slabs) with the wall planes given
  // (none for a region no wall reaches: the flat pieces and segments of the adaptive rule too).
  template <class Region, class Acc>
  void integrate_on_rail(const Region& r, const Trap& t, const PlaneZ* up, int nu, const PlaneZ* down, int nd,
                         Acc& acc) const {
    const auto pl = plane_of(t.owner);
    const bool taper = tan_taper > 0 && t.xb <= xt * (1 + 1e-12);
    integrate_composed(r, PlaneZ{pl[0], pl[1], pl[2]}, up, nu, down, nd, taper, 0, acc);
  }
  // Reduces the walls list[k..n) one by one on the region (dropping a wall where its zone does not reach, cutting
  // the region at its zone's boundaries, its edge's line and its profile's points; a part where the profile runs
  // in the distance to a vertex takes it as a radial wall), then integrates the composition.
  template <class Region, class Acc>
  void integrate_walls(const Region& r, const Trap& t, const std::uint32_t* list, int n, int k, PlaneStack& st,
                       Counts c, Acc& acc) const {
    if (!has_measure(r)) return;
    if (k == n) {
      if (c.nr > 0) return integrate_polar(r, t, st, c, acc);
      return integrate_on_rail(r, t, st.up, c.nu, st.down, c.nd, acc);
    }
    const Edge& e = edges[list[k]];
    const double reach = e.rail == t.owner ? e.reach_in : e.reach_out;
    auto next = [&](const Region& part) { integrate_walls(part, t, list, n, k + 1, st, c, acc); };
    if (!(e.len > 0) || !(reach > 0)) return next(r);
    if (p.wall_corners == WallCorners::Reference) return integrate_zone(r, t, list, n, k, st, c, acc);
    const bool round = p.wall_corners == WallCorners::Round;
    double ulo, uhi, slo, shi;  // u = ux x + uy y - cu, s = ux y - uy x - nc over the region
    value_range(r, -e.cu, e.ux, e.uy, ulo, uhi);
    value_range(r, -e.nc, -e.uy, e.ux, slo, shi);
    // the zone is not here (its boundary counts as inside, as in z_with: a face may lie on it)
    if (slo > reach || shi < -reach || (!round && (uhi < 0 || ulo > e.len))) return next(r);
    Region in = r;
    // past the strip's ends: nothing (Strip), or the distance to the vertex (Round)
    auto end = [&](const Region& part, Point2 v) {
      if (round) integrate_cap(part, t, list, n, k, v, st, c, acc);
      else next(part);
    };
    if (ulo < 0) end(clip(r, e.cu, -e.ux, -e.uy), e.a), in = clip(in, -e.cu, e.ux, e.uy);
    if (uhi > e.len) end(clip(r, -e.cu - e.len, e.ux, e.uy), e.b), in = clip(in, e.cu + e.len, -e.ux, -e.uy);
    if (slo < 0 && shi > 0) {  // both sides of the edge's line
      integrate_wall_side(clip(in, -e.nc, -e.uy, e.ux), t, list, n, k, 1.0, st, c, acc);
      integrate_wall_side(clip(in, e.nc, e.uy, -e.ux), t, list, n, k, -1.0, st, c, acc);
      return;
    }
    integrate_wall_side(in, t, list, n, k, shi > 0 ? 1.0 : -1.0, st, c, acc);
  }
  // The reference's zone of wall list[k] (WallCorners::Reference): the quadrilateral between the edge, its offset
  // line at the reach and the lines from the edge's ends to the crossings of the neighbours' offset lines, on the
  // side of the lower surface (or into the own rail). Outside it the wall does nothing; inside, beside the edge, the
  // profile runs in the normal distance, beyond the edge's ends in the distance to the vertex.
  template <class Region, class Acc>
  void integrate_zone(const Region& r, const Trap& t, const std::uint32_t* list, int n, int k, PlaneStack& st,
                      Counts c, Acc& acc) const {
    const Edge& e = edges[list[k]];
    const bool own = e.rail == t.owner;
    const double reach = own ? e.reach_in : e.reach_out;
    auto next = [&](const Region& part) { integrate_walls(part, t, list, n, k + 1, st, c, acc); };
    const double sg = own ? -e.out_sign : e.out_sign;          // the zone's side: sg s >= 0
    const double s0 = -sg * e.nc, sx = -sg * e.uy, sy = sg * e.ux;  // sg s = s0 + sx x + sy y
    const double ka = (own ? e.a_in : e.a_out) / reach, kb = ((own ? e.b_in : e.b_out) - e.len) / reach;
    const double H[4][3] = {{s0, sx, sy},
                            {reach - s0, -sx, -sy},
                            {-e.cu - ka * s0, e.ux - ka * sx, e.uy - ka * sy},
                            {e.len + e.cu + kb * s0, kb * sx - e.ux, kb * sy - e.uy}};
    Region in = r;
    for (const auto& h : H) {  // the zone's boundary counts as inside, as in wall_arg
      double lo, hi;
      value_range(in, h[0], h[1], h[2], lo, hi);
      if (hi < 0) return next(in);
      if (lo < 0) {
        next(clip(in, -h[0], -h[1], -h[2]));
        in = clip(in, h[0], h[1], h[2]);
        if (!has_measure(in)) return;
      }
    }
    double ulo, uhi;
    value_range(in, -e.cu, e.ux, e.uy, ulo, uhi);
    if (ulo < 0) integrate_cap(clip(in, e.cu, -e.ux, -e.uy), t, list, n, k, e.a, st, c, acc), in = clip(in, -e.cu, e.ux, e.uy);
    if (uhi > e.len)
      integrate_cap(clip(in, -e.cu - e.len, e.ux, e.uy), t, list, n, k, e.b, st, c, acc),
          in = clip(in, e.cu + e.len, -e.ux, -e.uy);
    integrate_wall_side(in, t, list, n, k, sg, st, c, acc);
  }
  // A part beyond an end of wall list[k]'s edge, where its profile runs in the distance to the vertex v.
  template <class Region, class Acc>
  void integrate_cap(const Region& r, const Trap& t, const std::uint32_t* list, int n, int k, Point2 v, PlaneStack& st,
                     Counts c, Acc& acc) const {
    if (!has_measure(r)) return;
    const Edge& e = edges[list[k]];
    const bool own = e.rail == t.owner;
    const double reach = own ? e.reach_in : e.reach_out;
    auto next = [&](const Region& part) { integrate_walls(part, t, list, n, k + 1, st, c, acc); };
    if (min_distance(r, v) > reach) return next(r);
    // the profile applies within its reach of v only: the parts outside the octagon about that disc take the
    // plane rules (the polar rule's cost grows with the area it covers)
    Region in = r;
    for (int q = 0; q < 8; ++q) {
      const double nx = kOctagon[q][0], ny = kOctagon[q][1];
      const double h0 = reach * kOctagonApothem + nx * v.x + ny * v.y;  // h0 - n . X >= 0 inside
      double lo, hi;
      value_range(in, h0, -nx, -ny, lo, hi);
      if (hi < 0) return next(in);
      if (lo < 0) {
        next(clip(in, -h0, nx, ny));
        in = clip(in, h0, -nx, -ny);
        if (!has_measure(in)) return;
      }
    }
    if (c.nr >= PlaneStack::kRadial || (c.nr > 0 && !(st.rad[0].c == v))) throw RadialOverlap{};
    st.rad[c.nr] = {v, e.profile, own};
    Counts c2 = c;
    ++c2.nr;
    integrate_walls(in, t, list, n, k + 1, st, c2, acc);
  }
  // The region inside the strip of wall list[k], on the side sigma of its edge's line (+1: s >= 0): d = kd s.
  template <class Region, class Acc>
  void integrate_wall_side(const Region& r, const Trap& t, const std::uint32_t* list, int n, int k, double sigma,
                           PlaneStack& st, Counts c, Acc& acc) const {
    if (!has_measure(r)) return;
    const Edge& e = edges[list[k]];
    auto next = [&](const Region& part) { integrate_walls(part, t, list, n, k + 1, st, c, acc); };
    const bool own = e.rail == t.owner;
    const double kd = own ? -sigma : sigma;
    const double c0 = -kd * e.nc, cx = -kd * e.uy, cy = kd * e.ux;
    double dlo, dhi;
    value_range(r, c0, cx, cy, dlo, dhi);
    const WallProfile& w = g.wall_profiles[static_cast<std::size_t>(e.profile)];
    const auto& D = w.distance;
    const auto& R = w.recess;
    const int m = static_cast<int>(D.size());
    const double inf = std::numeric_limits<double>::infinity();
    for (int piece = -1; piece < m; ++piece) {  // -1: before the first point, m - 1: after the last
      const double lo = piece < 0 ? -inf : D[static_cast<std::size_t>(piece)];
      const double hi = piece + 1 < m ? D[static_cast<std::size_t>(piece + 1)] : inf;
      if (!(hi > lo)) continue;
      // a region at one distance (a face along the edge) takes the one piece holding it, as WallProfile::at does
      if (dlo == dhi ? !(lo <= dlo && dlo < hi) : (hi <= dlo || lo >= dhi)) continue;
      Region part = r;
      if (lo > dlo) part = clip(part, c0 - lo, cx, cy);
      if (hi < dhi) part = clip(part, hi - c0, -cx, -cy);
      if (!has_measure(part)) continue;
      // z_with: a wall shapes its own rail from its first distance on, a lower surface up to its last
      const bool active = own ? lo >= D.front() : hi <= D.back();
      if (!active) {
        next(part);
        continue;
      }
      double a = 0, b = 0;  // wall = a + b d on this piece
      if (piece < 0) {
        a = R.front();
      } else if (piece + 1 >= m) {
        a = R.back();
      } else {
        const auto q = static_cast<std::size_t>(piece);
        b = (R[q + 1] - R[q]) / (D[q + 1] - D[q]), a = R[q] - b * D[q];
      }
      const PlaneZ wp{a + b * c0, b * cx, b * cy};
      Counts c2 = c;
      if (own) st.up[c2.nu++] = wp;
      else st.down[c2.nd++] = wp;
      integrate_walls(part, t, list, n, k + 1, st, c2, acc);
    }
  }

  // ---- Rounded corners: polar coordinates about the vertex -------------------------------------------------------
  // Along a ray from the vertex, or along a segment as a function of the distance to it, every plane is linear in
  // the parameter and every radial wall is linear in the distance on each piece of its profile, so the surface is a
  // max / min of such functions, split exactly where two of them cross. The radial direction (and a segment's
  // pieces where the surface is a plane) is integrated by 4-point Gauss-Legendre, exact for the moments there; the
  // angle by 6- to 12-point Gauss-Legendre (angular_points) on sub-intervals split at the polygon's vertices, where its edges and the
  // crossing lines of two planes meet the profiles' circles and the circles where a radial wall meets a level
  // surface, and graded towards the poles of the lines that bound a ray (docs/geometry.md has the accuracy).
  struct Fn {  // a + b t + q rho(t): a function along a ray (t = rho, q = 0) or a segment
    double a, b, q;
    double at(double t, double rho) const { return a + b * t + q * rho; }
  };
  // Radial wall q at distance rho: false where it does not apply, else its piece as a + b rho.
  bool radial_piece(const Radial& q, double rho, double& a, double& b) const {
    const WallProfile& w = g.wall_profiles[static_cast<std::size_t>(q.profile)];
    const double d = q.own ? -rho : rho;
    if (q.own ? !(d >= w.first_distance()) : !(d <= w.last_distance())) return false;
    const auto& D = w.distance;
    const auto& R = w.recess;
    if (!(d > D.front())) return a = R.front(), b = 0, true;
    if (d >= D.back()) return a = R.back(), b = 0, true;
    const auto i = static_cast<std::size_t>(std::upper_bound(D.begin(), D.end(), d) - D.begin()) - 1;
    const double sl = (R[i + 1] - R[i]) / (D[i + 1] - D[i]);
    a = R[i] - sl * D[i], b = q.own ? -sl : sl;
    return true;
  }
  // The pieces of radial wall q in the distance rho >= 0 where it applies: [r0, r1] with value a + b rho.
  struct RadialPiece {
    double r0, r1, a, b;
  };
  void radial_pieces(const Radial& q, std::vector<RadialPiece>& out) const {
    out.clear();
    const WallProfile& w = g.wall_profiles[static_cast<std::size_t>(q.profile)];
    std::vector<double> cuts{0.0};
    for (double d : w.distance)
      if ((q.own ? -d : d) > 0) cuts.push_back(q.own ? -d : d);
    std::sort(cuts.begin(), cuts.end());
    cuts.push_back(std::numeric_limits<double>::infinity());
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      const double m = std::isfinite(cuts[k + 1]) ? 0.5 * (cuts[k] + cuts[k + 1]) : cuts[k] + 1.0;
      double a, b;
      if (cuts[k + 1] > cuts[k] && radial_piece(q, m, a, b)) out.push_back({cuts[k], cuts[k + 1], a, b});
    }
  }
  // The distances where the surface's pieces change along every ray: the profiles' points, and where a radial wall
  // meets a level surface (the rail or a flat wall piece) or another radial wall.
  void polar_radii(const Trap& t, const PlaneStack& st, Counts c, std::vector<double>& radii) const {
    radii.clear();
    std::vector<double> levels;
    const auto pl = plane_of(t.owner);
    if (pl[1] == 0 && pl[2] == 0) levels.push_back(pl[0]);
    for (int i = 0; i < c.nu; ++i)
      if (st.up[i].cx == 0 && st.up[i].cy == 0) levels.push_back(st.up[i].c0);
    for (int i = 0; i < c.nd; ++i)
      if (st.down[i].cx == 0 && st.down[i].cy == 0) levels.push_back(st.down[i].c0);
    for (int i = 0; i < c.nr; ++i) {
      const WallProfile& w = g.wall_profiles[static_cast<std::size_t>(st.rad[i].profile)];
      const double sgn = st.rad[i].own ? -1.0 : 1.0;
      for (std::size_t j = 0; j < w.distance.size(); ++j) {
        if (sgn * w.distance[j] > 0) radii.push_back(sgn * w.distance[j]);
        if (j + 1 < w.distance.size() && w.recess[j + 1] != w.recess[j])
          for (double z : levels) {  // the crossing with a level z on this piece
            const double u = (z - w.recess[j]) / (w.recess[j + 1] - w.recess[j]);
            if (u > 0 && u < 1) {
              const double rho = sgn * (w.distance[j] + u * (w.distance[j + 1] - w.distance[j]));
              if (rho > 0) radii.push_back(rho);
            }
          }
      }
    }
    if (c.nr > 1) {  // two radial walls about the same vertex cross on a circle
      std::vector<RadialPiece> pi, pj;
      for (int i = 0; i < c.nr; ++i)
        for (int j = i + 1; j < c.nr; ++j) {
          radial_pieces(st.rad[i], pi), radial_pieces(st.rad[j], pj);
          for (const auto& u : pi)
            for (const auto& v : pj)
              if (u.b != v.b) {
                const double rho = (v.a - u.a) / (u.b - v.b);
                if (rho > std::max(u.r0, v.r0) && rho < std::min(u.r1, v.r1)) radii.push_back(rho);
              }
        }
    }
  }
  // The planes of the part (the rail, the flat walls, the taper), for the crossings of two of them.
  int polar_planes(const Trap& t, const PlaneStack& st, Counts c, PlaneZ* out) const {
    const auto pl = plane_of(t.owner);
    int m = 0;
    out[m++] = {pl[0], pl[1], pl[2]};
    for (int i = 0; i < c.nu; ++i) out[m++] = st.up[i];
    for (int i = 0; i < c.nd; ++i) out[m++] = st.down[i];
    if (tan_taper > 0 && t.xb <= xt * (1 + 1e-12)) out[m++] = {xt * tan_taper, -tan_taper, 0.0};
    return m;
  }
  // Integrates the surface along the ray C + rho dir, rho in [r0, r1], with weight wt per unit of rho dA / drho.
  template <class Acc>
  void integrate_ray(Point2 C, Point2 dir, double r0, double r1, double wt, const Trap& t, const PlaneStack& st,
                     Counts c, Acc& acc) const {
    thread_local std::vector<double> br, cr;
    thread_local std::vector<Fn> ups, downs;
    br.assign({r0, r1});
    for (int i = 0; i < c.nr; ++i) {
      const WallProfile& w = g.wall_profiles[static_cast<std::size_t>(st.rad[i].profile)];
      for (double d : w.distance) {
        const double rho = st.rad[i].own ? -d : d;
        if (rho > r0 && rho < r1) br.push_back(rho);
      }
    }
    std::sort(br.begin(), br.end());
    auto along = [&](const PlaneZ& z) { return Fn{z.c0 + z.cx * C.x + z.cy * C.y, z.cx * dir.x + z.cy * dir.y, 0.0}; };
    const auto pl = plane_of(t.owner);
    const Fn cur = along({pl[0], pl[1], pl[2]});
    const bool taper = tan_taper > 0 && t.xb <= xt * (1 + 1e-12);
    const Fn tp = along({xt * tan_taper, -tan_taper, 0.0});
    for (std::size_t s = 0; s + 1 < br.size(); ++s) {
      const double a0 = br[s], a1 = br[s + 1];
      if (!(a1 > a0)) continue;
      const double mid = 0.5 * (a0 + a1);
      ups.clear(), downs.clear();
      for (int i = 0; i < c.nu; ++i) ups.push_back(along(st.up[i]));
      for (int i = 0; i < c.nd; ++i) downs.push_back(along(st.down[i]));
      for (int i = 0; i < c.nr; ++i) {
        double a, b;
        if (radial_piece(st.rad[i], mid, a, b)) (st.rad[i].own ? ups : downs).push_back({a, b, 0.0});
      }
      // crossings of any two of the lines
      cr.assign({a0, a1});
      auto cross = [&](const Fn& f, const Fn& h) {
        if (f.b != h.b) {
          const double x = (h.a - f.a) / (f.b - h.b);
          if (x > a0 && x < a1) cr.push_back(x);
        }
      };
      for (std::size_t i = 0; i < ups.size(); ++i) {
        cross(cur, ups[i]);
        for (std::size_t j = i + 1; j < ups.size(); ++j) cross(ups[i], ups[j]);
        for (const Fn& d : downs) cross(ups[i], d);
        if (taper) cross(ups[i], tp);
      }
      for (std::size_t i = 0; i < downs.size(); ++i) {
        cross(cur, downs[i]);
        for (std::size_t j = i + 1; j < downs.size(); ++j) cross(downs[i], downs[j]);
        if (taper) cross(downs[i], tp);
      }
      if (taper) cross(cur, tp);
      std::sort(cr.begin(), cr.end());
      for (std::size_t q = 0; q + 1 < cr.size(); ++q) {
        const double b0 = cr[q], b1 = cr[q + 1];
        if (!(b1 > b0)) continue;
        const double m = 0.5 * (b0 + b1);
        Fn z = cur;
        for (const Fn& f : ups)
          if (f.at(m, 0) > z.at(m, 0)) z = f;
        for (const Fn& f : downs)
          if (f.at(m, 0) < z.at(m, 0)) z = f;
        if (taper && tp.at(m, 0) > z.at(m, 0)) z = tp;
        for (int gq = 0; gq < 4; ++gq) {
          const double rho = b0 + kGLx[gq] * (b1 - b0);
          const double x = C.x + rho * dir.x, y = C.y + rho * dir.y;
          acc(x, y, z.at(rho, 0) + g.profile_offset(x, y), wt * kGLw[gq] * (b1 - b0) * rho);
        }
      }
    }
  }
  // The polygon in polar coordinates about the radial walls' vertex.
  template <class Acc>
  void integrate_polar(const Poly& r0, const Trap& t, const PlaneStack& st, Counts c, Acc& acc) const {
    const Point2 C = st.rad[0].c;
    // without the near-repeated vertices clipping leaves (an edge of length ~1e-20 m has no direction to cut rays by)
    Poly r;
    double extent = 0;
    for (int i = 0; i < r0.n; ++i)
      extent = std::max(extent, std::hypot(r0.v[static_cast<std::size_t>(i)].x - r0.v[0].x,
                                           r0.v[static_cast<std::size_t>(i)].y - r0.v[0].y));
    for (int i = 0; i < r0.n; ++i) {
      const Point2 v = r0.v[static_cast<std::size_t>(i)];
      const Point2 w = r.n > 0 ? r.v[static_cast<std::size_t>(r.n - 1)] : r0.v[static_cast<std::size_t>(r0.n - 1)];
      if (std::hypot(v.x - w.x, v.y - w.y) > 1e-9 * extent) r.v[static_cast<std::size_t>(r.n++)] = v;
    }
    if (r.n < 3) return;
    const double o = poly_area(r) > 0 ? 1.0 : -1.0;
    double scale = 0;
    Point2 G{0, 0};
    for (int i = 0; i < r.n; ++i) {
      const Point2 v = r.v[static_cast<std::size_t>(i)];
      G.x += v.x / r.n, G.y += v.y / r.n;
      scale = std::max(scale, std::hypot(v.x - C.x, v.y - C.y));
    }
    const double tiny = 1e-12 * scale;
    bool strictly_inside = true;
    for (int i = 0; i < r.n; ++i) {
      const Point2 a = r.v[static_cast<std::size_t>(i)], b = r.v[static_cast<std::size_t>((i + 1) % r.n)];
      const double l = std::hypot(b.x - a.x, b.y - a.y);
      if (!(o * ((b.x - a.x) * (C.y - a.y) - (b.y - a.y) * (C.x - a.x)) > tiny * l)) strictly_inside = false;
    }
    if (strictly_inside) {  // (not met: a cap has its vertex on its boundary) split through the vertex
      integrate_polar(clip(r, -C.x, 1.0, 0.0), t, st, c, acc);
      integrate_polar(clip(r, C.x, -1.0, 0.0), t, st, c, acc);
      return;
    }
    double gx = G.x - C.x, gy = G.y - C.y;
    const double gl = std::hypot(gx, gy);
    if (!(gl > tiny)) return;
    gx /= gl, gy /= gl;
    auto angle = [&](double x, double y) {
      const double dx = x - C.x, dy = y - C.y;
      return std::atan2(gx * dy - gy * dx, gx * dx + gy * dy);
    };
    thread_local std::vector<double> th, radii, poles;
    th.clear(), poles.clear();
    double tmin = std::numbers::pi, tmax = -std::numbers::pi;
    for (int i = 0; i < r.n; ++i) {
      const Point2 v = r.v[static_cast<std::size_t>(i)];
      if (std::hypot(v.x - C.x, v.y - C.y) <= tiny) continue;
      const double a = angle(v.x, v.y);
      th.push_back(a), tmin = std::min(tmin, a), tmax = std::max(tmax, a);
    }
    if (!(tmax > tmin)) return;
    polar_radii(t, st, c, radii);
    // a line f0 + fx x + fy y = 0: its crossings with the circles, and its poles (foot angle +- pi / 2)
    auto line_marks = [&](double f0, double fx, double fy) {
      const double fl = std::hypot(fx, fy);
      if (!(fl > 0)) return;
      const double dist = (f0 + fx * C.x + fy * C.y) / fl;  // signed distance of C; the foot is C - dist n
      const double nx = fx / fl, ny = fy / fl;
      if (std::abs(dist) <= tiny) return;
      const double fa = angle(C.x - dist * nx, C.y - dist * ny);
      poles.push_back(fa + 0.5 * std::numbers::pi), poles.push_back(fa - 0.5 * std::numbers::pi);
      for (double R : radii)
        if (R > std::abs(dist)) {
          const double h = std::sqrt(R * R - dist * dist);
          th.push_back(angle(C.x - dist * nx - h * ny, C.y - dist * ny + h * nx));
          th.push_back(angle(C.x - dist * nx + h * ny, C.y - dist * ny - h * nx));
        }
    };
    for (int i = 0; i < r.n; ++i) {  // the polygon's edges: their circle crossings (within the edge) and poles
      const Point2 a = r.v[static_cast<std::size_t>(i)], b = r.v[static_cast<std::size_t>((i + 1) % r.n)];
      line_marks(a.x * b.y - b.x * a.y, a.y - b.y, b.x - a.x);
    }
    PlaneZ pz[PlaneStack::kCapacity * 2 + 2];
    const int np = polar_planes(t, st, c, pz);
    for (int i = 0; i < np; ++i)  // the crossing lines of two planes: where they meet the polygon and the circles
      for (int j = i + 1; j < np; ++j) {
        const double f0 = pz[i].c0 - pz[j].c0, fx = pz[i].cx - pz[j].cx, fy = pz[i].cy - pz[j].cy;
        if (fx == 0 && fy == 0) continue;
        line_marks(f0, fx, fy);
        for (int k = 0; k < r.n; ++k) {
          const Point2 a = r.v[static_cast<std::size_t>(k)], b = r.v[static_cast<std::size_t>((k + 1) % r.n)];
          const double va = f0 + fx * a.x + fy * a.y, vb = f0 + fx * b.x + fy * b.y;
          if ((va < 0) != (vb < 0)) {
            const double u = va / (va - vb);
            th.push_back(angle(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)));
          }
        }
      }
    // where a radial wall meets a sloped plane (the rail, a flat wall piece, the taper): a conic, or a line where the
    // wall is level; its crossings with the polygon's edges and with the circles at the ends of the wall's piece
    thread_local std::vector<RadialPiece> pieces;
    for (int i = 0; i < c.nr; ++i) {
      radial_pieces(st.rad[i], pieces);
      for (int j = 0; j < np; ++j) {
        const PlaneZ& P = pz[j];
        if (P.cx == 0 && P.cy == 0) continue;  // level: circles (polar_radii)
        for (const auto& pc : pieces) {
          if (pc.b == 0) {  // the line P(X) = a
            line_marks(P.c0 - pc.a, P.cx, P.cy);
            for (int k = 0; k < r.n; ++k) {
              const Point2 a = r.v[static_cast<std::size_t>(k)], b = r.v[static_cast<std::size_t>((k + 1) % r.n)];
              const double va = P.c0 - pc.a + P.cx * a.x + P.cy * a.y, vb = P.c0 - pc.a + P.cx * b.x + P.cy * b.y;
              if ((va < 0) != (vb < 0)) {
                const double u = va / (va - vb);
                th.push_back(angle(a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)));
              }
            }
            continue;
          }
          for (int k = 0; k < r.n; ++k) {  // along the edge: b rho(u) = P(u) - a, squared
            const Point2 a = r.v[static_cast<std::size_t>(k)], b = r.v[static_cast<std::size_t>((k + 1) % r.n)];
            const double lx = b.x - a.x, ly = b.y - a.y, l2 = lx * lx + ly * ly;
            if (!(l2 > 0)) continue;
            const double px = a.x - C.x, py = a.y - C.y;  // rho^2 = l2 u^2 + 2 (p . l) u + |p|^2
            const double e0 = P.c0 + P.cx * a.x + P.cy * a.y - pc.a, e1 = P.cx * lx + P.cy * ly;
            const double A = pc.b * pc.b * l2 - e1 * e1, B = 2 * pc.b * pc.b * (px * lx + py * ly) - 2 * e0 * e1,
                         Cq = pc.b * pc.b * (px * px + py * py) - e0 * e0;
            double roots[2];
            int nr = 0;
            if (A == 0) {
              if (B != 0) roots[nr++] = -Cq / B;
            } else if (const double disc = B * B - 4 * A * Cq; disc >= 0) {
              roots[nr++] = (-B - std::sqrt(disc)) / (2 * A), roots[nr++] = (-B + std::sqrt(disc)) / (2 * A);
            }
            for (int q = 0; q < nr; ++q)
              if (roots[q] > 0 && roots[q] < 1) th.push_back(angle(a.x + roots[q] * lx, a.y + roots[q] * ly));
          }
          for (double R : {pc.r0, pc.r1}) {  // the line P(X) = a + b R on the circle rho = R
            if (!(R > 0) || !std::isfinite(R)) continue;
            const double f0 = P.c0 - pc.a - pc.b * R, fl = std::hypot(P.cx, P.cy);
            const double dist = (f0 + P.cx * C.x + P.cy * C.y) / fl, nx = P.cx / fl, ny = P.cy / fl;
            if (std::abs(dist) >= R) continue;
            const double h = std::sqrt(R * R - dist * dist);
            th.push_back(angle(C.x - dist * nx - h * ny, C.y - dist * ny + h * nx));
            th.push_back(angle(C.x - dist * nx + h * ny, C.y - dist * ny - h * nx));
          }
        }
      }
    }
    std::sort(th.begin(), th.end());
    // half-planes of the polygon along a ray: h0 + rho h1 >= 0
    auto ray = [&](double theta, double w) {
      const double cs = std::cos(theta), sn = std::sin(theta);
      const Point2 dir{gx * cs - gy * sn, gy * cs + gx * sn};
      double lo = 0, hi = std::numeric_limits<double>::infinity();
      for (int i = 0; i < r.n; ++i) {
        const Point2 a = r.v[static_cast<std::size_t>(i)], b = r.v[static_cast<std::size_t>((i + 1) % r.n)];
        const double ex = b.x - a.x, ey = b.y - a.y;
        const double h0 = o * (ex * (C.y - a.y) - ey * (C.x - a.x)), h1 = o * (ex * dir.y - ey * dir.x);
        if (h1 > 0) lo = std::max(lo, -h0 / h1);
        else if (h1 < 0) hi = std::min(hi, -h0 / h1);
        else if (h0 < 0) return;
      }
      if (hi > lo) integrate_ray(C, dir, lo, hi, w, t, st, c, acc);
    };
    auto gauss = [&](auto& self, double ta, double tb, int depth) -> void {
      double best = std::numeric_limits<double>::infinity();
      int side = 0;
      for (double pole : poles)
        for (double q : {pole - 2 * std::numbers::pi, pole, pole + 2 * std::numbers::pi}) {
          if (q > ta && q < tb) continue;  // a line parallel to a ray inside the interval bounds none of its rays
          const double dist = q <= ta ? ta - q : q - tb;
          if (dist < best) best = dist, side = q <= ta ? -1 : 1;
        }
      if (depth < 60 && tb - ta > 2 * best && best > 1e-9 * (tb - ta)) {
        const double m = side > 0 ? tb - 2 * best : ta + 2 * best;
        self(self, ta, m, depth + 1);
        self(self, m, tb, depth + 1);
        return;
      }
      const GaussRule& R = gauss_rule(angular_points(tb - ta, best));
      for (int q = 0; q < R.n; ++q) ray(ta + R.x[q] * (tb - ta), R.w[q] * (tb - ta));
    };
    double prev = tmin;
    th.push_back(tmax);
    for (double a : th) {
      if (!(a > prev)) continue;
      if (a > tmax) a = tmax;
      const int parts = std::max(1, static_cast<int>(std::ceil((a - prev) / (std::numbers::pi / 8))));
      for (int q = 0; q < parts; ++q)
        gauss(gauss, prev + (a - prev) * q / parts, prev + (a - prev) * (q + 1) / parts, 0);
      prev = a;
      if (prev >= tmax) break;
    }
  }
  // A segment, as a function of the distance rho(t) = |P(t) - C| to the radial walls' vertex.
  template <class Acc>
  void integrate_polar(const Seg& r, const Trap& t, const PlaneStack& st, Counts c, Acc& acc) const {
    const Point2 C = st.rad[0].c;
    const double lx = r.b.x - r.a.x, ly = r.b.y - r.a.y, l = std::hypot(lx, ly);
    if (!(l > 0)) return;
    const double tf = ((C.x - r.a.x) * lx + (C.y - r.a.y) * ly) / (l * l);
    const double dd = std::abs(lx * (C.y - r.a.y) - ly * (C.x - r.a.x)) / l;
    auto rho = [&](double s) { return std::hypot(dd, l * (s - tf)); };
    thread_local std::vector<double> bt, cr, radii;
    thread_local std::vector<Fn> ups, downs;
    polar_radii(t, st, c, radii);
    bt.assign({0.0, 1.0});
    if (tf > 0 && tf < 1) bt.push_back(tf);
    for (double R : radii)
      if (R > dd)
        for (double u : {tf - std::sqrt(R * R - dd * dd) / l, tf + std::sqrt(R * R - dd * dd) / l})
          if (u > 0 && u < 1) bt.push_back(u);
    std::sort(bt.begin(), bt.end());
    auto along = [&](const PlaneZ& z) {
      return Fn{z.c0 + z.cx * r.a.x + z.cy * r.a.y, z.cx * lx + z.cy * ly, 0.0};
    };
    const auto pl = plane_of(t.owner);
    const Fn cur = along({pl[0], pl[1], pl[2]});
    const bool taper = tan_taper > 0 && t.xb <= xt * (1 + 1e-12);
    const Fn tp = along({xt * tan_taper, -tan_taper, 0.0});
    const GaussRule& R = gauss_rule(12);
    for (std::size_t s = 0; s + 1 < bt.size(); ++s) {
      const double t0 = bt[s], t1 = bt[s + 1];
      if (!(t1 > t0)) continue;
      const double mid = 0.5 * (t0 + t1);
      ups.clear(), downs.clear();
      for (int i = 0; i < c.nu; ++i) ups.push_back(along(st.up[i]));
      for (int i = 0; i < c.nd; ++i) downs.push_back(along(st.down[i]));
      for (int i = 0; i < c.nr; ++i) {
        double a, b;
        if (radial_piece(st.rad[i], rho(mid), a, b)) (st.rad[i].own ? ups : downs).push_back({a, 0.0, b});
      }
      cr.assign({t0, t1});
      auto cross = [&](const Fn& f, const Fn& h) {  // f - h = da + db t + dq rho(t) = 0
        const double da = f.a - h.a, db = f.b - h.b, dq = f.q - h.q;
        if (dq == 0) {
          if (db != 0 && -da / db > t0 && -da / db < t1) cr.push_back(-da / db);
          return;
        }
        // dq^2 (dd^2 + l^2 (t - tf)^2) = (da + db t)^2 (roots of the square; extra ones only add cuts)
        const double A = dq * dq * l * l - db * db, B = -2 * dq * dq * l * l * tf - 2 * da * db,
                     Cq = dq * dq * (dd * dd + l * l * tf * tf) - da * da;
        if (A == 0) {
          if (B != 0 && -Cq / B > t0 && -Cq / B < t1) cr.push_back(-Cq / B);
          return;
        }
        const double disc = B * B - 4 * A * Cq;
        if (disc < 0) return;
        for (double x : {(-B - std::sqrt(disc)) / (2 * A), (-B + std::sqrt(disc)) / (2 * A)})
          if (x > t0 && x < t1) cr.push_back(x);
      };
      std::vector<const Fn*> all{&cur};
      for (const Fn& f : ups) all.push_back(&f);
      for (const Fn& f : downs) all.push_back(&f);
      if (taper) all.push_back(&tp);
      for (std::size_t i = 0; i < all.size(); ++i)
        for (std::size_t j = i + 1; j < all.size(); ++j) cross(*all[i], *all[j]);
      std::sort(cr.begin(), cr.end());
      for (std::size_t q = 0; q + 1 < cr.size(); ++q) {
        const double b0 = cr[q], b1 = cr[q + 1];
        if (!(b1 > b0)) continue;
        const double m = 0.5 * (b0 + b1), rm = rho(m);
        Fn z = cur;
        for (const Fn& f : ups)
          if (f.at(m, rm) > z.at(m, rm)) z = f;
        for (const Fn& f : downs)
          if (f.at(m, rm) < z.at(m, rm)) z = f;
        if (taper && tp.at(m, rm) > z.at(m, rm)) z = tp;
        auto point = [&](double u, double w) {
          const double x = r.a.x + u * lx, y = r.a.y + u * ly;
          acc(x, y, z.at(u, rho(u)) + g.profile_offset(x, y), w * l);
        };
        if (z.q == 0) {  // a plane: exact with 4 points
          for (int gq = 0; gq < 4; ++gq) point(b0 + kGLx[gq] * (b1 - b0), kGLw[gq] * (b1 - b0));
          continue;
        }
        // in the distance: 12 points per piece, graded towards the branch points tf +- i dd / l of rho
        auto gauss = [&](auto& self, double u0, double u1, int depth) -> void {
          const double re = tf <= u0 ? u0 - tf : tf >= u1 ? tf - u1 : 0.0;
          const double best = std::hypot(re, dd / l);
          if (depth < 60 && u1 - u0 > 2 * best && best > 1e-9 * (u1 - u0)) {
            const double mm = tf <= u0 ? u0 + 2 * best : u1 - 2 * best;
            self(self, u0, mm, depth + 1);
            self(self, mm, u1, depth + 1);
            return;
          }
          for (int gq = 0; gq < 12; ++gq) point(u0 + R.x[gq] * (u1 - u0), R.w[gq] * (u1 - u0));
        };
        gauss(gauss, b0, b1, 0);
      }
    }
  }
  // A polygon or segment of trap t with the walls that can reach it (the disc of radius rad about (cx, cy)), or all
  // of the trap's if more than a list holds; false (nothing done) if even those are more than a PlaneStack holds.
  template <class Region, class Acc>
  bool integrate_exact(const Region& r, const Trap& t, double cx, double cy, double rad, Acc& acc) const {
    NearWalls nw;
    walls_near(t, cx, cy, rad, nw);
    const int all = static_cast<int>(t.wend - t.wbeg);
    if (nw.n < 0 && all > PlaneStack::kCapacity) return false;
    PlaneStack st;
    Acc local = acc;  // so that a region given up on midway leaves acc as it was
    try {
      if (nw.n >= 0) integrate_walls(r, t, nw.edge, nw.n, 0, st, Counts{}, local);
      else integrate_walls(r, t, wall_refs.data() + t.wbeg, all, 0, st, Counts{}, local);
    } catch (const PolyOverflow&) {
      return false;
    } catch (const RadialOverlap&) {
      return false;
    }
    acc = local;
    return true;
  }
  template <class Acc>
  bool integrate_exact_poly(const Poly& poly, const Trap& t, Acc& acc) const {
    double cx = 0, cy = 0;
    for (int i = 0; i < poly.n; ++i) cx += poly.v[static_cast<std::size_t>(i)].x, cy += poly.v[static_cast<std::size_t>(i)].y;
    cx /= poly.n, cy /= poly.n;
    double rad = 0;
    for (int i = 0; i < poly.n; ++i)
      rad = std::max(rad, std::hypot(poly.v[static_cast<std::size_t>(i)].x - cx, poly.v[static_cast<std::size_t>(i)].y - cy));
    return integrate_exact(poly, t, cx, cy, rad, acc);
  }

  // A triangle of a piece that walls may reach: exact rule where no wall reaches, forced subdivision down to
  // the wall feature size (so that no band is stepped over), then adaptive quadrature.
  template <class Acc>
  void integrate_wall_triangle(const Trap& t, Point2 A, Point2 B, Point2 C, int depth, Acc& acc) const {
    const double cx = (A.x + B.x + C.x) / 3, cy = (A.y + B.y + C.y) / 3;
    const double rad = std::sqrt(std::max({(A.x - cx) * (A.x - cx) + (A.y - cy) * (A.y - cy),
                                           (B.x - cx) * (B.x - cx) + (B.y - cy) * (B.y - cy),
                                           (C.x - cx) * (C.x - cx) + (C.y - cy) * (C.y - cy)}));
    NearWalls nw;
    const double need = walls_near(t, cx, cy, rad, nw);
    if (!std::isfinite(need)) {
      Poly tri;
      tri.n = 3, tri.v[0] = A, tri.v[1] = B, tri.v[2] = C;
      integrate_on_rail(tri, t, nullptr, 0, nullptr, 0, acc);
      return;
    }
    if (rad > need && depth < 24) {
      const Point2 ab{0.5 * (A.x + B.x), 0.5 * (A.y + B.y)}, bc{0.5 * (B.x + C.x), 0.5 * (B.y + C.y)},
          ca{0.5 * (C.x + A.x), 0.5 * (C.y + A.y)};
      integrate_wall_triangle(t, A, ab, ca, depth + 1, acc);
      integrate_wall_triangle(t, ab, B, bc, depth + 1, acc);
      integrate_wall_triangle(t, ca, bc, C, depth + 1, acc);
      integrate_wall_triangle(t, ab, bc, ca, depth + 1, acc);
      return;
    }
    TriEst e;
    estimate(t, nw, A, B, C, e);
    if (e.area > 0) adapt(t, nw, A, B, C, e, 1, acc);
  }

  template <class Acc>
  void integrate_piece(const Poly& poly, const Trap& t, Acc& acc) const {
    if (t.wend > t.wbeg && exact_here() && integrate_exact_poly(poly, t, acc)) return;
    if (t.wend > t.wbeg) {  // a wall may reach this piece: the adaptive rule
      const Point2 A = poly.v[0];
      for (int i = 1; i + 1 < poly.n; ++i)
        integrate_wall_triangle(t, A, poly.v[static_cast<std::size_t>(i)], poly.v[static_cast<std::size_t>(i + 1)], 0,
                                acc);
      return;
    }
    integrate_on_rail(poly, t, nullptr, 0, nullptr, 0, acc);
  }

  template <class Acc>
  void integrate_rect(const Rect& r, Acc& acc) const {
    for (std::size_t s = slab_of(r.x0); s < slab_count() && breaks[s] < r.x1; ++s) {
      const double xl = std::max(r.x0, breaks[s]), xr = std::min(r.x1, breaks[s + 1]);
      if (!(xr > xl)) continue;
      std::uint32_t lo = slab_begin[s], hi = slab_begin[s + 1];
      // skip traps entirely below y0 (tops are monotone through the slab)
      std::uint32_t a = lo, b = hi;
      while (a < b) {
        std::uint32_t m = a + (b - a) / 2;
        if (std::max(traps[m].ta, traps[m].tb) <= r.y0) a = m + 1;
        else b = m;
      }
      for (std::uint32_t k = a; k < hi; ++k) {
        const Trap& t = traps[k];
        if (std::min(t.ba, t.bb) >= r.y1) break;
        const double bl = t.bottom(xl), br = t.bottom(xr), tl = t.top(xl), tr = t.top(xr);
        if (t.wend == t.wbeg && !(tan_taper > 0 && t.xb <= xt * (1 + 1e-12)) && bl <= r.y0 && br <= r.y0 &&
            tl >= r.y1 && tr >= r.y1) {  // the piece is the whole rectangle strip: tensor rule
          auto pl = plane_of(t.owner);
          integrate_flat_rect(xl, xr, r.y0, r.y1, pl[0], pl[1], pl[2], acc);
          continue;
        }
        Poly q;
        q.n = 4;
        q.v[0] = {xl, bl}, q.v[1] = {xr, br}, q.v[2] = {xr, tr}, q.v[3] = {xl, tl};
        Poly c = clip(clip(q, -r.y0, 0.0, 1.0), r.y1, 0.0, -1.0);
        if (c.n < 3 || poly_area(c) <= 0) continue;
        integrate_piece(c, t, acc);
      }
    }
  }

  // Integral along the segment from P0 to P1 lying inside one trap: z is the trap's surface there.
  template <class Acc>
  void integrate_segment(const Trap& t, Point2 P0, Point2 P1, Acc& acc) const {
    const double len = std::hypot(P1.x - P0.x, P1.y - P0.y);
    if (!(len > 0)) return;
    if (t.wend > t.wbeg && exact_here() &&
        integrate_exact(Seg{P0, P1, true}, t, 0.5 * (P0.x + P1.x), 0.5 * (P0.y + P1.y), 0.5 * len, acc))
      return;
    if (t.wend > t.wbeg) {
      integrate_wall_segment(t, P0, P1, len, 0, acc);
      return;
    }
    integrate_on_rail(Seg{P0, P1, true}, t, nullptr, 0, nullptr, 0, acc);
  }
  template <class Acc>
  void integrate_wall_segment(const Trap& t, Point2 a, Point2 b, double len, int depth, Acc& acc) const {
    const Point2 m{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    NearWalls nw;
    const double need = walls_near(t, m.x, m.y, 0.5 * len, nw);
    if (!std::isfinite(need)) return integrate_on_rail(Seg{a, b, true}, t, nullptr, 0, nullptr, 0, acc);
    if (0.5 * len > need && depth < 48) {
      integrate_wall_segment(t, a, m, 0.5 * len, depth + 1, acc);
      integrate_wall_segment(t, m, b, 0.5 * len, depth + 1, acc);
      return;
    }
    adapt_segment(t, nw, a, b, len, 0, acc);
  }
  template <class Acc>
  void adapt_segment(const Trap& t, const NearWalls& nw, Point2 a, Point2 b, double len, int depth, Acc& acc) const {
    auto est = [&](Point2 u, Point2 v, double l, double* xs, double* ys, double* gs, double& i1, double& i3) {
      i1 = i3 = 0;
      for (int q = 0; q < 4; ++q) {
        xs[q] = u.x + kGLx[q] * (v.x - u.x), ys[q] = u.y + kGLx[q] * (v.y - u.y);
        gs[q] = z_list(t, nw, xs[q], ys[q]) + g.profile_offset(xs[q], ys[q]);
        i1 += kGLw[q] * l * gs[q], i3 += kGLw[q] * l * gs[q] * gs[q] * gs[q];
      }
    };
    double X[3][4], Y[3][4], G[3][4], I1[3], I3[3];
    Point2 m{0.5 * (a.x + b.x), 0.5 * (a.y + b.y)};
    est(a, b, len, X[0], Y[0], G[0], I1[0], I3[0]);
    est(a, m, 0.5 * len, X[1], Y[1], G[1], I1[1], I3[1]);
    est(m, b, 0.5 * len, X[2], Y[2], G[2], I1[2], I3[2]);
    const double tol = p.wall_tolerance * len * 1e-2;
    bool ok = std::abs(I1[1] + I1[2] - I1[0]) <= tol * gscale &&
              std::abs(I3[1] + I3[2] - I3[0]) <= tol * gscale * gscale * gscale;
    if (ok || depth >= 3 * p.wall_max_depth) {
      for (int h = 1; h <= 2; ++h)
        for (int q = 0; q < 4; ++q) acc(X[h][q], Y[h][q], G[h][q], kGLw[q] * 0.5 * len);
      return;
    }
    adapt_segment(t, nw, a, m, 0.5 * len, depth + 1, acc);
    adapt_segment(t, nw, m, b, 0.5 * len, depth + 1, acc);
  }

  // True if a slab break lies within tol of x (a vertical face on a rail edge).
  bool on_break(double x, double tol) const {
    auto it = std::lower_bound(breaks.begin(), breaks.end(), x - tol);
    return it != breaks.end() && *it <= x + tol;
  }
  // True if a trap boundary passes within tol of the line y = const somewhere in [x0, x1] without crossing it
  // cleanly (a horizontal face lying on a rail edge).
  bool on_boundary(double y, double x0, double x1, double tol) const {
    for (std::size_t s = slab_of(x0); s < slab_count() && breaks[s] < x1; ++s) {
      const double xl = std::max(x0, breaks[s]), xr = std::min(x1, breaks[s + 1]);
      for (std::uint32_t k = slab_begin[s] + 1; k < slab_begin[s + 1]; ++k) {
        const double ya = traps[k].bottom(xl) - y, yb = traps[k].bottom(xr) - y;
        if (std::abs(ya) <= tol || std::abs(yb) <= tol) return true;
      }
    }
    return false;
  }

  template <class Acc>
  void integrate_vertical(double x, double y0, double y1, Acc& acc) const {
    const std::size_t s = slab_of(x);
    for (std::uint32_t k = slab_begin[s]; k < slab_begin[s + 1]; ++k) {
      const Trap& t = traps[k];
      double lo = std::max(y0, t.bottom(x)), hi = std::min(y1, t.top(x));
      if (hi > lo) integrate_segment(t, {x, lo}, {x, hi}, acc);
    }
  }
  template <class Acc>
  void integrate_horizontal(double y, double x0, double x1, Acc& acc) const {
    thread_local std::vector<double> cuts;
    for (std::size_t s = slab_of(x0); s < slab_count() && breaks[s] < x1; ++s) {
      const double xl = std::max(x0, breaks[s]), xr = std::min(x1, breaks[s + 1]);
      if (!(xr > xl)) continue;
      cuts.assign({xl, xr});
      for (std::uint32_t k = slab_begin[s] + 1; k < slab_begin[s + 1]; ++k) {
        const Trap& t = traps[k];  // its bottom line is the boundary with the trap below
        double ya = t.bottom(xl) - y, yb = t.bottom(xr) - y;
        if ((ya < 0) != (yb < 0)) cuts.push_back(xl + ya / (ya - yb) * (xr - xl));
      }
      std::sort(cuts.begin(), cuts.end());
      for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
        if (!(cuts[c + 1] > cuts[c])) continue;
        const Trap& t = trap_at(s, 0.5 * (cuts[c] + cuts[c + 1]), y);
        integrate_segment(t, {cuts[c], y}, {cuts[c + 1], y}, acc);
      }
    }
  }
};

void SurfaceModel::Impl::build() {
  const double L = g.length, W = g.width;
  const double xtol = 1e-12 * L;
  planes.clear();
  for (const auto& r : g.rails) planes.push_back(r.plane());
  gscale = std::max(std::abs(g.base_recess), 1e-9);
  for (const auto& r : g.rails)
    for (double z : r.recess) gscale = std::max(gscale, std::abs(z));
  for (const auto& w : g.wall_profiles)
    for (double z : w.recess) gscale = std::max(gscale, std::abs(z));
  xt = g.taper_length;
  tan_taper = (g.taper_length > 0 && g.taper_angle > 0) ? std::tan(g.taper_angle) : 0.0;
  if (tan_taper > 0) gscale = std::max(gscale, xt * tan_taper);

  edges.clear();
  for (std::size_t r = 0; r < g.rails.size(); ++r) {
    const auto& rail = g.rails[r];
    const std::size_t n = rail.vertices.size();
    for (std::size_t i = 0; i < n; ++i) {
      Edge e;
      e.a = rail.vertices[i], e.b = rail.vertices[(i + 1) % n];
      e.rail = static_cast<int>(r);
      e.profile = rail.wall[i] - 1;
      if (e.profile >= 0) {
        const auto& w = g.wall_profiles[static_cast<std::size_t>(e.profile)];
        e.reach_out = std::max(0.0, w.last_distance());
        e.reach_in = std::max(0.0, -w.first_distance());
        e.feature = 0.25 * std::max({w.last_distance() - w.first_distance(), e.reach_in, e.reach_out});
      }
      e.len = std::hypot(e.b.x - e.a.x, e.b.y - e.a.y);
      if (e.len > 0) {
        e.ux = (e.b.x - e.a.x) / e.len, e.uy = (e.b.y - e.a.y) / e.len;
        e.cu = e.ux * e.a.x + e.uy * e.a.y, e.nc = e.ux * e.a.y - e.uy * e.a.x;
      }
      e.xmin = std::min(e.a.x, e.b.x), e.xmax = std::max(e.a.x, e.b.x);
      e.ymin = std::min(e.a.y, e.b.y), e.ymax = std::max(e.a.y, e.b.y);
      // s = ux y - uy x - nc is positive on the left of the edge: outside for a clockwise polygon
      e.out_sign = signed_area(rail.vertices) > 0 ? -1.0 : 1.0;
      e.step = rail.kind == RailKind::Step;
      edges.push_back(e);
    }
    // The reference's zone: where the edge's offset line (at its own reach) crosses the offset line of each
    // neighbour (at the neighbour's reach, 0 without a wall), as u along the edge; parallel neighbours (no
    // crossing) end the zone on the perpendicular at the shared vertex.
    const std::size_t first = edges.size() - n;
    for (std::size_t i = 0; i < n; ++i) {
      Edge& e = edges[first + i];
      const Edge& pv = edges[first + (i + n - 1) % n];
      const Edge& nx = edges[first + (i + 1) % n];
      if (!(e.len > 0)) continue;
      // outward unit normals: s_out grows along (-uy, ux) out_sign
      auto normal = [](const Edge& f) { return Point2{-f.uy * f.out_sign, f.ux * f.out_sign}; };
      const Point2 ne = normal(e), np = normal(pv), nn = normal(nx);
      auto crossing = [&](Point2 nf, double sigma, double re, double rf) {
        // the point A + u d_e + sigma re n_e on the neighbour's offset line n_f . (X - V) = sigma rf
        const double nd = nf.x * e.ux + nf.y * e.uy, nne = nf.x * ne.x + nf.y * ne.y;
        if (std::abs(nd) <= 1e-12 || !(re > 0)) return 0.0;
        return sigma * (rf - re * nne) / nd;
      };
      e.a_out = crossing(np, 1.0, e.reach_out, pv.reach_out);
      e.b_out = e.len + crossing(nn, 1.0, e.reach_out, nx.reach_out);
      e.a_in = crossing(np, -1.0, e.reach_in, pv.reach_in);
      e.b_in = e.len + crossing(nn, -1.0, e.reach_in, nx.reach_in);
    }
  }
  // Slab breaks: vertices, proper intersections between edges of different rails, taper start.
  std::vector<double> xs{0.0, L};
  for (const auto& e : edges) xs.push_back(std::clamp(e.a.x, 0.0, L));
  if (tan_taper > 0 && xt > 0 && xt < L) xs.push_back(xt);
  for (std::size_t i = 0; i < edges.size(); ++i)
    for (std::size_t j = i + 1; j < edges.size(); ++j) {
      const Edge &e = edges[i], &f = edges[j];
      if (e.rail == f.rail) continue;
      if (e.xmax < f.xmin || f.xmax < e.xmin || e.ymax < f.ymin || f.ymax < e.ymin) continue;
      const double rx = e.b.x - e.a.x, ry = e.b.y - e.a.y, sx = f.b.x - f.a.x, sy = f.b.y - f.a.y;
      const double den = rx * sy - ry * sx;
      if (std::abs(den) <= 1e-14 * (rx * rx + ry * ry + sx * sx + sy * sy)) continue;  // parallel
      const double qx = f.a.x - e.a.x, qy = f.a.y - e.a.y;
      const double t = (qx * sy - qy * sx) / den, u = (qx * ry - qy * rx) / den;
      if (t > 0 && t < 1 && u > 0 && u < 1) xs.push_back(std::clamp(e.a.x + t * rx, 0.0, L));
    }
  std::sort(xs.begin(), xs.end());
  breaks.clear();
  for (double x : xs)
    if (breaks.empty() || x - breaks.back() > xtol) breaks.push_back(x);
  if (breaks.back() < L) breaks.back() = L;
  if (breaks.size() < 2) breaks = {0.0, L};

  // Candidate wall edges per slab (those whose reach overlaps the slab).
  const std::size_t S = breaks.size() - 1;
  std::vector<std::vector<std::uint32_t>> slab_walls(S);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const Edge& e = edges[i];
    if (e.profile < 0) continue;
    const double reach = std::max(e.reach_in, e.reach_out);
    std::size_t s0 = slab_of(e.xmin - reach), s1 = slab_of(e.xmax + reach);
    for (std::size_t s = s0; s <= s1; ++s) slab_walls[s].push_back(static_cast<std::uint32_t>(i));
  }

  traps.clear();
  wall_refs.clear();
  slab_begin.assign(1, 0);
  struct Active {
    double ya, yb, ym;
    int rail;
  };
  std::vector<Active> act;
  std::vector<int> inside(g.rails.size());
  for (std::size_t s = 0; s < S; ++s) {
    const double xa = breaks[s], xb = breaks[s + 1], xm = 0.5 * (xa + xb);
    act.clear();
    for (const auto& e : edges) {
      if (!(e.xmin < xm && xm < e.xmax)) continue;
      auto yat = [&](double x) { return std::clamp(e.a.y + (x - e.a.x) * (e.b.y - e.a.y) / (e.b.x - e.a.x), 0.0, W); };
      act.push_back({yat(xa), yat(xb), yat(xm), e.rail});
    }
    std::sort(act.begin(), act.end(), [](const Active& u, const Active& v) { return u.ym < v.ym; });
    std::fill(inside.begin(), inside.end(), 0);
    double pa = 0.0, pb = 0.0;  // current bottom boundary
    for (std::size_t k = 0; k <= act.size(); ++k) {
      const double na = k < act.size() ? act[k].ya : W, nb = k < act.size() ? act[k].yb : W;
      int owner = -1;
      for (int r = static_cast<int>(inside.size()) - 1; r >= 0; --r)
        if (inside[static_cast<std::size_t>(r)] & 1) {
          owner = r;
          break;
        }
      if ((na - pa) > 1e-14 * W || (nb - pb) > 1e-14 * W) {
        Trap t{xa, xb, pa, pb, std::max(na, pa), std::max(nb, pb), owner};
        t.wbeg = static_cast<std::uint32_t>(wall_refs.size());
        const double tymin = std::min(t.ba, t.bb), tymax = std::max(t.ta, t.tb);
        for (std::uint32_t ei : slab_walls[s]) {
          const Edge& e = edges[ei];
          double reach;
          if (p.wall_visibility == WallVisibility::Reference) {
            // every step rail's walls stand on the finished surface outside that rail's polygon
            if (!e.step) continue;
            if (e.rail == owner) reach = e.reach_in;
            else if (!(inside[static_cast<std::size_t>(e.rail)] & 1)) reach = e.reach_out;
            else continue;
          } else {
            if (e.rail == owner) reach = e.reach_in;
            else if (e.rail > owner) reach = e.reach_out;
            else continue;
          }
          if (!(reach > 0)) continue;
          if (e.xmax + reach < xa || e.xmin - reach > xb || e.ymax + reach < tymin || e.ymin - reach > tymax) continue;
          wall_refs.push_back(ei);
        }
        t.wend = static_cast<std::uint32_t>(wall_refs.size());
        traps.push_back(t);
        pa = t.ta, pb = t.tb;
      } else {
        pa = std::max(pa, na), pb = std::max(pb, nb);
      }
      if (k < act.size()) inside[static_cast<std::size_t>(act[k].rail)] ^= 1;
    }
    slab_begin.push_back(static_cast<std::uint32_t>(traps.size()));
  }
}

SurfaceModel::SurfaceModel(SliderGeometry geometry, SurfaceParams params) : impl_(std::make_unique<Impl>()) {
  auto problems = geometry.validate();
  auto pp = params.validate();
  problems.insert(problems.end(), pp.begin(), pp.end());
  if (!problems.empty()) {
    std::string msg = "invalid slider geometry:";
    for (auto& p : problems) msg += "\n  - " + p;
    throw ConfigError(msg);
  }
  impl_->g = std::move(geometry);
  impl_->p = params;
  impl_->build();
}
SurfaceModel::~SurfaceModel() = default;
SurfaceModel::SurfaceModel(SurfaceModel&&) noexcept = default;
SurfaceModel& SurfaceModel::operator=(SurfaceModel&&) noexcept = default;

const SliderGeometry& SurfaceModel::geometry() const { return impl_->g; }

int SurfaceModel::owner(double x, double y) const {
  return impl_->trap_at(impl_->slab_of(x), x, y).owner;
}
double SurfaceModel::recess(double x, double y) const {
  return impl_->z_point(impl_->trap_at(impl_->slab_of(x), x, y), x, y);
}
double SurfaceModel::offset(double x, double y) const { return recess(x, y) + impl_->g.profile_offset(x, y); }
double SurfaceModel::spacing(const Attitude& att, double x, double y) const {
  const auto& g = impl_->g;
  return att.hm + att.pitch * (g.length - x) + att.roll * (0.5 * g.width - y) + offset(x, y);
}

namespace {
Rect clamp_rect(const Rect& r, const SliderGeometry& g) {
  Rect c{std::max(r.x0, 0.0), std::min(r.x1, g.length), std::max(r.y0, 0.0), std::min(r.y1, g.width)};
  if (!(c.x1 > c.x0) || !(c.y1 > c.y0))
    throw ConfigError(fmt::format("cell [{:g}, {:g}] x [{:g}, {:g}] m has no area inside the slider", r.x0, r.x1, r.y0,
                                  r.y1));
  return c;
}
}  // namespace

CellMoments SurfaceModel::cell_moments(const Rect& rect) const {
  Rect r = clamp_rect(rect, impl_->g);
  CellAcc acc{0.5 * (r.x0 + r.x1), 0.5 * (r.y0 + r.y1), 2.0 / (r.x1 - r.x0), 2.0 / (r.y1 - r.y0)};
  impl_->integrate_rect(r, acc);
  CellMoments m;
  m.rect = r;
  const double inv = 1.0 / r.area();
  for (std::size_t i = 0; i < 20; ++i) m.m[i] = acc.s[i] * inv;
  return m;
}

FaceMoments SurfaceModel::face_moments_x(double x, double y0, double y1) const {
  const auto& g = impl_->g;
  y0 = std::max(y0, 0.0), y1 = std::min(y1, g.width);
  if (!(y1 > y0) || !(x >= 0 && x <= g.length))
    throw ConfigError(fmt::format("face x = {:g} m, y in [{:g}, {:g}] m is not inside the slider", x, y0, y1));
  const double d = 1e-10 * g.length;
  FaceAcc acc{0.5 * (y0 + y1), 2.0 / (y1 - y0), false};
  int sides = 0;
  if (!impl_->on_break(x, 2 * d)) {
    impl_->integrate_vertical(x, y0, y1, acc), ++sides;
  } else {  // on a rail edge: the mean of the two one-sided limits
    if (x - d >= 0) impl_->integrate_vertical(x - d, y0, y1, acc), ++sides;
    if (x + d <= g.length) impl_->integrate_vertical(x + d, y0, y1, acc), ++sides;
  }
  FaceMoments m;
  m.x0 = m.x1 = x, m.y0 = y0, m.y1 = y1;
  for (std::size_t i = 0; i < 10; ++i) m.m[i] = acc.s[i] / (sides * (y1 - y0));
  return m;
}

FaceMoments SurfaceModel::face_moments_y(double y, double x0, double x1) const {
  const auto& g = impl_->g;
  x0 = std::max(x0, 0.0), x1 = std::min(x1, g.length);
  if (!(x1 > x0) || !(y >= 0 && y <= g.width))
    throw ConfigError(fmt::format("face y = {:g} m, x in [{:g}, {:g}] m is not inside the slider", y, x0, x1));
  const double d = 1e-10 * g.width;
  FaceAcc acc{0.5 * (x0 + x1), 2.0 / (x1 - x0), true};
  int sides = 0;
  if (!impl_->on_boundary(y, x0, x1, 2 * d)) {
    impl_->integrate_horizontal(y, x0, x1, acc), ++sides;
  } else {  // on a rail edge: the mean of the two one-sided limits
    if (y - d >= 0) impl_->integrate_horizontal(y - d, x0, x1, acc), ++sides;
    if (y + d <= g.width) impl_->integrate_horizontal(y + d, x0, x1, acc), ++sides;
  }
  FaceMoments m;
  m.y0 = m.y1 = y, m.x0 = x0, m.x1 = x1;
  for (std::size_t i = 0; i < 10; ++i) m.m[i] = acc.s[i] / (sides * (x1 - x0));
  return m;
}

double SurfaceModel::cell_average(const Rect& rect, const std::function<double(double, double, double)>& f) const {
  Rect r = clamp_rect(rect, impl_->g);
  FuncAcc acc{&f};
  impl_->integrate_rect(r, acc);
  return acc.sum / r.area();
}

std::vector<LevelArea> SurfaceModel::level_areas() const {
  std::map<int, double> by_owner;
  for (const auto& t : impl_->traps) by_owner[t.owner] += (t.xb - t.xa) * 0.5 * ((t.ta - t.ba) + (t.tb - t.bb));
  std::vector<LevelArea> out;
  std::map<double, double> steps;
  for (auto [owner, area] : by_owner) {
    if (owner < 0) {
      out.push_back({"base", impl_->g.base_recess, area});
    } else {
      const auto& r = impl_->g.rails[static_cast<std::size_t>(owner)];
      if (r.kind == RailKind::Step) steps[r.recess[0]] += area;
      else out.push_back({fmt::format("rail {} (ramp)", owner + 1), r.recess[0], area});
    }
  }
  for (auto [z, area] : steps) out.push_back({fmt::format("recess {:.4e} m", z), z, area});
  std::sort(out.begin(), out.end(), [](const LevelArea& a, const LevelArea& b) { return a.recess < b.recess; });
  return out;
}

std::size_t SurfaceModel::piece_count() const { return impl_->traps.size(); }

SurfaceModel::MinSpacing SurfaceModel::min_spacing(const Attitude& att) const {
  require_finite(att, "minimum spacing");
  const auto& I = *impl_;
  const auto& g = I.g;
  const double L = g.length, W = g.width;
  MinSpacing best{std::numeric_limits<double>::infinity(), 0, 0};
  // h = a0 + ax x + ay y + hxx x^2 / 2 + hyy y^2 / 2 + hxy x y within a piece (plane of the owner + attitude +
  // crown / camber / twist); walls and taper only deepen the surface next to the rail they belong to.
  const double hxx = 8 * g.crown / (L * L), hyy = 8 * g.camber / (W * W), hxy = 4 * g.twist / (L * W);
  auto consider = [&](const Trap& t, double x, double y) {
    x = std::clamp(x, t.xa, t.xb);
    const double lo = t.bottom(x), hi = t.top(x);
    y = std::clamp(y, std::min(lo, hi), std::max(lo, hi));
    const double h = att.hm + att.pitch * (L - x) + att.roll * (0.5 * W - y) + I.z_point(t, x, y) + g.profile_offset(x, y);
    if (h < best.h) best = {h, x, y};
  };
  for (const auto& t : I.traps) {
    const auto pl = I.plane_of(t.owner);
    // gradient of h without the quadratic part
    const double ax = pl[1] - att.pitch - 4 * g.crown / L - 2 * g.twist / L,
                 ay = pl[2] - att.roll - 4 * g.camber / W - 2 * g.twist / W;
    const Point2 v[4] = {{t.xa, t.ba}, {t.xb, t.bb}, {t.xb, t.tb}, {t.xa, t.ta}};
    for (const auto& p : v) consider(t, p.x, p.y);
    for (int k = 0; k < 4; ++k) {  // stationary point along each side
      const Point2 a = v[k], b = v[(k + 1) % 4];
      const double dx = b.x - a.x, dy = b.y - a.y;
      const double curv = hxx * dx * dx + hyy * dy * dy + 2 * hxy * dx * dy;
      if (!(curv > 0)) continue;
      const double slope = (ax + hxx * a.x + hxy * a.y) * dx + (ay + hyy * a.y + hxy * a.x) * dy;
      const double s = -slope / curv;
      if (s > 0 && s < 1) consider(t, a.x + s * dx, a.y + s * dy);
    }
    const double det = hxx * hyy - hxy * hxy;  // interior minimum of a convex quadratic
    if (hxx > 0 && det > 0) {
      const double x = (-ax * hyy + ay * hxy) / det, y = (-ay * hxx + ax * hxy) / det;
      if (x > t.xa && x < t.xb && y > t.bottom(x) && y < t.top(x)) consider(t, x, y);
    }
  }
  return best;
}

}  // namespace hdi::airbearing
