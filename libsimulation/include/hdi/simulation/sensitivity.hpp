#pragma once
/// \file The sensitivity runs of run.dat (CML Air 8.01 manual 3.1.3.6): for every non-zero increment, the base
/// case, the case with the parameter plus the increment and the case with it minus the increment.
#include <string>
#include <vector>

#include "hdi/airbearing/geometry.hpp"
#include "hdi/simulation/run_file.hpp"

namespace hdi::simulation {

/// One case of a sensitivity analysis: the slider and suspension load to run.
struct SensitivityCase {
  std::string parameter = "base";  ///< base, crown, camber, twist, taper_length, taper_angle, load, pitch_torque,
                                   ///< roll_torque or base_recess
  int sign = 0;                    ///< 0 for the base case, +1 / -1 for the incremented ones
  double increment = 0;            ///< the increment in run.dat's unit (m, rad, kg or uN m)
  airbearing::SliderGeometry slider;
  double f0 = 0, xfs = 0, yfs = 0;  ///< load [kg] and torques [uN m] of this case
  std::string label() const;        ///< e.g. "crown +2.000e-09"
};

/// The base case followed by the -/+ pairs of every non-zero increment (minus first, the reference's order), in
/// run.dat's order. With no increment
/// the list holds the base case only. A base-recess change moves the walls that end at the base recess with it:
/// iwscale = 0 (fixed width) scales only their depths, iwscale = 1 (proportional) also their distances.
std::vector<SensitivityCase> sensitivity_cases(const RunFile& run, const airbearing::SliderGeometry& slider);

/// Applies a base-recess change to a slider (what sensitivity_cases does for base_recess).
airbearing::SliderGeometry with_base_recess(const airbearing::SliderGeometry& slider, double new_recess,
                                            bool proportional);

}  // namespace hdi::simulation
