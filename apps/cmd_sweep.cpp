// hdi sweep: plan, run (local pool, MPI, a Slurm array task), collect and slurm (docs/sweeps.md).
#include <fmt/core.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include "commands.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/simulation/sweep.hpp"
#include "sweep_mpi.hpp"

namespace hdi::app {
namespace fs = std::filesystem;
using simulation::SweepPlan;
using simulation::SweepRow;

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MPI_LOCALRANKID"})
    if (std::getenv(v) != nullptr) return true;
  return false;
}

namespace {
struct SweepCli {
  std::string sweep, out, executor = "auto", script;
  int workers = 0, task = 0, tasks = 1, cpus_per_task = 0;
  bool without_wall_time = false;
  std::vector<std::string> sbatch;
};

std::string default_out(const std::string& sweep) {
  fs::path p(sweep);
  return (p.parent_path() / (p.stem().string() + "-out")).string();
}

std::string row_line(const SweepRow& r, std::size_t runs) {
  std::string what = r.message;
  if (r.ok && r.cases.size() == 1) {
    const auto& c = r.cases[0];
    what = fmt::format("hm {:.4f} nm, pitch {:.3f} urad, roll {:.3f} urad, ", c.hm * 1e9, c.pitch * 1e6, c.roll * 1e6) +
           (std::isfinite(c.time) ? fmt::format("at {:.6g} s, smallest hm {:.4f} nm", c.time, c.hm_min * 1e9)
                                  : fmt::format("min spacing {:.4f} nm", c.min_spacing * 1e9));
  }
  return fmt::format("run {} of {} done: {} ({:.2f} s)", r.run, runs, what, r.wall_seconds);
}

int collect_and_report(const SweepPlan& plan, const std::string& out, bool with_wall_time) {
  const auto table = simulation::collect_sweep(plan, out);
  for (const auto& w : table.warnings) fmt::print(stderr, "hdi: warning: {}\n", w);
  const auto files = simulation::write_sweep_table(table, out, with_wall_time);
  int failed = 0;
  for (const auto& r : table.rows) failed += r.ok ? 0 : 1;
  fmt::print("sweep {}: {} of {} run(s) finished, {} failed, {} not run yet\n", plan.path, table.rows.size(),
             plan.runs.size(), failed, table.missing);
  for (const auto& f : files) fmt::print("wrote {}\n", f);
  return table.missing > 0 ? 6 : failed > 0 ? 4 : 0;
}
}  // namespace

