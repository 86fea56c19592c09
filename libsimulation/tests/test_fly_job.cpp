#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <nlohmann/json.hpp>

#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid_io.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/fly_job.hpp"

#include "case_folder.hpp"

using namespace hdi::simulation;
namespace fs = std::filesystem;

namespace {
using hdi::test::src;
fs::path tfc3_case(const std::string& name, int n = 97) { return hdi::test::tfc3_case(name, n); }
}  // namespace

TEST_CASE("fixed-attitude fly reproduces the reference fly heights at the points of interest", "[simulation][fly]") {
  auto dir = tfc3_case("poi");
  FlyJobOptions opt;
  opt.folder = dir.string();
  opt.force_fixed_attitude = true;
  opt.override_attitude = true;
  opt.attitude = {6.8718e-9, 117.281e-6, -2.175e-6};  // the reference's solved attitude (../shared/cases/tfc3)
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  const auto& c = res.cases[0];
  REQUIRE(c.ok);
  // reference FH at the four points: 2.839, 3.347, 3.872, 33.993 nm (quoted to 1 pm)
  const double ref[4] = {2.839, 3.347, 3.872, 33.993};
  REQUIRE(c.poi_fh.size() == 4);
  for (int i = 0; i < 4; ++i) CHECK(c.poi_fh[static_cast<std::size_t>(i)] * 1e9 == Approx(ref[i]).margin(1.5e-3));
  CHECK(c.force_pos > 0);
  CHECK(c.force_neg < 0);
  for (auto name : {"result.dat", "result.csv", "result.json", "x.dat", "y.dat", "geom.dat", "press01.dat"})
    CHECK(fs::exists(dir / name));
}

TEST_CASE("a run whose attitude puts the slider into the disk is a failed row and not a crash", "[simulation][fly]") {
  auto dir = tfc3_case("touch", 33);
  FlyJobOptions opt;
  opt.folder = dir.string();
  opt.force_fixed_attitude = true;
  opt.override_attitude = true;
  opt.attitude = {-50e-9, 0.0, 0.0};
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  CHECK_FALSE(res.cases[0].ok);
  CHECK(res.cases[0].status.find("touches the disk") != std::string::npos);
  std::ifstream in(dir / "result.dat");
  std::stringstream s;
  s << in.rdbuf();
  CHECK(s.str().find("failed") != std::string::npos);
}

TEST_CASE("a missing case ends with a clear error", "[simulation][fly][errors]") {
  FlyJobOptions opt;
  opt.folder = hdi::test::temp_path("no_such_case").string();
  try {
    run_fly_job(opt);
    FAIL("expected an InputError");
  } catch (const hdi::InputError& e) {
    CHECK(std::string(e.what()).find("run.dat") != std::string::npos);
  }
}

TEST_CASE("a run.dat given instead of the folder's keeps the folder's rail.dat", "[simulation][fly][runpath]") {
  // The case folder holds rail.dat; the run.dat given instead of its own lies in a folder without one.
  auto dir = tfc3_case("run_elsewhere", 33);
  const fs::path other = dir / "other";
  fs::create_directories(other);
  fs::rename(dir / "run.dat", other / "run.dat");
  REQUIRE_FALSE(fs::exists(other / "rail.dat"));
  FlyJobOptions opt;
  opt.folder = dir.string();
  opt.run_path = (other / "run.dat").string();
  opt.force_fixed_attitude = true;
  auto res = run_fly_job(opt);  // read other/rail.dat before (an InputError: no such file)
  REQUIRE(res.cases.size() == 1);
  CHECK(res.cases[0].ok);
  CHECK(fs::exists(dir / "result.dat"));  // outputs go to the folder, as without --run
}

