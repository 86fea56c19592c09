#pragma once
// Inline, branch-light sin/cos and small-angle atan for the per-node loops of the disk surface
// (accurate to a few ulp; checked against std:: in the shape tests through the wave heights).
#include <cmath>
#include <numbers>

namespace hdi::disk::detail {

// Round to nearest for |v| < 2^51 without a library call.
inline double round_nearest(double v) {
  constexpr double magic = 6755399441055744.0;  // 1.5 * 2^52
  return (v + magic) - magic;
}

// cos(2 pi turns): reduce to a quarter turn, Taylor polynomials on [-pi/4, pi/4] (truncation < 1e-16).
inline double cos_turns(double turns) {
  const double z = 4.0 * (turns - round_nearest(turns));  // [-2, 2]
  const double k = round_nearest(z);
  const double f = (z - k) * (std::numbers::pi / 2);
  const double f2 = f * f;
  const double s = f * (1 + f2 * (-1.0 / 6 + f2 * (1.0 / 120 + f2 * (-1.0 / 5040 + f2 * (1.0 / 362880 +
                   f2 * (-1.0 / 39916800 + f2 * (1.0 / 6227020800.0 + f2 * (-1.0 / 1307674368000.0))))))));
  const double c = 1 + f2 * (-0.5 + f2 * (1.0 / 24 + f2 * (-1.0 / 720 + f2 * (1.0 / 40320 + f2 * (-1.0 / 3628800 +
                   f2 * (1.0 / 479001600.0 + f2 * (-1.0 / 87178291200.0 + f2 * (1.0 / 20922789888000.0))))))));
  const int q = static_cast<int>(k) & 3;  // angle = q pi/2 + f
  return q == 0 ? c : q == 1 ? -s : q == 2 ? -c : s;
}

// atan2(a, b) for b > 0; series when |a/b| <= 1/8 (truncation < 1e-17 relative), library otherwise.
inline double atan2_small(double a, double b) {
  if (!(b > 0) || std::abs(a) > 0.125 * b) return std::atan2(a, b);
  const double q = a / b, q2 = q * q;
  return q * (1 + q2 * (-1.0 / 3 + q2 * (1.0 / 5 + q2 * (-1.0 / 7 + q2 * (1.0 / 9 + q2 * (-1.0 / 11 +
         q2 * (1.0 / 13 + q2 * (-1.0 / 15 + q2 * (1.0 / 17)))))))));
}

inline double wrap_pi(double a) {
  constexpr double two_pi = 2 * std::numbers::pi;
  return a - two_pi * round_nearest(a / two_pi);
}

}  // namespace hdi::disk::detail
