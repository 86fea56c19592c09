#pragma once
/// \file The 4-DOF multi-state load/unload suspension of the CML L/UL simulator 421.40 (Zeng and Bogy, CML
/// report 99-003; manual sec. 4.2 "Suspension states" and "The stiffness matrices").
///
/// DOFs q = (tab z, slider z, pitch, roll). The slider is a rigid body (mass, pitch and roll inertia); the
/// suspension is massless and piecewise linear. E = (F_L, F_S, M_p, M_r) is the elastic force the structure
/// receives at the four points: F_L the ramp force on the tab (+z), F_S the force the slider applies to the
/// suspension (+z), i.e. the manual's "suspension force applied on the slider", positive toward the disk.
/// Within a state E changes incrementally, dE = K_state dq, so forces stay continuous across switches.
/// - State 1 (free): the tab is off the ramp; the slider feels the free-state springs skz, skp, skr and the
///   preload f0 (E_s = f0 + skz z, skp (p - psa), skr (r - rsa) from a flying start); the tab follows the
///   slider with zero force through the current contact state's matrix (static condensation).
/// - States 2..N (tab on the ramp, tab z prescribed by the ramp): state i holds while f_i2 < F_S <= f_i1
///   (manual: "We use the suspension force applied on the slider and the force applied by the ramp to
///   determine the suspension states"). The tab leaves the ramp when F_L drops to 0 and lands on it when the
///   ramp reaches it.
/// - Damping: scz, scp, scr act on the slider in every state (the manual gives no other damping data).
/// A step that crosses a threshold is split at the crossing (linear interpolation of the switching force).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "hdi/core/text_reader.hpp"
#include "hdi/core/units.hpp"
#include "hdi/suspension/structural.hpp"
#include "hdi/suspension/suspension.hpp"