TEST_CASE("a fly-height run without a load, and grid ratios so extreme that nodes coincide, name run.dat and the field",
          "[simulation][fly][errors]") {
  auto run = hdi::simulation::read_run_file(hdi::test::src("examples/tfc3/run.dat"));
  run.nx = run.ny = 33;
  // `label`: the start of the label line in the written run.dat; the error must name the value line after it
  auto expect = [](const hdi::simulation::RunFile& r, const std::string& name, const std::string& field,
                   const std::string& fragment, const std::string& label) {
    const auto dir = hdi::test::case_folder("test_" + name, r);
    int value_line = 0;
    {
      std::ifstream in(dir / "run.dat");
      int k = 0;
      for (std::string l; std::getline(in, l);)
        if (++k, l.rfind(label, 0) == 0) value_line = k + 1;
    }
    REQUIRE(value_line > 0);
    FlyJobOptions opt;
    opt.folder = dir.string();
    try {
      run_fly_job(opt);
      FAIL("expected an InputError");
    } catch (const hdi::InputError& e) {
      INFO(e.what());
      CHECK(e.file() == (dir / "run.dat").string());
      CHECK(e.field() == field);
      CHECK(e.line() == value_line);
      CHECK(std::string(e.what()).find(fragment) != std::string::npos);
    }
  };
  auto unloaded = run;
  unloaded.f0 = 0;  // the reader allows it (isolv 0 and 2 need no load); the fly-height job does not
  expect(unloaded, "no_load", "f0", "a fly-height run (isolv = 1) needs a load > 0 kg", "f0(kg)");
  auto extreme = run;
  extreme.nsx = 2, extreme.xnt = {0.4e-3}, extreme.nxt = {17}, extreme.dxr = {1e300, 1.0};
  expect(extreme, "extreme_ratio", "xnt/nxt/dxr", "", "dxr(i)");
  auto off_slider = run;
  off_slider.xf0 = 0.9e-3;  // beyond the 0.85 mm slider
  expect(off_slider, "off_slider", "xf0", "expected a load point on the slider", "f0(kg)");
}

TEST_CASE("the fly job's own checks of a TOML case name the key and its line", "[simulation][fly][errors][case]") {
  auto run = hdi::simulation::read_run_file(hdi::test::src("examples/tfc3/run.dat"));
  run.nx = run.ny = 33;
  run.f0 = 0;
  const auto dir = hdi::test::case_folder("test_toml_no_load", run);
  hdi::simulation::write_case_toml((dir / "case.toml").string(), run);
  int key_line = 0;
  {
    std::ifstream in(dir / "case.toml");
    bool in_load = false;
    int k = 0;
    for (std::string l; std::getline(in, l);) {
      ++k;
      if (l.rfind("[", 0) == 0) in_load = l.rfind("[load]", 0) == 0;
      if (in_load && l.rfind("load = ", 0) == 0) key_line = k;
    }
  }
  REQUIRE(key_line > 0);
  FlyJobOptions opt;
  opt.folder = (dir / "case.toml").string();
  try {
    run_fly_job(opt);
    FAIL("expected an InputError");
  } catch (const hdi::InputError& e) {
    INFO(e.what());
    CHECK(e.field() == "load.load");
    CHECK(e.line() == key_line);
  }
}

