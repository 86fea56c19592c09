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
  /// The acceleration that turns a load given in kilograms or grams into newtons, and newtons back into grams in
  /// the result files: the reference's 9.81 m/s^2, or standard gravity 9.80665 m/s^2 (the load differs by 0.034 %).
  double gravity = 9.81;
  static constexpr double reference_gravity = 9.81, standard_gravity = 9.80665;
  /// The reference's choices (default for legacy files) and the physically consistent set (default for TOML cases,
  /// whose walls keep rail.dat's meaning: only the drag differs).
  static ModelChoices reference() { return {}; }
  static ModelChoices consistent() {
    return {DragModel::Consistent, WallCorners::Reference, WallVisibility::Reference, standard_gravity};
  }
  bool operator==(const ModelChoices&) const = default;
  /// "drag = reference, wall_corners = reference, wall_visibility = reference, gravity = reference (9.81 m/s^2)":
  /// the line result files print.
  std::string describe() const;
};

}  // namespace hdi::simulation
