#pragma once
/// \file The shock job (`hdi shock`, issue 22, first stage): the dynamic flying job of a spring-damper case
/// (dynamic_job.hpp) under a base acceleration of the drive, with the FE spinning disk (libdisk fe_disk.hpp)
/// coupled both ways: its displacement and slopes under the slider enter the film through the DiskHeight hook
/// every step, and the air bearing force acts back on it. The shock and the disk are read from the "Shock Menu"
/// and "Disk Modeling" sections of a DynLULS.def in CML Air 8.01's layout (manual 4.5).
///
/// Coupling (docs/disk.md "Shock job"): relative coordinates (slider and disk displacements from the base); the
/// disk starts in the stationary-frame steady state under the initial bearing force and the film sees its motion
/// from that state; each step the disk is advanced first, with the bearing force of the step before (one step of
/// lag on the disk's load, the disk being 10^3 times heavier than the slider), then the film and the slider.
/// Under the slider the disk is the plane of its displacement and slopes at the gravity centre.
#include <string>
#include <vector>

#include "hdi/disk/fe_disk.hpp"
#include "hdi/disk/shock.hpp"
#include "hdi/simulation/dynamic_job.hpp"

namespace hdi::simulation {

/// The Shock Menu and Disk Modeling sections of a CML Air 8.01 DynLULS.def (SI).
struct ShockSections {
  disk::ShockParams shock;          ///< shmod sttime pulsewid magnitude(G -> m/s^2) tconst; shmod 5: shock_data.dat
  bool disk_model = false;          ///< disk_opt = 1
  int ramp_option = 0;              ///< ramp_opt: 0 none, 1 single side, 2 double side
  bool disk_history = false;        ///< data_opt = 1: disk_history/disk_NNNNNNN.vtk every output step
  disk::FeDiskParams disk;          ///< ri ro th, E nu density, rad_elem ang_elem, Newmark, Rayleigh
  double ramp_x = 0, ramp_angle = 0, ramp_clearance = 0;  ///< x_ramp [m], ramp_ang [rad], ramp_clr [m]
  int shock_line = 0, disk_line = 0;  ///< lines of the two banners (1-based)
};

/// Reads the two sections of a DynLULS.def (found by their banners "Shock Menu" and "Disk Modeling"); reads
/// shock_data.dat beside it for shmod 5. Throws InputError naming file, line and field.
ShockSections read_shock_sections(const std::string& path);
/// The same from the file's text; `path` names it in messages and locates shock_data.dat.
ShockSections parse_shock_sections(const std::string& path, const std::string& text);

struct ShockJobOptions {
  DynamicJobOptions dynamic;  ///< the slider's case and the run's grid, dt, end time, outputs (no restart)
  std::string shock_file;     ///< the DynLULS.def holding the sections (default: DynLULS.def in the case folder)
};

/// Summary of a shock run (shock.json).
struct ShockSummary {
  double initial_spacing = 0;     ///< nominal spacing (hm over the disk) at the trailing-edge centre at the start [m]
  double max_spacing_loss = 0;    ///< largest drop of that spacing below its start value [m]
  double max_spacing_loss_time = 0;
  double min_clearance = 0;       ///< least spacing at the points of interest (and hm) over the run [m]
  double min_clearance_time = 0;
  bool lifted_off = false;        ///< the air bearing's net force reached zero (the film no longer carries load)
  double lift_off_time = 0, lift_off_g = 0;  ///< when (the force's zero, linear between steps), the G then
  bool struck = false;            ///< a clearance reached zero, or a step failed as the film closed somewhere
  double strike_time = 0;
  double max_disk_displacement = 0;  ///< largest |disk z| under the slider [m]
  double max_acceleration_g = 0;     ///< largest |a| [G]
};

struct ShockJobResult {
  DynamicJobResult dynamic;
  ShockSummary summary;
  bool ok() const { return dynamic.ok(); }
  std::string report() const;
};

/// Runs a shock case. Throws InputError for bad or unsupported input (disk-ramp contact; data_opt without the
/// disk model) before anything runs.
ShockJobResult run_shock_job(const ShockJobOptions& options);

}  // namespace hdi::simulation
