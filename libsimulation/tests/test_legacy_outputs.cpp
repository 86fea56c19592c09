// Our legacy output files against the reference solver's own (CML Quick4 4.032 on tfc3, bundled in
// data/tfc3_reference, gzip-compressed there to save space): the same layout, read by one parser written from the
// reference's result.dat, and the same quantities, signs and units, compared value by value on the reference's own
// grid (its x01.dat / y01.dat, read through run.dat's ioldg = 1) at its attitude (6.8717950 nm, 117.28074 urad,
// -2.1747707 urad). The two codes discretize differently (the reference samples the geometry at nodes and face
// lines, we integrate it exactly; its wall corners are rounded), so values are compared to tolerances that follow
// from that, measured in docs/validation.md.
#include <unistd.h>
#include <zlib.h>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "case_folder.hpp"
#include "hdi/simulation/fly_job.hpp"
#include "hdi/simulation/run_file.hpp"

namespace fs = std::filesystem;
using hdi::test::src;
using namespace hdi::simulation;

namespace {

std::string reference_dir() { return src("libsimulation/tests/data/tfc3_reference"); }

// A file's text; a .gz one decompressed.
std::string text_of(const fs::path& p) {
  std::string s;
  if (p.extension() == ".gz") {
    gzFile f = gzopen(p.string().c_str(), "rb");
    REQUIRE(f != nullptr);
    char buf[65536];
    for (int n; (n = gzread(f, buf, sizeof buf)) > 0;) s.append(buf, static_cast<std::size_t>(n));
    gzclose(f);
    return s;
  }
  std::ifstream in(p, std::ios::binary);
  REQUIRE(in.good());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
// The reference's file `name` (plain or .gz).
std::string reference_text(const std::string& dir, const std::string& name) {
  const fs::path plain = fs::path(reference_dir()) / dir / name;
  return text_of(fs::exists(plain) ? plain : fs::path(plain.string() + ".gz"));
}
std::vector<std::string> lines_of(const std::string& t) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] == '\n') out.push_back(t.substr(start, k - start)), start = k + 1;
  if (start < t.size()) out.push_back(t.substr(start));
  return out;
}

// ---- result.dat, read the way a script written for the reference's file reads it ----

struct Block {
  int radius_no = 0, rpm_no = 0, altitude_no = 0, sensitivity = 0;
  double error = 0, hm = 0, pitch = 0, roll = 0;                  // -, nm, urad, urad
  std::vector<std::pair<double, double>> poi;                    // mm
  std::vector<double> poi_fh;                                    // nm
  double min_fh = 0, min_x = 0, min_y = 0;                       // nm, mm
  double f_pos = 0, f_neg = 0, f_contact = 0, f_vdw = 0;         // g
  double shear_x = 0, shear_y = 0, z_moment = 0;                 // g, uN m
  double xc_pos = 0, xc_neg = 0, yc_pos = 0, yc_neg = 0;         // mm
  bool has_stiffness = false;
  double stiffness[3][3] = {};
};
struct ResultDat {
  std::vector<std::string> lines;
  std::vector<double> radii, skews, rpms, altitudes;  // mm, deg, rpm, m
  double length = 0, width = 0, thickness = 0, load = 0;
  std::vector<Block> blocks;
};

std::vector<double> numbers_after_colon(const std::string& line) {
  std::vector<double> v;
  std::istringstream in(line.substr(line.find(':') + 1));
  for (double x; in >> x;) v.push_back(x);
  return v;
}
double value_after(const std::string& line, const std::string& label) {
  INFO(line);
  REQUIRE(line.rfind(label, 0) == 0);
  return std::strtod(line.c_str() + label.size(), nullptr);  // Fortran's "-.691945E-02" included
}

