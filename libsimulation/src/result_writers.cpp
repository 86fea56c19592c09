#include "hdi/simulation/result_writers.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>

#include "hdi/core/build_info.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/fortran_format.hpp"
#include "hdi/core/units.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/contact_loads.hpp"
#include "hdi/simulation/fly_job.hpp"
#include "json_io.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;
using namespace airbearing;

std::string one_line(const std::string& m) {
  std::string s;
  for (std::size_t k = 0; k < m.size(); ++k) {
    if (m[k] != '\n' && m[k] != '\r') {
      s += m[k];
      continue;
    }
    while (k + 1 < m.size() && (m[k + 1] == '\n' || m[k + 1] == '\r' || m[k + 1] == ' ')) ++k;
    s += ' ';
  }
  return s;
}

namespace {
// result.csv's columns: SI units in the names; the fly heights at the points of interest and the stiffness matrix
// (rows force, pitch torque, roll torque about the load point; columns per m toward the disk, per rad pitch, per
// rad roll; empty when not computed) come last.
constexpr const char* kCsvColumns =
    "run,radius_m,skew_deg,rpm,altitude_m,hm_m,pitch_rad,roll_rad,force_N,force_pos_N,force_neg_N,xc_m,yc_m,"
    "pitch_torque_Nm,roll_torque_Nm,min_fh_m,min_x_m,min_y_m,p_max_Pa,iterations,residual,seconds,status,"
    "contact_force_N,contact_pitch_torque_Nm,contact_roll_torque_Nm,imf_force_N,imf_pitch_torque_Nm,"
    "imf_roll_torque_Nm,friction_N,real_contact_area_m2,contact_p_max_Pa,total_force_N,drag_x_N,drag_y_N,"
    "shear_pitch_torque_Nm,shear_roll_torque_Nm,case";
// After the stiffness (columns added later keep the earlier ones in place): the model choices, the estimated
// discretization error of the attitude (empty when not estimated), the centres of the positive and suction forces,
// the film's yaw torque about the load point and a fly-height run's final load imbalance.
constexpr const char* kCsvTail = ",models,err_hm_m,err_pitch_rad,err_roll_rad,xc_pos_m,yc_pos_m,xc_neg_m,yc_neg_m,"
                                 "yaw_torque_Nm,shear_force_x_N,shear_force_y_N,imbalance,grid_nx,grid_ny,refinements,error_note";
constexpr const char* kStiffnessNames[3][3] = {
    {"k_force_hm_N_per_m", "k_force_pitch_N_per_rad", "k_force_roll_N_per_rad"},
    {"k_ptorque_hm_Nm_per_m", "k_ptorque_pitch_Nm_per_rad", "k_ptorque_roll_Nm_per_rad"},
    {"k_rtorque_hm_Nm_per_m", "k_rtorque_pitch_Nm_per_rad", "k_rtorque_roll_Nm_per_rad"}};
// From the CML units of FlyCaseResult::stiffness (g, uN m per nm, urad) to SI, per entry.
double stiffness_si(const FlyCaseResult& c, int i, int j) {
  const double row = i == 0 ? units::gram_force : units::uNm;
  const double col = j == 0 ? 1e-9 : 1e-6;
  return c.stiffness[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] * row / col;
}
std::string csv_header(std::size_t points) {
  std::string h = kCsvColumns;
  for (std::size_t k = 0; k < points; ++k) h += fmt::format(",poi{}_fh_m", k + 1);
  for (const auto& row : kStiffnessNames)
    for (const char* n : row) h += fmt::format(",{}", n);
  return h + kCsvTail;
}
// A number, or nothing when it is not known (NaN: no estimate, no suction force).
std::string csv_number(double v) { return std::isfinite(v) ? fmt::format("{:.9g}", v) : std::string(); }
// A CSV text field: quotes doubled.
std::string csv_text(const std::string& t) {
  std::string s = "\"";
  for (char ch : t) s += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return s + "\"";
}
// The stiffness matrix in SI (rows force N, pitch torque N m, roll torque N m about the load point; columns per m
// toward the disk, per rad pitch, per rad roll), or null.
detail::Json json_stiffness(const FlyCaseResult& c) {
  if (!c.has_stiffness) return nullptr;
  detail::Json values = detail::Json::array();
  for (int i = 0; i < 3; ++i) values.push_back({stiffness_si(c, i, 0), stiffness_si(c, i, 1), stiffness_si(c, i, 2)});
  return {{"rows", {"force_N", "pitch_torque_Nm", "roll_torque_Nm"}},
          {"columns", {"per_m_toward_disk", "per_rad_pitch", "per_rad_roll"}},
          {"values", values}};
}
// One run of result.json: its place in the case, the attitude and loads in SI, the model choices, the error
// estimate and the status (the keys of the file before it went through nlohmann-json, in their order).
detail::Json json_run(const FlyCaseResult& c) {
  using detail::number_or_null;
  detail::Json r = detail::Json::object();
  r["run"] = c.index;
  r["radius_m"] = c.radius, r["skew_deg"] = c.skew_deg, r["rpm"] = c.rpm, r["altitude_m"] = c.altitude;
  r["hm_m"] = c.attitude.hm, r["pitch_rad"] = c.attitude.pitch, r["roll_rad"] = c.attitude.roll;
  r["force_N"] = c.force, r["force_pos_N"] = c.force_pos, r["force_neg_N"] = c.force_neg;
  r["xc_m"] = c.xc, r["yc_m"] = c.yc, r["pitch_torque_Nm"] = c.pitch_torque, r["roll_torque_Nm"] = c.roll_torque;
  r["min_fh_m"] = c.min_fh, r["min_x_m"] = c.min_x, r["min_y_m"] = c.min_y;
  r["contact_force_N"] = c.contact_force, r["contact_pitch_torque_Nm"] = c.contact_pitch_torque;
  r["contact_roll_torque_Nm"] = c.contact_roll_torque;
  r["imf_force_N"] = c.imf_force, r["imf_pitch_torque_Nm"] = c.imf_pitch_torque;
  r["imf_roll_torque_Nm"] = c.imf_roll_torque;
  r["friction_N"] = c.friction_force, r["real_contact_area_m2"] = c.real_contact_area;
  r["contact_p_max_Pa"] = c.contact_p_max, r["total_force_N"] = c.total_force();
  r["drag_x_N"] = c.drag_x, r["drag_y_N"] = c.drag_y;
  r["shear_pitch_torque_Nm"] = c.shear_pitch_torque, r["shear_roll_torque_Nm"] = c.shear_roll_torque;
  r["poi_fh_m"] = c.poi_fh;
  r["stiffness"] = json_stiffness(c);
  r["case"] = c.variant;
  r["models"] = c.models.describe();
  r["err_hm_m"] = number_or_null(c.err_hm), r["err_pitch_rad"] = number_or_null(c.err_pitch);
  r["err_roll_rad"] = number_or_null(c.err_roll);
  r["xc_pos_m"] = number_or_null(c.xc_pos), r["yc_pos_m"] = number_or_null(c.yc_pos);
  r["xc_neg_m"] = number_or_null(c.xc_neg), r["yc_neg_m"] = number_or_null(c.yc_neg);
  r["yaw_torque_Nm"] = c.yaw_torque, r["shear_force_x_N"] = c.shear_force_x, r["shear_force_y_N"] = c.shear_force_y;
  r["grid"] = {c.grid_nx, c.grid_ny};
  r["refinements"] = c.refinements;
  r["error_note"] = c.error_note;
  r["ok"] = c.ok;
  r["status"] = c.status;
  return r;
}

// result.dat in the reference's layout (CML Quick4 4.032, as its files show): a header with the case's radii,
// skews, rpms, altitudes, slider and load, then one block per finished run (the attitude with its load error, the
// fly heights at the points of interest, the minimum spacing, the forces, the shear forces and yaw moment, the
// centres of the positive and suction forces, the stiffness), each written and flushed as the run ends. What the
// reference's layout has no room for (each run's status, model choices and error estimate, contact details,
// warnings, where an interrupted job stopped) follows the last block, after a line no block starts with, so that a
// script written for the reference's file reads ours unchanged.
class LegacyWriter final : public ResultWriter {
 public:
  explicit LegacyWriter(fs::path folder) : path_(std::move(folder) / "result.dat") {}
  std::string path() const override { return path_.string(); }
  void begin(const JobHeader& h) override {
    using core::fortran_f, core::fortran_g;
    header_ = h;
    dat_.emplace(fmt::output_file(path()));
    auto& dat = *dat_;
    static const RunFile none;
    const RunFile& run = h.run ? *h.run : none;
    const auto& g = h.slider;
    // The reference's first two lines name the program and where to report bugs; ours the program with the commit
    // it was built from and the model choices of the job (free text there: no reader takes values from them).
    dat.print(" HDISIM VERSION {}   RESULT.DAT (CML QUICK4 4.032 LAYOUT)   COMMIT {}\n", core::program_version(),
              core::program_commit());
    dat.print(" MODELS: {}\n", h.models.describe());
    std::string radii, skews, rpms, alts;
    for (double r : run.radii) radii += fortran_f(r * 1e3, 8, 4);
    for (double s : run.skews_deg) skews += fortran_f(s, 8, 3);
    for (double r : run.rpms) rpms += fortran_f(r, 9, 2);
    const std::vector<double> altitudes = run.altitudes.empty() ? std::vector<double>{0.0} : run.altitudes;
    for (double a : altitudes) alts += fortran_f(a, 8, 2);
    dat.print(" NUMBER OF DISK RADII:{:>13}\n    RADII(MM)   :{}\n    SKEWS(DEG)  :{}\n", run.radii.size(), radii, skews);
    dat.print(" NUMBER OF RPMS:{:>19}\n        RPMS\t   :{}\n", run.rpms.size(), rpms);
    dat.print(" NUMBER OF ALTITUDES:{:>14}\n    ALTITUDES(M):{}\n\n", altitudes.size(), alts);
    dat.print("  LENGTH(MM)     : {}\n  WIDTH(MM)      : {}\n  THICKNESS(MM)  : {}\n  TAPER LEN(MM)  : {}\n",
              fortran_g(g.length * 1e3, 12, 6), fortran_g(g.width * 1e3, 12, 6), fortran_g(g.thickness * 1e3, 12, 6),
              fortran_g(g.taper_length * 1e3, 12, 6));
    dat.print(" TAPER ANG(MRAD):{}\n  LOAD(G)        : {}\n\n", fortran_f(g.taper_angle * 1e3, 4, 1),
              fortran_g(run.f0 * 1e3, 12, 6));
    dat.print(" SENSITIVITY CASE IDENTIFIERS:\n    CROWN  : -1,+1\tCAMBER: -2,+2\t TWIST: -3,+3\n"
              "    LOAD   : -4,+4  PTORQUE: -5,+5  RTORQUE: -6,+6\n    TAPER-L: -7,+7  TAPER-A: -8,+8\tRECESS: -9,+9\n"
              "\n\n\n");
    dat.flush();
  }
  void add_run(const FlyCaseResult& c) override {
    if (!c.ok) return;  // a failed run has no block; its status is in the table after the last one
    using core::fortran_e, core::fortran_f, core::fortran_g;
    auto& dat = *dat_;
    const auto& g = header_.slider;
    dat.print("\n\n\n\n RADIUS NO.{:>2}   RPM    NO.{:>2}   ALTIT. NO.{:>2}   SENSI. NO.{:>2}\n\n", c.radius_no,
              c.rpm_no, c.altitude_no, c.sensitivity);
    // ERROR: the final normalized load imbalance of a fly-height run (a fixed-attitude run balances nothing: 0)
    dat.print("      ERROR       NOMINAL HM(NM)   PITCH(URAD)     ROLL(URAD)   \n{}{}{}{}\n\n",
              fortran_g(c.solved_attitude ? c.imbalance : 0.0, 16, 8), fortran_g(c.attitude.hm * 1e9, 16, 8),
              fortran_g(c.attitude.pitch * 1e6, 16, 8), fortran_g(c.attitude.roll * 1e6, 16, 8));
    std::string names, values;
    for (std::size_t k = 0; k < g.points_of_interest.size(); ++k) {
      const auto& p = g.points_of_interest[k];
      names += fmt::format(" H({},{})", fortran_f(p.x * 1e3, 5, 2), fortran_f(p.y * 1e3, 5, 2));
      values += fortran_g(k < c.poi_fh.size() ? c.poi_fh[k] * 1e9 : 0.0, 12, 6) + "   ";
    }
    dat.print("{}\n{}\n\n", names, values);
    auto g6 = [](double v) { return " " + fortran_g(v, 12, 6); };  // a value after a label
    const double gram = c.models.gravity * 1e-3;  // N per g: the case's gravity (the reference's 9.81)
    auto mm = [&](double v) { return g6(std::isfinite(v) ? v * 1e3 : 0.0); };
    dat.print(" MIN. HEIGHT ={} (NM) AT ({},{})\n", g6(c.min_fh * 1e9), fortran_f(c.min_x * 1e3, 6, 3),
              fortran_f(c.min_y * 1e3, 7, 3));
    dat.print(" POSITIVE FORCE(G):{}\n NEGATIVE FORCE(G):{}\n CONTACT  FORCE(G):{}\n VAN DER WALLS FORCE(G):{}\n",
              g6(c.force_pos / gram), g6(c.force_neg / gram), g6(c.contact_force / gram), g6(c.imf_force / gram));
    // the film's viscous stress on the slider, integrated, and its moment about z (the reference's quantities)
    dat.print(" X-SHEAR  FORCE(G):{}\n Y-SHEAR  FORCE(G):{}\n Z-MOMENT (uN-M):{}\n",
              g6(c.shear_force_x / gram), g6(c.shear_force_y / gram),
              g6(c.yaw_torque / units::uNm));
    dat.print(" X-CENTER OF POSITIVE FORCE(mm):{}\n X-CENTER OF NEGATIVE FORCE(mm):{}\n"
              " Y-CENTER OF POSITIVE FORCE(mm):{}\n Y-CENTER OF NEGATIVE FORCE(mm):{}\n",
              mm(c.xc_pos), mm(c.xc_neg), mm(c.yc_pos), mm(c.yc_neg));
    if (c.has_stiffness) {
      static const char* rows[3] = {"        LOAD(G)", " P-TORQUE(uN-M)", " R-TORQUE(uN-M)"};
      dat.print("\n STIFFNESS MATRIX\n");
      // FlyCaseResult::stiffness holds its load row in standard grams; the block, like its forces, in the case's
      // (the reference's 9.81 for run.dat cases).
      const double to_case_grams = units::gram_force / (c.models.gravity * 1e-3);
      for (int i = 0; i < 3; ++i) {
        const auto& r = c.stiffness[static_cast<std::size_t>(i)];
        const double f = i == 0 ? to_case_grams : 1.0;
        dat.print("{}{}{}{}\n", rows[i], fortran_e(f * r[0], 15, 6), fortran_e(f * r[1], 15, 6),
                  fortran_e(f * r[2], 15, 6));
      }
      dat.print("                    HEIGHT(NM)    PITCH(uRAD)     ROLL(uRAD)\n");
    }
    dat.flush();
  }
  void finish(const FlyJobResult& job, const std::string& stopped) override {
    if (!dat_) return;
    write_trailer(job);
    if (!stopped.empty()) dat_->print("the job stopped: {}\n", stopped);
    dat_->close();
    dat_.reset();
  }

