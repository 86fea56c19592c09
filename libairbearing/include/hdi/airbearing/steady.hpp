#pragma once
/// \file Steady flying attitude: (hm, pitch, roll) at which the air bearing carries the suspension load and
/// balances the applied torques about the load point, on a fixed grid.
///
/// Conventions (docs/reynolds.md): the air bearing force W = integral (p - pa) dA pushes the slider away from the
/// disk; its moments about the load point (xl, yl) are Mx = integral (p - pa)(x - xl) dA and
/// My = integral (p - pa)(y - yl) dA. A pitch torque T_p > 0 turns the leading edge up (pitch up) and a roll torque
/// T_r > 0 raises the inner edge (roll up, CML Air static sign), so equilibrium is W = F, Mx = T_p, My = T_r.
/// With suspension stiffness instead of static torques: T_p = k_p (psa - pitch), T_r = k_r (rsa - roll).
///
/// The air drag D (the film's whole in-plane force on the slider, slider_drag in reynolds.hpp: its shear plus the
/// pressure's push on inclined and stepped parts) acts in the ABS plane, a height z0 below the load point
/// (SuspensionLoad::pivot_height, the slider thickness by default, 0 when the slider has no thickness); about the load
/// point it adds z0 D_x to Mx and z0 D_y to My (the pitch-down and roll-down senses of the pressure moments), so the
/// balance is Mx + z0 D_x = T_p, My + z0 D_y = T_r. On tfc3 this moment is 0.28 uN m, comparable to the static pitch
/// torque (0.32 uN m).
///
/// Loads other than the air bearing's (asperity contact, intermolecular and electrostatic forces) come from an
/// optional ExtraLoadModel the caller sets (libsimulation builds it with libcontact; this library does not depend
/// on it). With a model set the equilibrium is W + W_c + W_imf = F and likewise for the moments.
#include <array>
#include <cstddef>
#include <functional>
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
  /// Height of the load point above the air bearing surface [m], the arm of the air drag's moments about it: the
  /// suspension holds the slider at its back, so the drag along the disk motion at the ABS turns the slider's
  /// nose down (and rolls it). Negative (the default): the slider thickness (0 if the slider has none). 0: a planar
  /// balance without them.
  double pivot_height = -1.0;
};

/// Controls of the attitude iteration.
struct SteadyOptions {
  double load_tolerance = 1e-4;   ///< max normalized imbalance (force / F, moments / (F L)), run.dat emax
  int max_iterations = 40;        ///< attitude updates
  SolverOptions reynolds;         ///< each Reynolds solve
  double step_hm = 0.02e-9;       ///< finite-difference step of hm [m]
  double step_angle = 0.2e-6;     ///< finite-difference step of pitch and roll [rad]
  /// A Jacobian to start from instead of finite differences (SteadyReport::jacobian of a neighbouring solve, e.g.
  /// the same slider on a coarser grid); empty: finite differences. A start that fails is refreshed as usual.
  std::vector<double> initial_jacobian;
  /// With an initial_jacobian, first try the chord iteration: Reynolds solves warm from the last pressure, each
  /// only as tight as the imbalance needs, and attitude updates with that Jacobian held fixed (no finite
  /// differences, no line search), the last solve at the requested tolerance; at most this many solves (0: off).
  /// If it does not converge it hands its best attitude and pressure to the Newton iteration. On a fine grid
  /// started from a coarse grid's answer it needs about half the V-cycles (tfc3 385^2 adaptive: 9 against 19).
  int coupled_updates = 20;
  /// What is wrong with the settings (empty if nothing; the Reynolds options included). solve and stiffness
  /// refuse such options.
  std::vector<std::string> validate() const;
};

/// Loads on the slider besides the air bearing's at one attitude, with the conventions of BearingLoads: forces
/// positive away from the disk [N], moments about the load point [N m], moment_x = integral p (x - xl) dA,
/// moment_y = integral p (y - yl) dA.
struct ExtraLoads {
  double contact_force = 0, contact_moment_x = 0, contact_moment_y = 0;  ///< asperity contact, force >= 0
  double imf_force = 0, imf_moment_x = 0, imf_moment_y = 0;  ///< intermolecular + electrostatic, < 0 (attractive)
                                                             ///< at normal spacings
};

/// The extra loads at an attitude; called once per Reynolds solve of the attitude iteration, on the solving thread.
using ExtraLoadModel = std::function<ExtraLoads(const Attitude&, const SuspensionLoad&)>;

/// How the air bearing treats a slider that touches the disk when an extra load model is set.
struct ExtraLoadSettings {
  /// true: attitudes with spacing <= 0 are allowed (the model carries load there, e.g. asperity contact);
  /// false: they are rejected as without a model.
  bool allows_contact = true;
  /// Reynolds film floor [m], > 0, used when contact is allowed: every control-volume and face mean of h below
  /// it is raised to it (mean h^3 to floor^3) before the Reynolds solve (clamp_film); the contact loads use the
  /// true spacing. Default 0.1 nm, the clearance floor of libcontact's surface forces.
  double film_floor = 0.1e-9;
};

