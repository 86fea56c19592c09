#pragma once
// Private to libsimulation: what the dynamic job (hdi dynamic) and the load / unload job (hdi lul) share: the
// case's references for messages, the refusal of unsupported inputs, the models of the case, the grid of the run
// (the case's, adapted by a steady solve, or a uniform override) and the 4.21 history files.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/steady.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid.hpp"
#include "hdi/simulation/dynamic_case.hpp"
#include "hdi/simulation/dynamic_solver.hpp"
#include "hdi/simulation/model_choices.hpp"

namespace hdi::simulation::detail {

/// The case file a path names: a folder's dynamics.def, or the path itself.
std::string case_file_of(const std::string& path);

/// A case with its path: InputErrors at a field's line.
struct CaseRef {
  const DynamicCaseFile& cf;
  std::string path;
  std::string program = "hdi dynamic";  ///< who refuses an unsupported input
  InputError error(const std::string& field, const std::string& problem) const;
  void unsupported(bool used, const std::string& field, const std::string& what) const;
};

/// Refuses what the jobs cannot run yet, each at its line (`lul`: hdi lul, which also takes contact zones).
void check_supported(const CaseRef& r, bool lul = false);
airbearing::FlowFactor flow_of(SlipModel s);
airbearing::ConvectionScheme scheme_of(const CaseRef& r);

/// The run's grid and, when one was solved, the steady state on it.
struct RunGrid {
  core::Grid2D grid;
  std::unique_ptr<airbearing::GridGeometry> geometry;
  std::vector<double> P0;        ///< the steady pressure (empty without a steady solve)
  airbearing::Attitude steady;   ///< the steady attitude (has_steady)
  bool has_steady = false;
};
/// The case's grid (x.dat / y.dat, the geometric series, adapted by a steady solve with iadpt = 1) or a uniform
/// n x n one (grid_nodes > 0); with `from_steady` (or an adaptive grid) the steady solve at `load` from `guess`.
RunGrid set_up_grid(const CaseRef& ref, const airbearing::SurfaceModel& surface,
                    const airbearing::SliderGeometry& slider, const airbearing::DiskMotion& motion,
                    const airbearing::GasParams& gas, const airbearing::FlowFactor& flow,
                    airbearing::ConvectionScheme scheme, const airbearing::Attitude& guess,
                    const airbearing::SuspensionLoad& load, std::size_t grid_nodes, bool from_steady, int threads);

/// The history files, a row per output step, flushed as they are written.
/// (fhhist.dat, hpoint.dat, load.dat of 4.21; dynamic.csv in SI)
class History {
 public:
  History(const std::filesystem::path& out, bool append, const airbearing::SurfaceModel& surface,
          const airbearing::SliderGeometry& slider)
      : surface_(surface), slider_(slider) {
    const auto mode = append ? "a" : "w";
    for (const char* name : {"fhhist.dat", "hpoint.dat", "load.dat", "dynamic.csv"}) {
      const std::filesystem::path p = out / name;
      FILE* f = std::fopen(p.string().c_str(), mode);
      if (!f) throw Error("cannot write " + p.string());
      files_.push_back(f);
      paths_.push_back(p.string());
    }
    if (!append)
      std::fprintf(files_[3],
                   "step,time_s,hm_m,pitch_rad,roll_rad,z_m,vz_m_per_s,pitch_rate_rad_per_s,roll_rate_rad_per_s,"
                   "force_N,force_pos_N,force_neg_N,xc_m,yc_m,coupling_iterations,cycles\n");
  }
  ~History() {
    for (FILE* f : files_) std::fclose(f);
  }
  History(const History&) = delete;
  History& operator=(const History&) = delete;
  static std::vector<std::string> names() { return {"fhhist.dat", "hpoint.dat", "load.dat", "dynamic.csv"}; }
  static std::size_t header_lines(std::size_t file) { return file == 3 ? 1 : 0; }

  void row(long step, const DynamicState& s, const DynamicStepReport* rep) {
    const auto& a = s.attitude;
    const double L = slider_.length;
    // 4.21's roll: + when the outer rail flies higher, the opposite of ours (docs/formats.md "dynamics.def")
    std::fprintf(files_[0], "%17.9E %17.9E %17.9E %17.9E %17.9E\n", s.time, a.hm, a.pitch, -a.roll, 0.0);
    std::fprintf(files_[1], "%17.9E", s.time);
    for (const auto& p : slider_.points_of_interest) std::fprintf(files_[1], " %17.9E", surface_.spacing(a, p.x, p.y));
    std::fprintf(files_[1], "\n");
    const auto& l = s.loads;
    std::fprintf(files_[2], "%17.9E %17.9E %17.9E %17.9E %17.9E %17.9E\n", s.time, l.force / ModelChoices::reference_gravity, l.xc / L,
                 l.yc / L, l.force_pos / ModelChoices::reference_gravity,
                 l.force_neg / ModelChoices::reference_gravity);
    std::fprintf(files_[3], "%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d\n",
                 step, s.time, a.hm, a.pitch, a.roll, s.q[0], s.velocity[0], s.velocity[1], s.velocity[2], l.force,
                 l.force_pos, l.force_neg, l.xc, l.yc, rep ? rep->coupling_iterations : 0, rep ? rep->cycles : 0);
    for (FILE* f : files_) std::fflush(f);
  }
  const std::vector<std::string>& paths() const { return paths_; }

 private:
  const airbearing::SurfaceModel& surface_;
  const airbearing::SliderGeometry& slider_;
  std::vector<FILE*> files_;
  std::vector<std::string> paths_;
};


}  // namespace hdi::simulation::detail
