#include "hdi/airbearing/adaptive_grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <utility>

#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/core/error.hpp"

namespace hdi::airbearing {

namespace {

// Joins a list of problems into one ConfigError message.
[[noreturn]] void fail(const std::string& what, const std::vector<std::string>& problems) {
  std::string msg = what + ":";
  for (const auto& p : problems) msg += "\n  " + p;
  throw ConfigError(msg);
}

void check_samples(const char* what, const std::vector<double>& s, std::vector<std::string>& problems) {
  if (s.size() < 2) {
    problems.push_back(fmt::format("{}: need at least 2 sample points, got {}", what, s.size()));
    return;
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!std::isfinite(s[i])) {
      problems.push_back(fmt::format("{}: sample point {} is not finite", what, i));
      return;
    }
    if (i > 0 && !(s[i] > s[i - 1])) {
      problems.push_back(fmt::format("{}: sample points must increase strictly, but s[{}] = {:g} <= s[{}] = {:g}",
                                     what, i, s[i], i - 1, s[i - 1]));
      return;
    }
  }
}

void check_bands(const char* axis, const std::vector<RefinementBand>& bands, double lo, double hi,
                 std::vector<std::string>& problems) {
  const double tol = 1e-9 * (hi - lo);
  for (std::size_t k = 0; k < bands.size(); ++k) {
    const auto& b = bands[k];
    if (!std::isfinite(b.lower) || !std::isfinite(b.upper) || !(b.upper > b.lower))
      problems.push_back(fmt::format("{} refinement band {}: need lower < upper, got [{:g}, {:g}] m", axis, k + 1,
                                     b.lower, b.upper));
    else if (b.lower < lo - tol || b.upper > hi + tol)
      problems.push_back(fmt::format("{} refinement band {}: [{:g}, {:g}] m must lie within the slider [{:g}, {:g}] m",
                                     axis, k + 1, b.lower, b.upper, lo, hi));
    if (!(b.amount > 0) || !std::isfinite(b.amount))
      problems.push_back(fmt::format("{} refinement band {}: amount must be > 0 (density factor), got {:g}", axis,
                                     k + 1, b.amount));
  }
}

// Control-volume widths of the sample points (half cells at the ends): the quadrature of the smoothing kernel.
std::vector<double> dual_widths(const std::vector<double>& s) {
  const std::size_t n = s.size();
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double left = i > 0 ? s[i] - s[i - 1] : 0.0;
    const double right = i + 1 < n ? s[i + 1] - s[i] : 0.0;
    d[i] = 0.5 * (left + right);
  }
  return d;
}

// sum_m q_m exp(-a |s_i - s_m|) for every i, by one forward and one backward recursion (exact, O(n)).
std::vector<double> exponential_sum(const std::vector<double>& s, const std::vector<double>& q, double a) {
  const std::size_t n = s.size();
  std::vector<double> fwd(n), bwd(n), out(n);
  fwd[0] = q[0];
  for (std::size_t i = 1; i < n; ++i) fwd[i] = q[i] + std::exp(-a * (s[i] - s[i - 1])) * fwd[i - 1];
  bwd[n - 1] = q[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) bwd[i] = q[i] + std::exp(-a * (s[i + 1] - s[i])) * bwd[i + 1];
  for (std::size_t i = 0; i < n; ++i) out[i] = fwd[i] + bwd[i] - q[i];
  return out;
}

// Gradients this small (P in units of pa, or g scaled by its range, per unit of x / L) are round-off of a uniform
// field.
constexpr double kNoiseGradient = 1e-8;

double cell_ratio(double a, double b) { return std::min(a, b) / std::max(a, b); }

