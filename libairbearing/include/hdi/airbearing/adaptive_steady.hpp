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

}  // namespace hdi::airbearing