TEST_CASE("isolv = 2 (geometry only) writes the grid, geom.dat and the spacings, and solves nothing",
          "[simulation][fly]") {
  auto dir = tfc3_case("isolv", 33);
  auto run = read_run_file((dir / "run.dat").string());
  run.isolv = 2;
  run.hm = 6.8718e-9, run.pitch = 117.281e-6, run.roll = -2.175e-6;  // the reference's 193^2 attitude
  write_run_file((dir / "run.dat").string(), run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  const auto res = run_fly_job(opt);
  CHECK(res.cases.empty());
  for (const char* f : {"x.dat", "y.dat", "geom.dat", "rails.svg", "result.dat"}) CHECK(fs::exists(dir / f));
  CHECK_FALSE(fs::exists(dir / "press01.svg"));
  const auto gx = hdi::core::read_grid_file((dir / "x.dat").string(), 0.85e-3);
  CHECK(gx.size() == 33);
  std::ifstream in(dir / "result.dat");
  std::stringstream s;
  s << in.rdbuf();
  CHECK(s.str().find("geometry only") != std::string::npos);
  // the reference's fly heights at the points of interest at that attitude (tfc3 README): 2.839 3.347 3.872 33.993
  const std::string text = s.str();
  std::istringstream poi(text.substr(text.find("(nm):") + 5));
  for (double ref : {2.839, 3.347, 3.872, 33.993}) {
    double v = 0;
    REQUIRE(poi >> v);
    CHECK(v == Approx(ref).margin(0.0015));
  }
}

TEST_CASE("isymm = 1 mirrors the first half of the y series across the centre line", "[simulation][fly][grid]") {
  auto dir = tfc3_case("isymm", 33);
  auto run = read_run_file((dir / "run.dat").string());
  run.isolv = 2, run.iadpt = 0, run.isymm = 1;
  // the half width 0.35 mm in two sections: 0-0.1 mm fine (nodes 1-9, ratio 1), 0.1-0.35 mm coarser (9-17, ratio 1.2)
  run.ny = 33, run.nsy = 2, run.ynt = {0.1e-3}, run.nyt = {9}, run.dyr = {1.0, 1.2};
  write_run_file((dir / "run.dat").string(), run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  run_fly_job(opt);
  const auto gy = hdi::core::read_grid_file((dir / "y.dat").string(), 0.85e-3);
  REQUIRE(gy.size() == 33);
  CHECK(gy[16] == Approx(0.35e-3).epsilon(0).margin(1e-12));                 // node (ny + 1) / 2 on the centre line
  CHECK(gy[8] == Approx(0.1e-3).epsilon(0).margin(1e-12));                   // the control point at its index
  CHECK(gy[24] == Approx(0.7e-3 - 0.1e-3).epsilon(0).margin(1e-12));         // and its mirror image
  CHECK(gy.spacing(0) == Approx(0.1e-3 / 8).epsilon(1e-9));       // uniform first section
  CHECK(gy.spacing(15) / gy.spacing(14) == Approx(1.2).epsilon(1e-9));  // the series grows toward the centre
  for (std::size_t j = 0; j < 33; ++j) CHECK(gy[j] + gy[32 - j] == Approx(0.7e-3).epsilon(0).margin(1e-12));

  run.ny = 32;  // no centre node to mirror about
  write_run_file((dir / "run.dat").string(), run);
  try {
    run_fly_job(opt);
    FAIL("expected an InputError");
  } catch (const hdi::InputError& e) {
    const std::string m = e.what();
    CHECK(m.find("run.dat") != std::string::npos);
    CHECK(m.find("ny") != std::string::npos);
    CHECK(m.find("odd") != std::string::npos);
  }
}

TEST_CASE("a fly-height run balances the load and the pitch torque of run.dat", "[simulation][fly]") {
  auto dir = tfc3_case("height", 65);
  FlyJobOptions opt;
  opt.folder = dir.string();
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  const auto& c = res.cases[0];
  INFO(c.status);
  REQUIRE(c.ok);
  CHECK(c.solved_attitude);
  // run.dat: f0 0.8 g, xfs 0.32 uN m, emax 1e-4 (normalized by F and F L)
  CHECK(c.force / 9.81e-3 == Approx(0.8).epsilon(1.5e-4));  // run.dat: f0 in kg at the reference's g = 9.81
  // the pressure's torque plus the air drag's (the load point on the slider's back) balance xfs
  CHECK(c.pitch_torque + c.shear_pitch_torque == Approx(0.32e-6).margin(1.5e-4 * 0.8 * 9.80665e-3 * 0.85e-3));
  CHECK(std::abs(c.roll_torque + c.shear_roll_torque) <= 1.5e-4 * 0.8 * 9.80665e-3 * 0.85e-3);
  // the drag points along the disk motion: skew 5.5 deg sends the air from the outer leading edge toward the inner
  // trailing edge, so +x with a small -y part (tan 5.5 deg = 0.096, the velocity varying a little over the slider)
  CHECK(c.drag_x > 0);
  CHECK(c.drag_y < 0);
  CHECK(-c.drag_y / c.drag_x == Approx(std::tan(5.5 * 3.14159265358979 / 180)).epsilon(0.3));
  CHECK(c.has_stiffness);
  for (int i = 0; i < 3; ++i) CHECK(c.stiffness[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)] > 0);
}

TEST_CASE("run.dat's akmax is the Reynolds residual to reach; an unusable one is warned about; --tolerance wins",
          "[simulation][fly]") {
  auto run = read_run_file(hdi::test::src("examples/tfc3/run.dat"));
  run.nx = run.ny = 65;
  run.isolv = 0, run.iadpt = 0;
  run.hm = 6.8718e-9, run.pitch = 117.281e-6, run.roll = -2.175e-6;
  auto solve = [&](double akmax, bool from_run) {
    run.akmax = akmax;
    FlyJobOptions opt;
    opt.folder = hdi::test::case_folder("akmax", run).string();
    opt.tolerance_from_run = from_run;
    return run_fly_job(opt);
  };
  const auto loose = solve(1e-4, true), tight = solve(1e-10, true), odd = solve(0.5, true), cli = solve(1e-4, false);
  REQUIRE(loose.cases.at(0).ok);
  REQUIRE(tight.cases.at(0).ok);
  CHECK(loose.cases[0].residual <= 1e-4);
  CHECK(loose.cases[0].residual > 1e-10);
  CHECK(tight.cases[0].residual <= 1e-10);
  CHECK(loose.cases[0].iterations < tight.cases[0].iterations);
  // 0.5 is not a residual: the default 1e-8 is used, and said
  REQUIRE(odd.cases.at(0).ok);
  CHECK(odd.cases[0].residual <= 1e-8);
  bool warned = false;
  for (const auto& w : odd.warnings) warned = warned || w.find("akmax = 0.5") != std::string::npos;
  CHECK(warned);
  // the job's own tolerance (hdi fly --tolerance) instead of the file's
  CHECK(cli.cases.at(0).residual <= 1e-8);
}

TEST_CASE("a fly-height search that starts with the slider in the disk is lifted clear, said, and converges",
          "[simulation][fly]") {
  auto dir = tfc3_case("liftoff", 65);
  FlyJobOptions opt;
  opt.folder = dir.string();
  opt.override_attitude = true;
  opt.attitude = {2e-9, 50e-6, 10e-6};  // the trailing pad 4.4 nm into the disk
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  const auto& c = res.cases[0];
  INFO(c.status);
  REQUIRE(c.ok);
  CHECK(c.min_fh > 0);
  CHECK(c.force / 9.81e-3 == Approx(0.8).epsilon(1.5e-4));  // run.dat: f0 in kg at the reference's g = 9.81
  bool warned = false;
  for (const auto& w : res.warnings) warned = warned || w.find("initial attitude touches the disk") != std::string::npos;
  CHECK(warned);
  // the same case from run.dat's own start finds the same attitude (load error 1e-4: spacing within ~1e-3 nm)
  FlyJobOptions plain;
  plain.folder = dir.string();
  const auto ref = run_fly_job(plain);
  REQUIRE(ref.cases.at(0).ok);
  CHECK(c.attitude.hm == Approx(ref.cases[0].attitude.hm).epsilon(2e-3));
  CHECK(c.attitude.pitch == Approx(ref.cases[0].attitude.pitch).epsilon(2e-3));
}

namespace {
std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
// The fields of a CSV line (quoted fields may hold commas; "" is a quote).
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char ch = line[k];
    if (quoted && ch == '"' && k + 1 < line.size() && line[k + 1] == '"') out.back() += '"', ++k;
    else if (ch == '"') quoted = !quoted;
    else if (ch == ',' && !quoted) out.emplace_back();
    else out.back() += ch;
  }
  return out;
}
// tfc3 on a 49^2 uniform grid at a fixed attitude near its converged one, with further changes to run.dat.
template <class Edit>
fs::path fixed_tfc3_case(const std::string& name, Edit edit) {
  auto dir = tfc3_case(name, 49);
  auto run = read_run_file((dir / "run.dat").string());
  run.isolv = 0, run.iadpt = 0;
  run.hm = 7e-9, run.pitch = 122e-6, run.roll = -5.8e-6;
  edit(run);
  write_run_file((dir / "run.dat").string(), run);
  return dir;
}
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}
}  // namespace

