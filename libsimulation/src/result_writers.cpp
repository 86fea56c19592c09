#include "hdi/simulation/result_writers.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>

#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/svg.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid_io.hpp"
#include "hdi/core/units.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/contact_loads.hpp"
#include "hdi/simulation/fly_job.hpp"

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
  return h;
}
// A CSV text field: quotes doubled.
std::string csv_text(const std::string& t) {
  std::string s = "\"";
  for (char ch : t) s += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return s + "\"";
}
// A JSON string: quotes, backslashes and control characters escaped.
std::string json_text(const std::string& raw) {
  const std::string t = text_as_utf8(raw);  // messages may quote run.dat's Latin-1 lines
  std::string s = "\"";
  for (char ch : t) {
    if (ch == '"' || ch == '\\') s += '\\', s += ch;
    else if (static_cast<unsigned char>(ch) < 0x20) s += fmt::format("\\u{:04x}", static_cast<int>(ch));
    else s += ch;
  }
  return s + "\"";
}
std::string json_poi(const FlyCaseResult& c) {
  std::string s;
  for (double h : c.poi_fh) s += fmt::format("{}{:.9g}", s.empty() ? "" : ", ", h);
  return s;
}
// The stiffness matrix in SI (rows force N, pitch torque N m, roll torque N m about the load point; columns per m
// toward the disk, per rad pitch, per rad roll), or null.
std::string json_stiffness(const FlyCaseResult& c) {
  if (!c.has_stiffness) return "null";
  std::string s = "{\"rows\": [\"force_N\", \"pitch_torque_Nm\", \"roll_torque_Nm\"], \"columns\": [\"per_m_toward_disk\", "
                  "\"per_rad_pitch\", \"per_rad_roll\"], \"values\": [";
  for (int i = 0; i < 3; ++i)
    s += fmt::format("{}[{:.9g}, {:.9g}, {:.9g}]", i ? ", " : "", stiffness_si(c, i, 0), stiffness_si(c, i, 1),
                     stiffness_si(c, i, 2));
  return s + "]}";
}
std::string row_label(const FlyCaseResult& c) {
  return fmt::format("{:>4} {:>12.5E} {:>10.4f} {:>9.1f} {:>10.1f}", c.index, c.radius, c.skew_deg, c.rpm, c.altitude);
}