// Indices of the edges strictly inside the grid, those closest to a node (to_faces false) or to their cell's
// midpoint (true) first, the distance in units of the cell holding the edge.
std::vector<std::size_t> snap_order(const core::Grid1D& grid, const std::vector<double>& edges, bool to_faces) {
  const auto& x = grid.nodes();
  std::vector<std::pair<double, std::size_t>> cand;
  for (std::size_t q = 0; q < edges.size(); ++q) {
    const double e = edges[q];
    if (!std::isfinite(e) || !(e > x.front() && e < x.back())) continue;
    const std::size_t k = grid.locate(e);
    const double h = x[k + 1] - x[k];
    cand.push_back({(to_faces ? std::abs(e - 0.5 * (x[k] + x[k + 1])) : std::min(e - x[k], x[k + 1] - e)) / h, q});
  }
  std::stable_sort(cand.begin(), cand.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::size_t> out;
  for (const auto& c : cand) out.push_back(c.second);
  return out;
}

// The cell [x_k, x_k+1] of the current nodes holding v (x_0 < v < x_n-1).
std::size_t cell_of(const std::vector<double>& x, double v) {
  const auto it = std::upper_bound(x.begin(), x.end(), v);
  return std::clamp<std::size_t>(static_cast<std::size_t>(it - x.begin()), 1, x.size() - 1) - 1;
}

// Moves the nodes first, first + 1, ... of x to `moved`, unless that breaks the order or leaves a pair of adjacent
// cells among those the move changes below min(min_ratio, the pair's ratio before). Returns whether it moved them.
// The rule both snapping kinds share (docs/grids.md 4).
bool move_if_graded(std::vector<double>& x, std::size_t first, std::initializer_list<double> moved, double min_ratio) {
  const std::size_t n = x.size(), last = first + moved.size() - 1;
  double prev = first > 0 ? x[first - 1] : -std::numeric_limits<double>::infinity();
  for (double v : moved) {
    if (!(v > prev)) return false;
    prev = v;
  }
  if (last + 1 < n && !(prev < x[last + 1])) return false;
  auto cell = [&](std::size_t c) { return x[c + 1] - x[c]; };
  // Cells first-1 .. last change: the pairs (first-2, first-1) .. (last, last+1) that exist are checked.
  const std::size_t a0 = first >= 2 ? first - 2 : 0, a1 = std::min(last, n - 3);
  std::vector<double> before, r_old;
  for (std::size_t a = a0; a <= a1; ++a) r_old.push_back(cell_ratio(cell(a), cell(a + 1)));
  std::size_t i = first;
  for (double v : moved) before.push_back(x[i]), x[i++] = v;
  for (std::size_t a = a0; a <= a1; ++a)
    if (cell_ratio(cell(a), cell(a + 1)) < std::min(min_ratio, r_old[a - a0])) {
      std::copy(before.begin(), before.end(), x.begin() + static_cast<long>(first));
      return false;
    }
  return true;
}

// Raw weight of every grid line along `axis` (0: lines x = x_i, 1: lines y = y_j) from a nodal field F
// (index i + nx j): at a node the larger of the two one-sided difference magnitudes |dF| / (dx / scale) along
// the axis, then the maximum (ipmax 0) or the average (ipmax 1) over the nodes of the line.
std::vector<double> line_weights(const core::Grid2D& grid, const std::vector<double>& F, int axis, int ipmax,
                                 double scale) {
  const std::size_t nx = grid.nx(), ny = grid.ny();
  const auto& g = axis == 0 ? grid.x : grid.y;
  const std::size_t n = g.size(), m = axis == 0 ? ny : nx;
  std::vector<double> w(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    double acc = 0.0;
    for (std::size_t l = 0; l < m; ++l) {
      auto at = [&](std::size_t kk) { return axis == 0 ? F[kk + nx * l] : F[l + nx * kk]; };
      double grad = 0.0;
      if (k > 0) grad = std::abs(at(k) - at(k - 1)) / ((g[k] - g[k - 1]) / scale);
      if (k + 1 < n) grad = std::max(grad, std::abs(at(k + 1) - at(k)) / ((g[k + 1] - g[k]) / scale));
      acc = ipmax == 0 ? std::max(acc, grad) : acc + grad;
    }
    w[k] = ipmax == 0 ? acc : acc / static_cast<double>(m);
  }
  return w;
}

// An edge a -> b parallel to the axis (0: an edge parallel to y, at x = c; 1: parallel to x, at y = c) within
// 1e-6 rad, and visible somewhere: the owning rail differs on its two sides at one of 8 points along it.
bool visible_axis_edge(const SurfaceModel& surface, Point2 a, Point2 b, int axis, double eps, double& c) {
  const double along = axis == 0 ? std::abs(b.y - a.y) : std::abs(b.x - a.x);
  const double across = axis == 0 ? std::abs(b.x - a.x) : std::abs(b.y - a.y);
  if (!(along > 0) || across > 1e-6 * along) return false;
  c = axis == 0 ? 0.5 * (a.x + b.x) : 0.5 * (a.y + b.y);
  for (int t = 0; t < 8; ++t) {
    const double f = (t + 0.5) / 8.0;
    const double px = a.x + f * (b.x - a.x), py = a.y + f * (b.y - a.y);
    if (axis == 0 ? surface.owner(c - eps, py) != surface.owner(c + eps, py)
                  : surface.owner(px, c - eps) != surface.owner(px, c + eps))
      return true;
  }
  return false;
}

// Trapezoid integral of a density linear between the sample points.
double integral(const std::vector<double>& s, const std::vector<double>& w) {
  double a = 0;
  for (std::size_t k = 0; k + 1 < s.size(); ++k) a += 0.5 * (w[k] + w[k + 1]) * (s[k + 1] - s[k]);
  return a;
}

// Growth of the wall zones' cells away from a zone: the floor's cell size is max_cell + kWallGrowth * distance, so
// neighbouring cells grow by about 1 + kWallGrowth (a jump from the zone's cells straight to the coarse ones put a
// 0.125 um cell beside a 1.4 um one and left most of the zone's gain unused on deep-walls: docs/grids.md 7).
constexpr double kWallGrowth = 0.5;

// Sample points that carry the graded floor beside each zone: its bounds, a point just outside each, and the
// nodes of the geometric series of cells growing from max_cell on both sides.
void add_zone_samples(const std::vector<WallZone>& zones, double size, std::vector<double>& extra) {
  const double delta = 1e-9 * size;
  for (const auto& z : zones) {
    for (double v : {z.lower - delta, z.lower, z.upper, z.upper + delta}) extra.push_back(v);
    double d = z.max_cell;
    for (int k = 0; k < 60 && d < size; ++k, d = d * (1 + kWallGrowth) + z.max_cell) {
      extra.push_back(z.lower - d);
      extra.push_back(z.upper + d);
    }
  }
}

// The density raised in and beside the wall zones so that n equidistributed nodes give cells of at most
// max_cell + kWallGrowth * (distance to the zone) there: w >= T / ((n - 1) h(s)), T the integral of the raised
// density (a fixed point; a contraction because the floor takes at most `share` of the nodes). When the floor would
// need more than that share, every zone's cells are scaled up by the same factor.
std::vector<double> wall_floor(const std::vector<double>& s, const std::vector<double>& w,
                               const std::vector<WallZone>& zones, std::size_t n, double share) {
  if (zones.empty() || n < 3) return w;
  auto cell = [&](double x, double scale) {  // the floor's cell size at x
    double h = std::numeric_limits<double>::infinity();
    for (const auto& z : zones) {
      const double d = x < z.lower ? z.lower - x : (x > z.upper ? x - z.upper : 0.0);
      h = std::min(h, scale * z.max_cell + kWallGrowth * d);
    }
    return h;
  };
  const double cells = static_cast<double>(n - 1);
  auto raised = [&](double T, double scale) {
    std::vector<double> out(w.size());
    for (std::size_t i = 0; i < s.size(); ++i) out[i] = std::max(w[i], T / (cells * cell(s[i], scale)));
    return out;
  };
  // Cells the floor alone would take where it governs: the integral of 1 / h over the samples where 1 / h exceeds
  // the plain density's share of cells, at the fixed point. Scale up until that is at most `share` of the cells.
  double scale = 1.0;
  std::vector<double> out;
  for (int round = 0; round < 60; ++round) {
    double T = integral(s, w);
    bool converged = false;
    for (int it = 0; it < 200; ++it) {
      out = raised(T, scale);
      const double T2 = integral(s, out);
      converged = std::abs(T2 - T) <= 1e-13 * T2;
      T = T2;
      if (converged || !std::isfinite(T) || T > 1e12 * integral(s, w)) break;
    }
    std::vector<double> floor_only(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) floor_only[i] = out[i] > w[i] ? out[i] : 0.0;
    const double taken = converged ? integral(s, floor_only) / T : 1.0;
    if (converged && taken <= share) return out;
    scale *= converged ? std::max(1.05, taken / share) : 2.0;
  }
  return w;  // not reached for share < 1: the floor vanishes as the scale grows
}

// One axis of adapt_grid: density on the old nodes plus the band and wall-zone bounds, equidistributed, snapped.
core::Grid1D adapt_axis(const core::Grid1D& old, std::vector<double> weights, double size, std::size_t n_new,
                        double difmax, double decay, const std::vector<RefinementBand>& bands,
                        const std::vector<double>& edges, bool snap, double min_ratio, bool faces,
                        const std::vector<int>& sides, double max_cell_factor, const std::vector<WallZone>& zones,
                        double zone_share) {
  if (*std::max_element(weights.begin(), weights.end()) <= kNoiseGradient)
    std::fill(weights.begin(), weights.end(), 0.0);
  std::vector<double> s = old.nodes();
  s.front() = 0.0;
  s.back() = size;
  // Band bounds become sample points (weights interpolated), each with a point just outside the band, so that
  // the density jumps at the bounds (over 1e-9 of the size) and a band narrower than a first-grid cell still acts.
  std::vector<double> extra;
  const double delta = 1e-9 * size;
  for (const auto& b : bands)
    for (double v : {b.lower - delta, b.lower, b.upper, b.upper + delta}) extra.push_back(v);
  add_zone_samples(zones, size, extra);
  if (!extra.empty()) {
    std::vector<double> s2 = s, w2 = weights;
    for (double v : extra) {
      const std::size_t k = old.locate(v);
      if (v <= s[k] || v >= s[k + 1]) continue;
      const double t = (v - s[k]) / (s[k + 1] - s[k]);
      s2.push_back(v);
      w2.push_back((1 - t) * weights[k] + t * weights[k + 1]);
    }
    std::vector<std::size_t> order(s2.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return s2[a] < s2[b]; });
    s.clear();
    weights.clear();
    for (std::size_t k : order)
      if (s.empty() || s2[k] > s.back()) s.push_back(s2[k]), weights.push_back(w2[k]);
  }
  const auto density = wall_floor(
      s, floor_density(s, density_from_weights(s, weights, difmax, decay, bands), max_cell_factor), zones, n_new,
      zone_share);
  auto grid = equidistribute(s, density, n_new);
  if (snap && !edges.empty())
    grid = faces ? snap_faces_to_edges(grid, edges, min_ratio, 1e-3, sides) : snap_to_edges(grid, edges, min_ratio);
  return grid;
}

}  // namespace

