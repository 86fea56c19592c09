#pragma once
/// \file The result files of the simulation jobs and the observer of a job's progress. A job hands every finished
/// run to a JobReporter, which writes its row to each result writer (result.dat, result.csv, result.json), flushes
/// them (an interrupted job keeps its finished runs), tells the observer (progress for the caller's eyes) and, when
/// the job stops early, records where. The field files of a run (pressNN.dat, geom.dat, ...) are written by
/// src/field_files.hpp. The fly job uses them; the dynamic, load/unload and shock jobs are meant to as well.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hdi/airbearing/geometry.hpp"
#include "hdi/core/build_info.hpp"
#include "hdi/simulation/model_choices.hpp"
#include "hdi/simulation/provenance.hpp"
#include "hdi/simulation/run_file.hpp"

namespace hdi::simulation {

struct FlyCaseResult;
struct FlyJobResult;

/// Progress of a job, for the caller: every hook is optional. A hook that throws does not touch the job.
class JobObserver {
 public:
  virtual ~JobObserver() = default;
  /// A warning the caller should see before the job runs (it is also kept in the job's warnings).
  virtual void on_warning(const std::string& /*warning*/) {}
  /// A run is finished and its row written and flushed; `runs` is the job's number of runs.
  virtual void on_run(const FlyCaseResult& /*run*/, int /*runs*/) {}
  /// The job stops before its last run (interrupted); `note` says where, as the result files record it.
  virtual void on_stopped(const std::string& /*note*/) {}
};

/// An observer made of callbacks (FlyJobOptions::on_run / on_warning).
class CallbackObserver : public JobObserver {
 public:
  std::function<void(const FlyCaseResult&, int)> run;
  std::function<void(const std::string&)> warning;
  void on_warning(const std::string& w) override {
    if (warning) warning(w);
  }
  void on_run(const FlyCaseResult& c, int runs) override {
    if (run) run(c, runs);
  }
};

/// What the result writers know of a job before its first run.
struct JobHeader {
  std::string program = core::program_name();
  bool fly_height = false;         ///< fly-height (isolv = 1) or fixed-attitude solution
  std::size_t nx = 0, ny = 0;      ///< the initial grid
  bool adaptive = false;           ///< grids adapted to each run
  int adapt_passes = 0;            ///< adaptations per run
  bool contact_on = false;         ///< asperity contact or intermolecular forces switched on
  std::size_t points_of_interest = 0;
  const RunFile* run = nullptr;    ///< the case (radii, skews, rpms, altitudes, load) for result.dat's header
  airbearing::SliderGeometry slider;  ///< the base slider (length, width, thickness for result.dat's header)
  ModelChoices models = ModelChoices::reference();  ///< the case's modelling choices
};

/// One result file, written run by run.
class ResultWriter {
 public:
  virtual ~ResultWriter() = default;
  /// Opens the file and writes its header.
  virtual void begin(const JobHeader& header) = 0;
  /// Writes one finished (or failed) run and flushes.
  virtual void add_run(const FlyCaseResult& run) = 0;
  /// Closes the file after the last run; `stopped` is empty, or says where an interrupted job stopped.
  virtual void finish(const FlyJobResult& job, const std::string& stopped) = 0;
  /// The file's path.
  virtual std::string path() const = 0;
};

/// result.dat (the reference's layout), result.csv and result.json (SI units) in a folder.
std::unique_ptr<ResultWriter> make_legacy_result_writer(const std::filesystem::path& folder);
std::unique_ptr<ResultWriter> make_csv_result_writer(const std::filesystem::path& folder);
std::unique_ptr<ResultWriter> make_json_result_writer(const std::filesystem::path& folder);

/// Hands each run to the writers, flushes, and tells the observer; the one place a job reports progress.
class JobReporter {
 public:
  JobReporter(std::vector<std::unique_ptr<ResultWriter>> writers, JobObserver& observer);
  /// The three result files of a steady job in `folder`.
  static std::vector<std::unique_ptr<ResultWriter>> steady_writers(const std::filesystem::path& folder);
  void begin(const JobHeader& header);
  /// A finished or failed run: its row in every file, flushed; then the observer (whose errors are dropped).
  void run_done(const FlyCaseResult& run, int runs);
  /// The job stopped early: each file says where (`note`), is closed, and the observer is told. Never throws.
  void stopped(const FlyJobResult& job, const std::string& note) noexcept;
  /// The job is done: the files are closed; their paths are added to job.written by the caller.
  void finish(const FlyJobResult& job);
  std::vector<std::string> paths() const;
  JobObserver& observer() { return observer_; }

 private:
  std::vector<std::unique_ptr<ResultWriter>> writers_;
  JobObserver& observer_;
};

/// result.dat, result.csv and result.json of a job that stopped on an error outside its runs: a row marked failed
/// that says why. `started`: the job had written rows (the row is added to them) or not (the files are replaced).
/// With `provenance` (the job's record as started), result.json holds it and provenance.json is written. Writes
/// nothing when the folder does not exist; never throws.
void write_failed_job(const std::filesystem::path& folder, bool create_folder, const std::string& why, bool started,
                      const Provenance* provenance = nullptr);

/// A message as one line (line breaks and the indentation after them become one space).
std::string one_line(const std::string& message);

}  // namespace hdi::simulation
