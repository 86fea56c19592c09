#pragma once
/// \file Slider-disk impact of the CML load/unload simulator 421.40 (manual: "Impact between the slider and the
/// disk ... is modeled by elastic-plastic contact model. The impact force and moments are calculated if the flying
/// height is less than zero"; parameters I_ey composite modulus, I_ydst yield strength, I_rad impact radius).
///
/// The manual gives the parameters but not the force law; this library uses the elastic-perfectly-plastic sphere
/// on a flat of Thornton (J. Appl. Mech. 64, 1997), with the impact region a sphere of radius R = I_rad and the
/// limiting pressure p_y = K H = (1.282 + 1.158 nu) Y of the CEB model, so that yield starts at the CEB critical
/// interference d_y = R (pi p_y / (2E))^2 (where the Hertz peak pressure reaches p_y):
///     loading  d <= d_y:  F = (4/3) E sqrt(R) d^3/2                      (Hertz)
///              d >  d_y:  F = F_y + pi p_y R (d - d_y)                   (Thornton eq. 11; C1 at d_y)
///     unloading from d_m > d_y:  F = (4/3) E sqrt(R_p) (d - d_r)^3/2, R_p = 4 E a_m^3 / (3 F_m), a_m^2 = R d_m,
///              d_r = d_m - a_m^2 / R_p                                   (Thornton eqs. 14-16)
/// The interference d is the largest interference -min(h) of the cells. Because plastic unloading is stiffer than
/// loading, energy is dissipated on every plastic impact and none on an elastic one. The model keeps the largest
/// interference of the current impact in ImpactState; the state returns to virgin when the surfaces separate
/// (d <= d_r), since the disk moves fresh material under the slider. The force acts at the centroid of the
/// interfering cells weighted by d_i^3/2 A_i; the pressure map spreads it over the cells inside the contact
/// circle a = sqrt(R_p (d - d_r)) around that point with the Hertz profile (or lumps it on the nearest cell when the
/// circle holds no centroid), so that the map integrates to the force exactly. max_pressure is the analytic peak
/// pressure (Hertz p0 = 3F / (2 pi a^2), at most p_y while yielding).
#include <string>
#include <vector>

#include "hdi/contact/cells.hpp"

namespace hdi::contact {

/// Parameters of the 421.40 impact model.
struct ImpactParams {
  double elastic_modulus = 100e9;     ///< composite modulus E [Pa], > 0 (I_ey)
  double yield_strength = 10e9;       ///< yield strength Y [Pa], > 0 (I_ydst)
  double impact_radius = 10e-6;       ///< radius R of the impact region [m], > 0 (I_rad)
  double poisson_ratio = 0.3;         ///< Poisson ratio in (-1, 0.5), enters p_y (pratio)
  double friction_coefficient = 0.3;  ///< Coulomb friction coefficient, >= 0 (frcoe)
  /// Lists every problem (empty when valid).
  std::vector<std::string> validate() const;
};

/// History of the current impact (the deepest interference reached since first touch).
struct ImpactState {
  double max_interference = 0.0;  ///< [m], 0 for a virgin contact
};

/// Force and geometry of the impact contact at one interference.
struct ImpactPoint {
  double force = 0.0;           ///< [N]
  double contact_radius = 0.0;  ///< [m]
  double max_pressure = 0.0;    ///< [Pa]
  ImpactState state;            ///< state after this evaluation (commit it when the step is accepted)
};

/// Result of an impact evaluation on cells.
struct ImpactResult {
  ContactResult contact;  ///< pressure map and resultants (real_area is the contact circle area)
  ImpactState state;      ///< state after this evaluation
};

/// The elastic-plastic impact model.
class ImpactModel {
 public:
  /// Validates (ConfigError listing every problem).
  explicit ImpactModel(ImpactParams params);
  /// Interference at the onset of yield d_y [m].
  double yield_interference() const noexcept { return yield_interference_; }
  /// Limiting contact pressure p_y [Pa].
  double limiting_pressure() const noexcept { return limiting_pressure_; }
  /// Force at interference d [m] (d <= 0: no contact) given the state before the step.
  ImpactPoint point(double interference, const ImpactState& state) const;
  /// The impact on cells (force, moments, friction, pressure map), given the state before the step.
  ImpactResult evaluate(const ContactCells& cells, const MomentPoint& point, const ImpactState& state) const;
  /// The parameters in use.
  const ImpactParams& params() const noexcept { return params_; }

 private:
  double loading_force(double d) const;
  ImpactParams params_;
  double limiting_pressure_ = 0, yield_interference_ = 0, yield_force_ = 0;
};

}  // namespace hdi::contact
