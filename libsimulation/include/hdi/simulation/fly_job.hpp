#pragma once
/// \file The fly job of the facade: a CML case folder (rail.dat + run.dat) solved at a fixed attitude (isolv = 0),
/// with result.dat, result.csv, result.json and the field files written in the folder.
#include <array>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "hdi/airbearing/reynolds.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/model_choices.hpp"
#include "hdi/simulation/provenance.hpp"
#include "hdi/simulation/run_file.hpp"

namespace hdi::simulation {

/// What to run.
struct FlyCaseResult;
struct FlyRunFields;

struct FlyJobOptions {
  std::string folder = ".";        ///< case folder (reads rail.dat and run.dat there), or a case file: a TOML
                                   ///< case (which names its rail file) or a run.dat (rail.dat beside it)
  std::string rail_path;           ///< overrides folder/rail.dat
  std::string run_path;            ///< overrides folder/run.dat (a run.dat's rail stays folder/rail.dat unless
                                   ///< rail_path says otherwise; a TOML case names its own)
  std::string output_dir;          ///< where outputs go (default: the folder, as the reference does)
  /// The case already read (and perhaps changed in code, as the Python module does): no case file is read, its
  /// rail_path names the rail (unless rail_path above says otherwise); folder is still the case's folder (x.dat /
  /// y.dat with ioldg, the default output), and run_path, when given, names the case in messages.
  std::optional<CaseFile> case_file;
  bool force_fixed_attitude = false;  ///< treat isolv as 0 (fixed attitude) whatever the file says
  bool fly_height = false;         ///< solve for the attitude (isolv = 1) whatever the file says
  bool override_attitude = false;  ///< use `attitude` instead of run.dat's initial attitude
  airbearing::Attitude attitude;   ///< [m, rad, rad], CML Air static convention
  airbearing::SolverOptions solver;
  /// true: the Reynolds tolerance is run.dat's akmax ("normalized residual for Reynolds equation", CML Air manual
  /// 3.1.3.1.5) when it lies in (0, 1e-3], else solver.tolerance with a warning; false: solver.tolerance always
  /// (`hdi fly --tolerance`).
  bool tolerance_from_run = true;
  int adapt_passes = 1;            ///< with run.dat iadpt = 1: grid adaptations per run after the first solve
  /// Fly-height runs: refine the grid (nodes per side times about sqrt 2 each time, up to accuracy_max_nodes) until
  /// the estimated discretization error of hm, pitch and roll is at most this fraction of hm and of the pitch
  /// (`hdi fly --accuracy`); 0: the case's own (TOML [solution] accuracy), else its grid only.
  double accuracy = 0;
  std::size_t accuracy_max_nodes = 2049;
  /// Progress: called after each run's row is written and flushed, with the run and the job's number of runs.
  std::function<void(const FlyCaseResult&, int runs)> on_run;
  /// Called at once with a warning the caller should see before the job runs (a grid that needs gigabytes); it is
  /// also kept in the result's warnings, as all others are.
  std::function<void(const std::string&)> on_warning;
  /// The process's command line, argv[0] first, for the provenance of the result files (empty: a library call).
  std::vector<std::string> command_line;
  /// Called after each solved run with its fields (the Python module keeps them); asking for them also computes the
  /// contact and intermolecular pressure maps without isave.
  std::function<void(const FlyCaseResult&, const FlyRunFields&)> on_fields;
  /// Also write fieldsNN.vtr per solved run (VTK rectilinear grid for ParaView: the FlyRunFields at the nodes,
  /// vtk_files.hpp) and fields.pvd listing them.
  bool vtk = false;
};

/// The fields of a solved run on its grid, node (i, j) at i + nx j (east faces at i + (nx - 1) j, north faces at
/// i + nx j), SI units.
struct FlyRunFields {
  std::vector<double> x, y;            ///< the grid's nodes [m]
  double ambient_pressure = 0;         ///< pa [Pa]
  std::vector<double> pressure;        ///< absolute pressure at the nodes [Pa]
  std::vector<double> spacing;         ///< slider to mean disk spacing at the nodes (exact geometry) [m]
  /// The surface offset g at the nodes: the slider surface's height above its reference plane, negated (recesses are
  /// positive; geom.dat holds -g) [m].
  std::vector<double> surface_offset;
  /// Control-volume mean asperity contact and intermolecular (+ electrostatic) pressure at the nodes [Pa], positive
  /// pushing the slider away (zeros when that model is off).
  std::vector<double> contact_pressure, imf_pressure;
  /// The film's stress on the slider [Pa]: Couette and Poiseuille parts along +x on the (nx - 1) x ny east faces
  /// and along +y on the nx x (ny - 1) north faces (the C/PShearX/YNN.dat fields in Pa; empty if not computed).
  std::vector<double> couette_x, poiseuille_x, couette_y, poiseuille_y;
  /// The total shear stress (Couette + Poiseuille) averaged from the faces to the nodes (a node on the edge takes
  /// its one face) [Pa]: the form the VTK files hold.
  std::vector<double> node_shear_x() const;
  std::vector<double> node_shear_y() const;
};

/// One run (a radius/skew pair at one rpm and altitude).
struct FlyCaseResult {
  int index = 0;
  std::string variant = "base";  ///< the sensitivity case: "base" or e.g. "crown +2e-09" (sensitivity.hpp)
  /// The run's place in the case, as result.dat's block header numbers it: radius (run.dat's order), rpm and
  /// altitude from 1, and the sensitivity case's signed identifier (0 base, +-1 crown, +-2 camber, +-3 twist, +-4
  /// load, +-5 pitch torque, +-6 roll torque, +-7 taper length, +-8 taper angle, +-9 base recess).
  int radius_no = 1, rpm_no = 1, altitude_no = 1, sensitivity = 0;
  bool adapted = false;          ///< solved on a grid adapted to this run (xNN.dat / yNN.dat hold every run's grid)
  double radius = 0, skew_deg = 0, rpm = 0, altitude = 0;
  airbearing::Attitude attitude;
  bool ok = false;
  std::string status;            ///< "converged", or why the run failed
  int iterations = 0;
  double residual = 0, seconds = 0;
  double force = 0, force_pos = 0, force_neg = 0;  ///< air bearing force [N]: total, positive, suction
  double xc = 0, yc = 0;         ///< centre of the total force [m]
  /// Centres of the positive (above ambient) and suction parts of the air bearing force [m] (NaN when that part is
  /// zero).
  double xc_pos = std::numeric_limits<double>::quiet_NaN(), yc_pos = std::numeric_limits<double>::quiet_NaN();
  double xc_neg = std::numeric_limits<double>::quiet_NaN(), yc_neg = std::numeric_limits<double>::quiet_NaN();
  double pitch_torque = 0, roll_torque = 0;  ///< about the load point: integral (p - pa)(x - xl), (y - yl) [N m]
  double p_max = 0;              ///< peak pressure [Pa]
  /// Air drag on the slider [N] (the film's in-plane force: shear plus the pressure's push on inclines; along +x / +y)
  /// and its torques about the load point through
  /// the pivot height (SuspensionLoad::pivot_height), in the senses of pitch_torque / roll_torque; a fly-height
  /// run balances pitch_torque + shear_pitch_torque (+ contact, intermolecular) against the static torque.
  double drag_x = 0, drag_y = 0;
  double shear_pitch_torque = 0, shear_roll_torque = 0;  ///< [N m]
  /// Moment about +z through the load point of the film's in-plane stress on the slider (Couette part by the run's
  /// drag model, Poiseuille part; no pressure push), result.dat's Z-MOMENT [N m].
  double yaw_torque = 0;
  /// That stress integrated over the slider [N] along +x / +y: result.dat's X-SHEAR / Y-SHEAR FORCE. It equals
  /// drag_x / drag_y under the reference's drag model; the consistent model's drag adds the pressure's push.
  double shear_force_x = 0, shear_force_y = 0;
  /// Asperity contact (run.dat icmodel > 0) and intermolecular + electrostatic force (use_imf = 1), with the
  /// signs of the air bearing's: force positive away from the disk, torques about the load point as above.
  bool has_contact = false, has_imf = false;  ///< which of them are switched on
  double contact_force = 0, contact_pitch_torque = 0, contact_roll_torque = 0;  ///< [N], [N m]
  double imf_force = 0, imf_pitch_torque = 0, imf_roll_torque = 0;              ///< [N], [N m]
  double friction_force = 0;     ///< magnitude of the asperity friction force [N]
  double real_contact_area = 0;  ///< [m^2]
  double contact_p_max = 0;      ///< largest control-volume mean contact pressure [Pa]
  /// Air bearing + contact + intermolecular force [N] (what balances the load in a fly-height run).
  double total_force() const { return force + contact_force + imf_force; }
  std::vector<double> poi_fh;    ///< spacing at the points of interest [m]
  double min_fh = 0, min_x = 0, min_y = 0;  ///< smallest spacing over the slider (exact geometry) [m] and where
  bool solved_attitude = false;  ///< true for fly-height runs (isolv = 1)
  double imbalance = 0;          ///< final normalized load imbalance of a fly-height run
  int attitude_iterations = 0, reynolds_solves = 0;
  bool has_stiffness = false;
  std::array<std::array<double, 3>, 3> stiffness{};  ///< CML units (g, uN m per nm, urad)
  /// The modelling choices the run used (drag, wall corners, wall visibility), which every result file states.
  ModelChoices models = ModelChoices::reference();
  /// Estimated discretization error of the attitude: Richardson's correction, converged minus this run's, from one
  /// more solve on half the intervals (airbearing::AttitudeError) [m, rad, rad]; NaN when no estimate was made
  /// (fixed-attitude runs; error_note says why for a fly-height run). The result files print it where they have room.
  double err_hm = std::numeric_limits<double>::quiet_NaN();
  double err_pitch = std::numeric_limits<double>::quiet_NaN();
  double err_roll = std::numeric_limits<double>::quiet_NaN();
  /// Why a fly-height run has no estimate (a grid too small to halve, ...), or what its estimate leaves out (walls
  /// the grid does not resolve: airbearing::check_wall_resolution).
  std::string error_note;
  std::size_t grid_nx = 0, grid_ny = 0;  ///< nodes of the grid the answer was solved on
  int refinements = 0;           ///< grid refinements made for FlyJobOptions::accuracy
};

/// Everything the job did.
struct FlyJobResult {
  RunFile run;
  std::vector<FlyCaseResult> cases;
  std::vector<std::string> written, warnings;
  /// Where the results came from (version, commit, command line, inputs' SHA-256, models, grid, threads, host,
  /// times), as result.json, result.dat's trailer and provenance.json record it.
  Provenance provenance;
  std::string report() const;
};

/// Runs the job; a run that fails is a row marked failed, the job goes on. Throws InputError / ConfigError for
/// unreadable or invalid input files.
FlyJobResult run_fly_job(const FlyJobOptions& options);

}  // namespace hdi::simulation
