#pragma once
/// \file Sweeps: a base case plus parameters varied as lists, ranges, zipped lists, Cartesian products and seeded
/// random samples (docs/sweeps.md). The plan lists the runs; each run is one fly job in its own folder under the
/// sweep's output folder, finished by an atomic rename, so that any executor (the local pool here, MPI ranks and
/// Slurm array tasks in the app) can run any subset, a killed sweep resumes where it stopped, and `collect_sweep`
/// merges the per-run rows into one table.
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hdi::simulation {

/// One parameter value of a run: the key as the sweep names it ("radius", "load.pitch_torque") and the value as
/// TOML text ("\"27 mm\"", "49", "true"), which goes into the run's case in place of the base's.
struct SweepValue {
  std::string key;
  std::string toml;  ///< TOML text of the value (a quoted string with its unit, a number, a boolean)
  int line = 0;      ///< the sweep file's line that gave it (0: unknown)
  /// The value as a table cell: the string's content without quotes ("27 mm"), or the number as written.
  std::string text() const;
};

/// One run of a sweep: its number (from 1, the plan's order) and the values that set it apart.
struct SweepRun {
  int index = 0;
  std::vector<SweepValue> values;
};

/// A sweep as read from its TOML file (docs/sweeps.md, "Sweep files").
struct SweepPlan {
  std::string path;                 ///< the sweep file
  std::string base;                 ///< the base case: a TOML case, a run.dat, or a folder with rail.dat + run.dat;
                                    ///< or a dynamic case (a TOML dynamic case, a dynamics.def, or their folder)
  bool dynamic = false;             ///< the runs are dynamic jobs (`hdi dynamic`), else fly jobs (`hdi fly`)
  int threads_per_run = 1;          ///< Reynolds threads of each run, the same under every executor
  bool keep_outputs = false;        ///< true: each run's folder keeps the fly job's files (result.dat, x.dat, ...)
  std::vector<SweepValue> set;      ///< values every run takes ([set])
  std::vector<std::string> keys;    ///< the varied keys, in the order of the file
  std::vector<SweepRun> runs;
};

/// Reads a sweep file; the base case is read too, and every key must be one of its TOML keys (or an alias:
/// radius, skew, rpm, altitude, load, crown, camber, twist). Throws InputError naming file, line and key.
SweepPlan read_sweep(const std::string& path);
/// Parses sweep text already in memory; `name` is used in messages and to resolve the base case.
SweepPlan parse_sweep(const std::string& name, const std::string& text);
/// The plan as a text table: one line per run with its values.
std::string format_plan(const SweepPlan& plan);

/// The case of one run: the base case with [set] and the run's values, as TOML text whose rail is an absolute
/// path, or "rail.dat" with `rail_text` to write beside it when the run varies the geometry (crown, camber, twist).
struct SweepCase {
  std::string toml;
  std::string rail_text;  ///< empty: the base's rail file is used as it is
};
/// Builds run `index` (1-based). Throws InputError for a value the case cannot take (named by the sweep's key).
SweepCase make_sweep_case(const SweepPlan& plan, int index);

/// The headline results of one run of a sweep run's job, SI units (a fly case may hold several radii, speeds,
/// altitudes or sensitivity cases, usually one; a dynamic case is one run).
struct SweepCaseRow {
  int case_no = 0;         ///< 1.. within the run
  std::string variant;     ///< "base" or the sensitivity case
  std::string status;      ///< "converged" or why the run failed
  double radius = 0, skew_deg = 0, rpm = 0, altitude = 0;  ///< [m], [deg], [rpm], [m]
  double hm = 0, pitch = 0, roll = 0;                       ///< [m], [rad], [rad]
  double min_spacing = 0, min_x = 0, min_y = 0;             ///< [m]
  double force = 0, contact_force = 0, p_max = 0;           ///< [N], [N], [Pa]
  double imbalance = 0;
  double err_hm = 0, err_pitch = 0, err_roll = 0;           ///< discretization error estimates (NaN: none)
  int grid_nx = 0, grid_ny = 0, attitude_iterations = 0, reynolds_solves = 0;
  /// Dynamic runs: the simulated time reached [s] and the smallest hm of the history [m] (NaN for fly runs;
  /// hm, pitch, roll, force are then the final state's, the spacing and error columns NaN).
  double time = std::numeric_limits<double>::quiet_NaN(), hm_min = std::numeric_limits<double>::quiet_NaN();
  bool ok = false;
};

/// The row file of one sweep run (runs/NNNN/row.json).
struct SweepRow {
  int run = 0;
  std::vector<SweepValue> values;
  bool ok = false;          ///< every case converged
  std::string message;      ///< "converged", or the first failure (a run that could not start has no cases)
  double wall_seconds = 0;  ///< the run's wall time
  std::vector<SweepCaseRow> cases;
  std::string commit;       ///< the build that ran it (core::program_commit()); not a table column
};

/// Where a sweep's files go. `out` holds runs/NNNN/ (case.toml, row.json, the legacy outputs when kept),
/// runs/NNNN.lock, and results.csv / results.json written by collect_sweep.
struct SweepRunOptions {
  std::string out;          ///< the sweep's output folder
  int workers = 0;          ///< concurrent runs (0: the cores / threads_per_run, at least 1)
  int task = 0, tasks = 1;  ///< this executor runs only the runs i with (i - 1) % tasks == task (Slurm arrays)
  /// Called (from the worker's thread, one call at a time) after each run's row is published; `ran` false: the
  /// run was finished before and is skipped.
  std::function<void(const SweepRow& row, bool ran)> on_row;
  /// Called at once with a warning (a finished run whose case is not this plan's).
  std::function<void(const std::string&)> on_warning;
};

/// What an executor did.
struct SweepRunSummary {
  int ran = 0, skipped = 0, busy = 0, failed = 0;  ///< busy: held by another executor's lock, left to it
};

/// The number of cores this process may use (its CPU affinity; SLURM_CPUS_PER_TASK when set).
int available_cores();

/// Runs sweep run `index` unless it is finished (its row is in `out`) or another executor holds it: in a private
/// scratch folder, published by renaming to runs/NNNN. Returns the row and whether it ran. A run that fails is a
/// failed row; core::Interrupted passes through (the run stays unfinished and the next executor redoes it).
std::pair<std::optional<SweepRow>, bool> run_sweep_run(const SweepPlan& plan, const std::string& out, int index,
                                                       bool* busy = nullptr);

/// The local executor: `workers` threads, each taking the next unfinished run of its task. Stops at the first
/// interruption (rethrown once every worker has stopped).
SweepRunSummary run_sweep(const SweepPlan& plan, const SweepRunOptions& options);

/// The merged table of a sweep's rows (runs not finished yet are absent).
struct SweepTable {
  std::vector<std::string> keys;  ///< the varied keys
  std::vector<SweepRow> rows;     ///< in run order
  int missing = 0;                ///< runs of the plan without a row
  /// Rows run by another build than this one (their commit differs): executors of different builds need not give
  /// the same numbers, so collect says which runs they are.
  std::vector<std::string> warnings;
  std::string csv(bool with_wall_time = true) const;
  std::string json(bool with_wall_time = true) const;
};
/// Reads the rows under `out` of every run of the plan.
SweepTable collect_sweep(const SweepPlan& plan, const std::string& out);
/// Writes results.csv and results.json into `out`, atomically; returns their paths.
std::vector<std::string> write_sweep_table(const SweepTable& table, const std::string& out,
                                           bool with_wall_time = true);

/// An sbatch array script that runs the sweep as `tasks` array tasks (SLURM_ARRAY_TASK_ID = 0..tasks-1).
struct SlurmScriptOptions {
  std::string hdi;        ///< absolute path of the hdi executable
  std::string sweep;      ///< absolute path of the sweep file
  std::string out;        ///< absolute path of the output folder
  int tasks = 1;          ///< array tasks (chunks of runs)
  int cpus_per_task = 1;  ///< each task's cores (its runs in parallel when more than threads_per_run)
  std::string job_name = "hdi-sweep";
  std::vector<std::string> sbatch_lines;  ///< extra "#SBATCH ..." options, e.g. "--partition=debug"
};
std::string format_slurm_script(const SweepPlan& plan, const SlurmScriptOptions& options);

}  // namespace hdi::simulation
