#include "hdi/core/grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hdi/core/error.hpp"

namespace hdi::core {

Grid1D::Grid1D(std::vector<double> nodes) : nodes_(std::move(nodes)) {
  if (nodes_.size() < 2) throw ConfigError(fmt::format("grid: need at least 2 nodes, got {}", nodes_.size()));
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    if (!std::isfinite(nodes_[i])) throw ConfigError(fmt::format("grid: node {} is not finite", i));
    if (i > 0 && !(nodes_[i] > nodes_[i - 1]))
      throw ConfigError(fmt::format("grid: nodes must increase strictly, but node {} ({:g}) <= node {} ({:g})", i,
                                    nodes_[i], i - 1, nodes_[i - 1]));
  }
}

double Grid1D::empty_grid() {
  throw ConfigError("grid: it has no nodes (a default-constructed Grid1D; give at least 2 nodes)");
}

std::size_t Grid1D::locate(double x) const {
  if (nodes_.size() < 2) empty_grid();
  auto it = std::upper_bound(nodes_.begin(), nodes_.end(), x);
  std::ptrdiff_t i = (it - nodes_.begin()) - 1;
  return static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(i, 0, static_cast<std::ptrdiff_t>(nodes_.size()) - 2));
}

std::vector<double> Grid1D::dual_edges() const {
  if (nodes_.size() < 2) empty_grid();
  std::vector<double> e(nodes_.size() + 1);
  e.front() = nodes_.front();
  e.back() = nodes_.back();
  for (std::size_t i = 1; i < nodes_.size(); ++i) e[i] = 0.5 * (nodes_[i - 1] + nodes_[i]);
  return e;
}

Grid1D make_uniform_grid(double a, double b, std::size_t n) {
  if (n < 2) throw ConfigError(fmt::format("uniform grid: need n >= 2, got {}", n));
  if (!(b > a)) throw ConfigError(fmt::format("uniform grid: need b > a, got [{:g}, {:g}]", a, b));
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1);
  x.back() = b;
  return Grid1D(std::move(x));
}

std::vector<std::string> GeometricSeriesSpec::validate(double a, double b) const {
  std::vector<std::string> problems;
  if (total_points < 2) problems.push_back(fmt::format("total points must be >= 2, got {}", total_points));
  if (!(b > a)) problems.push_back(fmt::format("interval must have b > a, got [{:g}, {:g}]", a, b));
  const std::size_t sections = ratios.size();
  if (sections < 1) problems.push_back("need one ratio per section (at least 1)");
  if (control_points.size() + 1 != sections || control_index.size() + 1 != sections)
    problems.push_back(fmt::format("{} sections need {} control points and {} control indices, got {} and {}",
                                   sections, sections ? sections - 1 : 0, sections ? sections - 1 : 0,
                                   control_points.size(), control_index.size()));
  for (std::size_t k = 0; k < ratios.size(); ++k)
    if (!(ratios[k] > 0) || !std::isfinite(ratios[k]))
      problems.push_back(fmt::format("ratio {} must be a positive number, got {:g}", k + 1, ratios[k]));
  double prev_x = a;
  std::size_t prev_i = 1;
  for (std::size_t k = 0; k < control_points.size() && k < control_index.size(); ++k) {
    if (!(control_points[k] > prev_x) || !(control_points[k] < b))
      problems.push_back(fmt::format("control point {} ({:g}) must lie strictly inside ({:g}, {:g}) and increase",
                                     k + 2, control_points[k], prev_x, b));
    if (control_index[k] <= prev_i || control_index[k] >= total_points)
      problems.push_back(fmt::format("control index {} ({}) must increase and lie in ({}, {})", k + 2,
                                     control_index[k], prev_i, total_points));
    prev_x = control_points[k];
    prev_i = control_index[k];
  }
  return problems;
}

Grid1D make_geometric_series_grid(double a, double b, const GeometricSeriesSpec& spec) {
  auto problems = spec.validate(a, b);
  if (!problems.empty()) {
    std::string msg = "geometric series grid:";
    for (auto& p : problems) msg += "\n  - " + p;
    throw ConfigError(msg);
  }
  std::vector<double> xs{a};
  std::vector<std::size_t> is{1};
  xs.insert(xs.end(), spec.control_points.begin(), spec.control_points.end());
  is.insert(is.end(), spec.control_index.begin(), spec.control_index.end());
  xs.push_back(b);
  is.push_back(spec.total_points);
  std::vector<double> nodes(spec.total_points);
  for (std::size_t k = 0; k + 1 < xs.size(); ++k) {
    const std::size_t i0 = is[k] - 1, i1 = is[k + 1] - 1, m = i1 - i0;  // m intervals
    const double r = spec.ratios[k], len = xs[k + 1] - xs[k];
    // spacings d, d r, ..., d r^(m-1) summing to len
    const double sum = std::abs(r - 1.0) < 1e-12 ? static_cast<double>(m)
                                                 : (std::pow(r, static_cast<double>(m)) - 1.0) / (r - 1.0);
    double d = len / sum, x = xs[k];
    nodes[i0] = xs[k];
    for (std::size_t j = 1; j < m; ++j) {
      x += d;
      nodes[i0 + j] = x;
      d *= r;
    }
    nodes[i1] = xs[k + 1];
  }
  return Grid1D(std::move(nodes));
}

Grid1D mirror_grid(const Grid1D& half) {
  const auto& h = half.nodes();
  if (h.size() < 2) throw ConfigError("mirror_grid: the half grid needs at least 2 nodes");
  const double c = h.back();
  std::vector<double> nodes(h);
  for (std::size_t k = h.size() - 1; k-- > 0;) nodes.push_back(2 * c - h[k]);
  return Grid1D(std::move(nodes));
}

}  // namespace hdi::core
