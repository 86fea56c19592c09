#pragma once
/// \file Dynamic flying: the slider's z, pitch and roll on a spring-damper suspension (the 4.21 dynamic
/// simulator's isusp 0 model), coupled each time step to the transient Reynolds equation on the slider-fixed
/// grid (docs/design.md, "Dynamic flying"), and the frequency-domain linearization of the same air bearing
/// that checks it.
///
/// Coordinates and signs (the CML Air static ones, docs/geometry.md): the slider's degrees of freedom are
/// q = (z, pitch, roll), z the spacing of the nominal surface at the load point (xl, yl) and the angles
/// turning the slider about the load point, so that the attitude of the steady solver is
///     hm = z - pitch (L - xl) - roll (W/2 - yl).
/// The mass centre is at the load point (diagonal mass matrix: mass, pitch and roll inertias about it).
/// Equations:
///     m z''  + cz z'  = W - F0 - kz (z - z_ref)
///     Ip p'' + cp p'  = Tp + kp (psa - p) - (Mx + z0 Dx)
///     Ir r'' + cr r'  = Tr + kr (rsa - r) - (My + z0 Dy)
/// W, Mx, My the air bearing force and its moments about the load point (plus the extra loads, if a model is
/// set), z0 D the air drag's moments through the pivot height (airbearing/steady.hpp): the same balance as
/// the steady solver, which is this system's equilibrium.
#include <array>
#include <complex>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "hdi/airbearing/bearing.hpp"
#include "hdi/airbearing/steady.hpp"
#include "hdi/suspension/structural.hpp"