// The reference's layout: a header (lines 3-16: the runs' radii, skews, rpms and altitudes, the slider and load),
// then per run a block starting with " RADIUS NO." whose lines follow at fixed offsets.
ResultDat parse_result_dat(const std::string& text) {
  ResultDat r;
  r.lines = lines_of(text);
  const auto& L = r.lines;
  REQUIRE(L.size() > 16);
  r.radii = numbers_after_colon(L[3]), r.skews = numbers_after_colon(L[4]);
  r.rpms = numbers_after_colon(L[6]), r.altitudes = numbers_after_colon(L[8]);
  r.length = value_after(L[10], "  LENGTH(MM)     :"), r.width = value_after(L[11], "  WIDTH(MM)      :");
  r.thickness = value_after(L[12], "  THICKNESS(MM)  :"), r.load = value_after(L[15], "  LOAD(G)        :");
  for (std::size_t k = 0; k < L.size(); ++k) {
    if (L[k].rfind(" RADIUS NO.", 0) != 0) continue;
    INFO("block at line " << k + 1);
    REQUIRE(k + 19 < L.size());
    Block b;
    REQUIRE(std::sscanf(L[k].c_str(), " RADIUS NO.%d RPM NO.%d ALTIT. NO.%d SENSI. NO.%d", &b.radius_no, &b.rpm_no,
                        &b.altitude_no, &b.sensitivity) == 4);
    CHECK(L[k + 1].empty());
    CHECK(L[k + 2] == "      ERROR       NOMINAL HM(NM)   PITCH(URAD)     ROLL(URAD)   ");
    REQUIRE(std::sscanf(L[k + 3].c_str(), "%lf %lf %lf %lf", &b.error, &b.hm, &b.pitch, &b.roll) == 4);
    CHECK(L[k + 4].empty());
    for (std::size_t p = 0; p + 15 <= L[k + 5].size(); p += 15) {
      double x = 0, y = 0;
      REQUIRE(std::sscanf(L[k + 5].c_str() + p, " H(%lf,%lf)", &x, &y) == 2);
      b.poi.emplace_back(x, y);
    }
    std::istringstream poi(L[k + 6]);
    for (double h; poi >> h;) b.poi_fh.push_back(h);
    CHECK(b.poi_fh.size() == b.poi.size());
    CHECK(L[k + 7].empty());
    REQUIRE(std::sscanf(L[k + 8].c_str(), " MIN. HEIGHT = %lf (NM) AT (%lf,%lf)", &b.min_fh, &b.min_x, &b.min_y) == 3);
    b.f_pos = value_after(L[k + 9], " POSITIVE FORCE(G):");
    b.f_neg = value_after(L[k + 10], " NEGATIVE FORCE(G):");
    b.f_contact = value_after(L[k + 11], " CONTACT  FORCE(G):");
    b.f_vdw = value_after(L[k + 12], " VAN DER WALLS FORCE(G):");
    b.shear_x = value_after(L[k + 13], " X-SHEAR  FORCE(G):");
    b.shear_y = value_after(L[k + 14], " Y-SHEAR  FORCE(G):");
    b.z_moment = value_after(L[k + 15], " Z-MOMENT (uN-M):");
    b.xc_pos = value_after(L[k + 16], " X-CENTER OF POSITIVE FORCE(mm):");
    b.xc_neg = value_after(L[k + 17], " X-CENTER OF NEGATIVE FORCE(mm):");
    b.yc_pos = value_after(L[k + 18], " Y-CENTER OF POSITIVE FORCE(mm):");
    b.yc_neg = value_after(L[k + 19], " Y-CENTER OF NEGATIVE FORCE(mm):");
    if (k + 21 < L.size() && L[k + 20].empty() && L[k + 21] == " STIFFNESS MATRIX") {
      REQUIRE(k + 25 < L.size());
      b.has_stiffness = true;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) b.stiffness[i][j] = std::strtod(L[k + 22 + i].substr(15 + 15 * j, 15).c_str(), nullptr);
      CHECK(L[k + 25] == "                    HEIGHT(NM)    PITCH(uRAD)     ROLL(uRAD)");
    }
    r.blocks.push_back(b);
  }
  return r;
}

// ---- our job on the reference's cases ----