std::vector<std::string> AdaptiveGridOptions::validate(double length, double width) const {
  std::vector<std::string> p;
  auto check_axis = [&](const char* axis, double difmax, double decay, int ipmax, int mode) {
    if (!(difmax >= 1) || !std::isfinite(difmax))
      p.push_back(fmt::format("difmax_{} (Max/Min) must be >= 1 (1 = uniform grid), got {:g}", axis, difmax));
    if (!(decay >= 0) || !std::isfinite(decay))
      p.push_back(fmt::format("decay_{} must be >= 0 (0 spreads every weight over the whole slider), got {:g}", axis,
                              decay));
    if (ipmax != 0 && ipmax != 1)
      p.push_back(fmt::format("ipmax_{} must be 0 (maximum gradient) or 1 (average gradient), got {}", axis, ipmax));
    if (mode != 0 && mode != 1)
      p.push_back(
          fmt::format("adapt_mode_{} must be 1 (pressure gradient) or 0 (geometry gradient), got {}", axis, mode));
  };
  check_axis("x", difmax_x, decay_x, ipmax_x, adapt_mode_x);
  check_axis("y", difmax_y, decay_y, ipmax_y, adapt_mode_y);
  if (!(length > 0) || !(width > 0))
    p.push_back(fmt::format("slider size must be positive, got {:g} x {:g} m", length, width));
  else {
    check_bands("x", x_bands, 0.0, length, p);
    check_bands("y", y_bands, 0.0, width, p);
  }
  for (auto [axis, gw] : {std::pair{"x", geometry_weight_x}, std::pair{"y", geometry_weight_y}})
    if (!(gw >= 0) || !std::isfinite(gw))
      p.push_back(fmt::format("geometry_weight_{} must be >= 0 (0 = pressure gradient only), got {:g}", axis, gw));
  if (!(snap_min_cell_ratio > 0 && snap_min_cell_ratio < 1))
    p.push_back(fmt::format("snap_min_cell_ratio must lie in (0, 1), got {:g}", snap_min_cell_ratio));
  if (!(wall_film_fraction >= 0) || !std::isfinite(wall_film_fraction))
    p.push_back(fmt::format("wall_film_fraction must be >= 0 (0: walls get no zones), got {:g}", wall_film_fraction));
  if (!(wall_node_share > 0 && wall_node_share < 1))
    p.push_back(fmt::format("wall_node_share must lie in (0, 1), got {:g}", wall_node_share));
  if (!(max_cell_factor == 0 || max_cell_factor > 1) || !std::isfinite(max_cell_factor))
    p.push_back(fmt::format("max_cell_factor must be 0 (no floor) or > 1 (largest cell over the uniform one), got {:g}",
                            max_cell_factor));
  return p;
}