 private:
  // After the last block: each run's status, model choices and error estimate, the contact details, the warnings.
  void write_trailer(const FlyJobResult& res) {
    auto& dat = *dat_;
    auto est = [](double v, double unit) { return std::isfinite(v) ? fmt::format("{:.3g}", v / unit) : std::string("-"); };
    dat.print("\n\n\n\n HDISIM: EACH RUN'S STATUS, MODELS AND ESTIMATED DISCRETIZATION ERROR (NOT A CML BLOCK; SI "
              "UNITS IN RESULT.CSV AND RESULT.JSON)\n");
    dat.print("{:>4} {:>6} {:>4} {:>4} {:>5} {:>11} {:>11} {:>11} {:>11}  {}  {}\n", "run", "radius", "rpm", "alt",
              "sensi", "grid", "err_hm(nm)", "err_p(urad)", "err_r(urad)", "models", "status");
    for (const auto& c : res.cases)
      dat.print("{:>4} {:>6} {:>4} {:>4} {:>5} {:>11} {:>11} {:>11} {:>11}  {}  {}\n", c.index, c.radius_no, c.rpm_no,
                c.altitude_no, c.sensitivity, c.grid_nx ? fmt::format("{}x{}", c.grid_nx, c.grid_ny) : "-",
                est(c.err_hm, 1e-9), est(c.err_pitch, 1e-6), est(c.err_roll, 1e-6), c.models.describe(), c.status);
    for (const auto& c : res.cases) {
      if (c.refinements > 0)
        dat.print("run {}: the grid was refined {} time(s) to meet the accuracy asked for\n", c.index, c.refinements);
      if (!c.error_note.empty())
        dat.print("run {}: {}: {}\n", c.index, std::isfinite(c.err_hm) ? "the error estimate's caveat" : "no error estimate",
                  one_line(c.error_note));
    }
    if (header_.contact_on) {
      dat.print("contact and intermolecular loads (forces g, torques about the load point uN m, friction g, real "
                "contact area um^2, peak contact pressure atm):\n");
      dat.print("{:>4} {:>11} {:>13} {:>13} {:>11} {:>13} {:>13} {:>11} {:>11} {:>11} {:>11}\n", "run", "cforce(g)",
                "cptorque", "crtorque", "imf(g)", "imfptorque", "imfrtorque", "friction", "area(um2)", "cpmax(atm)",
                "total(g)");
      for (const auto& c : res.cases) {
        const double gram = c.models.gravity * 1e-3;  // N per g, as in the blocks
        dat.print("{:>4} {:>11.5f} {:>13.5f} {:>13.5f} {:>11.5f} {:>13.5f} {:>13.5f} {:>11.5f} {:>11.4f} {:>11.5f} "
                  "{:>11.5f}\n",
                  c.index, c.contact_force / gram, c.contact_pitch_torque / units::uNm,
                  c.contact_roll_torque / units::uNm, c.imf_force / gram, c.imf_pitch_torque / units::uNm,
                  c.imf_roll_torque / units::uNm, c.friction_force / gram, c.real_contact_area * 1e12,
                  c.contact_p_max / 101325.0, c.total_force() / gram);
      }
    }
    if (!res.warnings.empty()) {  // kept with the results, not only printed
      dat.print("warnings:\n");
      for (const auto& w : res.warnings) dat.print("  {}\n", w);
    }
    dat.print("provenance (also in provenance.json):\n");
    for (const auto& l : res.provenance.text_lines()) dat.print("  {}\n", l);
  }
  fs::path path_;
  std::optional<fmt::ostream> dat_;
  JobHeader header_;
};

// result.csv: one record per run in SI units, flushed.
class CsvWriter final : public ResultWriter {
 public:
  explicit CsvWriter(fs::path folder) : path_(std::move(folder) / "result.csv") {}
  std::string path() const override { return path_.string(); }
  void begin(const JobHeader& h) override {
    points_ = h.points_of_interest;
    csv_.emplace(fmt::output_file(path()));
    csv_->print("{}\n", csv_header(points_));
    csv_->flush();
  }
  void add_run(const FlyCaseResult& c) override {
    auto& csv = *csv_;
    csv.print("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},"
              "{:.9g},{:.9g},{:.9g},{:.9g},{},{:.3g},{:.4g},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},"
              "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}",
              c.index, c.radius, c.skew_deg, c.rpm, c.altitude, c.attitude.hm, c.attitude.pitch, c.attitude.roll,
              c.force, c.force_pos, c.force_neg, c.xc, c.yc, c.pitch_torque, c.roll_torque, c.min_fh, c.min_x, c.min_y,
              c.p_max, c.iterations, c.residual, c.seconds, csv_text(c.status), c.contact_force, c.contact_pitch_torque,
              c.contact_roll_torque, c.imf_force, c.imf_pitch_torque, c.imf_roll_torque, c.friction_force,
              c.real_contact_area, c.contact_p_max, c.total_force(), c.drag_x, c.drag_y, c.shear_pitch_torque,
              c.shear_roll_torque, csv_text(c.variant));
    for (std::size_t k = 0; k < points_; ++k)
      csv.print("{}", k < c.poi_fh.size() ? fmt::format(",{:.9g}", c.poi_fh[k]) : std::string(","));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        csv.print("{}", c.has_stiffness ? fmt::format(",{:.9g}", stiffness_si(c, i, j)) : std::string(","));
    csv.print(",{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csv_text(c.models.describe()), csv_number(c.err_hm),
              csv_number(c.err_pitch), csv_number(c.err_roll), csv_number(c.xc_pos), csv_number(c.yc_pos),
              csv_number(c.xc_neg), csv_number(c.yc_neg), csv_number(c.yaw_torque), csv_number(c.shear_force_x),
              csv_number(c.shear_force_y),
              csv_number(c.solved_attitude ? c.imbalance : std::nan("")), c.grid_nx, c.grid_ny, c.refinements,
              csv_text(c.error_note));
    csv.flush();
  }
  void finish(const FlyJobResult&, const std::string&) override {
    if (!csv_) return;
    csv_->close();
    csv_.reset();
  }

