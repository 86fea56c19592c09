#pragma once
/// \file The dynamic flying job (`hdi dynamic`): a dynamic case (a folder with rail.dat + dynamics.def, a
/// dynamics.def, or a TOML dynamic case) set up on its grid (adapted by a first steady solve when iadpt = 1), run
/// step by step with DynamicSolver, and its history written as it goes: the 4.21 files fhhist.dat, hpoint.dat,
/// load.dat, x.dat / y.dat (docs/formats.md "Dynamic outputs"), dynamic.csv (SI) and dynamic.json (the summary), and
/// at the end p2.dat (the last pressure) with its picture press01.svg.
/// Supported: the spring-damper suspension (isusp 0) on a smooth disk at constant speed, radius and skew; every other
/// dynamic input (modal / FE suspension, disk or slider topography, track profile, seek, speed profile, flutter,
/// contact zones, intermolecular forces, shock, symmetric grid) is refused with an InputError naming its line.
///
/// Checkpoints (checkpoint_every > 0): after every N steps the job writes checkpoint.txt: the step, the state and the
/// pressure, the grid and the run's identity, doubles in hexadecimal so that they read back bit for bit. DynamicSolver
/// exports no history (the BDF2 film level before the last, the predictor's levels, the step Jacobian and when it
/// was refreshed, the sweep / multigrid switch), and re-seeding it with start() at a checkpoint loses the squeeze
/// film's state (on tfc3 at 49^2 that moved hm by up to 2.7 nm and made the run fail). So a restart sets the run up
/// again, steps silently up to the checkpoint's step, checks that it reproduced the checkpoint's state bit for bit,
/// drops what the stopped run wrote after that step and continues: the same numbers as an uninterrupted run, at the
/// cost of the replayed steps (one thread, or any fixed number, keeps the reductions reproducible).
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "hdi/airbearing/steady.hpp"
#include "hdi/core/grid.hpp"
#include "hdi/simulation/dynamic_case.hpp"
#include "hdi/simulation/dynamic_solver.hpp"
#include "hdi/simulation/provenance.hpp"

namespace hdi::simulation {

/// Progress after a step, for the caller's eyes.
struct DynamicProgress {
  long step = 0, steps = 0;      ///< steps done (counting those before a restart), steps of the whole run
  bool start = false;            ///< the call at the start, before this job's first step
  double time = 0, end_time = 0; ///< simulated time now and at the end [s]
  double wall_seconds = 0;       ///< since this job started stepping
  double steps_per_second = 0;   ///< of this job
  double eta_seconds = 0;        ///< wall time still needed at that rate
  const DynamicState* state = nullptr;
  const core::Grid2D* grid = nullptr;              ///< the run's grid [m]
  const std::vector<double>* pressure = nullptr;   ///< p / pa at its nodes now (node (i, j) at i + nx j)
};

struct DynamicJobOptions {
  std::string case_path = ".";   ///< a folder holding dynamics.def + rail.dat, a dynamics.def, or a .toml case
  std::string output_dir;        ///< where outputs go (default: the case's folder); created
  /// The case already read (and perhaps changed in code, as the Python module does): case_path is not read, it
  /// names the case in messages and in the checkpoint's identity; the case's folder and rail_path are used.
  std::optional<DynamicCaseFile> case_file;
  /// Overrides for quick looks and tests: a uniform n x n grid instead of the case's (and no adaptation), the time
  /// step and end time [s]; 0 keeps the case's.
  std::size_t grid_nodes = 0;
  double time_step = 0, end_time = 0;
  bool from_steady = false;      ///< start at the steady attitude on the run's grid (with the case's rates)
  int output_every = 1;          ///< a row in the history files every this many steps (and the last step), >= 1
  int checkpoint_every = 0;      ///< steps between checkpoints (0: none), see the file comment
  std::string restart;           ///< a checkpoint.txt to continue from (same case and options)
  int threads = 0;               ///< Reynolds solve threads (0: OpenMP's default)
  /// Steps between snapshots of the fields for ParaView (0: none): vtk/dynamicNNNNNN.vtr (pressure_Pa,
  /// gauge_pressure_Pa, spacing_m at the nodes, the step's time inside) at step 0, every this many steps and at the
  /// last, listed in dynamic.pvd, which is rewritten at every snapshot (an interrupted run's series is whole).
  int vtk_every = 0;
  std::function<void(const DynamicProgress&)> on_progress;  ///< at the start and after every step
  std::function<void(const std::string&)> on_warning;
  /// Extensions (hdi shock, shock_job.hpp): `prepare` is called once with the solver, the slider, the disk
  /// motion and the suspension before the start; `on_step` after the start (step 0) and after every accepted
  /// step, before the next one. Their state is not in a checkpoint, so a job with either refuses `restart`.
  std::function<void(DynamicSolver&, const airbearing::SliderGeometry&, const airbearing::DiskMotion&,
                     const DynamicSuspensionParams&)>
      prepare;
  std::function<void(long step, const DynamicSolver&)> on_step;
  /// The process's command line, argv[0] first, for the provenance of the result files (empty: a library call).
  std::vector<std::string> command_line;
  std::vector<std::string> validate() const;
};

struct DynamicJobResult {
  enum class Status { Completed, Interrupted, Failed };
  Status status = Status::Failed;
  std::string message;             ///< why it failed, or where it stopped
  long steps = 0;                  ///< steps done, those before a restart included
  long first_step = 0;             ///< the step it started from (0, or the checkpoint's)
  DynamicState final_state;
  DynamicStatistics statistics;    ///< this job's steps only
  double wall_seconds = 0;
  std::size_t nx = 0, ny = 0;      ///< the grid of the run
  airbearing::Attitude steady;     ///< the steady attitude when one was solved (adaptive grid or from_steady)
  bool has_steady = false;
  std::vector<std::string> written, warnings;
  /// Where the results came from, as dynamic.json and provenance.json record it.
  Provenance provenance;
  bool ok() const { return status == Status::Completed; }
  /// A few lines for stdout: status, steps, final attitude, files.
  std::string report() const;
};
const char* to_string(DynamicJobResult::Status s);

/// Runs a dynamic case. Throws InputError (file, line, field) for bad or unsupported input, before anything runs.
/// An interruption (core::interrupt_requested between steps, or core::Interrupted from a solve) stops it between
/// steps: the files hold every finished step and say where it stopped, a checkpoint of the last finished step is
/// written when checkpoint_every > 0, and core::Interrupted is thrown with that note. A failed step ends the run
/// with Status::Failed (the files say why).
DynamicJobResult run_dynamic_job(const DynamicJobOptions& options);

}  // namespace hdi::simulation