// result.dat: one row per run, flushed; the tables (fly heights at the points of interest, contact loads,
// stiffness, warnings) after the last row.
class LegacyWriter final : public ResultWriter {
 public:
  explicit LegacyWriter(fs::path folder) : path_(std::move(folder) / "result.dat") {}
  std::string path() const override { return path_.string(); }
  void begin(const JobHeader& h) override {
    contact_on_ = h.contact_on;
    dat_.emplace(fmt::output_file(path()));
    auto& dat = *dat_;
    dat.print("{} {} solution; grid {} x {}{}; units as labelled\n", h.program,
              h.fly_height ? "fly-height (isolv = 1)" : "fixed-attitude (isolv = 0)", h.nx, h.ny,
              h.adaptive ? fmt::format(", adapted to each run ({} pass{})", h.adapt_passes, h.adapt_passes > 1 ? "es" : "")
                         : std::string());
    // With contact or intermolecular forces switched on, two columns (their forces in g) come before the status;
    // without, the layout is unchanged.
    dat.print("{:>4} {:>12} {:>10} {:>9} {:>10} {:>13} {:>13} {:>13} {:>11} {:>11} {:>11} {:>12} {:>12} {:>13} {:>13} "
              "{:>11} {:>11}{}  {}\n",
              "run", "radius(m)", "skew(deg)", "rpm", "alt(m)", "hm(m)", "pitch(rad)", "roll(rad)", "force(g)", "pos(g)",
              "neg(g)", "xc(m)", "yc(m)", "ptorque(uNm)", "rtorque(uNm)", "minFH(nm)", "pmax(atm)",
              contact_on_ ? fmt::format(" {:>11} {:>11}", "cforce(g)", "imf(g)") : std::string(), "status");
    dat.flush();
  }
  void add_run(const FlyCaseResult& c) override {
    auto& dat = *dat_;
    if (c.variant != last_variant_) {  // a sensitivity case starts: a line names it (the rows keep their layout)
      dat.print("sensitivity case: {}\n", c.variant);
      last_variant_ = c.variant;
    }
    dat.print("{} {:>13.5E} {:>13.5E} {:>13.5E} {:>11.5f} {:>11.5f} {:>11.5f} {:>12.5E} {:>12.5E} {:>13.5f} {:>13.5f} "
              "{:>11.4f} {:>11.5f}{}  {}\n",
              row_label(c), c.attitude.hm, c.attitude.pitch, c.attitude.roll, c.force / units::gram_force,
              c.force_pos / units::gram_force, c.force_neg / units::gram_force, c.xc, c.yc, c.pitch_torque / units::uNm,
              c.roll_torque / units::uNm, c.min_fh * 1e9, c.p_max / 101325.0,
              contact_on_ ? fmt::format(" {:>11.5f} {:>11.5f}", c.contact_force / units::gram_force,
                                        c.imf_force / units::gram_force)
                          : std::string(),
              c.status);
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
  // The tables after the rows: fly heights at the points of interest, contact loads, stiffness, warnings (at the
  // end of the job, or before the line that says where an interrupted job stopped).
  void write_trailer(const FlyJobResult& res) {
    auto& dat = *dat_;
    dat.print("fly heights at the points of interest (nm):\n");
    for (const auto& c : res.cases) {
      dat.print("{:>4}", c.index);
      for (double h : c.poi_fh) dat.print(" {:>10.4f}", h * 1e9);
      dat.print("\n");
    }
    if (contact_on_) {
      dat.print("contact and intermolecular loads (forces g, torques about the load point uN m, friction g, real "
                "contact area um^2, peak contact pressure atm):\n");
      dat.print("{:>4} {:>11} {:>13} {:>13} {:>11} {:>13} {:>13} {:>11} {:>11} {:>11} {:>11}\n", "run", "cforce(g)",
                "cptorque", "crtorque", "imf(g)", "imfptorque", "imfrtorque", "friction", "area(um2)", "cpmax(atm)",
                "total(g)");
      for (const auto& c : res.cases)
        dat.print("{:>4} {:>11.5f} {:>13.5f} {:>13.5f} {:>11.5f} {:>13.5f} {:>13.5f} {:>11.5f} {:>11.4f} {:>11.5f} "
                  "{:>11.5f}\n",
                  c.index, c.contact_force / units::gram_force, c.contact_pitch_torque / units::uNm,
                  c.contact_roll_torque / units::uNm, c.imf_force / units::gram_force, c.imf_pitch_torque / units::uNm,
                  c.imf_roll_torque / units::uNm, c.friction_force / units::gram_force, c.real_contact_area * 1e12,
                  c.contact_p_max / 101325.0, c.total_force() / units::gram_force);
    }
    for (const auto& c : res.cases)
      if (c.has_stiffness) {
        dat.print("stiffness of run {} about the load point (rows: load g, pitch torque uN m, roll torque uN m; columns: "
                  "per nm toward the disk, per urad pitch, per urad roll):\n", c.index);
        for (const auto& row : c.stiffness) dat.print("  {:>12.5f} {:>12.5f} {:>12.5f}\n", row[0], row[1], row[2]);
      }
    if (!res.warnings.empty()) {  // kept with the results, not only printed
      dat.print("warnings:\n");
      for (const auto& w : res.warnings) dat.print("  {}\n", w);
    }
  }
  fs::path path_;
  std::optional<fmt::ostream> dat_;
  bool contact_on_ = false;
  std::string last_variant_ = "base";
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
    csv.print("\n");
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
    auto f = fmt::output_file(path());
    f.print("{{\n  \"program\": \"{}\",\n  \"mode\": \"{}\",\n  \"grid\": [{}, {}],\n  \"adaptive\": {},\n"
            "{}  \"runs\": [\n",
            header_.program, header_.fly_height ? "fly height" : "fixed attitude", header_.nx, header_.ny,
            header_.adaptive ? "true" : "false",
            interrupted.empty() ? std::string() : fmt::format("  \"interrupted\": {},\n", json_text(interrupted)));
    for (std::size_t k = 0; k < res.cases.size(); ++k) {
      const auto& c = res.cases[k];
      f.print("    {{\"run\": {}, \"radius_m\": {:.9g}, \"skew_deg\": {:.9g}, \"rpm\": {:.9g}, \"altitude_m\": {:.9g}, "
              "\"hm_m\": {:.9g}, \"pitch_rad\": {:.9g}, \"roll_rad\": {:.9g}, \"force_N\": {:.9g}, \"force_pos_N\": "
              "{:.9g}, \"force_neg_N\": {:.9g}, \"xc_m\": {:.9g}, \"yc_m\": {:.9g}, \"pitch_torque_Nm\": {:.9g}, "
              "\"roll_torque_Nm\": {:.9g}, \"min_fh_m\": {:.9g}, \"min_x_m\": {:.9g}, \"min_y_m\": {:.9g}, "
              "\"contact_force_N\": {:.9g}, "
              "\"contact_pitch_torque_Nm\": {:.9g}, \"contact_roll_torque_Nm\": {:.9g}, \"imf_force_N\": {:.9g}, "
              "\"imf_pitch_torque_Nm\": {:.9g}, \"imf_roll_torque_Nm\": {:.9g}, \"friction_N\": {:.9g}, "
              "\"real_contact_area_m2\": {:.9g}, \"contact_p_max_Pa\": {:.9g}, \"total_force_N\": {:.9g}, "
              "\"drag_x_N\": {:.9g}, \"drag_y_N\": {:.9g}, \"shear_pitch_torque_Nm\": {:.9g}, "
              "\"shear_roll_torque_Nm\": {:.9g}, "
              "\"poi_fh_m\": [{}], \"stiffness\": {}, \"case\": {}, \"ok\": {}, \"status\": {}}}{}\n",
              c.index, c.radius, c.skew_deg, c.rpm, c.altitude, c.attitude.hm, c.attitude.pitch, c.attitude.roll,
              c.force, c.force_pos, c.force_neg, c.xc, c.yc, c.pitch_torque, c.roll_torque, c.min_fh, c.min_x, c.min_y,
              c.contact_force,
              c.contact_pitch_torque, c.contact_roll_torque, c.imf_force, c.imf_pitch_torque, c.imf_roll_torque,
              c.friction_force, c.real_contact_area, c.contact_p_max, c.total_force(), c.drag_x, c.drag_y,
              c.shear_pitch_torque, c.shear_roll_torque, json_poi(c), json_stiffness(c), json_text(c.variant),
              c.ok ? "true" : "false", json_text(c.status), k + 1 < res.cases.size() ? "," : "");
    }
    f.print("  ],\n  \"warnings\": [");
    for (std::size_t k = 0; k < res.warnings.size(); ++k) f.print("{}{}", k ? ", " : "", json_text(res.warnings[k]));
    f.print("]\n}}\n");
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

void write_failed_job(const fs::path& out, bool create_folder, const std::string& why, bool started) {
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
        dat << "hdisim 0.1.0 fly job stopped before its first run (input error); no run was solved\n"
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
    auto f = fmt::output_file((out / "result.json").string());
    f.print("{{\n  \"program\": \"hdisim 0.1.0\",\n  \"ok\": false,\n  \"error\": {},\n  \"runs\": [\n    {{\"run\": 0, "
            "\"ok\": false, \"status\": {}}}\n  ]\n}}\n",
            json_text(one_line(why)), json_text(status));
  } catch (const std::exception&) {
    // the error itself is what the user needs to see; an unwritable folder adds nothing to it
  }
}

namespace fields {

void write_grid_files(const fs::path& out, const SurfaceModel& surface, const core::Grid2D& grid, double length,
                      std::vector<std::string>& written) {
  core::write_grid_file((out / "x.dat").string(), grid.x, length);
  core::write_grid_file((out / "y.dat").string(), grid.y, length);
  core::write_matrix_file((out / "geom.dat").string(), sample_offset(surface, grid));
  for (const char* f : {"x.dat", "y.dat", "geom.dat"}) written.push_back((out / f).string());
}

void write_pressure_files(const fs::path& out, const SliderGeometry& g, const RunFields& r, bool save,
                          std::vector<std::string>& written) {
  const auto& grid = *r.grid;
  {
    PressureSvgOptions so;
    so.title = r.title;
    const auto name = (out / fmt::format("press{:02d}.svg", r.index)).string();
    auto f = fmt::output_file(name);
    f.print("{}", pressure_svg(g, grid, *r.pressure, so));
    f.close();
    written.push_back(name);
  }
  if (r.adapted) {
    for (int axis = 0; axis < 2; ++axis) {
      const auto name = (out / fmt::format("{}{:02d}.dat", axis == 0 ? "x" : "y", r.index)).string();
      core::write_grid_file(name, axis == 0 ? grid.x : grid.y, g.length);
      written.push_back(name);
    }
  }
  if (!save) return;
  core::Field2D field(grid.nx(), grid.ny());
  field.values() = *r.pressure;
  const auto name = (out / fmt::format("press{:02d}.dat", r.index)).string();
  core::write_matrix_file(name, field);
  written.push_back(name);
}

void write_contact_files(const fs::path& out, const RunFields& r, const ContactEvaluation* contact, bool asperity,
                         bool surface_forces, std::vector<std::string>& written) {
  const std::size_t nx = r.grid->nx(), ny = r.grid->ny();
  auto write = [&](const char* stem, const core::Field2D& f, double scale) {
    const auto name = (out / fmt::format("{}{:02d}.dat", stem, r.index)).string();
    core::write_matrix_file(name, f, scale);
    written.push_back(name);
  };
  // kgf/m^2 (the manual's kg/(m*m)), pressNN.dat's layout; zero when the model is off
  if (asperity && contact) write("cprss", contact->contact_pressure, 1.0 / units::kg_force);
  else write("cprss", core::Field2D(nx, ny), 1.0);
  if (surface_forces && contact) write("imf", contact->imf_pressure, 1.0 / units::kg_force);
  else write("imf", core::Field2D(nx, ny), 1.0);
}

void write_flow_files(const fs::path& out, const SliderGeometry& g, const RunFields& r, const ReynoldsProblem& problem,
                      double href, const GasParams& gas, double temperature, bool save, bool shear,
                      std::vector<std::string>& written) {
  const std::size_t nx = problem.grid.nx(), ny = problem.grid.ny();
  auto write = [&](const std::string& stem, const core::Field2D& f, double scale) {
    const auto name = (out / fmt::format("{}{:02d}.dat", stem, r.index)).string();
    core::write_matrix_file(name, f, scale);
    written.push_back(name);
  };
  const ReynoldsOperator op(problem);
  const FlowFields ff = flow_fields(op, *r.pressure, r.drag);
  const auto ex = problem.grid.x.dual_edges(), ey = problem.grid.y.dual_edges();
  if (save) {
    // Mass flow per unit width [kg/(m s)], the magnitude of the face fluxes averaged to each cell centre:
    // m' = pa^2 hm^3 / (12 mu L R T) J per unit normalized face length (reynolds.hpp's normalization).
    const double scale = gas.pressure * gas.pressure * href * href * href /
                         (12.0 * gas.viscosity * g.length * 287.05 * temperature);
    core::Field2D m(nx - 1, ny - 1);
    for (std::size_t j = 0; j + 1 < ny; ++j)
      for (std::size_t i = 0; i + 1 < nx; ++i) {
        const double qx = 0.5 * (ff.east_flow[i + (nx - 1) * j] / (ey[j + 1] - ey[j]) +
                                 ff.east_flow[i + (nx - 1) * (j + 1)] / (ey[j + 2] - ey[j + 1]));
        const double qy = 0.5 * (ff.north_flow[i + nx * j] / (ex[i + 1] - ex[i]) +
                                 ff.north_flow[i + 1 + nx * j] / (ex[i + 2] - ex[i + 1]));
        m(i, j) = std::hypot(qx, qy) * scale;
      }
    write("mflow", m, 1.0);
    // xm.dat / ym.dat hold the last run's cell centres (as x.dat / y.dat its nodes); a run on its own adapted grid
    // also gets xmNN.dat / ymNN.dat, like xNN.dat / yNN.dat.
    for (int axis = 0; axis < 2; ++axis) {
      // the interior control-volume boundaries are the midpoints between nodes (normalized: times the length)
      const auto& edges = axis == 0 ? ex : ey;
      std::vector<double> mid(edges.begin() + 1, edges.end() - 1);
      for (double& v : mid) v *= g.length;
      const core::Grid1D centres(mid);
      std::vector<std::string> names{(out / (axis == 0 ? "xm.dat" : "ym.dat")).string()};
      if (r.adapted) names.push_back((out / fmt::format("{}m{:02d}.dat", axis == 0 ? "x" : "y", r.index)).string());
      for (const auto& name : names) {
        core::write_grid_file(name, centres, g.length);
        if (std::find(written.begin(), written.end(), name) == written.end()) written.push_back(name);
      }
    }
  }
  if (shear) {
    // FlowFields gives the shear of the film at the slider with the opposite sign (reynolds.hpp); stress =
    // value pa hm / L.
    const double to_atm = -gas.pressure * href / g.length / 101325.0;
    auto field = [](std::size_t fx, std::size_t fy, const std::vector<double>& v) {
      core::Field2D f(fx, fy);
      f.values() = v;
      return f;
    };
    write("CShearX", field(nx - 1, ny, ff.couette_x), to_atm);
    write("PShearX", field(nx - 1, ny, ff.poiseuille_x), to_atm);
    write("CShearY", field(nx, ny - 1, ff.couette_y), to_atm);
    write("PShearY", field(nx, ny - 1, ff.poiseuille_y), to_atm);
  }
}

}  // namespace fields

}  // namespace hdi::simulation
