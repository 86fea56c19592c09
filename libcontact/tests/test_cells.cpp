// Cell layouts of tensor grids and the integration of a pressure map.
#include <catch2/catch.hpp>

#include "hdi/contact/cells.hpp"
#include "hdi/core/grid.hpp"

using namespace hdi::contact;

TEST_CASE("node-centred cells of a grid tile the slider and integrate a linear pressure exactly",
          "[contact][cells]") {
  const double l = 1.25e-3, w = 1e-3;
  hdi::core::Grid2D grid{hdi::core::Grid1D({0, 0.1e-3, 0.3e-3, 0.7e-3, 1.25e-3}), hdi::core::make_uniform_grid(0, w, 7)};
  auto layout = CellLayout::node_centred(grid);
  double total = 0;
  for (double a : layout.area) total += a;
  CHECK(total == Approx(l * w).epsilon(1e-14));  // the dual cells cover the rectangle once
  // p = x: the midpoint rule on each dual cell integrates a linear pressure exactly, force = l^2 w / 2
  std::vector<double> h(layout.area.size(), 1e-9);
  ContactResult r;
  r.pressure = layout.x;
  integrate_pressure(layout.cells(h), {}, 0.0, r);
  CHECK(r.force == Approx(l * l * w / 2).epsilon(1e-13));
  // a uniform pressure has no moment about the rectangle centre
  r.pressure.assign(h.size(), 2.0);
  integrate_pressure(layout.cells(h), {l / 2, w / 2, 0.0}, 0.0, r);
  CHECK(r.force == Approx(2 * l * w).epsilon(1e-14));
  CHECK(std::abs(r.moment[0]) < 1e-14 * r.force * l);
  CHECK(std::abs(r.moment[1]) < 1e-14 * r.force * l);
}