fs::path unique_dir(const std::string& name) {
  auto dir = fs::temp_directory_path() / fmt::format("hdisim_legacy_{}_{}", name, ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// tfc3 as the reference ran it (single/run.dat: output_shear = 1), at its solved attitude on its adapted grid; run
// once for all the tests here (0.3 s).
fs::path single_case_at_reference_attitude() {
  struct Done {  // removed when the tests end
    fs::path dir;
    ~Done() {
      std::error_code ec;
      if (!dir.empty()) fs::remove_all(dir, ec);
    }
  };
  static Done done;
  if (!done.dir.empty()) return done.dir;
  const auto dir = unique_dir("single");
  fs::copy_file(src("examples/tfc3/rail.dat"), dir / "rail.dat");
  for (const char* f : {"x01.dat", "y01.dat"}) {
    std::ofstream out(dir / (f[0] == 'x' ? "x.dat" : "y.dat"), std::ios::binary);
    out << reference_text("single", f);
  }
  auto run = read_run_file(reference_dir() + "/single/run.dat");
  run.ioldg = 1, run.iadpt = 0;  // the grid of x.dat / y.dat as it is
  write_run_file((dir / "run.dat").string(), run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  opt.force_fixed_attitude = true;
  opt.override_attitude = true;
  opt.attitude = {6.8717950e-9, 117.28074e-6, -2.1747707e-6};  // reference-output/README.md
  const auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  REQUIRE(res.cases[0].ok);
  done.dir = dir;
  return dir;
}

// ---- matrices ----

struct Matrix {
  std::vector<std::string> lines;
  std::vector<std::vector<double>> rows;
};
Matrix matrix_of(const std::string& text) {
  Matrix m;
  m.lines = lines_of(text);
  for (const auto& l : m.lines) {
    std::vector<double> row;
    std::istringstream in(l);
    for (double v; in >> v;) row.push_back(v);
    m.rows.push_back(std::move(row));
  }
  return m;
}
// Every line a run of E23.15 fields: "  0.176470588235294E-02" or " -0.293278930068333E-03".
bool all_e23_15(const std::vector<std::string>& lines) {
  for (const auto& l : lines) {
    if (l.size() % 23 != 0) return false;
    for (std::size_t p = 0; p < l.size(); p += 23) {
      const std::string f = l.substr(p, 23);
      const bool ok = f[0] == ' ' && (f[1] == ' ' || f[1] == '-') && f.compare(2, 2, "0.") == 0 && f[19] == 'E' &&
                      (f[20] == '+' || f[20] == '-') &&
                      std::all_of(f.begin() + 4, f.begin() + 19, [](char c) { return c >= '0' && c <= '9'; });
      if (!ok) return false;
    }
  }
  return true;
}
// |ours - reference| over the largest |reference| value, sorted (quantiles are read off it).
std::vector<double> scaled_differences(const Matrix& ref, const Matrix& ours) {
  double top = 0;
  for (const auto& r : ref.rows)
    for (double v : r) top = std::max(top, std::abs(v));
  std::vector<double> d;
  for (std::size_t j = 0; j < ref.rows.size(); ++j)
    for (std::size_t i = 0; i < ref.rows[j].size(); ++i)
      d.push_back(top > 0 ? std::abs(ours.rows[j][i] - ref.rows[j][i]) / top : std::abs(ours.rows[j][i]));
  std::sort(d.begin(), d.end());
  return d;
}
double quantile(const std::vector<double>& sorted, double q) {
  return sorted[static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1))];
}
// The same layout: as many lines, as many values on each, each in E23.15.
void check_same_layout(const Matrix& ref, const Matrix& ours) {
  REQUIRE(ours.rows.size() == ref.rows.size());
  for (std::size_t j = 0; j < ref.rows.size(); ++j) REQUIRE(ours.rows[j].size() == ref.rows[j].size());
  CHECK(all_e23_15(ref.lines));
  CHECK(all_e23_15(ours.lines));
}

}  // namespace