std::vector<double> floor_density(const std::vector<double>& s, const std::vector<double>& w, double factor) {
  if (s.size() != w.size() || s.size() < 2)
    throw ConfigError(fmt::format("floor_density: {} sample points and {} densities (need equal counts, >= 2)",
                                  s.size(), w.size()));
  if (!(factor > 0)) return w;
  const double span = s.back() - s.front();
  auto mean_floored = [&](double f) {  // (1 / span) integral of max(w, f), trapezoid on the samples
    double a = 0;
    for (std::size_t k = 0; k + 1 < s.size(); ++k) a += 0.5 * (std::max(w[k], f) + std::max(w[k + 1], f)) * (s[k + 1] - s[k]);
    return a / span;
  };
  const double wmax = *std::max_element(w.begin(), w.end());
  if (factor <= 1) return std::vector<double>(w.size(), wmax);
  // g(f) = f - mean(max(w, f)) / factor rises strictly (slope >= 1 - 1 / factor > 0): bisection on [0, wmax].
  double lo = 0, hi = wmax;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * wmax; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mid - mean_floored(mid) / factor < 0 ? lo : hi) = mid;
  }
  std::vector<double> out(w);
  for (double& v : out) v = std::max(v, hi);
  return out;
}

std::vector<double> density_from_weights(const std::vector<double>& s, const std::vector<double>& weights,
                                         double difmax, double decay, const std::vector<RefinementBand>& bands) {
  std::vector<std::string> problems;
  check_samples("density", s, problems);
  if (weights.size() != s.size())
    problems.push_back(fmt::format("density: {} weights for {} sample points", weights.size(), s.size()));
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!(weights[i] >= 0) || !std::isfinite(weights[i])) {
      problems.push_back(fmt::format("density: weight {} must be finite and >= 0, got {:g}", i, weights[i]));
      break;
    }
  if (!(difmax >= 1) || !std::isfinite(difmax))
    problems.push_back(fmt::format("density: difmax (Max/Min) must be >= 1, got {:g}", difmax));
  if (!(decay >= 0) || !std::isfinite(decay))
    problems.push_back(fmt::format("density: decay must be >= 0, got {:g}", decay));
  if (problems.empty()) check_bands("density", bands, s.front(), s.back(), problems);
  if (!problems.empty()) fail("invalid adaptive grid density", problems);

  const std::size_t n = s.size();
  const double a = decay / (s.back() - s.front());
  const auto dw = dual_widths(s);
  std::vector<double> q(n);
  for (std::size_t i = 0; i < n; ++i) q[i] = dw[i] * weights[i];
  const auto num = exponential_sum(s, q, a), den = exponential_sum(s, dw, a);
  std::vector<double> smooth(n);
  for (std::size_t i = 0; i < n; ++i) smooth[i] = num[i] / den[i];
  const auto [lo, hi] = std::minmax_element(smooth.begin(), smooth.end());
  const double smin = *lo, smax = *hi;
  std::vector<double> d(n, 1.0);
  // Differences below 1e-10 of the largest weight are round-off of the sums (e.g. decay 0: one global mean).
  if (smax > 0 && smax - smin > 1e-10 * smax)
    for (std::size_t i = 0; i < n; ++i) d[i] = 1.0 + (difmax - 1.0) * (smooth[i] - smin) / (smax - smin);
  for (const auto& b : bands)
    for (std::size_t i = 0; i < n; ++i)
      if (s[i] >= b.lower && s[i] <= b.upper) d[i] *= b.amount;
  return d;
}

