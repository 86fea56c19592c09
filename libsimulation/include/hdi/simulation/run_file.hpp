#pragma once
/// \file run.dat of CML Air / Quick4 (CML Air 8.01 user manual 4.1.2), every section, read and written.
/// Units are those of the file (SI except skews in degrees and torques in micro newton metres), and the sign
/// conventions are CML Air static's, which are hdisim's internal ones (docs/geometry.md).
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "hdi/simulation/model_choices.hpp"

namespace hdi::simulation {

/// One mesh refinement band of run.dat.
struct RefinementRegion {
  double lower = 0, upper = 0, amount = 1;  ///< bounds [m] and weight factor
};

/// The whole of a run.dat.
struct RunFile {
  std::string header1 = "CML Version 7.0  RUN.DAT  4.24", header2 = "REPORT BUGS TO INFO@CML.ME.BERKELEY.EDU";
  // Solution control
  int istiff = 0;  ///< 1: compute the stiffness matrix
  int isolv = 1;   ///< 0 fixed attitude, 1 fly height, 2 geometry only
  int ioldg = 0;   ///< 1: start from x.dat / y.dat
  int iadpt = 0;   ///< 1: adaptive grid
  int isave = 0;   ///< 1: save the pressure files
  // Initial attitude
  double hm = 0, pitch = 0, roll = 0;  ///< [m], [rad], [rad]
  // Runs
  std::vector<double> radii;      ///< [m], one skew each
  std::vector<double> skews_deg;  ///< [deg]
  std::vector<double> rpms;
  std::vector<double> altitudes;  ///< [m]
  int sort = 0;
  // Air
  double p0 = 1.0135e5, mean_free_path = 63.5e-9, viscosity = 1.806e-5;  ///< [Pa], [m], [Pa s]
  // Load
  double f0 = 0, xf0 = 0, yf0 = 0;  ///< load [kg] and its offsets from the slider centre [m]
  double psa = 0, rsa = 0;          ///< static pitch and roll attitudes [rad]
  int usestiff = 0;
  double xfs = 0, yfs = 0;          ///< pitch and roll torques [uN m]
  double emax = 1e-3, skp = 0, skr = 0;  ///< load error, pitch and roll stiffness [N m / rad]
  /// Height of the load point above the ABS [m], the arm of the air drag's pitch and roll moments; negative: the
  /// slider thickness of rail.dat. An hdisim extension (TOML [load] pivot_height); run.dat cannot hold it.
  double pivot_height = -1;
  /// The modelling choices (model_choices.hpp): a run.dat gets the reference's; a TOML case names them in [models]
  /// (default ModelChoices::consistent()). run.dat cannot hold them.
  ModelChoices models = ModelChoices::reference();
  /// Fly-height runs: refine the grid until the estimated discretization error is at most this fraction of hm and
  /// of the pitch (0: the given grid only). An hdisim extension (TOML [solution] accuracy); run.dat cannot hold it.
  double accuracy = 0;
  // Grid control
  int nx = 0, ny = 0, nsx = 1, nsy = 1, isymm = 0;
  std::vector<double> xnt, ynt;  ///< control points i = 2..ns [m]
  std::vector<long> nxt, nyt;    ///< grid indices at the control points
  std::vector<double> dxr, dyr;  ///< ratios i = 1..ns
  // Adaptive grid
  double difmax_x = 100, decay_x = 50, difmax_y = 40, decay_y = 50;
  int ipmax_x = 0, iadaptmode_x = 1, ipmax_y = 0;
  bool has_iadaptmode = true;
  std::vector<RefinementRegion> x_regions, y_regions;
  // Reynolds equation
  int ischeme = 2, imodel = 3, mgnest = 4;
  double akmax = 1e-7, beta = 6, gamma = 6, accommodation = 1;
  // Partial contact
  int icmodel = 0;
  double stdasp = 0, dnsasp = 0, const_a = 1e-19, const_b = 1e-76, rdsasp = 0, eyoung = 0, yldstr = 0,
         elecpot = 0, frcoe = 0, pratio = 0.3;
  // Sensitivities
  double crowninc = 0, camberinc = 0, twistinc = 0, tlnginc = 0, tanginc = 0, loadinc = 0, ptrqinc = 0,
         rtrqinc = 0, recessinc = 0;
  int iwscale = 1;
  // Additional parameters (optional block)
  bool has_additional = false;
  int output_shear = 0, use_imf = 0, use_standard_air = 0;
  bool has_use_standard_air = false;
  bool has_humidity = false;
  int do_humidity = 0;
  double temperature = 25, humidity = 50;
  std::string comments;                 ///< the Comments section, verbatim
  std::vector<std::string> warnings;    ///< tolerated oddities (skipped unknown blocks, ...)
  /// Where the readers found a field (keyed by its run.dat name, e.g. "f0", "nx ny", "xnt/nxt/dxr"): its name in
  /// that file (the run.dat field or the TOML key) and its line. Empty for a RunFile built in code.
  std::map<std::string, std::pair<std::string, int>> sources;
};

/// Reads a run.dat. Throws InputError naming file, line and field.
RunFile read_run_file(const std::string& path);
/// Parses run.dat text already in memory.
RunFile parse_run_file(const std::string& name, const std::string& text);
/// Checks the values every case must have whatever its form (run.dat or TOML): a finite initial attitude, radii,
/// skews and speeds in range, positive air properties, a load >= 0, a load error in (0, 0.1], ...
/// `line_of(field)` names the line of a field (0 or no function: unknown). Throws InputError(path, line, field).
void check_run_values(const RunFile& run, const std::string& path,
                      const std::function<int(const std::string&)>& line_of = {});
/// Formats a run.dat in the reference's layout.
std::string format_run_file(const RunFile& run);
/// Writes format_run_file() to a path.
void write_run_file(const std::string& path, const RunFile& run);

}  // namespace hdi::simulation
