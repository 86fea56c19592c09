#include "hdi/airbearing/gas.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <complex>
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

namespace {
void check_scales(const GasParams& gas, double a, const char* what, double length, double hm, const char* number) {
  if (auto problems = gas.validate(); !problems.empty())
    throw ConfigError(fmt::format("{}: {}", number, problems.front()));
  if (!std::isfinite(a) || !std::isfinite(length) || !(length > 0) || !(hm > 0) || !std::isfinite(hm))
    throw ConfigError(fmt::format("{}: {} {:g}, length {:g} m and hm {:g} m must be finite, length and hm > 0", number,
                                  what, a, length, hm));
}
}  // namespace

double bearing_number(const GasParams& gas, double speed, double length, double hm) {
  check_scales(gas, speed, "speed [m/s]", length, hm, "bearing number");
  return 6.0 * gas.viscosity * speed * length / (gas.pressure * hm * hm);
}

double squeeze_number(const GasParams& gas, double omega, double length, double hm) {
  check_scales(gas, omega, "omega [rad/s]", length, hm, "squeeze number");
  return 12.0 * gas.viscosity * omega * length * length / (gas.pressure * hm * hm);
}

double inverse_knudsen_number(const GasParams& gas, double hm) {
  if (auto problems = gas.validate(); !problems.empty())
    throw ConfigError(fmt::format("inverse Knudsen number: {}", problems.front()));
  if (!(hm > 0) || !std::isfinite(hm))
    throw ConfigError(fmt::format("inverse Knudsen number: hm {:g} m must be finite and > 0", hm));
  return 0.5 * kSqrtPi * hm / gas.mean_free_path;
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
using Complex = std::complex<double>;
inline double re(double x) { return x; }
inline double re(const Complex& x) { return x.real(); }

// Abramowitz functions T_n(z) = int_0^inf t^n exp(-t^2 - z/t) dt, n = 0, 1, 2, by the trapezoidal rule in
// u = ln t (the integrand decays double-exponentially at both ends, so the rule converges spectrally). S is double
// or complex (a complex step in z gives dQp/dD without a difference quotient).
template <class S>
void abramowitz(S z, S T[3]) {
  const double h = 0.02;
  S s[3] = {0.0, 0.0, 0.0};
  // Where t < Re z / 745 the exponent is below -745 (exp underflows to 0), so the sum starts two grid points
  // before that; the points and the sum are those of the whole grid from u = -40.
  int k0 = 0;
  if (re(z) > 0) {  // clamped before the conversion (an infinite z would overflow it)
    const double k = std::floor((std::log(re(z) / 745.0) + 40.0) / h) - 1;
    k0 = static_cast<int>(std::clamp(k, 0.0, 44.0 / h + 1));
  }
  double u = -40.0;
  for (int k = 0; k < k0; ++k) u += h;  // the same sequence of u as stepping from -40
  for (; u <= 4.0; u += h) {
    const double t = std::exp(u);
    const S e = -t * t - z / t;
    if (re(e) < -745) continue;
    const S w = std::exp(e) * t;  // dt = t du
    s[0] += w, s[1] += w * t, s[2] += w * t * t;
  }
  for (int n = 0; n < 3; ++n) T[n] = s[n] * h;
}

// The closed form (physics.md) for D >= 8, with its polynomial parts combined exactly: c11 = P11 + R11,
// c12 = P12 + R12, c22 = 1 - 2 T1 with P11 = 8 - z^3 (sqrt(pi)/12 - z/16), P12 = 2 - sqrt(pi) z/2 + z^2/4, so
//   det = c11 c22 - c12^2 = [4 + 2 sqrt(pi) z - (1 + pi/4) z^2 + sqrt(pi) z^3/6] + R11 c22 - 2 P11 T1
//                           - 2 P12 R12 - R12^2,
//   num = c11 - z^2 (c12/6 - z^2 c22/144) = [8 - z^2/3 + z^4/36] + R11 - z^2 R12/6 - z^4 T1/72.
// Written directly, the z^4 terms of c11 and c12^2 cancel (3e-7 lost at D = 1e7); here they never appear. Above
// D = 500 the T_n are below exp(-119) and are left out.
template <class S>
S qp_closed_form(S z) {
  const S z2 = z * z, z3 = z2 * z, z4 = z2 * z2;
  S det = 4.0 + 2.0 * kSqrtPi * z - (1.0 + std::numbers::pi / 4.0) * z2 + kSqrtPi / 6.0 * z3;
  S num = 8.0 - z2 / 3.0 + z4 / 36.0;
  if (re(z) < 500) {
    S T[3];
    abramowitz(z, T);
    const S p11 = 8.0 - z3 * (kSqrtPi / 12.0 - z / 16.0), p12 = 2.0 - (kSqrtPi / 2.0) * z + z2 / 4.0;
    const S r11 = -2.0 * z * (4.0 + z2) * T[0] - (16.0 + z2 * (8.0 + z2 / 8.0)) * T[1] - z * (16.0 + z2) * T[2];
    const S r12 = -2.0 * z * T[0] - (4.0 + z2 / 2.0) * T[1] - 2.0 * z * T[2];
    const S c22 = 1.0 - 2.0 * T[1];
    det += r11 * c22 - 2.0 * p11 * T[1] - 2.0 * p12 * r12 - r12 * r12;
    num += r11 - z2 * r12 / 6.0 - z4 * T[1] / 72.0;
  }
  return kSqrtPi * num / det - 1.0 / z;
}

// The closed form for D <= 2 from the convergent expansion of the T_n (tools/fk_series.py derives it): the O(1)
// parts of c11 (~ z^5 at small z), c12 (~ z^3) and c22 (~ z), and the 1/z of Qp, cancel symbolically, leaving
//   Qp = [sum_a z^a (n_a0 + n_a1 L + n_a2 L^2)] / [sum_a z^a (d_a0 + d_a1 L + d_a2 L^2)],  L = ln z,
// the numerator N / z^7 and the denominator det / z^6 with N = sqrt(pi) z num - det. The closed form evaluated
// directly in double precision loses these digits: off by 2.6e-6 at D = 1e-3, 1.7e-5 at 0.00306, not monotone.
// Terms to z^26 are within 1e-20 of the closed form at D = 1 and 1e-17 at D = 2 (40-digit quadrature).
constexpr double kFkSeriesDet[27][3] = {
    {1.74532925199432955e-02, 0.00000000000000000e+00, 0.00000000000000000e+00},
    {-1.03476167897167091e-02, 9.84696583836397812e-03, 0.00000000000000000e+00},
    {-3.71155507672964137e-03, -2.31481481481481469e-03, 0.00000000000000000e+00},
    {2.58219441152702633e-03, -3.51677351370142076e-04, 0.00000000000000000e+00},
    {-5.00559650689834834e-04, 1.73611111111111118e-04, 0.00000000000000000e+00},
    {6.00718947079715437e-05, -4.72159406932135182e-05, 0.00000000000000000e+00},
    {6.23783377138215937e-08, 1.24027067003239698e-05, -3.85802469135802478e-06},
    {-3.85971928109701029e-06, 2.08697418111069146e-06, 0.00000000000000000e+00},
    {1.47276025514478057e-07, -3.80453198826802256e-07, 9.18577307466196408e-08},
    {7.48042729538463364e-08, -3.32731860513180562e-08, 0.00000000000000000e+00},
    {-3.25132303724729160e-09, 4.97467271770998549e-09, -1.03886719296772205e-09},
    {-7.03341110359177285e-10, 2.78669625588161206e-10, 0.00000000000000000e+00},
    {2.94419644194887634e-11, -3.53743317735593488e-11, 6.69657879571165846e-12},
    {3.90328509688568157e-12, -1.42027193235237576e-12, 0.00000000000000000e+00},
    {-1.52645896175701581e-13, 1.56812977978189747e-13, -2.75410005542199009e-14},
    {-1.40841977857105010e-14, 4.79283906881646741e-15, 0.00000000000000000e+00},
    {5.10155814484797166e-16, -4.67807885567275388e-16, 7.73398668865154486e-17},
    {3.51938525323425464e-17, -1.13345535392211243e-17, 0.00000000000000000e+00},
    {-1.17936654354696782e-18, 9.90135841390003976e-19, -1.55625475878480087e-19},
    {-6.37081087168442538e-20, 1.95825290852568705e-20, 0.00000000000000000e+00},
    {1.97816832782966234e-21, -1.54604499159024144e-21, 2.32703267454698732e-22},
    {8.64576532219331921e-23, -2.55237857894237221e-23, 0.00000000000000000e+00},
    {-2.49398512326855794e-24, 1.83589976764167318e-24, -2.66083610936269954e-25},
    {-9.03847435522701999e-26, 2.57525577778507264e-26, 0.00000000000000000e+00},
    {2.42940926644912681e-27, -1.69904807847574806e-27, 2.38147941793253172e-28},
    {7.44226631172900867e-29, -2.05447335989821803e-29, 0.00000000000000000e+00},
    {-1.86957628660933939e-30, 1.25047193865726653e-30, -1.70100598239865547e-31},
};
constexpr double kFkSeriesN[27][3] = {
    {6.24471435706505131e-03, -9.84696583836397812e-03, 0.00000000000000000e+00},
    {4.54266424434598883e-03, 2.31481481481481469e-03, 0.00000000000000000e+00},
    {-2.75314867955417852e-03, 3.51677351370142076e-04, 0.00000000000000000e+00},
    {5.46732382224076360e-04, -1.73611111111111118e-04, 0.00000000000000000e+00},
    {-7.24433524976539881e-05, 5.40541114142996149e-05, 0.00000000000000000e+00},
    {-1.46155202056962535e-06, -1.24027067003239698e-05, 3.85802469135802478e-06},
    {4.06611537921486421e-06, -2.16838097540933543e-06, 0.00000000000000000e+00},
    {-1.38306963444889570e-07, 3.80453198826802256e-07, -9.18577307466196408e-08},
    {-7.57630339343239695e-08, 3.35962288858364845e-08, 0.00000000000000000e+00},
    {3.22740553839505590e-09, -4.97467271770998549e-09, 1.03886719296772205e-09},
    {7.05352775435816654e-10, -2.79281449138385501e-10, 0.00000000000000000e+00},
    {-2.94084665219366119e-11, 3.53743317735593488e-11, -6.69657879571165846e-12},
    {-3.90560261458618276e-12, 1.42092558999150412e-12, 0.00000000000000000e+00},
    {1.52617911298882750e-13, -1.56812977978189747e-13, 2.75410005542199009e-14},
    {1.40858372147253761e-14, -4.79327484057588641e-15, 0.00000000000000000e+00},
    {-5.10140671153185192e-16, 4.67807885567275388e-16, -7.73398668865154486e-17},
    {-3.51946195487277174e-17, 1.13347477334098142e-17, 0.00000000000000000e+00},
    {1.17936091614763221e-18, -9.90135841390003976e-19, 1.55625475878480087e-19},
    {6.37083590926493733e-20, -1.95825899230352806e-20, 0.00000000000000000e+00},
    {-1.97816682718983959e-21, 1.54604499159024144e-21, -2.32703267454698732e-22},
    {-8.64577126118411290e-23, 2.55237997174865450e-23, 0.00000000000000000e+00},
    {2.49398482605330281e-24, -1.83589976764167318e-24, 2.66083610936269954e-25},
    {9.03847541227822827e-26, -2.57525601808981411e-26, 0.00000000000000000e+00},
    {-2.42940922149824113e-27, 1.69904807847574806e-27, -2.38147941793253172e-28},
    {-7.44226645662084844e-29, 2.05447339193885024e-29, 0.00000000000000000e+00},
    {1.86957628129787941e-30, -1.25047193865726653e-30, 1.70100598239865547e-31},
    {4.91672874147874151e-32, -1.31921664613185853e-32, 0.00000000000000000e+00},
};

template <class S>
S qp_series(S z) {
  const S L = std::log(z);
  S n = 0.0, d = 0.0;
  for (int a = 26; a >= 0; --a) {
    const auto& cn = kFkSeriesN[a];
    const auto& cd = kFkSeriesDet[a];
    n = n * z + (cn[0] + (cn[1] + cn[2] * L) * L);
    d = d * z + (cd[0] + (cd[1] + cd[2] * L) * L);
  }
  return n / d;
}

// The closed form as physics.md writes it, for 2 < D < 8: there the combined form above loses up to 2e-14 to
// the cancellation of its polynomial and T_n parts, this one at most 2e-15 (against the 40-digit table).
template <class S>
S qp_closed_form_direct(S z) {
  S T[3];
  abramowitz(z, T);
  const S z2 = z * z, z3 = z2 * z;
  const S c11 = 8.0 - z3 * (kSqrtPi / 12.0 - z / 16.0) - 2.0 * z * (4.0 + z2) * T[0] -
                (16.0 + z2 * (8.0 + z2 / 8.0)) * T[1] - z * (16.0 + z2) * T[2];
  const S c22 = 1.0 - 2.0 * T[1];
  const S c12 = 2.0 - (kSqrtPi / 2.0) * z + z2 / 4.0 - 2.0 * z * T[0] - (4.0 + z2 / 2.0) * T[1] - 2.0 * z * T[2];
  return kSqrtPi / (c11 * c22 - c12 * c12) * (c11 - z2 * (c12 / 6.0 - z2 * c22 / 144.0)) - 1.0 / z;
}

template <class S>
S qp_accurate(S z) {
  if (re(z) <= 2) return qp_series(z);
  if (re(z) < 8) return qp_closed_form_direct(z);
  return qp_closed_form(z);
}

// Qp and dQp/dD, the derivative by a complex step (exact to rounding: no difference quotient cancels).
void qp_and_slope(double D, double& qp, double& dqp) {
  const double step = D * 1e-20;
  const Complex v = qp_accurate(Complex(D, step));
  qp = v.real(), dqp = v.imag() / step;
}

// Q = 6 Qp / D and dQ/dD from the accurate form.
void fk_q(double D, double& q, double& dq) {
  double qp, dqp;
  qp_and_slope(D, qp, dqp);
  q = 6 * qp / D, dq = 6 * (dqp * D - qp) / (D * D);
}

// Fast form of the accurate evaluation for the solver's inner loops: Q(D) = 6 Qp(D)/D as cubic Hermite pieces on
// 64 equal intervals per octave of D (FlowFactor::fast_eval indexes them from the binary exponent), nodes and
// slopes from the accurate form; outside [2^kFastELo, 2^(kFastELo + kFastOctaves)] the accurate form takes over.
struct FastQ {
  std::vector<double> c;  // 5 numbers per piece
  FastQ() {
    constexpr int per = FlowFactor::kFastPer, n = FlowFactor::kFastOctaves * per;
    c.resize(5 * static_cast<std::size_t>(n));
    double q0 = 0, g0 = 0;
    for (int k = 0; k < n; ++k) {
      const int oct = k / per, sub = k % per;
      const double base = std::ldexp(1.0, FlowFactor::kFastELo + oct), w = base / per;
      const double d0 = base + sub * w, d1 = d0 + w;
      if (k == 0) fk_q(d0, q0, g0);
      double q1, g1;
      fk_q(d1, q1, g1);
      const double m0 = g0 * w, m1 = g1 * w;  // Hermite cubic in t = (D - d0)/w
      auto* a = &c[5 * static_cast<std::size_t>(k)];
      a[0] = q0, a[1] = m0, a[2] = 3 * (q1 - q0) - 2 * m0 - m1, a[3] = 2 * (q0 - q1) + m0 + m1, a[4] = 1 / w;
      q0 = q1, g0 = g1;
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
    const FlowFactor fk(FlowModel::FukuiKaneko);  // the nodes from the fast form (within 4e-9 of the accurate one)
    for (std::size_t i = 0; i < d.size(); ++i) q[i] = fk.q(d[i]) * d[i] / 6;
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
  if (!(D >= kFkExactMin && D <= kFkExactMax))
    throw ConfigError(fmt::format("Fukui-Kaneko closed form: D = {:g} is outside [{:g}, {:g}], where it is tested in "
                                  "double precision (FlowFactor continues it beyond)",
                                  D, kFkExactMin, kFkExactMax));
  return qp_accurate(D);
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
      if (model_ == FlowModel::FukuiKaneko) return fk_q(D, q, dq);
      double qp, dqp;
      ref_table().eval(D, qp, dqp);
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