 private:
  fs::path path_;
  std::optional<fmt::ostream> csv_;
  std::size_t points_ = 0;
};

// result.json: every run, written at the end (or when the job stops, with "interrupted": where); an earlier job's
// is removed when the job starts, so that it cannot stand in for this one's.
class JsonWriter final : public ResultWriter {
 public:
  explicit JsonWriter(fs::path folder) : path_(std::move(folder) / "result.json") {}
  std::string path() const override { return path_.string(); }
  void begin(const JobHeader& h) override {
    header_ = h;
    std::error_code ec;
    fs::remove(path_, ec);
  }
  void add_run(const FlyCaseResult&) override {}
  void finish(const FlyJobResult& res, const std::string& interrupted) override {
    detail::Json j = detail::Json::object();
    j["program"] = header_.program;
    j["mode"] = header_.fly_height ? "fly height" : "fixed attitude";
    j["grid"] = {header_.nx, header_.ny};
    j["adaptive"] = header_.adaptive;
    j["models"] = header_.models.describe();
    if (!interrupted.empty()) j["interrupted"] = interrupted;
    detail::Json runs = detail::Json::array();
    for (const auto& c : res.cases) runs.push_back(json_run(c));
    j["runs"] = runs;
    j["warnings"] = res.warnings;
    j["provenance"] = detail::provenance_json(res.provenance, false);
    detail::write_json_file(path_, j);
  }

