#pragma once
/// \file The modelling choices of a run where the reference tools and the physically consistent model differ.
/// Legacy input files (run.dat, dynamics.def, DynLULS.def) default to the reference's choices, so that an engineer's
/// existing results carry over; TOML cases name them (docs/formats.md). Every result file states the choices used.
#include <string>

#include "hdi/airbearing/models.hpp"

namespace hdi::simulation {

using airbearing::DragModel;
using airbearing::WallCorners;
using airbearing::WallVisibility;

/// The set a run uses.
struct ModelChoices {
  DragModel drag = DragModel::Reference;
  WallCorners wall_corners = WallCorners::Reference;
  WallVisibility wall_visibility = WallVisibility::Reference;
  /// The reference's choices (default for legacy files) and the physically consistent set (default for TOML cases,
  /// whose walls keep rail.dat's meaning: only the drag differs).
  static ModelChoices reference() { return {}; }
  static ModelChoices consistent() { return {DragModel::Consistent, WallCorners::Reference, WallVisibility::Reference}; }
  /// "drag = reference, wall_corners = reference, wall_visibility = reference": the line result files print.
  std::string describe() const;
};

}  // namespace hdi::simulation
