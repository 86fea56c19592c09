#pragma once
/// \file Steady flying on an adaptive grid: solve on the initial grid, adapt the grid to that solution
/// (adaptive_grid.hpp), solve again from the attitude found, and repeat for the requested number of passes.
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hdi/airbearing/adaptive_grid.hpp"
#include "hdi/airbearing/steady.hpp"

namespace hdi::airbearing {

/// Controls of the adaptive passes.
struct AdaptiveSteadyOptions {
  int passes = 1;               ///< grid adaptations after the first solve (0: the initial grid only)
  /// With passes > 0, the first solve (which only has to give an attitude and a pressure field to adapt to) runs
  /// on a coarse copy of the initial grid when this is true: every other node, halved again while both sides keep
  /// at least `first_pass_nodes` nodes (193 -> 97, 257 -> 129, 385 -> 97, 513 -> 129). The adaptation needs the
  /// shape of the pressure, not its detail: on tfc3, 385^2 adapted to a 97^2 solution flies within 0.02 % of
  /// 385^2 adapted to a 193^2 one (docs/grids.md).
  bool coarse_first_pass = true;
  int first_pass_nodes = 97;
  AdaptiveGridOptions grid;     ///< how each new grid is made (same node counts as the initial grid)
  /// After the last pass, estimate the attitude's discretization error (AttitudeError) by solving once more on a
  /// grid with half the intervals: adapted to the last pressure when passes > 0, else every other node.
  bool estimate_error = false;
  /// Observed orders of convergence that turn the fine-coarse difference into the estimate, for adapted and for
  /// uniform grids (docs/validation.md, "Error estimate": tfc3's adapted grids converge at about second order in hm
  /// from 193^2 to 769^2, its uniform grids at about first).
  double adapted_order = 2.0, uniform_order = 1.0;
};

/// Richardson's estimate of the discretization error of an attitude: with the fine grid's attitude a_h and the
/// coarse grid's a_2h (about half the intervals: ratio r), the converged attitude is about
/// a_h + (a_h - a_2h) / (r^p - 1); `hm`, `pitch` and `roll` hold that correction (converged minus fine).
struct AttitudeError {
  bool valid = false;            ///< false: not asked for, or the coarse solve failed (see `note`)
  double hm = 0, pitch = 0, roll = 0;  ///< estimated converged minus computed [m], [rad], [rad]
  double order = 0, ratio = 0;   ///< p and r used
  std::size_t coarse_nx = 0, coarse_ny = 0;
  Attitude coarse;               ///< the coarse grid's attitude
  std::string note;              ///< why it is not valid
  /// Largest of |hm| / hm_ref, |pitch| / pitch_ref and |roll| / pitch_ref (roll against the pitch's scale, as roll
  /// is often near zero): the relative accuracy `--accuracy` compares.
  double relative(const Attitude& a) const;
};

/// Everything the adaptive solve produced: the last grid, its solver (for stiffness) and the pass history.
struct AdaptiveSteadyResult {
  SteadyReport report;                  ///< of the last pass (seconds, solves and cycles summed over all passes)
  std::vector<SteadyReport> passes;     ///< one per pass, the initial grid first
  /// Nodes (nx, ny) of every grid solved on, in order: the coarse start grids, the first pass, each adapted grid.
  std::vector<std::pair<std::size_t, std::size_t>> grids;
  std::unique_ptr<GridGeometry> geometry;  ///< the last grid with its moments
  std::unique_ptr<SteadySolver> solver;    ///< built on `geometry`; holds the last pressure field
  double geometry_seconds = 0;          ///< building grids and their moments (all passes)
  bool flat_restart = false;            ///< some solve (a start grid's or a pass's) needed the flat restart
  std::string flat_restart_note;        ///< the first such solve: its grid and why its start failed
  AttitudeError error;                  ///< with AdaptiveSteadyOptions::estimate_error
  const core::Grid2D& grid() const { return geometry->grid; }
};

/// Solves the steady attitude on `initial`, then adapts the grid `options.passes` times. `configure` (may be
/// empty) is applied to every solver built (e.g. to add contact loads). A pass whose solve fails ends the
/// iteration: the result then holds that failed pass. Throws ConfigError for invalid grid options.
AdaptiveSteadyResult solve_steady_adaptive(const SurfaceModel& surface, const SliderGeometry& slider,
                                           const core::Grid2D& initial, const DiskMotion& motion,
                                           const GasParams& gas, const FlowFactor& flow, ConvectionScheme scheme,
                                           const Attitude& start, const SuspensionLoad& load,
                                           const SteadyOptions& steady, const AdaptiveSteadyOptions& options,
                                           const std::function<void(SteadySolver&)>& configure = {});

/// The error estimate on its own, for an attitude solved on `fine` (pressure `fine_pressure`, report `fine_report`):
/// one more solve, from that attitude and Jacobian, on half the intervals (adapted to the pressure when `adapted`,
/// else every other node); AdaptiveSteadyOptions gives the orders and the adaptation. Solver cost (solves, cycles,
/// seconds) is added to `cost` when given. Never throws for a failed coarse solve (the estimate says why).
AttitudeError estimate_attitude_error(const SurfaceModel& surface, const SliderGeometry& slider,
                                      const core::Grid2D& fine, const std::vector<double>& fine_pressure,
                                      const SteadyReport& fine_report, bool adapted, const DiskMotion& motion,
                                      const GasParams& gas, const FlowFactor& flow, ConvectionScheme scheme,
                                      const SuspensionLoad& load, const SteadyOptions& steady,
                                      const AdaptiveSteadyOptions& options,
                                      const std::function<void(SteadySolver&)>& configure = {},
                                      SteadyReport* cost = nullptr);

}  // namespace hdi::airbearing