/// Loads at one attitude: the air bearing's, and the extra loads (zero without a model).
struct BearingLoads {
  bool ok = false;
  std::string message;
  double force = 0, force_pos = 0, force_neg = 0;  ///< air bearing force [N]
  double moment_x = 0, moment_y = 0;               ///< air bearing moments about the load point [N m] (file comment)
  double xc = 0, yc = 0;                           ///< centre of the air bearing force [m]
  double p_max = 0;                                ///< [Pa]
  double drag_x = 0, drag_y = 0;                   ///< air drag on the slider [N], along +x / +y
  double shear_moment_x = 0, shear_moment_y = 0;   ///< its moments about the load point, z0 D_x, z0 D_y [N m]
  double contact_force = 0, contact_moment_x = 0, contact_moment_y = 0;  ///< asperity contact (ExtraLoads)
  double imf_force = 0, imf_moment_x = 0, imf_moment_y = 0;              ///< intermolecular + electrostatic
  std::size_t film_clamped = 0;  ///< film values raised to the floor for the Reynolds solve (ExtraLoadSettings)
  double total_force() const { return force + contact_force + imf_force; }                ///< [N]
  double total_moment_x() const { return moment_x + shear_moment_x + contact_moment_x + imf_moment_x; }  ///< [N m]
  double total_moment_y() const { return moment_y + shear_moment_y + contact_moment_y + imf_moment_y; }  ///< [N m]
  SolveReport reynolds;
};

/// The air bearing's part of BearingLoads from a solved problem, in SI: the force, its positive and suction parts
/// and centre, the moments about the load point, the peak pressure, and the air drag with its moments through the
/// pivot height (SuspensionLoad::pivot_height; negative: the slider's thickness). `h_ref` is the film scale hm of the
/// normalization and `gas.pressure` the ambient pressure pa. Sets those fields of `out` and ok; leaves the rest (the
/// Reynolds report, the film clamp count, the extra loads) as they are.
/// `drag` chooses the drag's model (reynolds.hpp DragSettings).
void set_air_bearing_loads(const ReynoldsOperator& op, const std::vector<double>& P, const SliderGeometry& slider,
                           const GasParams& gas, double h_ref, const SuspensionLoad& load, BearingLoads& out,
                           const DragSettings& drag = {});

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
  /// Converged from the flat slider (pitch and roll 0) after the given start failed (SteadySolver::solve).
  bool flat_restart = false;
  /// The last Jacobian of the imbalance (9 values, row major, in the solver's scaled unknowns nm / urad / urad);
  /// hand it to SteadyOptions::initial_jacobian of a neighbouring solve.
  std::vector<double> jacobian;
  bool converged() const { return status == Status::Converged; }
};

/// 3 x 3 stiffness about the load point (air bearing plus the extra loads when a model is set), CML units and signs: rows load [g], pitch moment Mx [uN m],
/// roll moment My [uN m]; columns per nm of spacing toward the disk (-d/dhm), per urad of pitch, per urad of roll,
/// the angles turning the slider about the load point (the spacing there held).
using Stiffness = std::array<std::array<double, 3>, 3>;

/// The steady flying solver of one slider on one grid at one operating condition.
class SteadySolver {
 public:
  SteadySolver(const GridGeometry& grid, const SliderGeometry& slider, const DiskMotion& motion, const GasParams& gas,
               FlowFactor flow, ConvectionScheme scheme = ConvectionScheme::PowerLaw);
  /// Sets (or, with an empty function, removes) the model of the loads besides the air bearing's.
  void set_extra_loads(ExtraLoadModel model, ExtraLoadSettings settings = {});
  /// Chooses the air drag's model in the moment balance (default DragModel::Consistent).
  void set_drag(const DragSettings& drag) { drag_ = drag; }
  const DragSettings& drag() const { return drag_; }
  /// Solves the Reynolds equation at an attitude (warm-started from and updating `P`) and integrates the loads,
  /// adding the extra loads when a model is set.
  BearingLoads loads_at(const Attitude& attitude, const SuspensionLoad& load, std::vector<double>& P,
                        const SolverOptions& options) const;
  /// Newton iteration (finite-difference Jacobian, Broyden updates, damped steps that keep the slider off the
  /// disk unless the extra load model allows contact) from the initial attitude; balances the total loads. With an
  /// extra load model, a failed iteration is retried by continuation: the air bearing alone, then the extra loads
  /// raised from 0 to 1 in adaptive steps (the report's message says so).
  SteadyReport solve(const Attitude& initial, const SuspensionLoad& load, const SteadyOptions& options) const;
  /// Stiffness by central differences around an attitude (6 Reynolds solves, warm-started from P).
  Stiffness stiffness(const Attitude& attitude, const SuspensionLoad& load, std::vector<double> P,
                      const SteadyOptions& options) const;
  /// The grid (with its moments) this solver works on.
  const GridGeometry& grid() const { return grid_; }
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
  BearingLoads loads_scaled(const Attitude& attitude, const SuspensionLoad& load, std::vector<double>& P,
                            const SolverOptions& options, double extra_scale) const;
  SteadyReport solve_stage(const Attitude& initial, const SuspensionLoad& load, const SteadyOptions& options,
                           double extra_scale) const;
  double h_ref_ = 10e-9;
  ExtraLoadModel extra_;
  ExtraLoadSettings extra_settings_;
  DragSettings drag_;
  mutable std::vector<double> last_P_;
};

}  // namespace hdi::airbearing
