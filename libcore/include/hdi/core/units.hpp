#pragma once
/// \file Named unit constants: multiply a value in the named unit to get SI, divide to get back.
#include <numbers>

namespace hdi::units {

inline constexpr double m = 1.0;
inline constexpr double mm = 1e-3;   ///< millimetre [m]
inline constexpr double um = 1e-6;   ///< micrometre [m]
inline constexpr double nm = 1e-9;   ///< nanometre [m]
inline constexpr double rad = 1.0;
inline constexpr double urad = 1e-6;                       ///< microradian [rad]
inline constexpr double deg = std::numbers::pi / 180.0;    ///< degree [rad]
inline constexpr double standard_gravity = 9.80665;        ///< [m/s^2]
inline constexpr double gram_force = 1e-3 * standard_gravity;  ///< gram-force [N] (loads quoted in g)
inline constexpr double kg_force = standard_gravity;       ///< kilogram-force [N] (run.dat f0 is in kg)
inline constexpr double uNm = 1e-6;                        ///< micro newton metre [N m]
inline constexpr double rpm = 2.0 * std::numbers::pi / 60.0;  ///< revolution per minute [rad/s]
inline constexpr double atm_cml = 1.0135e5;                ///< the CML codes' default ambient pressure [Pa]

}  // namespace hdi::units
