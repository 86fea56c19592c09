#pragma once
/// \file The 421.40 load / unload suspension coupled to the film (issue 21): libsuspension's 4-DOF multi-state
/// model (tab z, slider z, pitch, roll; states by the slider force; the ramp under the tab) seen by DynamicSolver
/// as a StepStructure, and the case's Dynamic Load/Unload section onto its parameters.
///
/// Coordinates: DynamicSolver's q = (z, pitch, roll), z the spacing at the load point. 421.40 puts the load point
/// at the gravity centre (xf0 = xg, yf0 = yg: its manual, "They must be same as xg and yg") and the 4-DOF model's
/// slider z there, so q = (z_ref + z_4dof, pitch, roll) with z_ref the load point's spacing at the start. The
/// model's E = K dq law and its free-state springs act on these same three coordinates, and its generalized
/// forces are DynamicSolver's (the air bearing's force and its moments with the solver's signs).
#include <array>

#include "hdi/simulation/dynamic_case.hpp"
#include "hdi/simulation/dynamic_solver.hpp"
#include "hdi/suspension/multistate.hpp"

namespace hdi::simulation {

/// The case's 4-DOF suspension: amz, aip, air, f0, skz..scr, S.pitch / S.roll, the State_i blocks, the ramp's
/// motion (L/UL 1 load: down; 2 unload: up; 0 settle: fixed), v and AccL/UL. Throws ConfigError if the case has
/// no Dynamic Load/Unload section.
suspension::MultiStateParams multistate_params(const DynamicCase& c);

/// A MultiStateSuspension as DynamicSolver's structure.
class MultiStateStructure final : public StepStructure {
 public:
  /// `reference_spacing`: the load point's spacing at which the model's slider z is 0 [m].
  MultiStateStructure(suspension::MultiStateSuspension model, double reference_spacing);
  std::array<double, 3> trial(const std::array<double, 3>& forces, double dt) const override;
  std::array<double, 9> step_matrix(double dt) const override;
  void commit(const std::array<double, 3>& forces, double dt) override;
  std::array<double, 3> displacement() const override;
  std::array<double, 3> velocity() const override;
  std::array<double, 3> acceleration() const override;
  const suspension::MultiStateSuspension& model() const { return model_; }
  /// The report of the last committed step (substeps > 1: a state switch inside it).
  const suspension::StepReport& last_report() const { return last_; }
  double reference_spacing() const { return z_ref_; }

 private:
  static std::array<double, 3> of(const suspension::MultiStateSuspension& m, double z_ref);
  static suspension::SliderLoads loads_of(const std::array<double, 3>& f);
  suspension::MultiStateSuspension model_;
  double z_ref_;
  suspension::StepReport last_;
};

}  // namespace hdi::simulation
