#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "case_folder.hpp"
#include "temp_folder.hpp"
#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid.hpp"
#include "hdi/core/interrupt.hpp"
#include "hdi/simulation/dynamic_job.hpp"

using namespace hdi::simulation;
using namespace hdi::airbearing;
namespace fs = std::filesystem;
using hdi::test::src;

namespace {
std::vector<std::vector<double>> read_rows(const fs::path& p, std::size_t skip = 0) {
  std::ifstream in(p);
  std::vector<std::vector<double>> rows;
  std::string line;
  for (std::size_t i = 0; i < skip; ++i) std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<double> r;
    for (double v; ls >> v;) r.push_back(v);
    rows.push_back(r);
  }
  return rows;
}
std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
fs::path fresh(const std::string& name) { return hdi::test::temp_folder("hdisim_dynjob_" + name); }
DynamicJobOptions coarse(const fs::path& out, double end_time) {
  DynamicJobOptions o;
  o.case_path = src("examples/tfc3-dynamic");
  o.output_dir = out.string();
  o.grid_nodes = 33;
  o.end_time = end_time;
  o.threads = 1;  // one thread: the reductions, and so the numbers, are the same from run to run
  return o;
}
}  // namespace

TEST_CASE("the dynamic job on tfc3 writes 4.21's fhhist, hpoint and load columns, a row per output step, equal to "
          "the solver run directly",
          "[simulation][dynamic][job]") {
  const auto out = fresh("columns");
  auto opt = coarse(out, 3e-6);  // 30 steps of the case's 0.1 us
  opt.output_every = 4;
  const auto result = run_dynamic_job(opt);
  REQUIRE(result.ok());
  CHECK(result.steps == 30);
  const auto fh = read_rows(out / "fhhist.dat");
  // Rows at steps 0, 4, ..., 28 and the last step, 30.
  REQUIRE(fh.size() == 9);
  for (const auto& r : fh) CHECK(r.size() == 5);
  const auto hp = read_rows(out / "hpoint.dat");
  REQUIRE(hp.size() == 9);
  CHECK(hp[0].size() == 5);  // time and tfc3's four points of interest
  const auto ld = read_rows(out / "load.dat");
  REQUIRE(ld.size() == 9);
  CHECK(ld[0].size() == 6);

  // The same run set up here from dynamics.def's numbers as the 4.21 manual defines them: 10000 rpm at 27 mm,
  // skew -5.5 deg and roll 2.175 urad in 4.21's signs (+5.5 deg, -2.175 urad in ours), f0 0.8 g at xf0 0.574 L on
  // the centre line, the CML default air, vz 0.5 mm/s at the gravity centre (the load point's too without pitch
  // and roll rates).
  const auto g = read_rail_file(src("examples/tfc3-dynamic/rail.dat")).geometry;
  const SurfaceModel surface(g);
  const auto gg = build_grid_geometry(surface, {hdi::core::make_uniform_grid(0, g.length, 33),
                                                hdi::core::make_uniform_grid(0, g.width, 33)});
  const double pi = std::numbers::pi;
  const double L = 8.5e-4;
  const DiskMotion motion{10000 * 2 * pi / 60, 2.7e-2, 5.5 * pi / 180, 0.5 * L, g.width / 2};
  DynamicSuspensionParams sp;
  sp.mass = 5.7477e-7, sp.pitch_inertia = 3.714e-14, sp.roll_inertia = 2.6004e-14;
  sp.preload = 8e-4 * 9.81, sp.x = 0.5741176470588235 * L, sp.y = g.width / 2;
  sp.vertical_stiffness = 18, sp.pitch_stiffness = 1.745e-5, sp.roll_stiffness = 1.745e-5;
  sp.vertical_damping = 1e-10, sp.pitch_damping = 1e-17, sp.roll_damping = 1e-17;
  const Attitude a0{6.8718e-9, 1.17281e-4, -2.175e-6};
  sp.reference_spacing = to_load_point(a0, g, sp.x, sp.y)[0];
  DynamicOptions dopt;
  dopt.dt = 1e-7;
  dopt.reynolds.threads = 1;
  // The file's akmax (1e-7) and emax (1e-4 of the initial 6.8718 nm, 4.21's "normalized difference of the flying
  // heights", manual 3.2.4).
  dopt.reynolds.tolerance = 1e-7;
  dopt.coupling_tolerance = 1e-4 * 6.8718e-9;
  DynamicSolver solver(gg, g, motion, GasParams{}, FlowFactor(FlowModel::FukuiKaneko), ConvectionScheme::PowerLaw, sp,
                       dopt);
  solver.start(a0, {5e-4, 0, 0});
  std::size_t row = 1;
  for (int k = 1; k <= 30; ++k) {
    REQUIRE(solver.step().ok());
    if (k % 4 != 0 && k != 30) continue;
    const auto& s = solver.state();
    INFO("step " << k);
    // fhhist.dat prints 10 significant digits: agreement to 1e-9 of each value is all it can show.
    CHECK(fh[row][0] == Approx(s.time).epsilon(1e-9));
    CHECK(fh[row][1] == Approx(s.attitude.hm).epsilon(1e-9));
    CHECK(fh[row][2] == Approx(s.attitude.pitch).epsilon(1e-9));
    CHECK(fh[row][3] == Approx(-s.attitude.roll).epsilon(1e-9));  // 4.21's roll sign
    CHECK(fh[row][4] == 0.0);                                      // no off-track motion
    CHECK(ld[row][1] == Approx(s.loads.force / 9.81).epsilon(1e-9));  // kilogram-force at the reference's g
    CHECK(ld[row][2] == Approx(s.loads.xc / L).epsilon(1e-9));
    CHECK(hp[row][1] == Approx(surface.spacing(s.attitude, g.points_of_interest[0].x, g.points_of_interest[0].y))
                            .epsilon(1e-9));
    ++row;
  }
  CHECK(row == fh.size());
  // p2.dat: the last level's p / pa, ny lines of nx values (printed to 11 significant digits)
  const auto p2 = read_rows(out / "p2.dat");
  REQUIRE(p2.size() == 33);
  REQUIRE(p2[0].size() == 33);
  for (std::size_t j = 0; j < 33; j += 8)
    for (std::size_t i = 0; i < 33; i += 8) CHECK(p2[j][i] == Approx(solver.pressure()[i + 33 * j]).epsilon(1e-10));
  const auto csv = read_rows(out / "dynamic.csv", 1);
  CHECK(csv.size() == 9);
  const auto json = nlohmann::json::parse(read_text(out / "dynamic.json"));
  CHECK(json.at("status").get<std::string>() == "completed");
  CHECK(json.at("steps_done").get<long>() == 30);
}

