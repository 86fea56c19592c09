#include "hdi/core/fortran_format.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

namespace hdi::core {
namespace {
// Right-justifies `s` in `width`: a leading "-0." becomes "-." and a leading "0." becomes "." when that makes it
// fit; asterisks when it still does not.
std::string justify(std::string s, int width) {
  const auto w = static_cast<std::size_t>(width);
  if (s.size() > w && s.rfind("-0.", 0) == 0) s.erase(1, 1);
  else if (s.size() > w && s.rfind("0.", 0) == 0) s.erase(0, 1);
  if (s.size() > w) return std::string(w, '*');
  return std::string(w - s.size(), ' ') + s;
}
}  // namespace

std::string fortran_e(double value, int width, int digits) {
  if (!std::isfinite(value)) return justify(std::isnan(value) ? "NaN" : value > 0 ? "Infinity" : "-Infinity", width);
  const bool negative = std::signbit(value);
  std::string mantissa;
  int exponent = 0;
  if (value == 0.0) {
    mantissa = std::string(static_cast<std::size_t>(digits), '0');
  } else {
    // d significant digits: fmt's d.ddd form rounded to d digits, read as 0.dddd times 10^(e + 1)
    const std::string s = fmt::format("{:.{}e}", std::abs(value), digits - 1);
    const auto e = s.find('e');
    for (std::size_t k = 0; k < e; ++k)
      if (s[k] != '.') mantissa += s[k];
    exponent = std::atoi(s.c_str() + e + 1) + 1;
  }
  const std::string exp = std::abs(exponent) <= 99 ? fmt::format("E{}{:02d}", exponent < 0 ? '-' : '+', std::abs(exponent))
                                                   : fmt::format("{}{:03d}", exponent < 0 ? '-' : '+', std::abs(exponent));
  return justify(fmt::format("{}0.{}{}", negative ? "-" : "", mantissa, exp), width);
}

std::string fortran_f(double value, int width, int decimals) {
  if (!std::isfinite(value)) return justify(std::isnan(value) ? "NaN" : value > 0 ? "Infinity" : "-Infinity", width);
  std::string s = fmt::format("{:.{}f}", value, decimals);
  return justify(std::move(s), width);
}

std::string fortran_g(double value, int width, int digits) {
  if (!std::isfinite(value)) return justify(std::isnan(value) ? "NaN" : value > 0 ? "Infinity" : "-Infinity", width);
  if (value == 0.0) return fortran_f(value, width - 4, digits - 1) + "    ";
  // the magnitude after rounding to d significant digits decides
  const std::string s = fmt::format("{:.{}e}", std::abs(value), digits - 1);
  const int k = std::atoi(s.c_str() + s.find('e') + 1) + 1;  // digits before the point
  if (k < 0 || k > digits) return fortran_e(value, width, digits);
  return fortran_f(value, width - 4, digits - k) + "    ";
}

}  // namespace hdi::core