core::Grid1D equidistribute(const std::vector<double>& s, const std::vector<double>& w, std::size_t n) {
  std::vector<std::string> problems;
  check_samples("equidistribution", s, problems);
  if (w.size() != s.size())
    problems.push_back(fmt::format("equidistribution: {} densities for {} sample points", w.size(), s.size()));
  for (std::size_t i = 0; i < w.size(); ++i)
    if (!(w[i] > 0) || !std::isfinite(w[i])) {
      problems.push_back(fmt::format("equidistribution: density {} must be finite and > 0, got {:g}", i, w[i]));
      break;
    }
  if (n < 2) problems.push_back(fmt::format("equidistribution: need at least 2 nodes, got {}", n));
  if (!problems.empty()) fail("invalid equidistribution", problems);

  if (std::all_of(w.begin(), w.end(), [&](double v) { return v == w.front(); }))
    return core::make_uniform_grid(s.front(), s.back(), n);
  const std::size_t m = s.size();
  std::vector<double> cum(m, 0.0);  // integral of w from s_front to s_k (exact: trapezoid on linear pieces)
  for (std::size_t k = 1; k < m; ++k) cum[k] = cum[k - 1] + 0.5 * (w[k - 1] + w[k]) * (s[k] - s[k - 1]);
  const double total = cum.back();
  std::vector<double> x(n);
  x.front() = s.front();
  x.back() = s.back();
  std::size_t k = 0;
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double target = total * static_cast<double>(i) / static_cast<double>(n - 1);
    while (k + 2 < m && cum[k + 1] < target) ++k;
    // On [s_k, s_k+1]: w0 t + slope t^2 / 2 = r, the root in [0, h] in the form free of cancellation.
    const double h = s[k + 1] - s[k], w0 = w[k], slope = (w[k + 1] - w[k]) / h;
    const double r = std::max(target - cum[k], 0.0);
    const double disc = std::max(w0 * w0 + 2.0 * slope * r, 0.0);
    const double t = 2.0 * r / (w0 + std::sqrt(disc));
    x[i] = s[k] + std::min(t, h);
  }
  return core::Grid1D(std::move(x));  // strictly increasing because w > 0 (Grid1D checks)
}

core::Grid1D snap_to_edges(const core::Grid1D& grid, const std::vector<double>& edges, double min_cell_ratio) {
  if (!(min_cell_ratio > 0 && min_cell_ratio < 1))
    throw ConfigError(fmt::format("snap to edges: min_cell_ratio must lie in (0, 1), got {:g}", min_cell_ratio));
  std::vector<double> x = grid.nodes();
  const std::size_t n = x.size();
  if (n < 3) return grid;
  std::vector<char> locked(n, 0);
  locked.front() = locked.back() = 1;
  for (std::size_t q : snap_order(grid, edges, false)) {
    const double e = edges[q];
    // Nearest node on the current grid (earlier snaps may have moved the neighbours).
    const std::size_t k = cell_of(x, e);
    const std::size_t p = (e - x[k] <= x[k + 1] - e) ? k : k + 1;
    if (x[p] == e) {  // already on a node
      locked[p] = 1;
      continue;
    }
    if (!locked[p] && move_if_graded(x, p, {e}, min_cell_ratio)) locked[p] = 1;
  }
  return core::Grid1D(std::move(x));
}

core::Grid1D snap_faces_to_edges(const core::Grid1D& grid, const std::vector<double>& edges, double min_cell_ratio,
                                 double offset_fraction, const std::vector<int>& sides) {
  if (!(min_cell_ratio > 0 && min_cell_ratio < 1))
    throw ConfigError(fmt::format("snap faces to edges: min_cell_ratio must lie in (0, 1), got {:g}", min_cell_ratio));
  if (!(offset_fraction >= 0 && offset_fraction < 0.5))
    throw ConfigError(
        fmt::format("snap faces to edges: offset_fraction must lie in [0, 0.5), got {:g}", offset_fraction));
  if (!sides.empty() && sides.size() != edges.size())
    throw ConfigError(fmt::format("snap faces to edges: {} sides for {} edges", sides.size(), edges.size()));
  for (int side : sides)
    if (side != -1 && side != 1)
      throw ConfigError(fmt::format("snap faces to edges: a side must be -1 (below) or +1 (above), got {}", side));
  std::vector<double> x = grid.nodes();
  const std::size_t n = x.size();
  if (n < 4) return grid;
  std::vector<char> locked(n, 0);
  locked.front() = locked.back() = 1;
  for (std::size_t q : snap_order(grid, edges, true)) {
    const std::size_t k = cell_of(x, edges[q]);
    if (locked[k] && locked[k + 1]) continue;
    // The face target is t = e + side f h', h' the cell's new width. Both nodes free: they shift together and the
    // cell keeps its width. One of them an end node or placed for another edge: only the other moves.
    const double e = edges[q], f = (sides.empty() ? -1 : sides[q]) * offset_fraction, xk = x[k], xk1 = x[k + 1];
    bool moved;
    if (!locked[k] && !locked[k + 1]) {
      const double d = e + f * (xk1 - xk) - 0.5 * (xk + xk1);
      moved = move_if_graded(x, k, {xk + d, xk1 + d}, min_cell_ratio);
    } else if (locked[k + 1]) {  // h' = 2 (x_k+1 - t)
      const double t = (e + 2 * f * xk1) / (1 + 2 * f);
      moved = move_if_graded(x, k, {2 * t - xk1}, min_cell_ratio);
    } else {  // h' = 2 (t - x_k)
      const double t = (e - 2 * f * xk) / (1 - 2 * f);
      moved = move_if_graded(x, k + 1, {2 * t - xk}, min_cell_ratio);
    }
    if (moved) locked[k] = locked[k + 1] = 1;
  }
  return core::Grid1D(std::move(x));
}

