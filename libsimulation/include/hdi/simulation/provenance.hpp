#pragma once
/// \file Where a result came from: the program's version and commit, the command line, the input files with their
/// SHA-256, the model choices, the grid, the thread count, the host and the start and end times. Every job keeps one
/// (its result's `provenance`), embeds it in its JSON result files and in the free-text parts of the legacy files
/// that have them (result.dat's first line and its trailer; the SVG pictures name program and commit in their
/// metadata), and writes it beside its outputs as provenance.json,
/// which covers the files whose layout has no room for it (docs/formats.md "Provenance"). A job records it with
/// Provenance::start, add_input per file read, and at the end finish + write_provenance.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace hdi::simulation {

/// One input file of a job.
struct ProvenanceInput {
  std::string role;        ///< what the job read it as: "rail", "run", "case", "checkpoint", "x.dat", ...
  std::string path;        ///< the path as the job was given it
  std::string sha256;      ///< SHA-256 of its contents, 64 lower-case hexadecimal digits
  std::uintmax_t bytes = 0;  ///< its size [bytes]
};

/// The record of one job.
struct Provenance {
  std::string program;                    ///< "hdisim 0.1.0"
  std::string version;                    ///< "0.1.0"
  std::string commit;                     ///< git describe of the sources when the build was configured
  std::string job;                        ///< "fly", "dynamic", "geometry", ...
  std::vector<std::string> command_line;  ///< the process's arguments, argv[0] first; empty for a library call
  std::string working_directory;          ///< where relative paths start
  std::vector<ProvenanceInput> inputs;    ///< every file the job read, in the order read
  /// The modelling choices (name, value as the result files print it): drag, wall rules, gravity, slip model, ...
  std::vector<std::pair<std::string, std::string>> models;
  std::string grid;                       ///< the grid in words, e.g. "193 x 193, adapted to each run"
  std::size_t nx = 0, ny = 0;             ///< the (initial) grid's nodes
  int threads_requested = 0;              ///< the job's thread option (0: OpenMP's default)
  int threads = 0;                        ///< the threads the solves use
  std::string host;                       ///< the machine's host name
  std::string start_time, end_time;       ///< UTC, ISO 8601 to the millisecond ("2026-12-22T13:20:05.123Z")
  std::vector<std::string> outputs;       ///< names of the files the job wrote, relative to its output folder

  /// A record started now: program, version, commit, host, working directory and start time filled in;
  /// `threads_requested` 0 resolves to OpenMP's default count.
  static Provenance start(std::string job, std::vector<std::string> command_line, int threads_requested);
  /// Records an input file and its SHA-256 (InputError when it cannot be read).
  void add_input(std::string role, const std::string& path);
  /// Records a model choice.
  void add_model(std::string name, std::string value);
  /// Sets the end time to now.
  void finish();
  /// The record as pretty-printed JSON (what provenance.json holds).
  std::string json() const;
  /// The record as short text lines (no line breaks inside), for the free-text parts of legacy files.
  std::vector<std::string> text_lines() const;
  /// The current time as start_time / end_time print it.
  static std::string now_utc();
};

/// Writes `folder`/provenance.json (the outputs listed relative to `folder`; paths outside it as given) and returns
/// its path. Throws Error when the file cannot be written.
std::string write_provenance(const std::filesystem::path& folder, const Provenance& provenance);
/// Reads a provenance.json back. Throws InputError (file, line, field) when it is not one.
Provenance read_provenance(const std::filesystem::path& file);

}  // namespace hdi::simulation
