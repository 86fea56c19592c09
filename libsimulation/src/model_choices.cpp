#include "hdi/simulation/model_choices.hpp"

#include <fmt/format.h>

namespace hdi::simulation {

std::string ModelChoices::describe() const {
  return fmt::format("drag = {}, wall_corners = {}, wall_visibility = {}", to_string(drag), to_string(wall_corners),
                     to_string(wall_visibility));
}

}  // namespace hdi::simulation