 private:
  fs::path path_;
  JobHeader header_;
};
}  // namespace

std::unique_ptr<ResultWriter> make_legacy_result_writer(const fs::path& folder) {
  return std::make_unique<LegacyWriter>(folder);
}
std::unique_ptr<ResultWriter> make_csv_result_writer(const fs::path& folder) {
  return std::make_unique<CsvWriter>(folder);
}
std::unique_ptr<ResultWriter> make_json_result_writer(const fs::path& folder) {
  return std::make_unique<JsonWriter>(folder);
}

JobReporter::JobReporter(std::vector<std::unique_ptr<ResultWriter>> writers, JobObserver& observer)
    : writers_(std::move(writers)), observer_(observer) {}

std::vector<std::unique_ptr<ResultWriter>> JobReporter::steady_writers(const fs::path& folder) {
  std::vector<std::unique_ptr<ResultWriter>> w;
  w.push_back(make_legacy_result_writer(folder));
  w.push_back(make_csv_result_writer(folder));
  w.push_back(make_json_result_writer(folder));
  return w;
}

void JobReporter::begin(const JobHeader& header) {
  for (auto& w : writers_) w->begin(header);
}

void JobReporter::run_done(const FlyCaseResult& run, int runs) {
  for (auto& w : writers_) w->add_run(run);
  try {  // progress is for the caller's eyes; a failure there (stderr closed) must not touch the job
    observer_.on_run(run, runs);
  } catch (const std::exception&) {
  }
}