namespace hdi::simulation {

/// The 4.21 spring-damper suspension (isusp 0) about the load point, with the slider's mass and inertias.
struct DynamicSuspensionParams {
  double mass = 0.58e-6;           ///< slider mass [kg], > 0 (a femto slider, 0.85 x 0.70 x 0.23 mm of AlTiC)
  double pitch_inertia = 3.7e-14;  ///< pitch moment of inertia about the load point [kg m^2], > 0
  double roll_inertia = 2.6e-14;   ///< roll moment of inertia about the load point [kg m^2], > 0
  double preload = 0.0;            ///< suspension force toward the disk at z = z_ref [N], >= 0
  double x = 0.0, y = 0.0;         ///< load point in the slider frame [m]
  double pitch_torque = 0.0;       ///< static pitch torque, pitch-up positive [N m]
  double roll_torque = 0.0;        ///< static roll torque, inner-edge-up positive [N m]
  double vertical_stiffness = 0.0;  ///< kz [N/m], >= 0
  double pitch_stiffness = 0.0;     ///< kp [N m/rad], >= 0
  double roll_stiffness = 0.0;      ///< kr [N m/rad], >= 0
  double vertical_damping = 0.0;    ///< cz [N s/m], >= 0
  double pitch_damping = 0.0;       ///< cp [N m s/rad], >= 0
  double roll_damping = 0.0;        ///< cr [N m s/rad], >= 0
  double static_pitch = 0.0;        ///< psa: pitch at which the pitch spring is relaxed [rad]
  double static_roll = 0.0;         ///< rsa: roll at which the roll spring is relaxed [rad]
  /// z_ref: spacing at the load point at which the vertical spring adds nothing to the preload [m]; NaN
  /// (default): the initial state's.
  double reference_spacing = std::numeric_limits<double>::quiet_NaN();
  /// Height of the load point above the air bearing surface [m], the air drag's moment arm (as
  /// airbearing::SuspensionLoad::pivot_height): negative, the slider thickness; 0, no drag moment.
  double pivot_height = -1.0;
  /// Lists every problem (empty when valid).
  std::vector<std::string> validate() const;
  /// The steady solver's view of the same suspension at rest: load, load point, and torques (static torques
  /// when kp = kr = 0, stiffness with the static angles shifted by the static torques when both are > 0).
  /// Throws ConfigError when only one of kp, kr is zero and its static torque is not (the steady solver has
  /// no such mix).
  airbearing::SuspensionLoad steady_load() const;
};

/// How the film's time derivative and the coupling are treated.
struct DynamicOptions {
  double dt = 1e-7;  ///< time step [s], > 0
  /// Time term of the Reynolds equation (BDF2 default; the first step is backward Euler, which BDF2 needs no
  /// history for and which keeps the global order 2).
  airbearing::TimeScheme film_scheme = airbearing::TimeScheme::Bdf2;
  suspension::NewmarkParams newmark;  ///< the structure: average acceleration by default (docs/design.md)
  /// Coupling: a step is done when the attitude update of a coupling iteration moves no point of the slider's
  /// nominal plane by more than this [m] (max(|dz|, |dpitch| L, |droll| W) over the three). 1e-12 m: tfc3 at
  /// dt 1e-7 then needs 1.00 iterations a step and ends within 7e-4 nm of a run at 1e-14 m (1.99 iterations).
  double coupling_tolerance = 1e-12;
  int max_coupling_iterations = 8;  ///< per step; a step that needs more reports NotConverged
  /// Steps between finite-difference refreshes of the air bearing's step Jacobian (3 more Reynolds solves);
  /// it is also refreshed after a step that needed more than 3 iterations. 0: only at the first step.
  int jacobian_interval = 0;
  /// Each Reynolds solve: tolerance, smoothing, threads. Relative residual 1e-8: tfc3 193^2 at dt 1e-7 moves
  /// by 2e-5 nm from 1e-8 to 1e-7, against a time error of 0.18 nm (docs/validation.md).
  airbearing::SolverOptions reynolds = [] {
    airbearing::SolverOptions o;
    o.tolerance = 1e-8;
    o.max_iterations = 40;
    return o;
  }();
  /// Transient solves first try up to this many pairs of alternating line sweeps on the fine grid (x then y
  /// lines), measuring the relative residual before each; the multigrid solve takes over when a pair leaves
  /// more than sweep_stall of the residual before it, and then does the next 32 solves alone (tfc3: the
  /// sweeps converge at 65^2 and dt 1e-7, not at 193^2, where the deep recesses' diffusion needs the coarse
  /// grids). 0: multigrid only.
  int fine_sweeps = 6;
  double sweep_stall = 0.3;
  /// Extrapolation order of the predictor (attitude from the extrapolated loads, pressure from the last
  /// levels): 0 the last value, 1 linear, 2 quadratic (default).
  int predictor_order = 2;
  /// The predicted pressure also follows the trial attitude's departure from the extrapolated one (and each
  /// coupling update) through the pressure's sensitivity to q, from the step Jacobian's differences.
  bool pressure_sensitivity = true;
  /// The step ends at the converged iteration's updated attitude (the pressure, film and loads carried to it
  /// linearly), not at the attitude last solved at: the equilibrium is then met to O(dq^2) instead of (S + K)
  /// dq (docs/design.md).
  bool accept_update = true;
  std::vector<std::string> validate() const;
};

/// A structure other than the built-in spring-damper that the film is coupled to (the L/UL job's 4-DOF multi-state
/// suspension, issue 21), in the generalized coordinates q = (z at the load point, pitch, roll) and forces of the
/// header. Over one step the coupling needs the structure's end displacement x(F) under end-of-step forces F and
/// the step matrix S = d(end forces)/d(end displacement); its residual is then r(x, F) = S (x - x(F)), exact for a
/// structure that is linear within the step (Newmark on a piecewise-linear model in a fixed state), and the
/// Newton iteration on (S + K_airbearing) dx = -r is unchanged. A structure that switches state within a step
/// (x(F) piecewise affine) is still iterated with the S of the state it starts the step in.
class StepStructure {
 public:
  virtual ~StepStructure() = default;
  /// x(F): the end displacement after a step of dt under F, the structure left as it is.
  virtual std::array<double, 3> trial(const std::array<double, 3>& forces, double dt) const = 0;
  /// S of a step of dt in the current state (row major).
  virtual std::array<double, 9> step_matrix(double dt) const = 0;
  /// Takes the step of dt under F.
  virtual void commit(const std::array<double, 3>& forces, double dt) = 0;
  /// Displacement, velocity and acceleration now.
  virtual std::array<double, 3> displacement() const = 0;
  virtual std::array<double, 3> velocity() const = 0;
  virtual std::array<double, 3> acceleration() const = 0;
};

/// Height of the disk surface toward the slider [m] under the slider-frame point (x, y) [m] at time t [s]:
/// the hook through which waviness and topography enter (libdisk's DiskSurface composes with it). It is
/// evaluated at every control-volume centre and face centre per Reynolds solve: the film of a control volume
/// or face is the exact slider moment less the disk height at its centre (a disk feature smaller than a cell
/// is averaged out, not integrated: enough for smooth waviness, not for asperities).
using DiskHeight = std::function<double(double x, double y, double t)>;

/// State of the slider at one time level.
struct DynamicState {
  double time = 0.0;                     ///< [s]
  airbearing::Attitude attitude;         ///< hm, pitch, roll
  std::array<double, 3> q{};             ///< z at the load point [m], pitch, roll [rad]
  std::array<double, 3> velocity{};      ///< [m/s], [rad/s]
  std::array<double, 3> acceleration{};  ///< [m/s^2], [rad/s^2]
  /// Air bearing (and extra) loads at this level: those of the last Reynolds solve of the step, carried to
  /// the accepted attitude by the step Jacobian when DynamicOptions::accept_update (the change booked to the
  /// air bearing's force and moments).
  airbearing::BearingLoads loads;
};

/// Outcome of one step.
struct DynamicStepReport {
  enum class Status { Ok, NotConverged, Failed };
  Status status = Status::Failed;
  int coupling_iterations = 0;  ///< Reynolds solves at trial attitudes (Jacobian refreshes not counted)
  int cycles = 0;               ///< V-cycles of all solves of the step (Jacobian refreshes included)
  int sweeps = 0;               ///< pairs of fine-grid line sweeps (DynamicOptions::fine_sweeps) of the step
  int jacobian_solves = 0;      ///< Reynolds solves spent on the Jacobian this step
  double attitude_change = 0;   ///< last coupling update [m] (the measure of coupling_tolerance)
  double seconds = 0;
  std::string message;
  bool ok() const { return status == Status::Ok; }
};
const char* to_string(DynamicStepReport::Status s);

/// Totals over the steps so far.
struct DynamicStatistics {
  long steps = 0, coupling_iterations = 0, cycles = 0, sweeps = 0, jacobian_solves = 0, not_converged = 0;
  double seconds = 0;
};

/// The time-stepping dynamic flying solver of one slider on one grid (set up, step, observe, stop).
/// The grid geometry, slider and the disk-height function must outlive the solver.
class DynamicSolver {
 public:
  DynamicSolver(const airbearing::GridGeometry& grid, const airbearing::SliderGeometry& slider,
                const airbearing::DiskMotion& motion, const airbearing::GasParams& gas,
                airbearing::FlowFactor flow, airbearing::ConvectionScheme scheme,
                DynamicSuspensionParams suspension, DynamicOptions options);
  ~DynamicSolver();
  DynamicSolver(DynamicSolver&&) noexcept;
  DynamicSolver& operator=(DynamicSolver&&) noexcept;

