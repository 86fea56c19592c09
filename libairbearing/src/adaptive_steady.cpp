#include "hdi/airbearing/adaptive_steady.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>

#include "hdi/core/error.hpp"

namespace hdi::airbearing {

double AttitudeError::relative(const Attitude& a) const {
  if (!valid) return std::numeric_limits<double>::infinity();
  const double hs = std::max(std::abs(a.hm), 1e-12), ps = std::max(std::abs(a.pitch), 1e-9);
  return std::max({std::abs(hm) / hs, std::abs(pitch) / ps, std::abs(roll) / ps});
}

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
  if (options.first_pass_nodes < 9)
    throw ConfigError(fmt::format("adaptive solve: first_pass_nodes = {}: must be >= 9", options.first_pass_nodes));
  AdaptiveSteadyResult out;
  core::Grid2D grid = initial;
  auto every_other = [](const core::Grid1D& g) {
    std::vector<double> v;
    for (std::size_t i = 0; i < g.size(); i += 2) v.push_back(g[i]);
    if (v.back() != g.back()) v.push_back(g.back());
    return core::Grid1D(v);
  };
  auto halve = [&](const core::Grid2D& g) { return core::Grid2D{every_other(g.x), every_other(g.y)}; };
  if (options.passes > 0 && options.coarse_first_pass && initial.nx() >= 33 && initial.ny() >= 33) {
    grid = halve(initial);
    const auto least = static_cast<std::size_t>(options.first_pass_nodes);
    for (auto next = halve(grid); next.nx() >= least && next.ny() >= least; next = halve(grid)) grid = next;
  }
  Attitude attitude = start;
  int solves = 0, cycles = 0;
  double seconds = 0;
  std::vector<double> jacobian;  // handed from each solve to the next
  // One attitude solve on a grid, from the current attitude and Jacobian; the grid's moments and its solver are
  // returned (the solver refers to the moments).
  struct Step {
    std::unique_ptr<GridGeometry> geometry;
    std::unique_ptr<SteadySolver> solver;
    SteadyReport report;
  };
  auto solve_on = [&](const core::Grid2D& g) {
    Step st;
    const auto t0 = Clock::now();
    st.geometry = std::make_unique<GridGeometry>(build_grid_geometry(surface, g));
    out.grids.emplace_back(g.nx(), g.ny());
    out.geometry_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    st.solver = std::make_unique<SteadySolver>(*st.geometry, slider, motion, gas, flow, scheme);
    if (configure) configure(*st.solver);
    SteadyOptions so = steady;
    so.initial_jacobian = jacobian;
    st.report = st.solver->solve(attitude, load, so);
    if (st.report.flat_restart && !out.flat_restart)
      out.flat_restart_note = fmt::format("on the {} x {} grid: {}", g.nx(), g.ny(), st.report.message);
    out.flat_restart = out.flat_restart || st.report.flat_restart;
    solves += st.report.reynolds_solves, cycles += st.report.cycles, seconds += st.report.seconds;
    return st;
  };
  // Nested start: the attitude (and its Jacobian) from ever coarser copies of the first grid, down to 49-95 nodes a
  // side, so that the first real solve starts next to its answer. A failed coarse solve is simply skipped.
  if (options.passes > 0 && options.coarse_first_pass) {
    std::vector<core::Grid2D> chain;
    for (core::Grid2D g = grid; g.nx() >= 97 && g.ny() >= 97;) {
      g = halve(g);
      chain.insert(chain.begin(), g);
    }
    for (const auto& g : chain) {
      const auto st = solve_on(g);
      if (st.report.converged()) attitude = st.report.attitude, jacobian = st.report.jacobian;
    }
  }
  for (int pass = 0;; ++pass) {
    auto st = solve_on(grid);
    const auto& rep = st.report;
    jacobian = rep.jacobian;
    out.passes.push_back(rep);
    out.report = rep;
    out.report.reynolds_solves = solves, out.report.cycles = cycles, out.report.seconds = seconds;
    out.geometry = std::move(st.geometry);
    out.solver = std::move(st.solver);
    if (!out.report.converged() || pass >= options.passes) break;
    attitude = out.report.attitude;  // the next grid starts from the attitude found
    const auto t1 = Clock::now();
    grid = adapt_grid(out.geometry->grid, out.solver->last_pressure(), initial.nx(), initial.ny(), slider, options.grid,
                      &out.report.attitude);
    out.geometry_seconds += std::chrono::duration<double>(Clock::now() - t1).count();
  }
  if (options.estimate_error && out.report.converged()) {
    const auto t1 = Clock::now();
    SteadyReport cost;
    out.error = estimate_attitude_error(surface, slider, out.geometry->grid, out.solver->last_pressure(), out.report,
                                        options.passes > 0, motion, gas, flow, scheme, load, steady, options,
                                        configure, &cost);
    out.report.reynolds_solves += cost.reynolds_solves, out.report.cycles += cost.cycles;
    out.report.seconds += cost.seconds;
    out.geometry_seconds += std::chrono::duration<double>(Clock::now() - t1).count() - cost.seconds;
  }
  return out;
}

}  // namespace hdi::airbearing

