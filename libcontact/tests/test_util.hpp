#pragma once
// Small helpers shared by the contact tests: a uniform cell grid with owning storage.
#include <cstddef>
#include <functional>
#include <vector>

#include "hdi/contact/cells.hpp"

namespace hdi::test {

/// n x n uniform cells covering [x0, x0 + L] x [y0, y0 + L], with a clearance function of the centroid.
struct UniformCells {
  std::vector<double> h, area, x, y, radius;
  UniformCells(std::size_t n, double x0, double y0, double length, const std::function<double(double, double)>& gap) {
    double d = length / static_cast<double>(n);
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t i = 0; i < n; ++i) {
        double xc = x0 + (static_cast<double>(i) + 0.5) * d, yc = y0 + (static_cast<double>(j) + 0.5) * d;
        x.push_back(xc);
        y.push_back(yc);
        area.push_back(d * d);
        h.push_back(gap(xc, yc));
      }
  }
  hdi::contact::ContactCells cells() const {
    hdi::contact::ContactCells c;
    c.clearance = h;
    c.area = area;
    c.x = x;
    c.y = y;
    if (!radius.empty()) c.radius = radius;
    return c;
  }
};

}  // namespace hdi::test
