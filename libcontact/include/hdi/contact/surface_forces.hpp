#pragma once
/// \file Non-contact surface forces between slider and disk (CML Air 8.01 manual, Partial Contact window:
/// "Hamaker constants A and B", "Electrostatic Pot."):
///     intermolecular (Gupta & Bogy two-constant form)  p = -A / (6 pi h^3) + B / (45 pi h^9)
///     electrostatic (parallel plates)                   p = -eps0 V^2 / (2 h^2)
/// Positive pressure pushes the slider away from the disk. Both diverge as h -> 0; clearances below
/// min_clearance (including interference, h <= 0) are evaluated at min_clearance, which keeps the pressure
/// continuous and bounded (the contact models take over there).
#include <string>
#include <vector>

#include "hdi/contact/cells.hpp"

namespace hdi::contact {

/// Vacuum permittivity [F/m].
inline constexpr double vacuum_permittivity = 8.8541878128e-12;

/// Parameters of the surface forces.
struct SurfaceForceParams {
  bool intermolecular = true;              ///< include the intermolecular pressure
  double hamaker_a = 1e-19;                ///< Hamaker constant A [J], > 0
  double constant_b = 1e-76;               ///< repulsive constant B [J m^6], >= 0
  double potential = 0.0;                  ///< electrostatic potential V between slider and disk [V] (0: off)
  double permittivity = vacuum_permittivity;  ///< permittivity of the gap [F/m], > 0
  double min_clearance = 0.1e-9;           ///< clearance floor [m], > 0: smaller clearances are evaluated here
  /// Lists every problem (empty when valid).
  std::vector<std::string> validate() const;
};

/// Intermolecular pressure [Pa] at clearance h (no floor applied).
double intermolecular_pressure(double h, double hamaker_a, double constant_b);
/// Clearance [m] at which the intermolecular pressure vanishes, (2B / (15A))^(1/6).
double intermolecular_zero(double hamaker_a, double constant_b);
/// Electrostatic pressure [Pa] at clearance h (no floor applied).
double electrostatic_pressure(double h, double potential, double permittivity = vacuum_permittivity);

/// Intermolecular plus electrostatic pressure on cells.
class SurfaceForces {
 public:
  /// Validates (ConfigError listing every problem).
  explicit SurfaceForces(SurfaceForceParams params);
  /// Pressure [Pa] at clearance h, with the floor.
  double pressure(double h) const;
  /// Pressure map, force and moments (no friction, real_area 0, max_pressure = largest |p|).
  ContactResult evaluate(const ContactCells& cells, const MomentPoint& point = {}) const;
  /// The parameters in use.
  const SurfaceForceParams& params() const noexcept { return params_; }

 private:
  SurfaceForceParams params_;
};

}  // namespace hdi::contact
