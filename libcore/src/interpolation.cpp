#include "hdi/core/interpolation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hdi/core/error.hpp"

namespace hdi::core {

LinearTable::LinearTable(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
  if (x_.size() != y_.size())
    throw ConfigError(fmt::format("table: {} abscissae but {} values", x_.size(), y_.size()));
  if (x_.empty()) throw ConfigError("table: needs at least one sample");
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (!std::isfinite(x_[i]) || !std::isfinite(y_[i]))
      throw ConfigError(fmt::format("table: sample {} is not finite", i + 1));
    if (i > 0 && !(x_[i] > x_[i - 1]))
      throw ConfigError(fmt::format("table: abscissae must increase strictly (sample {} is {:g}, sample {} is {:g})",
                                    i, x_[i - 1], i + 1, x_[i]));
  }
}

double LinearTable::operator()(double x) const {
  if (x_.empty()) throw ConfigError("table: it has no samples (a default-constructed LinearTable)");
  if (!(x > x_.front())) {
    if (std::isnan(x)) throw ConfigError("table: looked up at NaN (expected a number)");
    return y_.front();
  }
  if (x >= x_.back()) return y_.back();
  auto it = std::upper_bound(x_.begin(), x_.end(), x);
  std::size_t i = static_cast<std::size_t>(it - x_.begin()) - 1;
  double t = (x - x_[i]) / (x_[i + 1] - x_[i]);
  return y_[i] + t * (y_[i + 1] - y_[i]);
}

double interpolate_bilinear(const Grid2D& grid, const Field2D& field, double x, double y) {
  if (field.nx() != grid.nx() || field.ny() != grid.ny())
    throw ConfigError(fmt::format("bilinear interpolation: the field is {} x {} but the grid {} x {}", field.nx(),
                                  field.ny(), grid.nx(), grid.ny()));
  if (std::isnan(x) || std::isnan(y))
    throw ConfigError(fmt::format("bilinear interpolation: looked up at ({:g}, {:g}) (expected numbers)", x, y));
  x = std::clamp(x, grid.x.front(), grid.x.back());
  y = std::clamp(y, grid.y.front(), grid.y.back());
  std::size_t i = grid.x.locate(x), j = grid.y.locate(y);
  double tx = (x - grid.x[i]) / grid.x.spacing(i), ty = (y - grid.y[j]) / grid.y.spacing(j);
  return (1 - tx) * (1 - ty) * field(i, j) + tx * (1 - ty) * field(i + 1, j) + (1 - tx) * ty * field(i, j + 1) +
         tx * ty * field(i + 1, j + 1);
}

}  // namespace hdi::core
