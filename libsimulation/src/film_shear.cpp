#include "film_shear.hpp"

namespace hdi::simulation::detail {
using namespace airbearing;

FilmShear film_shear(const ReynoldsProblem& problem, const std::vector<double>& P, double pa, double href,
                     double length, double viscosity, double temperature, const DragSettings& drag) {
  const std::size_t nx = problem.grid.nx(), ny = problem.grid.ny();
  const FlowFields ff = flow_fields(ReynoldsOperator(problem), P, drag);
  FilmShear s;
  // FlowFields: the film's shear at the slider with the opposite sign, in units of pa hm / L (reynolds.hpp)
  const double stress = -pa * href / length;
  auto scaled = [](const std::vector<double>& v, double k) {
    std::vector<double> out(v.size());
    for (std::size_t e = 0; e < v.size(); ++e) out[e] = v[e] * k;
    return out;
  };
  s.poiseuille_x = scaled(ff.poiseuille_x, stress);
  s.poiseuille_y = scaled(ff.poiseuille_y, stress);
  s.couette_x = scaled(ff.couette_x, stress);
  s.couette_y = scaled(ff.couette_y, stress);
  // J (normalized flux integrated over a normalized face length) to kg/s: pa^2 hm^3 / (12 mu R T)
  const double flow = pa * pa * href * href * href / (12.0 * viscosity * 287.05 * temperature);
  s.flow_unit = 24.0 * flow;
  s.east_flow = scaled(ff.east_flow, flow);
  s.north_flow = scaled(ff.north_flow, flow);
  // the stress on the staggered control volume of each face
  const auto& X = problem.grid.x.nodes();
  const auto& Y = problem.grid.y.nodes();
  const auto ex = problem.grid.x.dual_edges(), ey = problem.grid.y.dual_edges();
  const double L2 = length * length;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i)
      s.force_x += (s.couette_x[i + (nx - 1) * j] + s.poiseuille_x[i + (nx - 1) * j]) * (X[i + 1] - X[i]) *
                   (ey[j + 1] - ey[j]) * L2;
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i)
      s.force_y += (s.couette_y[i + nx * j] + s.poiseuille_y[i + nx * j]) * (ex[i + 1] - ex[i]) * (Y[j + 1] - Y[j]) * L2;
  return s;
}

double yaw_torque(const FilmShear& s, const core::Grid2D& g, double xl, double yl) {
  const std::size_t nx = g.nx(), ny = g.ny();
  const auto& X = g.x.nodes();
  const auto& Y = g.y.nodes();
  const auto ex = g.x.dual_edges(), ey = g.y.dual_edges();
  double m = 0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      const double f = (s.couette_x[i + (nx - 1) * j] + s.poiseuille_x[i + (nx - 1) * j]) * (X[i + 1] - X[i]) *
                       (ey[j + 1] - ey[j]);
      m -= (Y[j] - yl) * f;
    }
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const double f = (s.couette_y[i + nx * j] + s.poiseuille_y[i + nx * j]) * (ex[i + 1] - ex[i]) * (Y[j + 1] - Y[j]);
      m += (X[i] - xl) * f;
    }
  return m;
}

}  // namespace hdi::simulation::detail