std::vector<double> rail_edge_coordinates(const SliderGeometry& slider, int axis) {
  if (axis != 0 && axis != 1) throw ConfigError(fmt::format("rail edge coordinates: axis must be 0 (x) or 1 (y), got {}", axis));
  const SurfaceModel surface(slider);
  const double size = axis == 0 ? slider.length : slider.width;
  const double tol = 1e-9 * size, eps = 1e-7 * std::max(slider.length, slider.width);
  std::vector<double> out;
  for (const auto& rail : slider.rails) {
    const std::size_t nv = rail.vertices.size();
    for (std::size_t k = 0; k < nv; ++k) {
      const Point2 a = rail.vertices[k], b = rail.vertices[(k + 1) % nv];
      double c = 0;
      if (visible_axis_edge(surface, a, b, axis, eps, c) && c > tol && c < size - tol) out.push_back(c);
    }
  }
  if (axis == 0 && slider.taper_length > tol && slider.taper_length < size - tol && slider.taper_angle != 0)
    out.push_back(slider.taper_length);
  std::sort(out.begin(), out.end());
  std::vector<double> merged;
  for (double c : out)
    if (merged.empty() || c - merged.back() > tol) merged.push_back(c);
  return merged;
}

std::vector<int> raised_sides(const SliderGeometry& slider, int axis, const std::vector<double>& edges) {
  if (axis != 0 && axis != 1) throw ConfigError(fmt::format("raised sides: axis must be 0 (x) or 1 (y), got {}", axis));
  const SurfaceModel surface(slider);
  const double across = axis == 0 ? slider.width : slider.length;
  const double eps = 1e-7 * std::max(slider.length, slider.width);
  std::vector<int> out;
  for (double e : edges) {
    double sum = 0;  // offset above minus below, summed where they differ
    for (int q = 0; q < 512; ++q) {
      const double t = across * (q + 0.5) / 512;
      const double below = axis == 0 ? surface.offset(e - eps, t) : surface.offset(t, e - eps);
      const double above = axis == 0 ? surface.offset(e + eps, t) : surface.offset(t, e + eps);
      sum += above - below;
    }
    out.push_back(sum > 0 ? -1 : 1);  // deeper above: the raised side is below
  }
  return out;
}

