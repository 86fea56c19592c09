#pragma once
/// \file Non-uniform 1-D grids, 2-D tensor grids, and the CML piecewise geometric-series generator.
#include <string>
#include <vector>

namespace hdi::core {

/// A strictly increasing set of node coordinates [m] (or any unit the caller keeps consistent).
class Grid1D {
 public:
  Grid1D() = default;
  /// Takes the nodes; throws ConfigError unless there are at least 2 finite, strictly increasing values.
  explicit Grid1D(std::vector<double> nodes);
  std::size_t size() const noexcept { return nodes_.size(); }
  double operator[](std::size_t i) const { return nodes_[i]; }
  const std::vector<double>& nodes() const noexcept { return nodes_; }
  /// The first / last node; a default-constructed (empty) grid throws ConfigError here, in length(), locate() and
  /// dual_edges(), instead of reading nothing.
  double front() const { return nodes_.empty() ? empty_grid() : nodes_.front(); }
  double back() const { return nodes_.empty() ? empty_grid() : nodes_.back(); }
  double length() const { return back() - front(); }
  /// Spacing x[i+1] - x[i].
  double spacing(std::size_t i) const { return nodes_[i + 1] - nodes_[i]; }
  /// Index i with x[i] <= x < x[i+1], clamped to [0, size-2].
  std::size_t locate(double x) const;
  /// Control-volume boundaries of a node-centred scheme: x[0], midpoints, x[n-1] (size n+1).
  std::vector<double> dual_edges() const;

 private:
  [[noreturn]] static double empty_grid();
  std::vector<double> nodes_;
};

/// n nodes spaced evenly on [a, b].
Grid1D make_uniform_grid(double a, double b, std::size_t n);

/// One piecewise geometric series as run.dat / dynamics.def define it (nsx sections).
struct GeometricSeriesSpec {
  std::size_t total_points = 0;            ///< nx: nodes in all, >= 2
  std::vector<double> control_points;      ///< xnt(2..nsx): section boundaries inside (a, b), increasing
  std::vector<std::size_t> control_index;  ///< nxt(2..nsx): 1-based node index at each control point
  std::vector<double> ratios;              ///< dxr(1..nsx): successive spacing ratio in each section (> 0)
  /// Lists every problem (empty when valid) for the interval [a, b].
  std::vector<std::string> validate(double a, double b) const;
};

/// Nodes of the piecewise geometric series on [a, b]: within section k the spacing grows by ratios[k]
/// from one interval to the next. Throws ConfigError listing every problem of an invalid spec.
Grid1D make_geometric_series_grid(double a, double b, const GeometricSeriesSpec& spec);

/// The half grid mirrored about its last node: nodes x[0..n-1] on [a, c] become the 2 n - 1 nodes x[0..n-1],
/// 2 c - x[n-2], ..., 2 c - x[0] on [a, 2 c - a] (run.dat's isymm = 1: the y series gives the first half of the
/// width and the rest is its mirror image across the centre line, which is a node).
Grid1D mirror_grid(const Grid1D& half);

/// A tensor-product grid: x nodes times y nodes.
struct Grid2D {
  Grid1D x;  ///< nodes along the slider length
  Grid1D y;  ///< nodes along the slider width
  std::size_t nx() const { return x.size(); }
  std::size_t ny() const { return y.size(); }
};

}  // namespace hdi::core
