#pragma once
/// \file The film's in-plane stress on the slider and its mass flow through the control-volume faces of a solved
/// run, dimensional, with the Couette part of the run's drag model (airbearing::flow_fields with DragSettings: the
/// reference's mu U / (h + 2 sigma lambda_a) with the ambient mean free path, or the consistent first-order slip
/// form with the local one). Used by the shear and mass-flow files and result.dat's shear forces and yaw moment.
#include <vector>

#include "hdi/airbearing/gas.hpp"
#include "hdi/airbearing/models.hpp"
#include "hdi/airbearing/reynolds.hpp"

namespace hdi::simulation::detail {

/// Face fields of a solution; east faces (between nodes i and i + 1 of row j) at i + (nx - 1) j, north faces
/// (between rows j and j + 1 at node i) at i + nx j.
struct FilmShear {
  std::vector<double> couette_x, poiseuille_x;  ///< stress on the slider along +x on east faces [Pa]
  std::vector<double> couette_y, poiseuille_y;  ///< along +y on north faces [Pa]
  std::vector<double> east_flow, north_flow;    ///< mass flow through the control-volume faces along +x / +y [kg/s]
  double force_x = 0, force_y = 0;              ///< the stress integrated over the slider [N]
  /// The reference's unit of mass flow in mflowNN.dat [kg/s]: 2 pa^2 hm^3 / (mu R T), measured (docs/formats.md).
  double flow_unit = 1;
};

/// The shear and flow of `problem` (normalized by `href`, the slider `length`) at pressures P; `pa` the ambient
/// pressure, `viscosity` and `temperature` [K] the air's, `drag` the drag model.
FilmShear film_shear(const airbearing::ReynoldsProblem& problem, const std::vector<double>& P, double pa,
                     double href, double length, double viscosity, double temperature,
                     const airbearing::DragSettings& drag);

/// Moment about +z through (xl, yl) of the stress on the slider [N m]: sum of (x - xl) F_y - (y - yl) F_x.
double yaw_torque(const FilmShear& s, const core::Grid2D& grid_m, double xl, double yl);

}  // namespace hdi::simulation::detail