std::vector<WallZone> wall_zones(const SliderGeometry& slider, int axis, double fraction, const Attitude* attitude,
                                 double reference_cell) {
  if (axis != 0 && axis != 1) throw ConfigError(fmt::format("wall zones: axis must be 0 (x) or 1 (y), got {}", axis));
  if (!(fraction > 0)) return {};
  const SurfaceModel surface(slider);
  const double size = axis == 0 ? slider.length : slider.width;
  const double eps = 1e-7 * std::max(slider.length, slider.width);
  std::vector<WallZone> zones;
  for (const auto& rail : slider.rails) {
    const std::size_t nv = rail.vertices.size();
    double area2 = 0;  // twice the signed area: > 0 counter-clockwise in (x, y)
    for (std::size_t k = 0; k < nv; ++k) {
      const Point2 a = rail.vertices[k], b = rail.vertices[(k + 1) % nv];
      area2 += a.x * b.y - b.x * a.y;
    }
    for (std::size_t k = 0; k < nv && k < rail.wall.size(); ++k) {
      const int w = rail.wall[k];
      if (w <= 0 || static_cast<std::size_t>(w) > slider.wall_profiles.size()) continue;
      const WallProfile& prof = slider.wall_profiles[static_cast<std::size_t>(w - 1)];
      const Point2 a = rail.vertices[k], b = rail.vertices[(k + 1) % nv];
      double c = 0;
      if (!visible_axis_edge(surface, a, b, axis, eps, c)) continue;
      const double along = axis == 0 ? std::abs(b.y - a.y) : std::abs(b.x - a.x);
      // Outward normal of a counter-clockwise polygon's edge a -> b: (dy, -dx).
      const double normal = axis == 0 ? (b.y - a.y) : -(b.x - a.x);
      const double out = normal * area2 > 0 ? 1.0 : -1.0;
      const double t0 = axis == 0 ? std::min(a.y, b.y) : std::min(a.x, b.x);
      // Only the part of a wall that stands proud of its own rail (shallower than the rail's top: a rim) is a
      // film minimum the faces cannot represent; a wall that descends from its rail's top is a softened step,
      // which the snapped faces and the exact moments already represent (model1's 0.2-4 um walls: 401^2 and
      // 801^2 agree to 0.01 % in hm without zones, docs/grids.md 7).
      const double top = rail.kind == RailKind::Step ? rail.recess[0] : -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i + 1 < prof.distance.size(); ++i) {
        const double d0 = prof.distance[i], d1 = prof.distance[i + 1], dr = prof.recess[i + 1] - prof.recess[i];
        if (!(d1 > d0) || dr == 0) continue;
        if (!(std::min(prof.recess[i], prof.recess[i + 1]) < top - 1e-3 * std::abs(dr))) continue;
        const double slope = std::abs(dr) / (d1 - d0);
        double cap = (d1 - d0) / 4;
        if (attitude) {
          // Films at the segment's ends (just inside it) and on the rail's top just inside the edge, the smallest
          // of three points along the edge each (away from the corners, where another edge's wall may stand).
          auto film_at = [&](double d) {
            double h = std::numeric_limits<double>::infinity();
            for (double f : {0.25, 0.5, 0.75}) {
              const double u = c + out * d, v = t0 + f * along;
              const double x = axis == 0 ? u : v, y = axis == 0 ? v : u;
              if (x >= 0 && x <= slider.length && y >= 0 && y <= slider.width)
                h = std::min(h, surface.spacing(*attitude, x, y));
            }
            return std::max(h, 1e-10);
          };
          const double h0 = film_at(d0 + 1e-3 * (d1 - d0)), h1 = film_at(d1 - 1e-3 * (d1 - d0));
          const double htop = film_at(-std::max(1e-3 * (d1 - d0), eps));
          if (!std::isfinite(h0) || !std::isfinite(h1) || !std::isfinite(htop)) continue;
          const double film = std::min(h0, h1);
          // The film changes by less than the fraction across the segment: nothing to resolve.
          if (std::abs(dr) <= fraction * film) continue;
          // The segment's resistance to flow across it, as extra length of the rail's film: integral of
          // (htop / h)^3 ds - length with h linear from h0 to h1. Below a quarter of the plain cell it cannot
          // matter (model1's 0.6 um rim at x = 241 um: its resolution changed the load by 1e-5 relative).
          const double len = d1 - d0;
          const double extra = htop * htop * htop * len * (h0 + h1) / (2 * h0 * h0 * h1 * h1) - len;
          if (reference_cell > 0 && extra < 0.25 * reference_cell) continue;
          // At least four cells across it, more where the film is thin against the slope.
          cap = std::max(fraction * film / slope, len / 16);
          cap = std::min(cap, len / 4);
        }
        const double lo = std::max(0.0, c + std::min(out * d0, out * d1));
        const double hi = std::min(size, c + std::max(out * d0, out * d1));
        if (hi > lo) zones.push_back({lo, hi, cap, c});
      }
    }
  }
  std::sort(zones.begin(), zones.end(), [](const WallZone& p, const WallZone& q) { return p.lower < q.lower; });
  return zones;
}

std::string WallResolution::note() const {
  if (unresolved == 0) return {};
  return fmt::format("{} of {} wall zones under-resolved (worst: the wall at {} = {:.2f} um has cells up to {:.3g} um "
                     "where its profile needs {:.3g} um); the error estimate does not include that error",
                     unresolved, zones, worst_axis == 0 ? "x" : "y", worst_edge * 1e6, worst_cell * 1e6,
                     worst_max_cell * 1e6);
}

WallResolution check_wall_resolution(const core::Grid2D& grid, const SliderGeometry& slider, double fraction,
                                     const Attitude* attitude, double slack) {
  WallResolution r;
  for (int axis : {0, 1}) {
    const auto& g = axis == 0 ? grid.x : grid.y;
    const double cell = (axis == 0 ? slider.length : slider.width) / static_cast<double>(std::max<std::size_t>(g.size(), 2) - 1);
    for (const auto& z : wall_zones(slider, axis, fraction, attitude, cell)) {
      ++r.zones;
      double largest = 0;  // cells whose midpoint lies in the zone, or that hold the whole zone
      for (std::size_t k = 0; k + 1 < g.size(); ++k) {
        const double a = g[k], b = g[k + 1], m = 0.5 * (a + b);
        if ((m >= z.lower && m <= z.upper) || (a <= z.lower && b >= z.upper)) largest = std::max(largest, b - a);
      }
      const double ratio = largest / z.max_cell;
      if (ratio > slack) ++r.unresolved;
      if (ratio > r.worst_ratio)
        r.worst_ratio = ratio, r.worst_edge = z.edge, r.worst_axis = axis, r.worst_cell = largest,
        r.worst_max_cell = z.max_cell;
    }
  }
  return r;
}

