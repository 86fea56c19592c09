#pragma once
/// \file Case set-up of the steady jobs: the inputs read and checked (run.dat or TOML case, rail.dat), the output
/// folder, the initial grid, the gas, flow model, scheme and Reynolds controls of a run, the suspension load of a
/// sensitivity case and the order of the runs. Shared by the fly job and the jobs built on it (dynamic, load/unload,
/// shock), which take the same case files.
#include <filesystem>
#include <string>
#include <vector>

#include "hdi/airbearing/adaptive_steady.hpp"
#include "hdi/airbearing/gas.hpp"
#include "hdi/airbearing/reynolds.hpp"
#include "hdi/airbearing/steady.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid.hpp"
#include "hdi/simulation/contact_loads.hpp"
#include "hdi/simulation/fly_job.hpp"
#include "hdi/simulation/model_choices.hpp"
#include "hdi/simulation/result_writers.hpp"
#include "hdi/simulation/run_file.hpp"
#include "hdi/simulation/sensitivity.hpp"

namespace hdi::simulation::detail {

/// A case read, checked and ready to run: everything a job decides before its first run.
struct FlyCase {
  RunFile run;                        ///< the case as read (run.dat or TOML)
  std::string run_path, rail_path;    ///< the files it came from
  std::filesystem::path folder;       ///< the case folder (x.dat / y.dat with ioldg are read there)
  std::filesystem::path out;          ///< where outputs go (created)
  airbearing::SliderGeometry slider;  ///< the rail file's slider (the base case)
  ModelChoices models = ModelChoices::reference();  ///< the case's modelling choices (RunFile::models), every run's
  bool solves = true;                 ///< false for a geometry-only case (isolv = 2 and nothing forcing a solve)
  bool fly_height = false;            ///< solve for the attitude (isolv = 1 or --fly-height)
  bool adaptive = false;              ///< adapt the grid to each run (iadpt = 1 and passes > 0)
  int adapt_passes = 1;               ///< grid adaptations per run after the first solve
  airbearing::AdaptiveGridOptions adapt_options;  ///< run.dat's Adaptive Grid and Mesh Refinement blocks
  airbearing::SolverOptions solver;   ///< Reynolds controls of every run
  ContactLoadParams contact;          ///< asperity contact and surface forces (friction arm = pivot height)
  double pivot_height = 0;            ///< load point above the ABS: arm of drag and friction [m]
  bool allows_contact = false;        ///< asperity contact on: spacing <= 0 is allowed
  core::Grid2D initial;               ///< the initial grid (run.dat's series, or x.dat / y.dat with ioldg)
  airbearing::Attitude attitude;      ///< initial attitude (run.dat's, or the job's override) [m, rad, rad]
  std::vector<SensitivityCase> variants;  ///< the base case, then the sensitivity cases
  std::vector<double> altitudes;      ///< run.dat's altitudes (0 when it lists none) [m]
  std::vector<std::size_t> radius_order;  ///< the order of the radius/skew pairs (Sort Runs)
  int total_runs = 0;                 ///< variants x altitudes x rpms x radii
  /// Fly-height runs: refine the grid until the error estimate's relative size (AttitudeError::relative) is at most
  /// this (FlyJobOptions::accuracy, TOML [solution] accuracy); 0: solve on the case's grid only.
  double accuracy = 0;
  std::size_t accuracy_max_nodes = 2049;  ///< the largest side the refinement goes to
  bool keep_fields = false;           ///< the job hands out each run's fields (FlyJobOptions::on_fields, vtk)
};

/// Where a job writes, known before any input is read: --out, else the case folder (a case file's folder).
std::filesystem::path output_folder(const FlyJobOptions& opt);

/// Reads and checks the case of a job: InputError (file, line, field) / ConfigError for what cannot run. Warnings
/// go to `warnings`; one the caller should see before the job runs (a grid needing gigabytes) also goes to
/// observer.on_warning at once. Creates the output folder.
FlyCase set_up_fly_case(const FlyJobOptions& opt, std::vector<std::string>& warnings, JobObserver& observer);

/// An error about a field of the case, at the place the reader found it (RunFile::sources); line 0 when unknown.
InputError case_error(const RunFile& run, const std::string& path, const std::string& field,
                      const std::string& problem);

/// The air of a run at an altitude: run.dat's Air Parameters (standard air with use_standard_air) at altitude 0,
/// the drive air at the drive temperature elsewhere.
airbearing::GasParams gas_for(const RunFile& run, double altitude);
/// Its temperature [K]: the drive temperature at altitude or with standard air, else 25 C.
double air_temperature(const RunFile& run, double altitude);
/// The air drag of the case's model choices, with the slip coefficient of run.dat's accommodation.
airbearing::DragSettings drag_for(const RunFile& run);
/// The surface evaluation of the case's wall rules (ModelChoices::wall_corners, wall_visibility).
airbearing::SurfaceParams surface_params_for(const ModelChoices& models);
/// The flow factor of run.dat's imodel.
airbearing::FlowFactor flow_for(const RunFile& run);
/// The convection scheme of run.dat's ischeme (3, 4 are hdisim extensions).
airbearing::ConvectionScheme scheme_for(int ischeme);
/// The suspension load of one sensitivity case of the case.
airbearing::SuspensionLoad load_for(const FlyCase& fc, const SensitivityCase& variant);

}  // namespace hdi::simulation::detail