  /// Loads besides the air bearing's (contact, intermolecular), as for the steady solver.
  void set_extra_loads(airbearing::ExtraLoadModel model, airbearing::ExtraLoadSettings settings = {});
  /// The disk's height under the slider (empty: a smooth disk).
  void set_disk_height(DiskHeight height);
  /// Shock: the drive's base acceleration a(t) along +z, away from the disk [m/s^2] (empty: none). The slider's
  /// q is relative to the base (which carries the suspension's mount), so the z equation gains -m a(t); the
  /// disk height given by set_disk_height must then be relative to the base as well.
  void set_base_acceleration(std::function<double(double)> acceleration);
  /// Couples the film to `structure` instead of the spring-damper of the parameters (which then only give the
  /// load point and pivot height); set it before start(), which takes the structure's displacement and rates as
  /// the initial state (the attitude given to start() must agree with it). The structure must outlive the solver.
  void set_structure(StepStructure* structure);
  /// Changes the time step from the next step on (the step reduction of contact or a state switch, and its
  /// restoration): the film's next step is backward Euler (BDF2 needs equal steps), the predictor restarts from
  /// the last level and the step Jacobian is refreshed. No effect when dt equals the current step.
  void set_time_step(double dt);

  /// Starts at time t0 from an attitude and the rates (vz of the load point [m/s], pitch and roll rates
  /// [rad/s]); the film starts in equilibrium with that attitude (the steady Reynolds pressure there, cold or
  /// from `P`, p / pa at the nodes). Throws NumericalError if that Reynolds solve fails.
  void start(const airbearing::Attitude& attitude, std::array<double, 3> rates = {}, double t0 = 0.0,
             std::vector<double> P = {});
  /// Starts from the steady attitude (the steady solver on the same grid, from `guess`), with the rates
  /// given. Returns the steady report; throws NumericalError if it did not converge.
  airbearing::SteadyReport start_from_steady(const airbearing::Attitude& guess,
                                             std::array<double, 3> rates = {},
                                             const airbearing::SteadyOptions& steady = {}, double t0 = 0.0);

