#include "hdi/airbearing/adaptive_steady.hpp"

#include <chrono>

#include "hdi/core/error.hpp"

namespace hdi::airbearing {

AdaptiveSteadyResult solve_steady_adaptive(const SurfaceModel& surface, const SliderGeometry& slider,
                                           const core::Grid2D& initial, const DiskMotion& motion,
                                           const GasParams& gas, const FlowFactor& flow, ConvectionScheme scheme,
                                           const Attitude& start, const SuspensionLoad& load,
                                           const SteadyOptions& steady, const AdaptiveSteadyOptions& options,
                                           const std::function<void(SteadySolver&)>& configure) {
  using Clock = std::chrono::steady_clock;
  if (options.passes > 0) {
    auto problems = options.grid.validate(slider.length, slider.width);
    if (!problems.empty()) throw ConfigError("adaptive grid: " + problems.front());
  }
  AdaptiveSteadyResult out;
  core::Grid2D grid = initial;
  if (options.passes > 0 && options.coarse_first_pass && initial.nx() >= 33 && initial.ny() >= 33) {
    auto every_other = [](const core::Grid1D& g) {
      std::vector<double> v;
      for (std::size_t i = 0; i < g.size(); i += 2) v.push_back(g[i]);
      if (v.back() != g.back()) v.push_back(g.back());
      return core::Grid1D(v);
    };
    grid = {every_other(initial.x), every_other(initial.y)};
  }
  Attitude attitude = start;
  int solves = 0, cycles = 0;
  double seconds = 0;
  for (int pass = 0;; ++pass) {
    const auto t0 = Clock::now();
    auto geometry = std::make_unique<GridGeometry>(build_grid_geometry(surface, grid));
    out.geometry_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    auto solver = std::make_unique<SteadySolver>(*geometry, slider, motion, gas, flow, scheme);
    if (configure) configure(*solver);
    SteadyOptions so = steady;
    if (pass > 0 && !out.passes.back().jacobian.empty()) so.initial_jacobian = out.passes.back().jacobian;
    auto rep = solver->solve(attitude, load, so);
    solves += rep.reynolds_solves, cycles += rep.cycles, seconds += rep.seconds;
    out.passes.push_back(rep);
    out.report = rep;
    out.report.reynolds_solves = solves, out.report.cycles = cycles, out.report.seconds = seconds;
    out.geometry = std::move(geometry);
    out.solver = std::move(solver);
    if (!rep.converged() || pass >= options.passes) break;
    attitude = rep.attitude;  // the next grid starts from the attitude found
    const auto t1 = Clock::now();
    grid = adapt_grid(out.geometry->grid, out.solver->last_pressure(), initial.nx(), initial.ny(), slider, options.grid);
    out.geometry_seconds += std::chrono::duration<double>(Clock::now() - t1).count();
  }
  return out;
}

}  // namespace hdi::airbearing