TEST_CASE("one parser reads the reference's result.dat and ours for tfc3 as shipped into the same fields",
          "[simulation][legacy][fly]") {
  const auto ref = parse_result_dat(reference_text("single", "result.dat"));
  const auto dir = single_case_at_reference_attitude();
  const auto ours = parse_result_dat(text_of(dir / "result.dat"));
  // the header: the same lines (the first two name the program: ours names the models instead of where to report
  // bugs), the same fields
  REQUIRE(ours.lines.size() > 28);
  for (std::size_t k = 2; k < 28; ++k) CHECK(ours.lines[k] == ref.lines[k]);
  CHECK(ours.lines[1].find("drag = reference") != std::string::npos);
  CHECK(ref.radii == std::vector<double>{27.0});
  CHECK(ours.radii == ref.radii);
  CHECK(ours.skews == ref.skews);
  CHECK(ours.rpms == ref.rpms);
  CHECK(ours.length == ref.length);
  CHECK(ours.load == ref.load);
  REQUIRE(ref.blocks.size() == 1);
  REQUIRE(ours.blocks.size() == 1);
  const auto& r = ref.blocks[0];
  const auto& o = ours.blocks[0];
  // the values the reference printed (its README) were read where they are
  CHECK(r.hm == 6.8717950);
  CHECK(r.pitch == 117.28074);
  CHECK(r.stiffness[0][0] == 0.403746);
  // the block's lines have the reference's widths, line by line (the same number formats)
  const auto at = [](const ResultDat& d) {
    return std::find_if(d.lines.begin(), d.lines.end(), [](auto& l) { return l.rfind(" RADIUS NO.", 0) == 0; }) -
           d.lines.begin();
  };
  const auto rk = static_cast<std::size_t>(at(ref)), ok = static_cast<std::size_t>(at(ours));
  for (std::size_t k = 0; k < 26; ++k) {
    INFO("block line " << k + 1 << ": ours '" << ours.lines[ok + k] << "', the reference's '" << ref.lines[rk + k]
                       << "'");
    CHECK(ours.lines[ok + k].size() == ref.lines[rk + k].size());
  }
  CHECK(o.radius_no == 1);
  CHECK(o.sensitivity == 0);
  // the same attitude (given), to its 8 printed digits; a fixed-attitude run balances nothing: ERROR 0
  CHECK(o.hm == r.hm);
  CHECK(o.pitch == r.pitch);
  CHECK(o.roll == r.roll);
  CHECK(o.error == 0.0);
  CHECK(o.poi == r.poi);
  // the points of interest lie on flat rail, where both codes have the same geometry: equal to the printed digits
  // (G12.6: 1e-5 nm at 2.8 nm, 1e-4 nm at 34 nm)
  for (std::size_t p = 0; p < r.poi_fh.size(); ++p) CHECK(o.poi_fh[p] == Approx(r.poi_fh[p]).margin(1.5e-4));
  // the minimum: ours is the exact one over the slider, the reference's the smallest at its nodes (0.6 % above
  // ours here, measured), at the same node
  CHECK(o.min_fh <= r.min_fh);
  CHECK(o.min_fh == Approx(r.min_fh).epsilon(0.01));
  CHECK(o.min_x == r.min_x);
  CHECK(o.min_y == r.min_y);
  // forces at the same attitude: the two discretizations differ by 0.26 % in the positive and 0.91 % in the
  // suction force (measured, with the reference's wall rules)
  CHECK(o.f_pos == Approx(r.f_pos).epsilon(0.01));
  CHECK(o.f_neg == Approx(r.f_neg).epsilon(0.02));
  CHECK(o.f_contact == 0.0);
  CHECK(o.f_vdw == 0.0);
  // the film's viscous force and its yaw moment, by the reference's Couette formula: 0.05 % (x), 0.03 % (y) and
  // 0.14 % apart (measured), the pressure gradient's part differing between the discretizations
  CHECK(o.shear_x == Approx(r.shear_x).epsilon(0.005));
  CHECK(o.shear_y == Approx(r.shear_y).epsilon(0.005));
  CHECK(o.z_moment == Approx(r.z_moment).epsilon(0.005));
  // force centres within 0.3 % of the slider length (measured: 0.0012 mm at most of 0.85 mm)
  CHECK(o.xc_pos == Approx(r.xc_pos).margin(0.0025));
  CHECK(o.xc_neg == Approx(r.xc_neg).margin(0.0025));
  CHECK(o.yc_pos == Approx(r.yc_pos).margin(0.0025));
  CHECK(o.yc_neg == Approx(r.yc_neg).margin(0.0025));
  // the stiffness: both by differences of the loads, on different discretizations and steps (the load at the same
  // attitude differs by 3.7 %, 0.771 g against 0.8 g, the small difference of the positive and suction parts): its
  // entries agree in sign and to 13.8 % (measured; the roll torque per nm); 15 % allows for that
  REQUIRE(o.has_stiffness);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      INFO("stiffness row " << i + 1 << " column " << j + 1);
      CHECK(std::signbit(o.stiffness[i][j]) == std::signbit(r.stiffness[i][j]));
      CHECK(o.stiffness[i][j] == Approx(r.stiffness[i][j]).epsilon(0.15));
    }
}