core::Grid2D adapt_grid(const core::Grid2D& grid, const std::vector<double>& P, std::size_t nx_new,
                        std::size_t ny_new, const SliderGeometry& slider, const AdaptiveGridOptions& options,
                        const Attitude* attitude) {
  auto problems = options.validate(slider.length, slider.width);
  const std::size_t nx = grid.nx(), ny = grid.ny();
  if (nx < 2 || ny < 2) problems.push_back(fmt::format("the first grid must have at least 2 x 2 nodes, got {} x {}", nx, ny));
  if (nx_new < 2 || ny_new < 2)
    problems.push_back(fmt::format("the new grid must have at least 2 x 2 nodes, got {} x {}", nx_new, ny_new));
  if (problems.empty())
    if (auto problem = grid_coverage_problem(grid, slider.length, slider.width); !problem.empty())
      problems.push_back("the first grid: " + problem);
  const bool need_p = options.adapt_mode_x == 1 || options.adapt_mode_y == 1;
  if (problems.empty() && (need_p || !P.empty())) {
    if (P.size() != nx * ny)
      problems.push_back(fmt::format("pressure: {} values for a {} x {} grid (need {}, x index fastest)", P.size(), nx,
                                     ny, nx * ny));
    else
      for (std::size_t k = 0; k < P.size(); ++k)
        if (!std::isfinite(P[k])) {
          problems.push_back(fmt::format("pressure: value {} (i = {}, j = {}) is not finite", k, k % nx, k / nx));
          break;
        }
  }
  if (!problems.empty()) fail("adaptive grid", problems);

  // The surface offset g at the nodes, scaled by its range, where a weight needs it.
  std::vector<double> G;
  const bool need_g = options.adapt_mode_x == 0 || options.adapt_mode_y == 0 ||
                      (options.adapt_mode_x == 1 && options.geometry_weight_x > 0) ||
                      (options.adapt_mode_y == 1 && options.geometry_weight_y > 0);
  if (need_g) {
    const SurfaceModel surface(slider);
    G.resize(nx * ny);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) G[i + nx * j] = surface.offset(grid.x[i], grid.y[j]);
    const auto [lo, hi] = std::minmax_element(G.begin(), G.end());
    const double range = *hi - *lo, base = *lo;
    for (double& v : G) v = range > 0 ? (v - base) / range : 0.0;
  }
  const double L = slider.length;
  auto weights = [&](int axis, int mode, int ipmax, double geometry_weight) {
    if (mode == 0) return line_weights(grid, G, axis, ipmax, L);
    auto w = line_weights(grid, P, axis, ipmax, L);
    const double wmax = *std::max_element(w.begin(), w.end());
    if (wmax <= kNoiseGradient) return std::vector<double>(w.size(), 0.0);  // uniform pressure: uniform grid
    for (double& v : w) v /= wmax;
    if (geometry_weight > 0) {
      const auto wg = line_weights(grid, G, axis, ipmax, L);
      const double gmax = *std::max_element(wg.begin(), wg.end());
      if (gmax > 0)
        for (std::size_t k = 0; k < w.size(); ++k) w[k] += geometry_weight * wg[k] / gmax;
    }
    return w;
  };
  auto wx = weights(0, options.adapt_mode_x, options.ipmax_x, options.geometry_weight_x);
  auto wy = weights(1, options.adapt_mode_y, options.ipmax_y, options.geometry_weight_y);
  core::Grid2D out;
  const auto zx = wall_zones(slider, 0, options.wall_film_fraction, attitude,
                             slider.length / static_cast<double>(std::max<std::size_t>(nx_new, 2) - 1));
  const auto zy = wall_zones(slider, 1, options.wall_film_fraction, attitude,
                             slider.width / static_cast<double>(std::max<std::size_t>(ny_new, 2) - 1));
  // Edges inside a wall zone get a node, not a face: the zone's cells resolve the wall, and a face put just beside
  // such an edge takes the wall's extreme film (a rim's top) over the whole link; with a node on the edge each
  // face samples one smooth side (docs/grids.md 7).
  auto split = [](const std::vector<double>& edges, const std::vector<WallZone>& zones, bool walled) {
    std::vector<double> kept;
    for (double e : edges)
      if (std::any_of(zones.begin(), zones.end(), [&](const WallZone& z) { return e >= z.lower && e <= z.upper; }) ==
          walled)
        kept.push_back(e);
    return kept;
  };
  const auto ax = options.snap_to_rail_edges ? rail_edge_coordinates(slider, 0) : std::vector<double>{};
  const auto ay = options.snap_to_rail_edges ? rail_edge_coordinates(slider, 1) : std::vector<double>{};
  const auto ex = split(ax, zx, false), ey = split(ay, zy, false);
  const auto wx_edges = split(ax, zx, true), wy_edges = split(ay, zy, true);
  // x edges: the face upstream (below); y edges: the face on the raised side.
  const auto sy = options.snap_to_rail_edges && options.snap_y_faces ? raised_sides(slider, 1, ey) : std::vector<int>{};
  out.x = adapt_axis(grid.x, std::move(wx), slider.length, nx_new, options.difmax_x, options.decay_x, options.x_bands,
                     ex, options.snap_to_rail_edges, options.snap_min_cell_ratio, options.snap_x_faces, {},
                     options.max_cell_factor, zx, options.wall_node_share);
  if (!wx_edges.empty()) out.x = snap_to_edges(out.x, wx_edges, options.snap_min_cell_ratio);
  out.y = adapt_axis(grid.y, std::move(wy), slider.width, ny_new, options.difmax_y, options.decay_y, options.y_bands,
                     ey, options.snap_to_rail_edges, options.snap_min_cell_ratio, options.snap_y_faces, sy,
                     options.max_cell_factor, zy, options.wall_node_share);
  if (!wy_edges.empty()) out.y = snap_to_edges(out.y, wy_edges, options.snap_min_cell_ratio);
  return out;
}

}  // namespace hdi::airbearing