namespace hdi::airbearing {

AttitudeError estimate_attitude_error(const SurfaceModel& surface, const SliderGeometry& slider,
                                      const core::Grid2D& fine, const std::vector<double>& fine_pressure,
                                      const SteadyReport& fine_report, bool adapted, const DiskMotion& motion,
                                      const GasParams& gas, const FlowFactor& flow, ConvectionScheme scheme,
                                      const SuspensionLoad& load, const SteadyOptions& steady,
                                      const AdaptiveSteadyOptions& options,
                                      const std::function<void(SteadySolver&)>& configure, SteadyReport* cost) {
  AttitudeError e;
  const std::size_t cx = (fine.nx() - 1) / 2 + 1, cy = (fine.ny() - 1) / 2 + 1;
  if (cx < 9 || cy < 9) {
    e.note = fmt::format("the {} x {} grid is too small to halve for an error estimate", fine.nx(), fine.ny());
    return e;
  }
  auto every_other = [](const core::Grid1D& g) {
    std::vector<double> v;
    for (std::size_t i = 0; i < g.size(); i += 2) v.push_back(g[i]);
    if (v.back() != g.back()) v.push_back(g.back());
    return core::Grid1D(v);
  };
  // The coarse grid: half the intervals of the fine one, adapted to its pressure like the passes (or every other
  // node of a uniform or given grid), solved from the fine attitude with its Jacobian.
  const core::Grid2D coarse = adapted ? adapt_grid(fine, fine_pressure, cx, cy, slider, options.grid, &fine_report.attitude)
                                      : core::Grid2D{every_other(fine.x), every_other(fine.y)};
  const GridGeometry geometry = build_grid_geometry(surface, coarse);
  SteadySolver solver(geometry, slider, motion, gas, flow, scheme);
  if (configure) configure(solver);
  SteadyOptions so = steady;
  so.initial_jacobian = fine_report.jacobian;
  const SteadyReport rep = solver.solve(fine_report.attitude, load, so);
  if (cost) cost->reynolds_solves += rep.reynolds_solves, cost->cycles += rep.cycles, cost->seconds += rep.seconds;
  e.coarse_nx = coarse.nx(), e.coarse_ny = coarse.ny();
  if (!rep.converged()) {
    e.note = fmt::format("the coarse {} x {} solve failed: {}", coarse.nx(), coarse.ny(), rep.message);
    return e;
  }
  e.valid = true;
  e.coarse = rep.attitude;
  e.order = adapted ? options.adapted_order : options.uniform_order;
  // Intervals per side, the geometric mean of the two directions.
  e.ratio = std::sqrt(double(fine.nx() - 1) * double(fine.ny() - 1) /
                      (double(coarse.nx() - 1) * double(coarse.ny() - 1)));
  const double d = std::pow(e.ratio, e.order) - 1;
  const Attitude& a = fine_report.attitude;
  e.hm = (a.hm - e.coarse.hm) / d, e.pitch = (a.pitch - e.coarse.pitch) / d, e.roll = (a.roll - e.coarse.roll) / d;
  return e;
}

}  // namespace hdi::airbearing
