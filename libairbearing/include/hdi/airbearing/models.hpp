#pragma once
/// \file Named modelling choices where the reference tools and the physically consistent model differ: the air drag
/// in the moment balance and the meaning of rail.dat's walls. hdi::simulation::ModelChoices gathers them per run.
#include <optional>
#include <string_view>

namespace hdi::airbearing {

/// The air drag in the moment balance about the load point (docs/design.md, "Drag").
enum class DragModel {
  Reference,   ///< the reference's: viscous stress on the slider only, Couette slip with the ambient mean free path
  Consistent,  ///< the film's whole in-plane force on the slider: shear with the local mean free path plus the push
};
/// What a wall next to a rail vertex covers (docs/geometry.md, "Walls").
enum class WallCorners {
  Reference,  ///< the reference's zone: quadrilateral per walled edge, rounded convex corners, bisected concave ones
  Strip,      ///< the edge's perpendicular strip only (convex wedges left unfilled)
  Round,      ///< distance to the edge segment (round caps also beside unwalled edges)
};
/// Which rail's walls show where polygons touch or overlap (docs/geometry.md, "Walls").
enum class WallVisibility {
  Reference,  ///< walls of every raised step rail apply to the finished surface, outside the rail's own edge
  RailOrder,  ///< a later rail's polygon removes the walls of earlier rails inside it
};

std::string_view to_string(DragModel m);
std::string_view to_string(WallCorners m);
std::string_view to_string(WallVisibility m);
/// Parse the names to_string gives; nullopt for anything else (the caller names the file, line and field).
std::optional<DragModel> parse_drag_model(std::string_view s);
std::optional<WallCorners> parse_wall_corners(std::string_view s);
std::optional<WallVisibility> parse_wall_visibility(std::string_view s);

}  // namespace hdi::airbearing