TEST_CASE("one parser reads the reference's multi-run result.dat and ours for the same case into the same blocks",
          "[simulation][legacy][fly]") {
  // two radii, a crown and a load sensitivity: ten runs; the stiffness only for the base case's
  const auto ref = parse_result_dat(reference_text("multi", "result.dat"));
  const auto dir = unique_dir("multi");
  fs::copy_file(src("examples/tfc3/rail.dat"), dir / "rail.dat");
  auto run = read_run_file(reference_dir() + "/multi/run.dat");
  run.nx = run.ny = 33, run.iadpt = 0;  // the layout does not depend on the grid; a coarse one is fast
  write_run_file((dir / "run.dat").string(), run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  opt.force_fixed_attitude = true;
  const auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 10);
  const auto ours = parse_result_dat(text_of(dir / "result.dat"));
  for (std::size_t k = 2; k < 28; ++k) CHECK(ours.lines[k] == ref.lines[k]);
  CHECK(ours.radii == std::vector<double>{20.0, 27.0});
  CHECK(ours.skews == ref.skews);
  REQUIRE(ref.blocks.size() == 10);
  REQUIRE(ours.blocks.size() == 10);
  auto keys = [](const ResultDat& d) {
    std::vector<std::pair<int, int>> k;
    for (const auto& b : d.blocks) k.emplace_back(b.sensitivity, b.radius_no);
    return k;
  };
  // the same blocks, in the same order: base, crown -, crown +, load -, load +, each over both radii
  CHECK(keys(ours) == keys(ref));
  for (std::size_t k = 0; k < 10; ++k) {
    CHECK(ref.blocks[k].has_stiffness == (ref.blocks[k].sensitivity == 0));
    CHECK(ours.blocks[k].has_stiffness == ref.blocks[k].has_stiffness);
    CHECK(ours.blocks[k].poi.size() == ref.blocks[k].poi.size());
  }
  fs::remove_all(dir);
}