  /// Advances one time step. A failed step (a Reynolds solve that failed, the slider in the disk without a
  /// contact model) leaves the state as it was.
  DynamicStepReport step();
  /// Steps until `t_end` [s] or until `observer` (may be empty; called after every step) returns false or a
  /// step fails; returns the last step's report.
  DynamicStepReport run_until(
      double t_end, const std::function<bool(const DynamicState&, const DynamicStepReport&)>& observer = {});

  const DynamicState& state() const;
  const std::vector<double>& pressure() const;  ///< p / pa at the nodes, current level
  const DynamicStatistics& statistics() const;
  const DynamicSuspensionParams& suspension() const;
  const DynamicOptions& options() const;
  /// The air bearing's step Jacobian -dF/dq in use (3 x 3, row major; generalized forces of the equations
  /// above): the "instantaneous" stiffness of one step with the film's history held.
  std::array<double, 9> step_jacobian() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Conversions between the attitude and the load-point coordinates q of the header.
std::array<double, 3> to_load_point(const airbearing::Attitude& a, const airbearing::SliderGeometry& slider,
                                    double load_x, double load_y);
airbearing::Attitude from_load_point(const std::array<double, 3>& q, const airbearing::SliderGeometry& slider,
                                     double load_x, double load_y);

/// Dynamic stiffness of the air bearing about an equilibrium, from the linearized transient Reynolds
/// equation.
///
/// With P = P0 + dP e^{st}, q = q0 + dq e^{st}, the discrete equations R(P, H(q)) + sigma A d(PH)/dt = 0 give
///     (J_P + s sigma A H0) dP = -(dR/dq + s sigma A P0 dH/dq) dq,
/// one sparse complex solve per s for the three columns; the generalized forces of the dynamic solver's
/// equations follow linearly (pressure integrals exactly, the drag by central differences), K(s) = -dF/dq. At
/// s = i omega its real part is the stiffness and its imaginary part omega times the damping.
class BearingLinearization {
 public:
  /// Linearizes about `attitude` with the steady pressure `P0` there (solves it when empty).
  BearingLinearization(const airbearing::GridGeometry& grid, const airbearing::SliderGeometry& slider,
                       const airbearing::DiskMotion& motion, const airbearing::GasParams& gas,
                       airbearing::FlowFactor flow, airbearing::ConvectionScheme scheme,
                       const DynamicSuspensionParams& suspension, const airbearing::Attitude& attitude,
                       std::vector<double> P0 = {});
  ~BearingLinearization();
  /// K(s) [N/m, N/rad, N m/m, N m/rad], rows (Fz, F_pitch, F_roll), columns (z, pitch, roll); s in [1/s].
  std::array<std::array<std::complex<double>, 3>, 3> dynamic_stiffness(std::complex<double> s) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The air bearing's complex dynamic stiffness at angular frequency omega [rad/s]: K(i omega).
std::array<std::array<std::complex<double>, 3>, 3> airbearing_dynamic_stiffness(
    const BearingLinearization& lin, double omega);

/// One mode of the slider on the linearized air bearing and the suspension.
struct PredictedMode {
  std::complex<double> s;    ///< eigenvalue [1/s]: e^{st} response
  double frequency = 0;      ///< damped frequency Im(s) / 2 pi [Hz]
  double damping_ratio = 0;  ///< -Re(s) / |s|
  std::array<std::complex<double>, 3>
      shape{};         ///< (z, pitch, roll), scaled to q^H M q = 1 [m, rad per sqrt(kg)]
  int iterations = 0;  ///< fixed-point updates of s
  bool converged = false;
};

/// Modes of det(s^2 M + s C + K_s + K(s)) = 0 (M, C, K_s the suspension's and slider's, K(s) the air
/// bearing's), found by fixed point: each update solves the 3-DOF quadratic eigenproblem with K frozen at the
/// current s and takes the root nearest to it. Seeds: the roots with K(0), and the roots with K at each of
/// those. The distinct converged fixed points (Im s >= 0), sorted by frequency; a seed that does not converge
/// is dropped.
std::vector<PredictedMode> predict_modes(const BearingLinearization& lin,
                                         const DynamicSuspensionParams& suspension, double tolerance = 1e-10,
                                         int max_iterations = 60);

}  // namespace hdi::simulation