TEST_CASE("a dynamic run interrupted and restarted from its checkpoint gives the uninterrupted run's numbers bit for "
          "bit",
          "[simulation][dynamic][job]") {
  const auto a = fresh("whole"), b = fresh("stopped");
  auto opt = coarse(a, 3e-6);
  opt.checkpoint_every = 10;
  REQUIRE(run_dynamic_job(opt).ok());

  auto stop = coarse(b, 3e-6);
  stop.checkpoint_every = 10;
  stop.on_progress = [](const DynamicProgress& p) {
    if (p.step == 17) hdi::core::request_interrupt(0);
  };
  std::string note;
  try {
    run_dynamic_job(stop);
  } catch (const hdi::core::Interrupted& e) {
    note = e.what();
  }
  hdi::core::clear_interrupt();
  INFO(note);
  CHECK(note.find(" at step 17 of 30") != std::string::npos);
  CHECK(read_rows(b / "fhhist.dat").size() == 18);  // steps 0..17: the files end where it stopped
  CHECK(nlohmann::json::parse(read_text(b / "dynamic.json")).at("status").get<std::string>() == "interrupted");

  auto again = coarse(b, 3e-6);
  again.checkpoint_every = 10;
  again.restart = (b / "checkpoint.txt").string();
  const auto r = run_dynamic_job(again);
  REQUIRE(r.ok());
  CHECK(r.first_step == 10);  // the last checkpoint written before the stop at step 17
  for (const char* f : {"fhhist.dat", "hpoint.dat", "load.dat", "dynamic.csv"}) {
    INFO(f);
    CHECK(read_text(b / f) == read_text(a / f));
  }
  // A checkpoint whose state the replay does not reproduce (here its hm moved by one bit) is refused.
  {
    std::string text = read_text(b / "checkpoint.txt");
    const auto at = text.find("attitude ");
    const auto end = text.find(' ', at + 9);
    const double hm = std::strtod(text.substr(at + 9, end - at - 9).c_str(), nullptr);
    text.replace(at + 9, end - at - 9, fmt::format("{:a}", std::nextafter(hm, 1.0)));
    std::ofstream(b / "checkpoint.txt") << text;
    again.restart = (b / "checkpoint.txt").string();
    try {
      run_dynamic_job(again);
      FAIL("not refused");
    } catch (const hdi::InputError& e) {
      CHECK(e.field() == "state");
    }
  }
}

TEST_CASE("hdi dynamic refuses what it cannot run yet and bad values, naming the file, line and field",
          "[simulation][dynamic][job]") {
  const std::string def = read_text(src("examples/tfc3-dynamic/dynamics.def"));
  auto with = [&](const std::string& from, const std::string& to) {
    const auto d = fresh("bad");
    fs::copy_file(src("examples/tfc3-dynamic/rail.dat"), d / "rail.dat");
    std::string text = def;
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    std::ofstream(d / "dynamics.def") << text;
    auto o = coarse(d, 1e-6);
    o.case_path = d.string();
    return o;
  };
  auto refused = [](const DynamicJobOptions& o) -> hdi::InputError {
    try {
      run_dynamic_job(o);
    } catch (const hdi::InputError& e) {
      return e;
    }
    FAIL("not refused");
    throw;
  };
  SECTION("a modal suspension") {
    const auto e = refused(with(" 0              0              0              0.0            0.0",
                                " 1              2              1              0.0            0.0"));
    CHECK(e.field() == "isusp");
    CHECK(e.line() == 12);
    CHECK(e.file().find("dynamics.def") != std::string::npos);
    CHECK(std::string(e.what()).find("not yet supported") != std::string::npos);
  }
  SECTION("disk flutter") {
    const auto e = refused(with(" 0              0.0            0.0            0.0            0.0",
                                " 1              0.0            1e-3           1e3            1e-9"));
    CHECK(e.field() == "iflut");
    CHECK(e.line() == 58);
  }
  SECTION("a negative time step") {
    const auto e = refused(with("1.0000E-007    1.0000E-003", "-1.0000E-007    1.0000E-003"));
    CHECK(e.field() == "dt");
    CHECK(e.line() == 7);
  }
}
