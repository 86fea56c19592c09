#include "hdi/airbearing/models.hpp"

namespace hdi::airbearing {

std::string_view to_string(DragModel m) { return m == DragModel::Reference ? "reference" : "consistent"; }
std::string_view to_string(WallCorners m) {
  switch (m) {
    case WallCorners::Reference: return "reference";
    case WallCorners::Strip: return "strip";
    default: return "round";
  }
}
std::string_view to_string(WallVisibility m) { return m == WallVisibility::Reference ? "reference" : "rail-order"; }

std::optional<DragModel> parse_drag_model(std::string_view s) {
  if (s == "reference") return DragModel::Reference;
  if (s == "consistent") return DragModel::Consistent;
  return std::nullopt;
}
std::optional<WallCorners> parse_wall_corners(std::string_view s) {
  if (s == "reference") return WallCorners::Reference;
  if (s == "strip") return WallCorners::Strip;
  if (s == "round") return WallCorners::Round;
  return std::nullopt;
}
std::optional<WallVisibility> parse_wall_visibility(std::string_view s) {
  if (s == "reference") return WallVisibility::Reference;
  if (s == "rail-order") return WallVisibility::RailOrder;
  return std::nullopt;
}

}  // namespace hdi::airbearing
