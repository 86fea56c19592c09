#include "hdi/simulation/sensitivity.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hdi/core/error.hpp"

namespace hdi::simulation {
using airbearing::SliderGeometry;

std::string SensitivityCase::label() const {
  if (sign == 0) return "base";
  return fmt::format("{} {}{:.4g}", parameter, sign > 0 ? "+" : "-", std::abs(increment));
}

SliderGeometry with_base_recess(const SliderGeometry& slider, double new_recess, bool proportional) {
  if (!std::isfinite(new_recess)) throw ConfigError(fmt::format("base recess {:g} m: must be finite", new_recess));
  SliderGeometry s = slider;
  const double old = slider.base_recess;
  s.base_recess = new_recess;
  const double tol = 1e-12 + 1e-9 * std::abs(old);
  for (auto& w : s.wall_profiles) {
    if (w.recess.empty() || std::abs(w.recess.back() - old) > tol) continue;  // the wall ends elsewhere
    const double top = w.recess.front(), depth = old - top;
    if (std::abs(depth) <= tol) continue;
    const double scale = (new_recess - top) / depth;
    if (!(scale > 0))
      throw ConfigError(fmt::format("base recess sensitivity: the new base recess {:.4g} m is not below the top "
                                    "{:.4g} m of a wall that ends at the base recess",
                                    new_recess, top));
    for (auto& r : w.recess) r = top + (r - top) * scale;
    if (proportional) {
      const double d0 = w.distance.front();
      for (auto& d : w.distance) d = d0 + (d - d0) * scale;
    }
  }
  return s;
}

std::vector<SensitivityCase> sensitivity_cases(const RunFile& run, const SliderGeometry& slider) {
  std::vector<SensitivityCase> out;
  SensitivityCase base;
  base.slider = slider, base.f0 = run.f0, base.xfs = run.xfs, base.yfs = run.yfs;
  out.push_back(base);
  auto add = [&](const char* name, double inc, auto apply) {
    if (!std::isfinite(inc)) throw ConfigError(fmt::format("sensitivity increment of {} is {:g}: must be finite", name, inc));
    if (inc == 0.0) return;
    for (int sign : {-1, +1}) {  // minus first, as the reference runs them (its result.dat)
      SensitivityCase c = base;
      c.parameter = name, c.sign = sign, c.increment = inc;
      apply(c, sign * inc);
      out.push_back(std::move(c));
    }
  };
  add("crown", run.crowninc, [](SensitivityCase& c, double d) { c.slider.crown += d; });
  add("camber", run.camberinc, [](SensitivityCase& c, double d) { c.slider.camber += d; });
  add("twist", run.twistinc, [](SensitivityCase& c, double d) { c.slider.twist += d; });
  add("taper_length", run.tlnginc, [](SensitivityCase& c, double d) { c.slider.taper_length += d; });
  add("taper_angle", run.tanginc, [](SensitivityCase& c, double d) { c.slider.taper_angle += d; });
  add("load", run.loadinc, [](SensitivityCase& c, double d) { c.f0 += d; });
  add("pitch_torque", run.ptrqinc, [](SensitivityCase& c, double d) { c.xfs += d; });
  add("roll_torque", run.rtrqinc, [](SensitivityCase& c, double d) { c.yfs += d; });
  add("base_recess", run.recessinc, [&](SensitivityCase& c, double d) {
    c.slider = with_base_recess(c.slider, c.slider.base_recess + d, run.iwscale != 0);
  });
  for (const auto& c : out) {
    if (c.slider.taper_length < 0 || c.slider.taper_length > c.slider.length)
      throw ConfigError(fmt::format("sensitivity {}: taper length {:.4g} m is outside the slider", c.label(),
                                    c.slider.taper_length));
    if (!(c.f0 > 0) && run.isolv == 1)
      throw ConfigError(fmt::format("sensitivity {}: the load {:.4g} kg is not positive", c.label(), c.f0));
  }
  return out;
}

}  // namespace hdi::simulation
