#pragma once
/// \file Piecewise-linear interpolation in 1-D and bilinear interpolation on tensor grids.
#include <vector>

#include "hdi/core/field.hpp"
#include "hdi/core/grid.hpp"

namespace hdi::core {

/// Piecewise-linear interpolation of (x, y) samples; x strictly increasing. Outside the samples the end
/// values are held (the rule the CML codes use for rpm(t) and profile tables).
class LinearTable {
 public:
  LinearTable() = default;
  /// Throws ConfigError unless sizes match, there is at least one sample, and x increases strictly.
  LinearTable(std::vector<double> x, std::vector<double> y);
  double operator()(double x) const;
  const std::vector<double>& x() const noexcept { return x_; }
  const std::vector<double>& y() const noexcept { return y_; }
  bool empty() const noexcept { return x_.empty(); }

 private:
  std::vector<double> x_, y_;
};

/// Bilinear interpolation of a nodal field at (x, y); points outside the grid are clamped to its edge.
double interpolate_bilinear(const Grid2D& grid, const Field2D& field, double x, double y);

}  // namespace hdi::core