TEST_CASE("a case that cannot be read leaves a result.dat row marked failed in place of an earlier job's",
          "[simulation][fly][errors]") {
  auto dir = tfc3_case("unreadable", 33);
  {
    auto run = read_run_file((dir / "run.dat").string());
    run.isolv = 0, run.iadpt = 0;
    write_run_file((dir / "run.dat").string(), run);
  }
  FlyJobOptions opt;
  opt.folder = dir.string();
  REQUIRE(run_fly_job(opt).cases.at(0).ok);
  REQUIRE(read_text(dir / "result.dat").find("converged") != std::string::npos);
  auto expect_failed = [&](const std::string& must_name) {
    try {
      run_fly_job(opt);
      FAIL("expected an InputError");
    } catch (const hdi::InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(must_name) != std::string::npos);
    }
    const auto dat = read_text(fs::path(opt.folder) / "result.dat");
    INFO(dat);
    CHECK(dat.find("failed") != std::string::npos);
    CHECK(dat.find(must_name) != std::string::npos);
    CHECK(dat.find("converged") == std::string::npos);  // the earlier job's row is gone
    const auto csv = lines_of(read_text(fs::path(opt.folder) / "result.csv"));
    REQUIRE(csv.size() == 2);
    const auto head = csv_fields(csv[0]), row = csv_fields(csv[1]);
    REQUIRE(head.size() == row.size());
    const auto status = std::find(head.begin(), head.end(), "status") - head.begin();
    CHECK(row[static_cast<std::size_t>(status)].rfind("failed: ", 0) == 0);
    const auto json = nlohmann::json::parse(read_text(fs::path(opt.folder) / "result.json"));
    CHECK_FALSE(json.at("ok").get<bool>());
    REQUIRE(json.at("runs").size() == 1);  // the earlier job's run is gone
    CHECK(json.at("runs").at(0).at("status").get<std::string>().rfind("failed: ", 0) == 0);
  };
  // a missing rail file
  fs::rename(dir / "rail.dat", dir / "rail.keep");
  expect_failed("rail.dat");
  fs::rename(dir / "rail.keep", dir / "rail.dat");
  // an unreadable number: the message names the file, the line and the field
  auto text = read_text(dir / "run.dat");
  const auto pos = text.find("8.0000E-004");
  REQUIRE(pos != std::string::npos);
  text.replace(pos, 11, "8.0000E-0O4");
  std::ofstream(dir / "run.dat", std::ios::binary) << text;
  expect_failed("field 'f0'");
  // an altitude the air model cannot give: refused before any run is solved
  auto run = read_run_file(hdi::test::src("examples/tfc3/run.dat"));
  run.nx = run.ny = 33;
  run.altitudes = {0.0, 20000.0};
  auto high = hdi::test::case_folder("test_altitude_range", run);
  opt.folder = high.string();
  expect_failed("altitude");
  // a drive temperature the air model cannot take, at an altitude where it is used: refused before any run
  run.altitudes = {0.0, 1000.0};
  run.has_additional = run.has_humidity = true, run.temperature = 300.0;
  auto hot = hdi::test::case_folder("test_temperature_range", run);
  opt.folder = hot.string();
  expect_failed("field 'temperature'");
  // a load point off the slider (0.85 mm long)
  run.altitudes = {0.0}, run.xf0 = 0.5e-3;
  auto off = hdi::test::case_folder("test_load_point", run);
  opt.folder = off.string();
  expect_failed("field 'xf0'");
}

