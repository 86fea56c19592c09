#pragma once
/// \file The per-run solve of the steady jobs: one run (a radius/skew pair at one rpm and altitude) of one slider
/// (a sensitivity case), at a fixed attitude or solved for the attitude, on the initial grid or adapted to it. It
/// fills the run's FlyCaseResult and leaves the fields the writers need; it writes nothing.
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "film_shear.hpp"
#include "fly_setup.hpp"
#include "hdi/airbearing/adaptive_steady.hpp"
#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/steady.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/simulation/contact_loads.hpp"
#include "hdi/simulation/fly_job.hpp"

namespace hdi::simulation::detail {

/// What a finished run leaves for the field writers; valid until the next solve of the same SliderRuns.
struct RunOutput {
  const core::Grid2D* grid = nullptr;              ///< the grid it was solved on [m]
  std::vector<double> pressure;                    ///< P = p / pa at the nodes
  airbearing::GasParams gas;                       ///< the run's air
  std::optional<FilmShear> shear;                  ///< the film's stress on the slider and its mass flow
  std::optional<ContactEvaluation> contact;        ///< contact and surface-force loads (with maps under isave)
};

/// The runs of one slider of a case: its surface, the initial grid's moments and contact model (built on first
/// use), the adapted grids of the current run, and the warm start across the runs of a fixed grid.
class SliderRuns {
 public:
  SliderRuns(const FlyCase& fc, const SensitivityCase& variant);
  SliderRuns(const SliderRuns&) = delete;
  SliderRuns& operator=(const SliderRuns&) = delete;

  /// Solves run `c` (index, variant, radius, skew, rpm and altitude set): its attitude, loads, fly heights,
  /// stiffness (istiff, base case only: the reference gives none for sensitivity cases) and status. Returns false for a failed run, with c.status saying why (c.ok false). Notes (a flat
  /// restart, a film raised to the contact floor, a stiffness not computed) go to `warnings`. Throws
  /// core::Interrupted when the job is stopped, and hdi::Error for a run that cannot be set up or solved (the
  /// caller marks it failed and calls forget_warm_start).
  bool solve(FlyCaseResult& c, std::vector<std::string>& warnings, RunOutput& output);
  /// The next run starts from the flat pressure field.
  void forget_warm_start() { warm_.clear(); }
  const airbearing::SurfaceModel& surface() const { return *surface_; }
  std::unique_ptr<airbearing::SurfaceModel> release_surface() { return std::move(surface_); }
  const airbearing::SliderGeometry& slider() const { return slider_; }

 private:
  const airbearing::GridGeometry& base_geometry();
  const airbearing::GridGeometry& geometry_for(const core::Grid2D& grid);
  ContactLoads* contact_for(const core::Grid2D& grid, const airbearing::DiskMotion& motion);
  void spacing_min(FlyCaseResult& c, const airbearing::Attitude& a) const;
  void film_results(FlyCaseResult& c, const airbearing::ReynoldsProblem& problem, double href,
                    const airbearing::GasParams& gas, const core::Grid2D& grid, RunOutput& output) const;
  void contact_results(FlyCaseResult& c, const ContactLoads* contact, const airbearing::Attitude& a,
                       RunOutput& output) const;

  const FlyCase& fc_;
  const airbearing::SliderGeometry& slider_;
  std::unique_ptr<airbearing::SurfaceModel> surface_;
  airbearing::SuspensionLoad load_;
  bool base_;  // the base case: the only one whose stiffness is computed (istiff), as the reference does
  std::optional<airbearing::GridGeometry> base_geometry_;
  std::optional<ContactLoads> base_contact_;
  std::deque<airbearing::GridGeometry> run_geometries_;  // this run's adapted grids, alive while solvers use them
  std::deque<ContactLoads> run_contacts_;
  std::unique_ptr<airbearing::SteadySolver> own_solver_;  // this run's fly-height solver (non-adaptive)
  airbearing::AdaptiveSteadyResult adaptive_;             // this run's adaptive fly-height solution
  std::vector<double> warm_;                              // warm start across the runs of a fixed grid
};

}  // namespace hdi::simulation::detail
