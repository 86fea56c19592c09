#include "hdi/disk/shock.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"
#include "hdi/core/units.hpp"
#include "util.hpp"

namespace hdi::disk {
namespace {
constexpr double kPi = std::numbers::pi;
}

const char* to_string(ShockMode mode) {
  switch (mode) {
    case ShockMode::None: return "none";
    case ShockMode::HalfSine: return "half-sine";
    case ShockMode::Square: return "square";
    case ShockMode::Sinusoid: return "sinusoid";
    case ShockMode::DecayingSinusoid: return "decaying sinusoid";
    case ShockMode::Table: return "table";
  }
  return "?";
}

ShockMode shock_mode_from_code(long code, const std::string& field) {
  if (code < 0 || code > 5)
    throw ConfigError(fmt::format("{} = {}: expected 0 (no shock), 1 (half-sine), 2 (square), 3 (sinusoid), "
                                  "4 (decaying sinusoid) or 5 (user table)",
                                  field, code));
  return static_cast<ShockMode>(code);
}

std::vector<std::string> ShockParams::validate() const {
  std::vector<std::string> p;
  if (!std::isfinite(start_time)) p.push_back("shock: start_time is not finite");
  if (!std::isfinite(magnitude)) p.push_back("shock: magnitude is not finite");
  const bool pulse = mode == ShockMode::HalfSine || mode == ShockMode::Square || mode == ShockMode::Sinusoid ||
                     mode == ShockMode::DecayingSinusoid;
  if (pulse && (!std::isfinite(pulse_width) || pulse_width <= 0))
    p.push_back(fmt::format("shock: pulse_width = {:g} s (allowed: > 0 for the {} mode)", pulse_width,
                            to_string(mode)));
  if (mode == ShockMode::DecayingSinusoid && (!std::isfinite(time_constant) || time_constant <= 0))
    p.push_back(fmt::format("shock: time_constant = {:g} s (allowed: > 0 for the decaying sinusoid)", time_constant));
  if (mode == ShockMode::Table) {
    if (table_times.size() < 2 || table_times.size() != table_accelerations.size())
      p.push_back(fmt::format("shock: table of {} times and {} accelerations (need at least 2 points, equal counts)",
                              table_times.size(), table_accelerations.size()));
    for (std::size_t i = 1; i < table_times.size(); ++i)
      if (!(table_times[i] > table_times[i - 1]))
        p.push_back(fmt::format("shock: table time {} = {:g} s does not exceed time {} = {:g} s (must increase "
                                "strictly)",
                                i + 1, table_times[i], i, table_times[i - 1]));
  }
  return p;
}

Shock::Shock(ShockParams params) : p_(std::move(params)) {
  detail::throw_if_problems("ShockParams", p_.validate());
  if (p_.mode == ShockMode::Table) table_ = core::LinearTable(p_.table_times, p_.table_accelerations);
}

double Shock::acceleration(double t) const {
  const double s = t - p_.start_time, T = p_.pulse_width, M = p_.magnitude;
  switch (p_.mode) {
    case ShockMode::None: return 0.0;
    case ShockMode::HalfSine: return s >= 0 && s <= T ? M * std::sin(kPi * s / T) : 0.0;
    case ShockMode::Square: return s >= 0 && s < T ? M : 0.0;
    case ShockMode::Sinusoid: return s >= 0 ? M * std::sin(kPi * s / T) : 0.0;
    case ShockMode::DecayingSinusoid:
      return s >= 0 ? M * std::exp(-s / p_.time_constant) * std::sin(kPi * s / T) : 0.0;
    case ShockMode::Table:
      if (t < p_.table_times.front() || t > p_.table_times.back()) return 0.0;
      return table_(t);
  }
  return 0.0;
}

double Shock::acceleration_g(double t) const { return acceleration(t) / units::standard_gravity; }

double Shock::velocity_change(double t) const {
  const double s = t - p_.start_time, T = p_.pulse_width, M = p_.magnitude;
  const double w = kPi / T;
  switch (p_.mode) {
    case ShockMode::None: return 0.0;
    case ShockMode::HalfSine:
      if (s <= 0) return 0.0;
      return M / w * (1 - std::cos(w * std::min(s, T)));
    case ShockMode::Square: return s <= 0 ? 0.0 : M * std::min(s, T);
    case ShockMode::Sinusoid: return s <= 0 ? 0.0 : M / w * (1 - std::cos(w * s));
    case ShockMode::DecayingSinusoid: {
      if (s <= 0) return 0.0;
      // integral of exp(-u/tau) sin(w u) from 0 to s
      const double k = 1.0 / p_.time_constant;
      return M * (w - std::exp(-k * s) * (k * std::sin(w * s) + w * std::cos(w * s))) / (k * k + w * w);
    }
    case ShockMode::Table: {
      const auto& x = p_.table_times;
      const auto& y = p_.table_accelerations;
      double v = 0.0;
      for (std::size_t i = 1; i < x.size() && x[i - 1] < t; ++i) {
        const double te = std::min(t, x[i]);
        const double ye = y[i - 1] + (y[i] - y[i - 1]) * (te - x[i - 1]) / (x[i] - x[i - 1]);
        v += 0.5 * (y[i - 1] + ye) * (te - x[i - 1]);
      }
      return v;
    }
  }
  return 0.0;
}

ShockParams read_shock_table(const std::string& path) {
  auto r = core::TextReader::from_file(path);
  ShockParams p;
  p.mode = ShockMode::Table;
  int k = 0;
  while (!r.at_end()) {
    ++k;
    auto v = r.read_reals({fmt::format("point {} time", k), fmt::format("point {} acceleration", k)});
    if (!p.table_times.empty() && !(v[0] > p.table_times.back()))
      throw r.error(fmt::format("point {} time", k),
                    fmt::format("times must increase strictly, found {:g} s after {:g} s", v[0], p.table_times.back()));
    p.table_times.push_back(v[0]);
    p.table_accelerations.push_back(v[1] * units::standard_gravity);
  }
  if (p.table_times.size() < 2)
    throw InputError(path, r.line_number(), "shock table",
                     fmt::format("{} point(s), expected at least 2 (time, acceleration) lines", p.table_times.size()));
  return p;
}

}  // namespace hdi::disk
