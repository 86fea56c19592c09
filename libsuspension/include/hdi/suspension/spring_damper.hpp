#pragma once
/// \file Spring-damper suspension with a rigid slider (CML dynamic simulator 4.21, isusp = 0: skz, skp, skr,
/// scz, scp, scr; static angles psa, rsa of CMLAir 4.039 dynamics.def).
///
/// Equations (slider z a displacement from the reference position, pitch and roll absolute):
///     m z''  = Fz - f0 - kz z - cz z'
///     Ip p'' = Mp - kp (p - psa) - cp p'
///     Ir r'' = Mr - kr (r - rsa) - cr r'
/// Fz, Mp, Mr: the external loads (SliderLoads z, pitch and roll); x, y, yaw are not modelled (stay 0).
/// Integrated by Newmark (average acceleration by default).
#include <vector>

#include "hdi/suspension/structural.hpp"
#include "hdi/suspension/suspension.hpp"

namespace hdi::suspension {

/// Parameters of the spring-damper suspension.
struct SpringDamperParams {
  double mass = 1.6e-6;            ///< slider mass amz [kg], > 0
  double pitch_inertia = 6e-13;    ///< slider pitch moment of inertia aip [kg m^2], > 0
  double roll_inertia = 4.6e-13;   ///< slider roll moment of inertia air [kg m^2], > 0
  double preload = 0.0;            ///< suspension load f0 toward the disk [N], >= 0
  double vertical_stiffness = 20;  ///< skz [N/m], >= 0
  double pitch_stiffness = 7e-5;   ///< skp [N m/rad], >= 0
  double roll_stiffness = 7e-5;    ///< skr [N m/rad], >= 0
  double vertical_damping = 0;     ///< scz [N s/m], >= 0
  double pitch_damping = 0;        ///< scp [N m s/rad], >= 0
  double roll_damping = 0;         ///< scr [N m s/rad], >= 0
  double static_pitch = 0;         ///< psa: pitch at which the suspension moment vanishes [rad]
  double static_roll = 0;          ///< rsa: roll at which the suspension moment vanishes [rad]
  NewmarkParams newmark;           ///< time integration
  /// Lists every problem (empty if valid).
  std::vector<std::string> validate() const;
};

/// Rigid slider on three uncoupled springs and dampers (vertical, pitch, roll).
class SpringDamperSuspension final : public Suspension {
 public:
  /// Throws ConfigError naming every invalid field.
  explicit SpringDamperSuspension(SpringDamperParams params);
  /// Sets z [m], pitch, roll [rad] and their rates; accelerations from equilibrium with `loads`.
  void set_state(double z, double pitch, double roll, double vz, double vp, double vr,
                 const SliderLoads& loads = {});
  StepReport step(const SliderLoads& loads, double dt) override;
  SliderMotion motion() const override;
  double time() const override { return t_; }
  /// Suspension force and moments acting on the slider at the current state [N, N m] (z, pitch, roll).
  std::array<double, 3> suspension_load() const;
  const SpringDamperParams& params() const { return p_; }

 private:
  Eigen::VectorXd external(const SliderLoads& loads) const;
  SpringDamperParams p_;
  NewmarkIntegrator integ_;
  double t_ = 0.0;
};

}  // namespace hdi::suspension