TEST_CASE("result.json stays UTF-8 when a warning quotes a Latin-1 line of run.dat", "[simulation][fly]") {
  auto dir = tfc3_case("latin1_warning", 33);
  auto text = read_text(dir / "run.dat");
  const std::string anchor = "frcoe          pratio\n";
  auto pos = text.find(anchor);
  REQUIRE(pos != std::string::npos);
  pos = text.find('\n', pos + anchor.size()) + 1;
  text.insert(pos, "SBL_params (\xB5m)\n 1  2.5E-9  0.5\n");
  std::ofstream(dir / "run.dat", std::ios::binary) << text;
  FlyJobOptions opt;
  opt.folder = dir.string();
  const auto res = run_fly_job(opt);
  REQUIRE(res.warnings.size() == 1);
  const auto written = read_text(dir / "result.json");
  CHECK(written.find("SBL_params (\xC2\xB5m)") != std::string::npos);  // the µ as UTF-8
  CHECK(written.find("(\xB5m)") == std::string::npos);
  const auto json = nlohmann::json::parse(written);  // throws on invalid UTF-8
  CHECK(json.at("warnings").at(0).get<std::string>().find("SBL_params (\xC2\xB5m)") != std::string::npos);
}

TEST_CASE("the shear files add up to the shear force result.dat reports and to the reference's drag",
          "[simulation][fly][fields]") {
  // X-SHEAR FORCE = integral of (Couette + Poiseuille) stress on the slider over each face's staggered control volume
  // (the reference's own files add up to its X-SHEAR FORCE this way: 0.072931 g against 0.0729307 g printed), so the
  // files' faces, units and signs must all be right to give it; a run.dat case takes the reference's drag, which is
  // that shear alone
  auto dir = fixed_tfc3_case("shear_sum", [](RunFile& r) { r.istiff = 0, r.output_shear = 1; });
  FlyJobOptions opt;
  opt.folder = dir.string();
  const auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  const auto& c = res.cases[0];
  REQUIRE(c.ok);
  const auto x = hdi::core::read_grid_file((dir / "x.dat").string(), 0.85e-3);
  const auto y = hdi::core::read_grid_file((dir / "y.dat").string(), 0.85e-3);
  const std::size_t nx = x.size(), ny = y.size();
  const auto ey = y.dual_edges(), ex = x.dual_edges();
  const auto cx = hdi::core::read_matrix_file((dir / "CShearX01.dat").string(), nx - 1, ny);
  const auto px = hdi::core::read_matrix_file((dir / "PShearX01.dat").string(), nx - 1, ny);
  const auto cy = hdi::core::read_matrix_file((dir / "CShearY01.dat").string(), nx, ny - 1);
  const auto py = hdi::core::read_matrix_file((dir / "PShearY01.dat").string(), nx, ny - 1);
  double dx = 0, dy = 0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i + 1 < nx; ++i) dx += (cx(i, j) + px(i, j)) * x.spacing(i) * (ey[j + 1] - ey[j]);
  for (std::size_t j = 0; j + 1 < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) dy += (cy(i, j) + py(i, j)) * y.spacing(j) * (ex[i + 1] - ex[i]);
  CHECK(dx * 101325.0 == Approx(c.shear_force_x).epsilon(1e-10));  // the files hold 15 significant digits
  CHECK(dy * 101325.0 == Approx(c.shear_force_y).epsilon(1e-10));
  CHECK(c.shear_force_x == Approx(c.drag_x).epsilon(1e-6));  // the same faces and stresses (slider_drag)
  CHECK(c.shear_force_y == Approx(c.drag_y).epsilon(1e-6));
  CHECK(c.shear_force_x > 0);  // the disk drags the slider toward the trailing edge
}

