#include "hdi/airbearing/gas.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "hdi/core/error.hpp"

namespace hdi::airbearing {
namespace {
constexpr double kSqrtPi = 1.7724538509055160273;
}

std::vector<std::string> GasParams::validate() const {
  std::vector<std::string> out;
  if (!(pressure > 0) || !std::isfinite(pressure))
    out.push_back(fmt::format("gas pressure must be > 0 Pa, got {:g}", pressure));
  if (!(mean_free_path > 0) || !std::isfinite(mean_free_path))
    out.push_back(fmt::format("gas mean free path must be > 0 m, got {:g}", mean_free_path));
  if (!(viscosity > 0) || !std::isfinite(viscosity))
    out.push_back(fmt::format("gas viscosity must be > 0 Pa s, got {:g}", viscosity));
  return out;
}

GasParams standard_air(double temperature_c) {
  if (!(temperature_c >= -60.0 && temperature_c <= 200.0))
    throw ConfigError(fmt::format("air temperature must lie in [-60, 200] C, got {:g} C", temperature_c));
  const double T = 273.15 + temperature_c, p = 101325.0;
  const double mu = 1.458e-6 * std::pow(T, 1.5) / (T + 110.4);  // Sutherland
  constexpr double k_boltzmann = 1.380649e-23, d = 3.65e-10;     // [J/K], molecular diameter of air [m]
  const double lambda = k_boltzmann * T / (std::sqrt(2.0) * 3.14159265358979323846 * d * d * p);
  return {p, lambda, mu};
}

GasParams standard_air_25c() { return standard_air(25.0); }

GasParams standard_atmosphere(double altitude, double sea_level_mfp) {
  if (!(sea_level_mfp > 0) || !std::isfinite(sea_level_mfp))
    throw ConfigError(fmt::format("sea-level mean free path must be finite and > 0 m, got {:g}", sea_level_mfp));
  if (!(altitude >= -500.0 && altitude <= 11000.0))
    throw ConfigError(fmt::format("altitude must lie in [-500, 11000] m (troposphere), got {:g} m", altitude));
  const double T = 288.15 - 0.0065 * altitude;
  const double p = 101325.0 * std::pow(T / 288.15, 5.25588);
  const double mu = 1.458e-6 * std::pow(T, 1.5) / (T + 110.4);
  const double lambda = sea_level_mfp * (T / 288.15) * (101325.0 / p);
  return {p, lambda, mu};
}

GasParams drive_air(double altitude, double temperature_c) {
  if (!(altitude >= -500.0 && altitude <= 11000.0))
    throw ConfigError(fmt::format("altitude must lie in [-500, 11000] m (troposphere), got {:g} m", altitude));
  if (!(temperature_c >= -60.0 && temperature_c <= 200.0))
    throw ConfigError(fmt::format("drive temperature must lie in [-60, 200] C, got {:g} C", temperature_c));
  const double p = 101325.0 * std::pow(1.0 - 0.0065 * altitude / 288.15, 5.25588);  // ambient, 1976 troposphere
  const double T = 273.15 + temperature_c;
  const double mu = 1.458e-6 * std::pow(T, 1.5) / (T + 110.4);  // Sutherland; 1.8372e-5 Pa s at 25 C
  const GasParams ref = standard_air_25c();
  return {p, ref.mean_free_path * (T / 298.15) * (ref.pressure / p), mu};
}

const char* to_string(FlowModel m) {
  switch (m) {
    case FlowModel::Continuum: return "continuum";
    case FlowModel::FirstOrderSlip: return "first-order";
    case FlowModel::SecondOrderSlip: return "second-order";
    case FlowModel::FukuiKaneko: return "fk";
    case FlowModel::FukuiKanekoTable: return "fk-table";
    case FlowModel::Polynomial: return "polynomial";
  }
  return "?";
}

FlowModel flow_model_from_string(const std::string& s) {
  for (auto m : {FlowModel::Continuum, FlowModel::FirstOrderSlip, FlowModel::SecondOrderSlip, FlowModel::FukuiKaneko,
                 FlowModel::FukuiKanekoTable, FlowModel::Polynomial})
    if (s == to_string(m)) return m;
  throw ConfigError(fmt::format("unknown flow model '{}' (continuum, first-order, second-order, fk, fk-table, polynomial)", s));
}

namespace {
// Abramowitz functions T_n(z) = int_0^inf t^n exp(-t^2 - z/t) dt, n = 0, 1, 2, by the trapezoidal rule in
// u = ln t (the integrand decays double-exponentially at both ends, so the rule converges spectrally).
void abramowitz(double z, double T[3]) {
  const double h = 0.02;
  double s[3] = {0, 0, 0};
  // Where t < z / 745 the exponent is below -745 (exp underflows to 0), so the sum starts two grid points before
  // that; the points and the sum are those of the whole grid from u = -40.
  int k0 = 0;
  if (z > 0) {  // clamped before the conversion (an infinite z would overflow it)
    const double k = std::floor((std::log(z / 745.0) + 40.0) / h) - 1;
    k0 = static_cast<int>(std::clamp(k, 0.0, 44.0 / h + 1));
  }
  double u = -40.0;
  for (int k = 0; k < k0; ++k) u += h;  // the same sequence of u as stepping from -40
  for (; u <= 4.0; u += h) {
    const double t = std::exp(u);
    const double e = -t * t - z / t;
    if (e < -745) continue;
    const double w = std::exp(e) * t;  // dt = t du
    s[0] += w, s[1] += w * t, s[2] += w * t * t;
  }
  for (int n = 0; n < 3; ++n) T[n] = s[n] * h;
}

double qp_closed_form(double z) {
  double T[3];
  abramowitz(z, T);
  const double z2 = z * z, z3 = z2 * z;
  const double c11 = 8 - z3 * (kSqrtPi / 12 - z / 16) - 2 * z * (4 + z2) * T[0] - (16 + z2 * (8 + z2 / 8)) * T[1] -
                     z * (16 + z2) * T[2];
  const double c22 = 1 - 2 * T[1];
  const double c12 = 2 - (kSqrtPi / 2) * z + z2 / 4 - 2 * z * T[0] - (4 + z2 / 2) * T[1] - 2 * z * T[2];
  return kSqrtPi / (c11 * c22 - c12 * c12) * (c11 - z2 * (c12 / 6 - z2 * c22 / 144)) - 1 / z;
}

// Our accurate form: the closed form tabulated once on a log-spaced grid, cubic Hermite in ln D with
// derivatives from the closed form's neighbours; below D_min the -ln(D)/sqrt(pi) asymptote continues it;
// above D_max the continuum-plus-slip expansion of the closed form (exponentially small terms dropped).
struct FkTable {
  static constexpr double lo = 1e-3, hi = 1e4;
  static constexpr int n = 2801;  // 400 points per decade
  std::vector<double> lnD, q;
  FkTable() {
    lnD.resize(n), q.resize(n);
    for (int i = 0; i < n; ++i) {
      lnD[static_cast<std::size_t>(i)] = std::log(lo) + (std::log(hi) - std::log(lo)) * i / (n - 1);
      q[static_cast<std::size_t>(i)] = qp_closed_form(std::exp(lnD[static_cast<std::size_t>(i)]));
    }
  }
  void eval(double D, double& qp, double& dqp) const {
    if (D <= lo) {  // Qp ~ -ln(D)/sqrt(pi) + c: continue with the asymptote's slope (the end chord's is 2.5 % less)
      qp = q[0] - (std::log(D) - lnD[0]) / kSqrtPi;
      dqp = -1 / (kSqrtPi * D);
      return;
    }
    if (D >= hi) {  // Qp ~ D/6 + c: continue with the asymptote's slope 1/6 (the end chord's fell short of it
      qp = q[n - 1] + (D - hi) / 6;  // by 1e-8, 11 at D = 1e9)
      dqp = 1.0 / 6;
      return;
    }
    const double x = std::log(D);
    const double step = (lnD[n - 1] - lnD[0]) / (n - 1);
    int i = std::clamp(static_cast<int>((x - lnD[0]) / step), 1, n - 3);
    const auto I = static_cast<std::size_t>(i);
    const double t = (x - lnD[I]) / step;
    // Catmull-Rom cubic through q[i-1..i+2]
    const double p0 = q[I - 1], p1 = q[I], p2 = q[I + 1], p3 = q[I + 2];
    const double a = -0.5 * p0 + 1.5 * p1 - 1.5 * p2 + 0.5 * p3, b = p0 - 2.5 * p1 + 2 * p2 - 0.5 * p3,
                 c = -0.5 * p0 + 0.5 * p2, d = p1;
    qp = ((a * t + b) * t + c) * t + d;
    dqp = ((3 * a * t + 2 * b) * t + c) / step / D;
  }
};
const FkTable& fk_table() {
  static const FkTable t;
  return t;
}

// Fast form of the accurate table for the solver's inner loops: Q(D) = 6 Qp(D)/D as cubic Hermite pieces on
// 64 equal intervals per octave of D (FlowFactor::fast_eval indexes them from the binary exponent), nodes and slopes
// from the accurate table; outside [2^-10, 2^14] the accurate evaluation takes over.
struct FastQ {
  std::vector<double> c;  // 5 numbers per piece
  FastQ() {
    const auto& acc = fk_table();
    constexpr int per = FlowFactor::kFastPer, n = FlowFactor::kFastOctaves * per;
    c.resize(5 * static_cast<std::size_t>(n));
    auto q_at = [&](double D, double& q, double& dq) {
      double qp, dqp;
      acc.eval(D, qp, dqp);
      q = 6 * qp / D, dq = 6 * (dqp * D - qp) / (D * D);
    };
    for (int k = 0; k < n; ++k) {
      const int oct = k / per, sub = k % per;
      const double base = std::ldexp(1.0, FlowFactor::kFastELo + oct), w = base / per;
      const double d0 = base + sub * w, d1 = d0 + w;
      double q0, g0, q1, g1;
      q_at(d0, q0, g0), q_at(d1, q1, g1);
      const double m0 = g0 * w, m1 = g1 * w;  // Hermite cubic in t = (D - d0)/w
      auto* a = &c[5 * static_cast<std::size_t>(k)];
      a[0] = q0, a[1] = m0, a[2] = 3 * (q1 - q0) - 2 * m0 - m1, a[3] = 2 * (q0 - q1) + m0 + m1, a[4] = 1 / w;
    }
  }
};
const FastQ& fast_q() {
  static const FastQ t;
  return t;
}

// The reference's tabulation: steps 1e-4 on [0.01, 1), 0.01 on [1, 100), 1 on [100, 1e4], linear interpolation;
// -ln(D)/sqrt(pi) continuation below 0.01.
struct RefTable {
  std::vector<double> d, q;
  RefTable() {
    for (int i = 0; i < 9900; ++i) d.push_back(0.01 + 1e-4 * i);
    for (int i = 0; i < 9900; ++i) d.push_back(1.0 + 0.01 * i);
    for (int i = 0; i <= 9900; ++i) d.push_back(100.0 + 1.0 * i);
    q.resize(d.size());
    const auto& acc = fk_table();
    for (std::size_t i = 0; i < d.size(); ++i) {
      double dq;
      acc.eval(d[i], q[i], dq);
    }
  }
  void eval(double D, double& qp, double& dqp) const {
    if (D < d.front()) {
      qp = q.front() - (std::log(D) - std::log(d.front())) / kSqrtPi;
      dqp = -1 / (kSqrtPi * D);
      return;
    }
    if (D >= d.back()) {
      dqp = (q.back() - q[q.size() - 2]) / (d.back() - d[d.size() - 2]);
      qp = q.back() + dqp * (D - d.back());
      return;
    }
    auto it = std::upper_bound(d.begin(), d.end(), D);
    std::size_t i = static_cast<std::size_t>(it - d.begin()) - 1;
    dqp = (q[i + 1] - q[i]) / (d[i + 1] - d[i]);
    qp = q[i] + dqp * (D - d[i]);
  }
};
const RefTable& ref_table() {
  static const RefTable t;
  return t;
}
}  // namespace

double fukui_kaneko_qp_exact(double D) {
  // Outside this range the closed form loses its digits in double precision (the -1/z and z^4 terms cancel): against
  // a 60-digit evaluation it is off by 7e-8 at D = 1e-5, 1.1e-4 at 1e-6, 2.7e-3 at 1e-7 and about 2 at 1e-8; at
  // 1e7 by 3e-7, and from 1e8 on by more than 0.05.
  if (!(D >= kFkExactMin && D <= kFkExactMax))
    throw ConfigError(fmt::format("Fukui-Kaneko closed form: D = {:g} is outside [{:g}, {:g}], where it holds in double "
                                  "precision (FlowFactor continues it by its asymptotes)",
                                  D, kFkExactMin, kFkExactMax));
  return qp_closed_form(D);
}

FlowFactor::FlowFactor(FlowModel model, std::vector<double> polynomial, double slip)
    : model_(model), poly_(std::move(polynomial)), slip_(slip) {
  if (model_ == FlowModel::Polynomial && poly_.empty())
    throw ConfigError("polynomial flow factor: give at least one coefficient (Q = sum c_k Kn^k)");
  if (!(slip_ > 0) || !std::isfinite(slip_))
    throw ConfigError(fmt::format("slip coefficient must be finite and > 0, got {:g}", slip_));
  for (std::size_t k = 0; k < poly_.size(); ++k)
    if (!std::isfinite(poly_[k]))
      throw ConfigError(fmt::format("polynomial flow factor: coefficient {} is {:g}: must be finite", k, poly_[k]));
  if (model_ == FlowModel::FukuiKaneko) fast_ = fast_q().c.data();
  if (model_ == FlowModel::FukuiKanekoTable) (void)ref_table();
}

void FlowFactor::q_and_derivative_slow(double D, double& q, double& dq) const {
  if (std::isnan(D)) {  // a NaN film or pressure: NaN out (the solver reports it), not a table index from NaN
    q = dq = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  D = std::max(D, 1e-12);
  const double kn = 0.5 * kSqrtPi / D, dkn = -kn / D;  // Kn and dKn/dD
  switch (model_) {
    case FlowModel::Continuum: q = 1, dq = 0; return;
    case FlowModel::FirstOrderSlip: q = 1 + 6 * slip_ * kn, dq = 6 * slip_ * dkn; return;
    case FlowModel::SecondOrderSlip: q = 1 + 6 * kn + 6 * kn * kn, dq = (6 + 12 * kn) * dkn; return;
    case FlowModel::Polynomial: {
      double v = 0, dv = 0, p = 1;
      for (std::size_t k = 0; k < poly_.size(); ++k) {
        v += poly_[k] * p;
        if (k + 1 < poly_.size()) dv += static_cast<double>(k + 1) * poly_[k + 1] * p;
        p *= kn;
      }
      q = v, dq = dv * dkn;
      return;
    }
    case FlowModel::FukuiKaneko:
    case FlowModel::FukuiKanekoTable: {
      double qp, dqp;
      if (model_ == FlowModel::FukuiKaneko) fk_table().eval(D, qp, dqp);
      else ref_table().eval(D, qp, dqp);
      q = 6 * qp / D;  // Q = Qp / (D/6)
      dq = 6 * (dqp * D - qp) / (D * D);
      return;
    }
  }
}

double FlowFactor::q(double D) const {
  double v, d;
  q_and_derivative(D, v, d);
  return v;
}

}  // namespace hdi::airbearing
