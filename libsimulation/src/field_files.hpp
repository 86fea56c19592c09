#pragma once
/// \file The field files of the reference's static solver, in its layout, quantity, sign, unit and number format
/// (docs/formats.md, measured against the reference's own files in docs/validation.md): x.dat / y.dat and the
/// adapted grids xNN / yNN / xxNN / yyNN.dat, geom.dat, pressNN.dat, FHSpacingGridNN.dat, cprssNN.dat, imfNN.dat,
/// mflowNN.dat with xm.dat / ym.dat, and the shear files C/PShearX/YNN.dat. Shared by the jobs that write them.
#include <filesystem>
#include <string>
#include <vector>

#include "film_shear.hpp"
#include "hdi/airbearing/geometry.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/core/grid.hpp"
#include "hdi/simulation/contact_loads.hpp"

namespace hdi::simulation::detail {

/// x.dat, y.dat (nodes over the slider length, one line each) and geom.dat (the surface height at the nodes: minus
/// the recess, in m) of a grid [m]; the paths are added to `written`.
void write_grid_files(const std::filesystem::path& out, const airbearing::SurfaceModel& surface,
                      const core::Grid2D& grid, double length, std::vector<std::string>& written);

/// What the field writers need of one finished run.
struct RunFields {
  int index = 0;                          ///< the run's number (the NN of the file names)
  std::string title;                      ///< the picture's title
  const core::Grid2D* grid = nullptr;     ///< the grid of the run [m]
  const std::vector<double>* pressure = nullptr;  ///< P = p / pa at the nodes (node (i, j) at i + nx j)
  airbearing::Attitude attitude;          ///< of the run
  double flow_unit = 1;                   ///< mflowNN.dat's unit [kg/s] (FilmShear::flow_unit)
};
/// pressNN.svg and xNN / yNN / xxNN / yyNN.dat (the run's grid) always; with `save` pressNN.dat ((p - pa) / pa)
/// and FHSpacingGridNN.dat (x / L, y [m], spacing [nm] per node, x fastest).
void write_pressure_files(const std::filesystem::path& out, const airbearing::SurfaceModel& surface,
                          const airbearing::SliderGeometry& slider, const RunFields& run, bool save,
                          std::vector<std::string>& written);
/// With `save` mflowNN.dat (the stream function of the mass flow at the cell corners xm.dat x ym.dat) and xm.dat /
/// ym.dat with the run's xmNN / ymNN.dat; with `shear` C/PShearX/YNN.dat (atm, along +x / +y).
void write_flow_files(const std::filesystem::path& out, double length, const RunFields& run, const FilmShear& shear,
                      bool save, bool shear_files, std::vector<std::string>& written);
/// cprssNN.dat and imfNN.dat: the contact and intermolecular pressures [kgf/m^2] (zero when their model is off).
void write_contact_files(const std::filesystem::path& out, const RunFields& run, const ContactEvaluation* contact,
                         bool asperity, bool surface_forces, std::vector<std::string>& written);

}  // namespace hdi::simulation::detail