namespace hdi::suspension {

/// One ramp-contact state of the 4-DOF model (the manual's "State_i" block).
struct ContactStateParams {
  double upper_force = 0.0;  ///< f_i1 [N]: the state holds while F_S <= f_i1
  double lower_force = 0.0;  ///< f_i2 [N]: ... and F_S > f_i2; f_i2 < f_i1
  Eigen::Matrix4d stiffness = Eigen::Matrix4d::Zero();  ///< 4x4 stiffness (tab z, slider z, pitch, roll), SI
  bool operator==(const ContactStateParams& o) const {
    return upper_force == o.upper_force && lower_force == o.lower_force && stiffness == o.stiffness;
  }
};

/// Motion of the ramp under the tab.
enum class RampMotion {
  None,    ///< no ramp: the model stays in the free state
  Fixed,   ///< the ramp stays where it starts
  Load,    ///< the ramp moves down (-z) at the L/UL speed
  Unload,  ///< the ramp moves up (+z) at the L/UL speed
};

/// Ramp travel from rest with initial acceleration a0 up to the steady L/UL speed v (421.40: "AccL/UL ...
/// initial vertical acceleration", "v ... quickly reached steady L/UL speed"): s = a0 t^2/2 until t = v/a0,
/// then v t - v^2/(2 a0); a0 <= 0 or infinite means full speed from t = 0. Returns travel [m] (>= 0).
double ramp_travel(double t, double speed, double initial_acceleration);
/// Rate of ramp_travel [m/s].
double ramp_speed(double t, double speed, double initial_acceleration);

/// Parameters of the 4-DOF multi-state model.
struct MultiStateParams {
  double mass = 1.62e-6;           ///< slider mass amz [kg], > 0
  double pitch_inertia = 6.15e-13; ///< aip [kg m^2], > 0
  double roll_inertia = 4.61e-13;  ///< air [kg m^2], > 0
  double preload = 0.0;            ///< f0 [N], >= 0 (free state)
  double vertical_stiffness = 13.82;  ///< skz, free state [N/m], >= 0
  double pitch_stiffness = 6.886e-5;  ///< skp, free state [N m/rad], >= 0
  double roll_stiffness = 7.049e-5;   ///< skr, free state [N m/rad], >= 0
  double vertical_damping = 4.73e-5;  ///< scz [N s/m], >= 0
  double pitch_damping = 2.82e-10;    ///< scp [N m s/rad], >= 0
  double roll_damping = 3.42e-10;     ///< scr [N m s/rad], >= 0
  double static_pitch = 0.0;          ///< S.pitch (PSA) [rad]
  double static_roll = 0.0;           ///< S.roll (RSA) [rad]
  std::vector<ContactStateParams> states;  ///< states 2..N_Sta (1 to 4 entries), contiguous: f_(i+1)1 = f_i2
  RampMotion ramp = RampMotion::Fixed;     ///< ramp motion
  double speed = 0.1;                 ///< v, steady L/UL speed [m/s], >= 0
  double initial_acceleration = 0.0;  ///< AccL/UL [m/s^2], >= 0 (0: full speed at once)
  NewmarkParams newmark;              ///< time integration of the slider
  int max_events_per_step = 8;        ///< state switches handled within one step, >= 1
  /// Lists every problem (empty if valid).
  std::vector<std::string> validate() const;
};

/// Initial condition of the 4-DOF model.
struct MultiStateInitial {
  double z = 0, pitch = 0, roll = 0;  ///< slider z [m] (relative), absolute pitch and roll [rad]
  double vz = 0, vp = 0, vr = 0;      ///< rates [m/s], [rad/s]
  bool tab_on_ramp = false;           ///< the tab starts on the ramp (the ramp starts at the tab)
  double ramp_force = 0;              ///< F_L at t = 0 [N] (>= 0; 0 for a tab just touching the ramp)
  /// E_s at t = 0 (F_S [N], M_p, M_r [N m]); if not set, the free-state values f0 + skz z, skp (p - psa), ...
  bool slider_force_given = false;
  std::array<double, 3> slider_force{};
  /// External loads at t = 0 (z force [N], pitch and roll moments [N m]) for a consistent initial acceleration.
  std::array<double, 3> loads{};
};

/// The 4-DOF multi-state suspension with a rigid slider.
class MultiStateSuspension final : public Suspension {
 public:
  /// Throws ConfigError naming every invalid field.
  MultiStateSuspension(MultiStateParams params, const MultiStateInitial& initial = {});
  /// Advances by dt [s]; loads.tab_force is ignored (the ramp reaction is computed).
  StepReport step(const SliderLoads& loads, double dt) override;
  SliderMotion motion() const override;
  double time() const override { return t_; }
  /// Current state: 1 = free, 2..N = ramp contact state (the manual's numbering).
  int state() const { return on_ramp_ ? contact_state_ + 2 : 1; }
  /// Contact state the slider force F_S selects (2..N), also while the tab is free.
  int contact_state() const { return contact_state_ + 2; }
  double ramp_force() const { return e_(0); }      ///< F_L [N]
  double slider_force() const { return e_(1); }    ///< F_S [N], positive toward the disk
  double ramp_height() const;                      ///< ramp z under the tab [m]
  bool tab_on_ramp() const { return on_ramp_; }    ///< the tab rests on the ramp (states 2..N)
  /// Stiffness of the slider's DOFs (z, pitch, roll) in the current state with the tab held: the slider block of
  /// the contact state's matrix on the ramp, diag(skz, skp, skr) when free.
  Eigen::Matrix3d slider_stiffness() const;
  /// d(end loads)/d(end displacement) of a step of dt in the current state: K + M/(beta dt^2) + gamma C/(beta dt)
  /// (slider z, pitch, roll), what a coupling iteration needs to linearize the structure.
  Eigen::Matrix3d step_matrix(double dt) const;
  const MultiStateParams& params() const { return p_; }

 private:
  int select_state(double fs) const;
  void advance(const Eigen::Vector3d& f_ext, double dt);
  MultiStateParams p_;
  double t_ = 0.0;
  double ramp0_ = 0.0;
  bool on_ramp_ = false;
  int contact_state_ = 0;  // index into p_.states
  Eigen::Vector4d q_ = Eigen::Vector4d::Zero();   // tab z, slider z, pitch - psa, roll - rsa
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero(), a_ = Eigen::Vector3d::Zero();
  double tab_v_ = 0.0;
  Eigen::Vector4d e_ = Eigen::Vector4d::Zero();   // F_L, F_S, M_p, M_r
};

/// Reads the manual's state blocks (N_Sta - 1 of them) from a dynamics.def of 421.40, starting at the
/// "State_2 f21(gram) f22 ..." header: per state one header line, one line "f_i1 f_i2 n/a n/a" in gram, then
/// four rows of the stiffness matrix (SI). Forces are converted from gram to N with `gram` [N/g] (default the
/// standard gram-force; the dynamics.def reader passes the reference's 9.81e-3, as for f0). With `header_lines`,
/// the line of each block's header is appended to it (for messages about a block's values).
std::vector<ContactStateParams> read_contact_states(core::TextReader& reader, int n_states,
                                                    double gram = units::gram_force,
                                                    std::vector<int>* header_lines = nullptr);

}  // namespace hdi::suspension