TEST_CASE("a fixed-attitude run computes the stiffness when istiff = 1, and it matches the loads' differences",
          "[simulation][fly][stiffness]") {
  auto dir = fixed_tfc3_case("fixed_stiffness", [](RunFile& r) { r.istiff = 1; });
  const auto run = read_run_file((dir / "run.dat").string());
  FlyJobOptions opt;
  opt.folder = dir.string();
  const auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  const auto& c = res.cases[0];
  REQUIRE(c.ok);
  REQUIRE(c.has_stiffness);
  // the load column against the job's own forces 0.05 nm either side (per nm toward the disk: -dF/dhm)
  double force[2];
  for (int s = 0; s < 2; ++s) {
    FlyJobOptions o = opt;
    o.output_dir = (dir / (s ? "minus" : "plus")).string();
    o.override_attitude = true;
    o.attitude = {run.hm + (s ? -0.05e-9 : 0.05e-9), run.pitch, run.roll};
    const auto r = run_fly_job(o);
    REQUIRE(r.cases.at(0).ok);
    force[s] = r.cases[0].force;
  }
  const double k11 = -(force[0] - force[1]) / 0.1 / 9.80665e-3;  // g per nm
  CHECK(c.stiffness[0][0] == Approx(k11).epsilon(0.01));
  CHECK(c.stiffness[0][0] > 0);
  // result.dat holds the matrix, result.csv and result.json hold it in SI next to the fly heights at the points of
  // interest and where the smallest spacing is
  CHECK(read_text(dir / "result.dat").find("\n STIFFNESS MATRIX\n") != std::string::npos);
  const auto csv = lines_of(read_text(dir / "result.csv"));
  REQUIRE(csv.size() == 2);
  const auto head = csv_fields(csv[0]), row = csv_fields(csv[1]);
  REQUIRE(head.size() == row.size());
  auto value = [&](const std::string& name) {
    const auto at = std::find(head.begin(), head.end(), name);
    REQUIRE(at != head.end());
    return std::stod(row[static_cast<std::size_t>(at - head.begin())]);
  };
  CHECK(value("k_force_hm_N_per_m") == Approx(c.stiffness[0][0] * 9.80665e-3 / 1e-9).epsilon(1e-6));
  CHECK(value("k_ptorque_pitch_Nm_per_rad") == Approx(c.stiffness[1][1] * 1e-6 / 1e-6).epsilon(1e-6));
  REQUIRE(c.poi_fh.size() == 4);
  for (std::size_t k = 0; k < 4; ++k) CHECK(value(fmt::format("poi{}_fh_m", k + 1)) == Approx(c.poi_fh[k]));
  CHECK(value("min_x_m") == Approx(c.min_x));
  const auto jrun = nlohmann::json::parse(read_text(dir / "result.json")).at("runs").at(0);
  CHECK(jrun.at("min_y_m").get<double>() == c.min_y);  // the same double
  REQUIRE(jrun.at("poi_fh_m").size() == 4);
  for (std::size_t k = 0; k < 4; ++k) CHECK(jrun.at("poi_fh_m").at(k).get<double>() == c.poi_fh[k]);
  const auto& stiff = jrun.at("stiffness");
  CHECK(stiff.at("columns").at(1).get<std::string>() == "per_rad_pitch");
  REQUIRE(stiff.at("values").size() == 3);
  for (const auto& r : stiff.at("values")) CHECK(r.size() == 3);
  // the CSV's value to its 9 significant digits
  CHECK(stiff.at("values").at(0).at(0).get<double>() == Approx(value("k_force_hm_N_per_m")).epsilon(1e-8));
}

