#include "hdi/disk/disk_speed.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hdi/core/error.hpp"
#include "hdi/core/units.hpp"
#include "util.hpp"

namespace hdi::disk {

std::vector<std::string> DiskSpeedParams::validate() const {
  std::vector<std::string> p;
  if (!std::isfinite(speed) || speed < 0)
    p.push_back(fmt::format("disk speed: speed = {:g} rad/s (allowed: finite, >= 0)", speed));
  if (times.size() != speeds.size())
    p.push_back(fmt::format("disk speed profile: {} times but {} speeds", times.size(), speeds.size()));
  for (std::size_t i = 0; i < times.size(); ++i) {
    if (!std::isfinite(times[i])) p.push_back(fmt::format("disk speed profile: time {} is not finite", i + 1));
    if (i > 0 && !(times[i] > times[i - 1]))
      p.push_back(fmt::format("disk speed profile: time {} = {:g} s does not exceed time {} = {:g} s (must increase "
                              "strictly)",
                              i + 1, times[i], i, times[i - 1]));
  }
  for (std::size_t i = 0; i < speeds.size(); ++i)
    if (!std::isfinite(speeds[i]) || speeds[i] < 0)
      p.push_back(fmt::format("disk speed profile: speed {} = {:g} rad/s (allowed: finite, >= 0)", i + 1, speeds[i]));
  return p;
}

DiskSpeed::DiskSpeed(DiskSpeedParams params) : p_(std::move(params)) {
  detail::throw_if_problems("DiskSpeedParams", p_.validate());
  cumulative_.assign(p_.times.size(), 0.0);
  for (std::size_t i = 1; i < p_.times.size(); ++i)
    cumulative_[i] = cumulative_[i - 1] + 0.5 * (p_.speeds[i] + p_.speeds[i - 1]) * (p_.times[i] - p_.times[i - 1]);
}

double DiskSpeed::omega(double t) const {
  const auto& T = p_.times;
  if (T.empty()) return p_.speed;
  if (t <= T.front()) return p_.speeds.front();
  if (t >= T.back()) return p_.speeds.back();
  std::size_t i = static_cast<std::size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin());
  const double w = (t - T[i - 1]) / (T[i] - T[i - 1]);
  return p_.speeds[i - 1] + w * (p_.speeds[i] - p_.speeds[i - 1]);
}

double DiskSpeed::rpm(double t) const { return omega(t) / units::rpm; }

double DiskSpeed::primitive(double t) const {
  const auto& T = p_.times;
  if (T.empty()) return p_.speed * t;
  if (t <= T.front()) return p_.speeds.front() * (t - T.front());
  if (t >= T.back()) return cumulative_.back() + p_.speeds.back() * (t - T.back());
  std::size_t i = static_cast<std::size_t>(std::upper_bound(T.begin(), T.end(), t) - T.begin());
  const double h = t - T[i - 1];
  return cumulative_[i - 1] + 0.5 * (p_.speeds[i - 1] + omega(t)) * h;
}

double DiskSpeed::angle(double t) const { return primitive(t) - primitive(0.0); }

}  // namespace hdi::disk