TEST_CASE("every legacy field file matches the reference's in layout and, within the discretizations' difference, "
          "in value on tfc3 at its attitude on its grid",
          "[simulation][legacy][fly]") {
  const auto dir = single_case_at_reference_attitude();
  auto ours = [&](const std::string& name) { return matrix_of(text_of(dir / name)); };
  auto ref = [&](const std::string& name) { return matrix_of(reference_text("single", name)); };
  SECTION("the grids: the reference's own, written back digit for digit") {
    for (const char* f : {"x.dat", "y.dat", "x01.dat", "y01.dat", "xx01.dat", "yy01.dat"}) {
      INFO(f);
      CHECK(text_of(dir / f) == reference_text("single", f));
    }
    // the cell corners: midpoints of the nodes, to the last of the 15 digits
    for (const char* f : {"xm.dat", "ym.dat", "xm01.dat", "ym01.dat"}) {
      INFO(f);
      const auto r = ref(f), o = ours(f);
      check_same_layout(r, o);
      CHECK(quantile(scaled_differences(r, o), 1.0) < 2e-15);
    }
  }
  SECTION("geom.dat: the same surface height at the nodes except beside walls") {
    const auto r = ref("geom.dat"), o = ours("geom.dat");
    check_same_layout(r, o);
    const auto d = scaled_differences(r, o);
    // 99.76 % of the nodes agree to 1e-6 of the largest value (2e-12 m; measured), the rest lie beside walls
    CHECK(quantile(d, 0.99) < 1e-6);
  }
  SECTION("press01.dat: the same (p - pa) / pa within a few percent of the peak on most nodes") {
    const auto r = ref("press01.dat"), o = ours("press01.dat");
    check_same_layout(r, o);
    const auto d = scaled_differences(r, o);
    // measured: median 9.6e-6, 90 % 2.3e-4, 95 % 6.1e-4, 99 % 2.1e-3, largest 2.5e-2 (at the peak on the trailing
    // pad, where the pressure gradient is steepest and the discretizations differ most)
    CHECK(quantile(d, 0.9) < 1e-3);
    CHECK(quantile(d, 0.95) < 2e-3);
    CHECK(quantile(d, 0.99) < 5e-3);
    CHECK(quantile(d, 1.0) < 5e-2);
  }
  SECTION("FHSpacingGrid01.dat: the same nodes and, except beside walls, the same spacing") {
    const auto rl = lines_of(reference_text("single", "FHSpacingGrid01.dat"));
    const auto ol = lines_of(text_of(dir / "FHSpacingGrid01.dat"));
    REQUIRE(ol.size() == rl.size());
    std::size_t apart = 0, widths = 0, nodes = 0;
    for (std::size_t k = 0; k < rl.size(); ++k) {
      // three G18.12 fields, not always separated by a blank: read by column
      if (ol[k].size() != 54 || rl[k].size() != 54) {
        ++widths;
        continue;
      }
      if (ol[k].substr(0, 36) != rl[k].substr(0, 36)) ++nodes;  // x / L and y [m]: the same text
      if (std::abs(std::stod(ol[k].substr(36)) - std::stod(rl[k].substr(36))) > 1e-5) ++apart;  // nm
    }
    CHECK(widths == 0);
    CHECK(nodes == 0);
    // 0.24 % of the nodes differ by more than 1e-5 nm (measured), all beside walls (geom.dat's nodes)
    CHECK(static_cast<double>(apart) < 0.005 * static_cast<double>(rl.size()));
  }
  SECTION("cprss01.dat and imf01.dat: no contact or intermolecular model, zero in both") {
    for (const char* f : {"cprss01.dat", "imf01.dat"}) {
      INFO(f);
      const auto r = ref(f), o = ours(f);
      check_same_layout(r, o);
      CHECK(quantile(scaled_differences(r, o), 1.0) == 0.0);
    }
  }
  SECTION("mflow01.dat: the same stream function of the mass flow within 2 % of its largest value") {
    const auto r = ref("mflow01.dat"), o = ours("mflow01.dat");
    check_same_layout(r, o);
    // measured: median 4.7e-3, largest 1.1e-2 of the largest value: psi sums the flow from the corner along the
    // leading edge and the side, and our unit's constant is fitted to 1 % (docs/formats.md)
    CHECK(quantile(scaled_differences(r, o), 1.0) < 0.02);
  }
  SECTION("the shear files: the same Couette and Poiseuille stress") {
    for (const char* f : {"CShearX01.dat", "CShearY01.dat"}) {
      INFO(f);
      const auto r = ref(f), o = ours(f);
      check_same_layout(r, o);
      const auto d = scaled_differences(r, o);
      // measured: 95 % within 2.5e-4 / 3.7e-4 of the largest value, 99 % within 4.6e-4 / 9.5e-4 (beside walls)
      CHECK(quantile(d, 0.95) < 1e-3);
      CHECK(quantile(d, 0.99) < 3e-3);
    }
    for (const char* f : {"PShearX01.dat", "PShearY01.dat"}) {
      INFO(f);
      const auto r = ref(f), o = ours(f);
      check_same_layout(r, o);
      const auto d = scaled_differences(r, o);
      // the pressure gradient's part follows press01.dat's differences: 90 % within 7.3e-4 / 7.6e-4, 99 % within
      // 6.9e-3 / 7.7e-3
      CHECK(quantile(d, 0.9) < 2e-3);
      CHECK(quantile(d, 0.99) < 2e-2);
    }
  }
}