Action add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepCli>();
  auto* cmd = app.add_subcommand(
      "sweep",
      "Sweeps: a base case plus parameters varied as lists, ranges, zipped lists, Cartesian products and seeded\n"
      "random samples (a TOML sweep file, docs/sweeps.md). Each run flies in its own folder <out>/runs/NNNN;\n"
      "a sweep that was stopped resumes where it stopped (finished runs are kept, not redone).\n"
      "Examples: hdi sweep plan examples/sweeps/tfc3-radius.toml\n"
      "          hdi sweep run examples/sweeps/tfc3-radius.toml --out out/radius\n"
      "          mpirun -n 4 hdi sweep run examples/sweeps/tfc3-radius.toml --out out/radius\n"
      "          hdi sweep slurm examples/sweeps/tfc3-radius.toml --out out/radius --tasks 8 && sbatch out/radius/sweep.sbatch\n"
      "          hdi sweep collect examples/sweeps/tfc3-radius.toml --out out/radius");
  cmd->require_subcommand(1);
  auto* plan = cmd->add_subcommand("plan", "print the runs of a sweep");
  auto* run = cmd->add_subcommand(
      "run",
      "run the sweep's unfinished runs, then write results.csv / results.json (exit status 0: every run converged,\n"
      "4: a run failed, 130/143: interrupted, the finished runs are kept). Started by mpirun: the runs are handed\n"
      "out over MPI (rank 0 hands out and collects).");
  auto* collect = cmd->add_subcommand(
      "collect", "merge the finished runs' rows into <out>/results.csv and results.json (exit status 0: complete, "
                 "4: a run failed, 6: runs not finished yet)");
  auto* slurm = cmd->add_subcommand(
      "slurm", "write an sbatch job-array script (<out>/sweep.sbatch): one array task per chunk of runs, each "
               "writing its own run folders; submit it with sbatch, then hdi sweep collect");
  for (auto* c : {plan, run, collect, slurm}) c->add_option("sweep", o->sweep, "the sweep file (.toml)")->required();
  for (auto* c : {run, collect, slurm})
    c->add_option("-o,--out", o->out, "the sweep's output folder (default: <sweep file without .toml>-out)");
  for (auto* c : {run, collect})
    c->add_flag("--without-wall-time", o->without_wall_time,
                "leave the wall-time column out of the table (then every executor writes the same bytes)");
  run->add_option("--workers", o->workers, "runs at a time (default: the cores / the sweep's threads_per_run)")
      ->check(CLI::Range(1, 4096));
  run->add_option("--task", o->task, "run only the runs i with (i - 1) % tasks == task (a Slurm array task)")
      ->check(CLI::Range(0, 1000000));
  run->add_option("--tasks", o->tasks, "the number of tasks the runs are dealt to")->check(CLI::Range(1, 1000000));
  run->add_option("--executor", o->executor, "auto (MPI when started by mpirun), local or mpi")
      ->check(CLI::IsMember({"auto", "local", "mpi"}))
      ->capture_default_str();
  slurm->add_option("--tasks", o->tasks, "array tasks (default: one per 8 runs)")->check(CLI::Range(1, 1000000));
  slurm->add_option("--cpus-per-task", o->cpus_per_task, "cores of each task (default: the sweep's threads_per_run)")
      ->check(CLI::Range(1, 4096));
  slurm->add_option("--sbatch", o->sbatch, "an extra sbatch option for the script, e.g. --sbatch=--partition=debug");
  slurm->add_option("--script", o->script, "where to write the script (default: <out>/sweep.sbatch)");

  return [o, plan, run, collect, slurm]() -> int {
    const SweepPlan p = simulation::read_sweep(o->sweep);
    const std::string out = o->out.empty() ? default_out(o->sweep) : o->out;
    if (plan->parsed()) {
      fmt::print("{}", simulation::format_plan(p));
      return 0;
    }
    if (collect->parsed()) return collect_and_report(p, out, !o->without_wall_time);
    if (slurm->parsed()) {
      simulation::SlurmScriptOptions s;
      s.hdi = fs::read_symlink("/proc/self/exe").string();
      s.sweep = fs::absolute(o->sweep).lexically_normal().string();
      s.out = fs::absolute(out).lexically_normal().string();
      s.tasks = o->tasks > 1 ? o->tasks : std::max<int>(1, static_cast<int>((p.runs.size() + 7) / 8));
      s.tasks = std::min<int>(s.tasks, static_cast<int>(std::max<std::size_t>(1, p.runs.size())));
      s.cpus_per_task = o->cpus_per_task > 0 ? o->cpus_per_task : p.threads_per_run;
      s.job_name = "hdi-sweep-" + fs::path(o->sweep).stem().string();
      for (const auto& l : o->sbatch) s.sbatch_lines.push_back(l);
      const std::string script = o->script.empty() ? (fs::path(s.out) / "sweep.sbatch").string() : o->script;
      fs::create_directories(fs::path(s.out) / "slurm");  // the tasks' logs (sbatch does not make the folder)
      if (const auto parent = fs::path(script).parent_path(); !parent.empty()) fs::create_directories(parent);
      {
        std::ofstream f(script);
        f << simulation::format_slurm_script(p, s);
        if (!f) throw InputError(script, 0, "script", "cannot be written");
      }
      fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
      fmt::print("wrote {}: {} runs as {} array tasks of {} core(s)\nsubmit: sbatch {}\nthen:   hdi sweep collect {} --out {}\n",
                 script, p.runs.size(), s.tasks, s.cpus_per_task, script, s.sweep, s.out);
      return 0;
    }
    (void)run;
    simulation::SweepRunOptions ro;
    ro.out = out;
    ro.workers = o->workers, ro.task = o->task, ro.tasks = o->tasks;
    if (ro.task >= ro.tasks) {  // a command-line error: exit status 2, as CLI11's own checks
      fmt::print(stderr, "hdi: error: --task {}: expected a task below --tasks {}\n", ro.task, ro.tasks);
      return 2;
    }
    const bool mpi = o->executor == "mpi" || (o->executor == "auto" && launched_by_mpi());
    core::install_interrupt_handlers();  // Ctrl-C stops the runs between V-cycles; finished runs stay
#if defined(HDI_HAVE_MPI)
    if (mpi) return run_sweep_mpi(p, ro, ro.tasks == 1, !o->without_wall_time);
#else
    if (mpi) {
      if (o->executor == "mpi")
        throw InputError("command line", 0, "--executor", "this hdi was built without MPI (install libopenmpi-dev "
                                                         "and rebuild), use --executor local");
      fmt::print(stderr, "hdi: warning: started by an MPI launcher, but this hdi has no MPI: each process runs the "
                         "sweep on its own (the run locks keep them from doing a run twice)\n");
    }
#endif
    const std::size_t runs = p.runs.size();
    ro.on_row = [runs](const SweepRow& r, bool ran) {
      if (ran) fmt::print(stderr, "hdi: {}\n", row_line(r, runs));
    };
    const auto sum = simulation::run_sweep(p, ro);
    fmt::print("sweep {}: ran {} run(s) ({} failed), {} finished before, {} left to another executor\n", p.path,
               sum.ran, sum.failed, sum.skipped, sum.busy);
    if (ro.tasks == 1) return collect_and_report(p, out, !o->without_wall_time);
    return sum.failed > 0 ? 4 : 0;
  };
}

}  // namespace hdi::app
