#pragma once
/// \file The load / unload job (`hdi lul`, issue 21): a 421.40 dynamics.def (a folder with rail.dat + dynamics.def,
/// or the file) with its Dynamic Load/Unload section, run with DynamicSolver coupled to the 4-DOF multi-state
/// suspension (lul_structure.hpp) and the ramp under its tab (docs/lul.md).
///  - Unload (L/UL = 2): the steady flying state is found first (PSA / RSA and the free-state springs, the steady
///    solver on the run's grid), the tab starts on the ramp touching it, the ramp rises at AccL/UL then v; the run
///    ends when the smallest clearance over the slider exceeds `clear_height` (unload cleared), or at tf.
///  - Load (L/UL = 1): parked on the ramp at the case's hm, pitch S.pitch + hp, roll S.roll + hr, the slider in
///    static balance with the air bearing at that height, the ramp carrying the preload; the ramp moves down; the run
///    ends `settle_time` after the tab left the ramp (load settled), or at tf.
///  - Settle (L/UL = 0): the steady attitude with PSA / RSA (the procedure's first run), then a dynamic run on the
///    fixed ramp's free state up to tf.
/// The step: the case's dt; a step in which the suspension switched state (or that failed) is followed by
/// `reduced_steps` steps of dt x `reduction`, then dt again (the manual's 421.40 reduces the step in contact).
/// Outputs (421.40's names, columns and units, its manual 4.3-4.4): nload.dat (13 columns), lduldpair.out, the
/// 4.21 files fhhist.dat, hpoint.dat, load.dat (+ dynamic.csv in SI), preshN.dat / pressN.dat at p@t1..p@t4 with
/// OutPr5 = 1, x.dat / y.dat; lul.csv (SI, every row) and lul.json (the summary: lift-off time and tab position,
/// the air bearing force there, peak ramp force, minimum clearance with time and place, contact), flushed row by
/// row; SIGINT / SIGTERM stop between steps as in hdi dynamic.
#include <functional>
#include <string>
#include <vector>

#include "hdi/simulation/dynamic_job.hpp"
#include "hdi/simulation/provenance.hpp"

namespace hdi::simulation {

struct LulJobOptions {
  std::string case_path = ".";  ///< a folder with dynamics.def + rail.dat, or a dynamics.def (421.40)
  std::string output_dir;       ///< where outputs go (default: the case's folder); created
  std::size_t grid_nodes = 0;   ///< a uniform n x n grid instead of the case's (0: the case's)
  double time_step = 0;         ///< [s] instead of the case's dt (0: the case's)
  double end_time = 0;          ///< [s] instead of the case's tf (0: the case's)
  /// Unload cleared: the smallest clearance over the slider above this [m] ends an unload. 5 um: the air
  /// bearing force there is below 1e-4 of the preload on tfc3 (docs/lul.md).
  double clear_height = 5e-6;
  double settle_time = 0.2e-3;  ///< load settled: this long after the tab left the ramp [s]
  double reduction = 0.1;       ///< the reduced step's fraction of dt, in (0, 1]
  int reduced_steps = 20;       ///< steps at the reduced step after a state switch or a failed step, >= 0
  int max_retries = 4;          ///< a failed step is retried at a quarter of its step this many times, >= 0
  int output_every = 1;         ///< a row every this many steps (and the last, and at every state switch), >= 1
  int threads = 0;              ///< Reynolds solve threads (0: OpenMP's default)
  /// The process's command line, argv[0] first, for the provenance of the result files (empty: a library call).
  std::vector<std::string> command_line;
  std::function<void(const DynamicProgress&)> on_progress;
  std::function<void(const std::string&)> on_warning;
  std::vector<std::string> validate() const;
};

/// The figures an engineer looks for first.
struct LulSummary {
  bool lifted_off = false;         ///< unload: the slider left the air bearing (the clearance passed clear_height)
  double lift_off_time = 0;        ///< [s]: the time of the air bearing's largest suction (the force's minimum)
  double lift_off_tab = 0;         ///< tab displacement then [m]
  double lift_off_force = 0;       ///< the suction then: minus the air bearing force [N], positive (0: none)
  double peak_ramp_force = 0;      ///< the largest ramp force F_L [N]
  double peak_ramp_time = 0;       ///< [s]
  double min_clearance = 0;        ///< smallest clearance over the slider and the run [m]
  double min_clearance_time = 0;   ///< [s]
  double min_clearance_x = 0, min_clearance_y = 0;  ///< where on the slider [m]
  bool contact = false;            ///< the clearance reached zero or asperity contact carried load
  double peak_impact_force = 0;    ///< the largest impact force (I_ey, I_ydst, I_rad) [N]
  double peak_impact_time = 0;     ///< [s]
  bool tab_left_ramp = false;      ///< load: the tab left the ramp
  double tab_leave_time = 0;       ///< [s]
  std::vector<std::pair<double, int>> switches;  ///< (time [s], the state entered) of every state switch
};

struct LulJobResult {
  enum class Status { Completed, Interrupted, Failed };
  Status status = Status::Failed;
  std::string message;
  std::string stop_reason;      ///< "unload cleared", "load settled", "end time"
  long steps = 0;
  double time = 0;              ///< simulated time at the end [s]
  double wall_seconds = 0;
  std::size_t nx = 0, ny = 0;
  airbearing::Attitude steady;  ///< the steady start (unload, settle)
  bool has_steady = false;
  LulSummary summary;
  DynamicStatistics statistics;
  Provenance provenance;        ///< where the results came from, as lul.json and provenance.json record it
  std::vector<std::string> written, warnings;
  bool ok() const { return status == Status::Completed; }
  std::string report() const;
};
const char* to_string(LulJobResult::Status s);

/// Runs a 421.40 load / unload case. Throws InputError (file, line, field) for bad or unsupported input before
/// anything runs; core::Interrupted after an interruption (the files hold every finished step).
LulJobResult run_lul_job(const LulJobOptions& options);

}  // namespace hdi::simulation