void JobReporter::stopped(const FlyJobResult& job, const std::string& note) noexcept {
  for (auto& w : writers_) {
    try {  // the stop must reach the caller whatever the disk says
      w->finish(job, note);
    } catch (const std::exception&) {
    }
  }
  try {
    observer_.on_stopped(note);
  } catch (const std::exception&) {
  }
}

void JobReporter::finish(const FlyJobResult& job) {
  for (auto& w : writers_) w->finish(job, "");
}

std::vector<std::string> JobReporter::paths() const {
  std::vector<std::string> p;
  for (const auto& w : writers_) p.push_back(w->path());
  return p;
}

void write_failed_job(const fs::path& out, bool create_folder, const std::string& why, bool started,
                      const Provenance* provenance) {
  std::error_code ec;
  if (create_folder) fs::create_directories(out, ec);
  if (!fs::is_directory(out, ec)) return;
  try {
    const std::string status = "failed: " + one_line(why);
    const auto mode = started ? std::ios::app : std::ios::trunc;
    {
      std::ofstream dat(out / "result.dat", std::ios::binary | std::ios::out | mode);
      if (started)
        dat << "the job stopped:\n";
      else
        dat << core::program_name() << " fly job stopped before its first run (input error); no run was solved\n"
            << fmt::format("{:>4}  {}\n", "run", "status");
      dat << fmt::format("{:>4}  {}\n", 0, status);
    }
    {
      std::string header = csv_header(0);
      if (started) {  // the row follows the columns of the file's own header
        std::ifstream in(out / "result.csv");
        std::getline(in, header);
      }
      std::string row;
      std::size_t column = 0, start = 0;
      for (std::size_t k = 0; k <= header.size(); ++k) {
        if (k < header.size() && header[k] != ',') continue;
        const auto name = header.substr(start, k - start);
        row += column ? "," : "";
        row += name == "run" ? std::string("0") : name == "status" ? csv_text(status) : std::string();
        ++column, start = k + 1;
      }
      std::ofstream csv(out / "result.csv", std::ios::binary | std::ios::out | mode);
      if (!started) csv << header << "\n";
      csv << row << "\n";
    }
    detail::Json j = detail::Json::object();
    j["program"] = core::program_name();
    j["ok"] = false;
    j["error"] = one_line(why);
    j["runs"] = detail::Json::array({detail::Json{{"run", 0}, {"ok", false}, {"status", status}}});
    if (provenance) {
      Provenance p = *provenance;
      p.finish();
      j["provenance"] = detail::provenance_json(p, false);
      detail::write_json_file(out / "result.json", j);
      for (const char* f : {"result.dat", "result.csv", "result.json"}) p.outputs.push_back((out / f).string());
      write_provenance(out, p);
    } else {
      detail::write_json_file(out / "result.json", j);
    }
  } catch (const std::exception&) {
    // the error itself is what the user needs to see; an unwritable folder adds nothing to it
  }
}

}  // namespace hdi::simulation
