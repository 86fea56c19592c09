#pragma once
/// \file Steady flying attitude: (hm, pitch, roll) at which the air bearing carries the suspension load and
/// balances the applied torques about the load point, on a fixed grid.
///
/// Conventions (docs/reynolds.md): the air bearing force W = integral (p - pa) dA pushes the slider away from the
/// disk; its moments about the load point (xl, yl) are Mx = integral (p - pa)(x - xl) dA and
/// My = integral (p - pa)(y - yl) dA. A pitch torque T_p > 0 turns the leading edge up (pitch up) and a roll torque
/// T_r > 0 raises the inner edge (roll up, CML Air static sign), so equilibrium is W = F, Mx = T_p, My = T_r.
/// With suspension stiffness instead of static torques: T_p = k_p (psa - pitch), T_r = k_r (rsa - roll).
#include <array>
#include <string>
#include <vector>

#include "hdi/airbearing/bearing.hpp"

namespace hdi::airbearing {

/// The suspension's action on the slider.
struct SuspensionLoad {
  double force = 0.0;         ///< preload toward the disk [N], > 0
  double x = 0.0, y = 0.0;    ///< load point [m] in the slider frame
  double pitch_torque = 0.0;  ///< static pitch torque, pitch-up positive [N m]
  double roll_torque = 0.0;   ///< static roll torque, inner-edge-up positive [N m]
  bool use_stiffness = false; ///< torques from stiffness and static attitudes instead of the static torques
  double pitch_stiffness = 0.0, roll_stiffness = 0.0;  ///< [N m / rad]
  double pitch_static = 0.0, roll_static = 0.0;        ///< PSA, RSA [rad]
};

/// Controls of the attitude iteration.
struct SteadyOptions {
  double load_tolerance = 1e-4;   ///< max normalized imbalance (force / F, moments / (F L)), run.dat emax
  int max_iterations = 40;        ///< attitude updates
  SolverOptions reynolds;         ///< each Reynolds solve
  double step_hm = 0.02e-9;       ///< finite-difference step of hm [m]
  double step_angle = 0.2e-6;     ///< finite-difference step of pitch and roll [rad]
};

/// Air bearing loads at one attitude.
struct BearingLoads {
  bool ok = false;
  std::string message;
  double force = 0, force_pos = 0, force_neg = 0;  ///< [N]
  double moment_x = 0, moment_y = 0;               ///< about the load point [N m] (see the file comment)
  double xc = 0, yc = 0;                           ///< centre of the total force [m]
  double p_max = 0;                                ///< [Pa]
  SolveReport reynolds;
};

/// Outcome of the attitude iteration.
struct SteadyReport {
  enum class Status { Converged, MaxIterations, Failed };
  Status status = Status::Failed;
  Attitude attitude;
  BearingLoads loads;
  int iterations = 0, reynolds_solves = 0, cycles = 0;
  double imbalance = 0;               ///< final max normalized imbalance
  std::vector<double> history;        ///< imbalance after each update
  double seconds = 0;
  std::string message;
  bool converged() const { return status == Status::Converged; }
};

/// 3 x 3 air bearing stiffness about the load point, CML units and signs: rows load [g], pitch moment Mx [uN m],
/// roll moment My [uN m]; columns per nm of spacing toward the disk (-d/dhm), per urad of pitch, per urad of roll,
/// the angles turning the slider about the load point (the spacing there held).
using Stiffness = std::array<std::array<double, 3>, 3>;

/// The steady flying solver of one slider on one grid at one operating condition.
class SteadySolver {
 public:
  SteadySolver(const GridGeometry& grid, const SliderGeometry& slider, const DiskMotion& motion, const GasParams& gas,
               FlowFactor flow, ConvectionScheme scheme = ConvectionScheme::PowerLaw);
  /// Solves the Reynolds equation at an attitude (warm-started from and updating `P`) and integrates the loads.
  BearingLoads loads_at(const Attitude& attitude, const SuspensionLoad& load, std::vector<double>& P,
                        const SolverOptions& options) const;
  /// Newton iteration (finite-difference Jacobian, Broyden updates, damped steps that keep the slider off the
  /// disk) from the initial attitude.
  SteadyReport solve(const Attitude& initial, const SuspensionLoad& load, const SteadyOptions& options) const;
  /// Stiffness by central differences around an attitude (6 Reynolds solves, warm-started from P).
  Stiffness stiffness(const Attitude& attitude, const SuspensionLoad& load, std::vector<double> P,
                      const SteadyOptions& options) const;
  /// The pressure field of the last successful solve() (p / pa at the grid nodes).
  const std::vector<double>& last_pressure() const { return last_P_; }
  /// Smallest spacing over the grid nodes at an attitude [m].
  double min_spacing(const Attitude& attitude) const;

 private:
  const GridGeometry& grid_;
  const SliderGeometry& slider_;
  DiskMotion motion_;
  GasParams gas_;
  FlowFactor flow_;
  ConvectionScheme scheme_;
  double h_ref_ = 10e-9;
  mutable std::vector<double> last_P_;
};

}  // namespace hdi::airbearing
