#pragma once
/// \file The Gaussian-summit integrals of asperity contact theory (Greenwood & Williamson 1966, eq. 8):
///     F_n(s) = integral_s^inf (x - s)^n phi(x) dx,   phi the standard normal density,
/// and their tails T_n(s, c) = integral_{s+c}^inf (x - s)^n phi(x) dx, needed by the Chang-Etsion-Bogy model.
///
/// Accurate evaluation: the substitution x = s + u^2 removes the t^n endpoint singularity of half-integer n, and
/// the smooth integrand 2 u^(2n+1) phi(s + u^2) is integrated by adaptive Gauss-Kronrod 7-15 to a relative
/// tolerance of 1e-13 over a range that drops less than 1e-20 of the integral. F_0 and F_1 have closed forms
/// (Q(s), phi(s) - s Q(s)); the tests check the quadrature against them, against F_n(0), against the
/// recurrence F_(n+1) = n F_(n-1) - s F_n and against the large-s asymptotic series.
///
/// Fast evaluation (LogHermiteTable): ln f is tabulated on a uniform s grid with its exact derivative f'/f and
/// interpolated by cubic Hermite polynomials; the error bound h^4/384 max|(ln f)''''| is below 1e-9 for the
/// table step used (1/32), and the tests measure the relative error against the accurate value (< 1e-6 required).
#include <cmath>
#include <functional>
#include <utility>
#include <vector>

namespace hdi::contact {

/// Standard normal density phi(s).
double normal_density(double s);
/// Upper tail Q(s) = integral_s^inf phi = F_0(s), accurate in relative terms for large s.
double normal_tail(double s);
/// F_1(s) = phi(s) - s Q(s) (closed form).
double asperity_f1(double s);
/// F_n(s) for real n >= 0 by adaptive quadrature (relative error about 1e-13).
double asperity_integral(double n, double s);
/// Tail T_n(s, c) = integral_{s+c}^inf (x - s)^n phi(x) dx for n >= 0, c >= 0 (T_n(s, 0) = F_n(s)).
double asperity_integral_tail(double n, double s, double c);
/// F_3/2(s) interpolated in a table (relative error below 1e-8 on [-10, 30], exact quadrature below -10,
/// zero above 30 where F_3/2 < 1e-198).
double asperity_f32_fast(double s);

/// A positive function of s tabulated as ln f with derivative, interpolated by cubic Hermite polynomials.
/// Below the table the function given as fallback is called; above it the value is zero.
class LogHermiteTable {
 public:
  /// Value and derivative of the tabulated function at s.
  using ValueAndSlope = std::function<std::pair<double, double>(double)>;
  LogHermiteTable() = default;
  /// Tabulates f on [s_lo, s_hi] with step h; f must be positive there. fallback evaluates f below s_lo.
  LogHermiteTable(double s_lo, double s_hi, double h, const ValueAndSlope& f, std::function<double(double)> fallback);
  /// Interpolated value at s.
  double operator()(double s) const {
    if (s < s_lo_) return fallback_(s);
    if (!(s < s_hi_)) return 0.0;  // also +inf
    double t = (s - s_lo_) * inv_h_;
    auto k = static_cast<std::size_t>(t);
    if (k + 1 >= log_value_.size()) return 0.0;
    double u = t - static_cast<double>(k);
    double u2 = u * u, u3 = u2 * u;
    double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    double lf = h00 * log_value_[k] + h10 * h_ * log_slope_[k] + h01 * log_value_[k + 1] +
                h11 * h_ * log_slope_[k + 1];
    return std::exp(lf);
  }
  /// Lower end of the table (values below come from the fallback).
  double lower() const noexcept { return s_lo_; }
  /// Upper end of the table (values above are zero).
  double upper() const noexcept { return s_hi_; }

 private:
  double s_lo_ = 0, s_hi_ = 0, h_ = 1, inv_h_ = 1;
  std::vector<double> log_value_, log_slope_;
  std::function<double(double)> fallback_;
};

}  // namespace hdi::contact