TEST_CASE("shear and mass flow files of a flat film hold the Couette values", "[simulation][fly][fields]") {
  // A flat slider parallel to the disk: P = 1 everywhere, so the Poiseuille shear vanishes, the Couette shear on
  // the slider is mu U / (h + 2 lambda) (first-order slip form) and the mass flow is rho U h / 2.
  namespace ab = hdi::airbearing;
  const fs::path dir = hdi::test::temp_folder("flat_fields");
  ab::SliderGeometry g;
  g.length = 1e-3, g.width = 0.8e-3, g.thickness = 0.2e-3, g.base_recess = 0;
  ab::write_rail_file((dir / "rail.dat").string(), g, ab::RailLayout::Cml7);
  auto run = read_run_file(src("examples/tfc3/run.dat"));
  run.isolv = 0, run.iadpt = 0, run.istiff = 0, run.isave = 1, run.output_shear = 1;
  run.nx = 17, run.ny = 13;
  run.hm = 100e-9, run.pitch = 0, run.roll = 0;
  const double radius = 1000.0, speed = 10.0;  // a nearly uniform 10 m/s along +x
  run.radii = {radius}, run.skews_deg = {0.0}, run.rpms = {speed / radius * 60.0 / (2 * M_PI)};
  write_run_file((dir / "run.dat").string(), run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  const auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  REQUIRE(res.cases[0].ok);
  const double mu = 1.8372e-5, lambda = 68.63e-9, h = 100e-9;  // standard air (use_standard_air 1)
  const double couette_atm = mu * speed / (h + 2 * lambda) / 101325.0;
  const auto cx = hdi::core::read_matrix_file((dir / "CShearX01.dat").string(), 16, 13);
  const auto px = hdi::core::read_matrix_file((dir / "PShearX01.dat").string(), 16, 13);
  const auto cy = hdi::core::read_matrix_file((dir / "CShearY01.dat").string(), 17, 12);
  for (double v : cx.values()) CHECK(v == Approx(couette_atm).epsilon(1e-4));
  for (double v : px.values()) CHECK(std::abs(v) < 1e-9 * couette_atm);
  for (double v : cy.values()) CHECK(std::abs(v) < 1e-4 * couette_atm);  // the disk's y speed is 1e-5 of U here
  // mflow01.dat: the stream function of the mass flow at the cell corners xm x ym, zero at the first: with the
  // Couette flow rho U h / 2 per unit width along +x only, psi = rho U h / 2 (y - ym[0]) in the reference's unit
  // 2 pa^2 h^3 / (mu R T) kg/s (docs/formats.md)
  const double T = 298.15, R = 287.05, pa = 101325.0, rho = pa / (R * T);
  const double unit = 2 * pa * pa * h * h * h / (mu * R * T);
  const auto m = hdi::core::read_matrix_file((dir / "mflow01.dat").string(), 16, 12);
  // xm.dat / ym.dat: the cell corners (midpoints between nodes), normalized by the length
  const auto xm = hdi::core::read_grid_file((dir / "xm.dat").string(), g.length);
  const auto ym = hdi::core::read_grid_file((dir / "ym.dat").string(), g.length);
  REQUIRE(xm.nodes().size() == 16);
  REQUIRE(ym.nodes().size() == 12);
  CHECK(xm.nodes()[0] == Approx(g.length / 32));
  const double across = rho * speed * h / 2 * g.width / unit;  // psi from one side to the other
  for (std::size_t b = 0; b < 12; ++b)
    for (std::size_t a = 0; a < 16; ++a)  // 1e-4: the disk's y speed is 1e-5 of U here (its flux moves psi too)
      CHECK(m(a, b) ==
            Approx(rho * speed * h / 2 * (ym.nodes()[b] - ym.nodes()[0]) / unit).epsilon(1e-4).margin(1e-4 * across));
  // no contact model: the contact and intermolecular pressure files are there, all zero
  for (const char* f : {"cprss01.dat", "imf01.dat"}) {
    const auto z = hdi::core::read_matrix_file((dir / f).string(), 17, 13);
    for (double v : z.values()) CHECK(v == 0.0);
  }
}

TEST_CASE("a load the bearing cannot carry is a failed row, not a hang or a crash", "[simulation][fly][errors]") {
  auto dir = tfc3_case("overload", 33);
  auto run = read_run_file((dir / "run.dat").string());
  run.iadpt = 0, run.istiff = 0;
  run.f0 = 1.0;  // 1 kg on a femto slider: no spacing above the disk carries it
  run.has_additional = run.has_humidity = true, run.do_humidity = 1;  // not modelled: said
  write_run_file((dir / "run.dat").string(), run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  const auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  CHECK_FALSE(res.cases[0].ok);
  CHECK(res.cases[0].status.rfind("failed: ", 0) == 0);
  const auto dat = read_text(dir / "result.dat");
  CHECK(dat.find("failed: attitude not found") != std::string::npos);
  CHECK_FALSE(nlohmann::json::parse(read_text(dir / "result.json")).at("runs").at(0).at("ok").get<bool>());
  // the job's warnings are kept with its results
  REQUIRE(res.warnings.size() == 1);
  CHECK(res.warnings[0].find("do_humidity") != std::string::npos);
  CHECK(dat.find("warnings:\n  " + res.warnings[0]) != std::string::npos);
}

TEST_CASE("ioldg = 1 starts from the x.dat and y.dat in the case folder", "[simulation][fly][grid]") {
  auto dir = tfc3_case("oldgrid", 33);
  auto run = read_run_file((dir / "run.dat").string());
  run.isolv = 0, run.iadpt = 0, run.istiff = 0, run.ioldg = 1;
  run.nx = run.ny = 5;  // ignored: the grid files decide
  write_run_file((dir / "run.dat").string(), run);
  // a graded grid of 21 x 17 nodes, normalized by the length as the reference writes it
  const double L = 0.85e-3, W = 0.70e-3;
  std::vector<double> x, y;
  for (int i = 0; i <= 20; ++i) x.push_back(L * std::pow(i / 20.0, 1.3));
  for (int j = 0; j <= 16; ++j) y.push_back(W * j / 16.0);
  hdi::core::write_grid_file((dir / "x.dat").string(), hdi::core::Grid1D(x), L);
  hdi::core::write_grid_file((dir / "y.dat").string(), hdi::core::Grid1D(y), L);
  FlyJobOptions opt;
  opt.folder = dir.string();
  opt.override_attitude = true;
  opt.attitude = {7e-9, 122e-6, -5.8e-6};
  const auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  REQUIRE(res.cases[0].ok);
  const auto back = hdi::core::read_grid_file((dir / "x.dat").string(), L);
  REQUIRE(back.nodes().size() == 21);
  for (std::size_t i = 0; i < 21; ++i) CHECK(back.nodes()[i] == Approx(x[i]).epsilon(0).margin(1e-12));
  const auto p = hdi::core::read_matrix_file((dir / "press01.dat").string(), 21, 17);
  CHECK(p.values().size() == 21u * 17u);
  // a missing grid file is an input error naming it
  fs::remove(dir / "y.dat");
  try {
    run_fly_job(opt);
    FAIL("expected an InputError");
  } catch (const hdi::InputError& e) {
    CHECK(std::string(e.what()).find("y.dat") != std::string::npos);
  }
}

TEST_CASE("every fly-height run carries an error estimate, and --accuracy refines until it is met",
          "[simulation][fly][error]") {
  auto dir = tfc3_case("accuracy", 49);
  FlyJobOptions opt;
  opt.folder = dir.string();
  auto plain = run_fly_job(opt);
  REQUIRE(plain.cases.size() == 1);
  const auto& p = plain.cases[0];
  REQUIRE(p.ok);
  CHECK(p.refinements == 0);
  CHECK(p.grid_nx == 49);
  REQUIRE(std::isfinite(p.err_hm));
  REQUIRE(std::isfinite(p.err_pitch));
  const double rel0 = std::max(std::abs(p.err_hm) / p.attitude.hm, std::abs(p.err_pitch) / p.attitude.pitch);
  // 49^2 is coarse: tfc3's adapted grids are a few % off there (docs/validation.md), so 1 % needs refinement.
  CHECK(rel0 > 0.01);
  opt.accuracy = 0.01;
  auto fine = run_fly_job(opt);
  REQUIRE(fine.cases.size() == 1);
  const auto& f = fine.cases[0];
  REQUIRE(f.ok);
  CHECK(f.refinements >= 1);
  CHECK(f.grid_nx == 48 * (1u << f.refinements) + 1);  // a node between every two, each time
  CHECK(std::abs(f.err_hm) <= 0.01 * f.attitude.hm);
  CHECK(std::abs(f.err_pitch) <= 0.01 * f.attitude.pitch);
  CHECK(std::abs(f.err_roll) <= 0.01 * f.attitude.pitch);
  // The refined answer moved the way the first estimate said (toward converged).
  CHECK((f.attitude.hm - p.attitude.hm) * p.err_hm > 0);
  // A limit below the next grid stops the refinement with a warning naming the accuracy.
  opt.accuracy_max_nodes = 60;
  auto capped = run_fly_job(opt);
  REQUIRE(capped.cases.size() == 1);
  CHECK(capped.cases[0].refinements == 0);
  bool warned = false;
  for (const auto& w : capped.warnings) warned = warned || w.find("accuracy 0.01 not reached") != std::string::npos;
  CHECK(warned);
}
