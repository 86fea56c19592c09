#include "hdi/simulation/model_choices.hpp"

#include <fmt/format.h>

namespace hdi::simulation {

std::string ModelChoices::describe() const {
  return fmt::format("drag = {}, wall_corners = {}, wall_visibility = {}, gravity = {} ({:g} m/s^2)", to_string(drag),
                     to_string(wall_corners), to_string(wall_visibility),
                     gravity == reference_gravity  ? "reference"
                     : gravity == standard_gravity ? "standard"
                                                   : "custom",
                     gravity);
}

}  // namespace hdi::simulation
