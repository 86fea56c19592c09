#pragma once
/// \file Gas properties and Poiseuille flow factors of the generalized Reynolds equation (physics.md).
///
/// Q(D) multiplies the continuum Poiseuille flow P H^3; D is the local inverse Knudsen number
/// D = (sqrt(pi)/2) p h / (pa lambda_a) = D0 P H with D0 = (sqrt(pi)/2) hm / lambda_a.
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

namespace hdi::airbearing {

/// Ambient gas: pressure, mean free path and viscosity.
struct GasParams {
  double pressure = 1.0135e5;          ///< ambient pressure pa [Pa] (CML default)
  double mean_free_path = 63.5e-9;     ///< mean free path at ambient pressure [m] (CML default)
  double viscosity = 1.806e-5;         ///< dynamic viscosity [Pa s] (CML default)
  std::vector<std::string> validate() const;
};

/// Standard air at a temperature as the reference static solver uses it with use_standard_air = 1 (measured, issue
/// 19): 101325 Pa, Sutherland's viscosity at that temperature (1.458e-6 T^1.5 / (T + 110.4)), and the kinetic-theory
/// mean free path k T / (sqrt(2) pi d^2 p) with the molecular diameter d = 3.65e-10 m. At 25 C: 1.8372e-5 Pa s and
/// 68.635 nm. Throws ConfigError outside [-60, 200] C.
GasParams standard_air(double temperature_c);
/// standard_air(25): 101325 Pa, 68.635 nm, 1.8372e-5 Pa s.
GasParams standard_air_25c();
/// 1976 standard atmosphere (troposphere, altitude <= 11 km): p, lambda proportional to T/p, Sutherland viscosity.
/// The mean free path scales from `sea_level` (lambda at 288.15 K and 101325 Pa).
GasParams standard_atmosphere(double altitude, double sea_level_mean_free_path = 65.0e-9);

/// The air in a drive at an altitude (CML Air manual 3.1.3.6 and 3.3.3.1.4: with a non-zero altitude the air
/// parameters of the case are ignored and the air follows from altitude and drive temperature): the ambient
/// pressure of the 1976 standard atmosphere at that altitude, Sutherland's viscosity at the drive temperature, and
/// a mean free path proportional to T / p from standard air at 25 C (68.63 nm at 101325 Pa). At altitude 0 and
/// 25 C it is standard_air_25c(). Throws ConfigError outside [-500, 11000] m or [-60, 200] C.
GasParams drive_air(double altitude, double temperature_c = 25.0);

/// Slip / rarefaction models for Q.
enum class FlowModel {
  Continuum,         ///< Q = 1
  FirstOrderSlip,    ///< Q = 1 + 6 a Kn (a: accommodation-corrected coefficient, 1 for full accommodation)
  SecondOrderSlip,   ///< Q = 1 + 6 Kn + 6 Kn^2 (Hsia-Domoto)
  FukuiKaneko,       ///< linearized Boltzmann, closed form evaluated accurately (default for rarefied runs)
  FukuiKanekoTable,  ///< the reference's tabulation of the closed form with linear interpolation
  Polynomial         ///< Q = sum c_k Kn^k from user coefficients
};
const char* to_string(FlowModel m);
FlowModel flow_model_from_string(const std::string& name);

/// Fukui-Kaneko Poiseuille flow rate Qp(D) from the closed form with the Abramowitz functions (physics.md), for
/// D in [kFkExactMin, kFkExactMax], where the form holds in double precision; ConfigError outside.
inline constexpr double kFkExactMin = 1e-5, kFkExactMax = 1e7;
double fukui_kaneko_qp_exact(double D);

/// Evaluates Q(D) and dQ/dD for one model. Construction is cheap except for the FK models, which build their
/// tables once per process.
class FlowFactor {
 public:
  explicit FlowFactor(FlowModel model = FlowModel::Continuum, std::vector<double> polynomial = {},
                      double slip_coefficient = 1.0);
  FlowModel model() const { return model_; }
  /// Q at inverse Knudsen number D > 0.
  double q(double D) const;
  /// Q and its derivative dQ/dD.
  void q_and_derivative(double D, double& q, double& dq) const {
    if (fast_ && fast_eval(D, q, dq)) return;
    q_and_derivative_slow(D, q, dq);
  }

  // Layout of the fast Fukui-Kaneko table: cubic pieces on kFastPer intervals per octave of D from 2^kFastELo.
  static constexpr int kFastELo = -10, kFastOctaves = 24, kFastPer = 64;

 private:
  void q_and_derivative_slow(double D, double& q, double& dq) const;
  // Piece index from the binary exponent and mantissa of D (no logarithm): 5 numbers per piece, the cubic's
  // coefficients in the local coordinate and the inverse piece width.
  bool fast_eval(double D, double& q, double& dq) const {
    std::uint64_t bits;
    std::memcpy(&bits, &D, sizeof bits);
    const int oct = static_cast<int>((bits >> 52) & 0x7ff) - 1023 - kFastELo;
    if (oct < 0 || oct >= kFastOctaves) return false;
    const std::uint64_t mb = (bits & 0xfffffffffffffULL) | 0x3ff0000000000000ULL;
    double m;
    std::memcpy(&m, &mb, sizeof m);
    const double t_all = (m - 1.0) * kFastPer;
    int sub = static_cast<int>(t_all);
    if (sub >= kFastPer) sub = kFastPer - 1;
    const double t = t_all - sub;
    const double* a = fast_ + 5 * (oct * kFastPer + sub);
    q = ((a[3] * t + a[2]) * t + a[1]) * t + a[0];
    dq = ((3 * a[3] * t + 2 * a[2]) * t + a[1]) * a[4];
    return true;
  }
  FlowModel model_;
  std::vector<double> poly_;
  double slip_ = 1.0;
  const double* fast_ = nullptr;
};

}  // namespace hdi::airbearing
