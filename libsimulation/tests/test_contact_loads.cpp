#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/contact/surface_forces.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/grid_io.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/contact_loads.hpp"
#include "hdi/simulation/fly_job.hpp"

#include "case_folder.hpp"

using namespace hdi;
using namespace hdi::simulation;
using airbearing::Attitude;
namespace fs = std::filesystem;

namespace {
constexpr double gram = 9.81e-3;  // run.dat loads are in kg at the reference's g = 9.81
using hdi::test::src;
using hdi::test::tfc3_case;

// A flat slider (no rails, no recess) on a grid that is not uniform in x.
struct FlatSlider {
  airbearing::SliderGeometry g;
  std::unique_ptr<airbearing::SurfaceModel> surface;
  core::Grid2D grid;
  FlatSlider(std::size_t nx = 33, std::size_t ny = 25, bool graded = true) {
    g.length = 1e-3, g.width = 0.8e-3, g.thickness = 0.2e-3;
    surface = std::make_unique<airbearing::SurfaceModel>(g);
    std::vector<double> xs(nx);
    for (std::size_t i = 0; i < nx; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(nx - 1);
      xs[i] = g.length * (graded ? t * t * (3 - 2 * t) : t);  // finer at both ends when graded
    }
    grid = {core::Grid1D(xs), core::make_uniform_grid(0, g.width, ny)};
  }
};

ContactLoadParams gw(double sigma) {
  ContactLoadParams p;
  p.asperity = true;
  p.asperity_params.zones[0].sigma = sigma;  // E 100 GPa, eta 2e11 /m^2, R 1 um (libcontact defaults)
  return p;
}

}  // namespace

TEST_CASE("the intermolecular force at a uniform spacing is the slider area times the libcontact pressure",
          "[simulation][contact][imf]") {
  FlatSlider f;
  ContactLoadParams p;
  p.surface_forces = true;
  ContactLoads cl(*f.surface, f.grid, p);
  const double A = f.g.length * f.g.width, xl = 0.3e-3, yl = 0.25e-3;
  for (double h : {1e-9, 2e-9, 5e-9}) {
    const auto e = cl.evaluate({h, 0.0, 0.0}, xl, yl);
    const double expected = A * contact::intermolecular_pressure(h, 1e-19, 1e-76);
    // the Gauss weights sum to the control-volume areas, which sum to A: round-off only
    CHECK(e.loads.imf_force == Approx(expected).epsilon(1e-10));
    CHECK(e.loads.imf_force < 0);  // attractive at these spacings
    // uniform pressure: the force acts at the slider centre
    CHECK(e.loads.imf_moment_x == Approx(expected * (f.g.length / 2 - xl)).epsilon(1e-10));
    CHECK(e.loads.imf_moment_y == Approx(expected * (f.g.width / 2 - yl)).epsilon(1e-10));
    CHECK(e.loads.contact_force == 0);
  }
}

TEST_CASE("the moments of a contact force at the trailing edge are the force times the arm to the load point",
          "[simulation][contact]") {
  FlatSlider f(65, 33, false);
  ContactLoads cl(*f.surface, f.grid, gw(1e-9));
  // 200 urad of pitch: the spacing grows by 3.1 nm = 3 sigma per cell from the trailing edge, so the contact force
  // sits in the last control volume (half a cell, dx / 2 wide).
  const double xl = 0.45e-3, yl = f.g.width / 2, dx = f.g.length / 64;
  const auto e = cl.evaluate({0.5e-9, 200e-6, 0.0}, xl, yl);
  REQUIRE(e.loads.contact_force > 0);
  CHECK(e.loads.contact_moment_x == Approx(e.loads.contact_force * (f.g.length - xl)).margin(e.loads.contact_force * dx));
  CHECK(e.loads.contact_moment_x < e.loads.contact_force * (f.g.length - xl));  // the centroid is inside the slider
  CHECK(std::abs(e.loads.contact_moment_y) < 1e-9 * e.loads.contact_force * f.g.width);  // uniform across y
  CHECK(e.min_spacing == Approx(0.5e-9 + 200e-6 * (f.g.length - f.grid.x[64] + dx / 4 * (1 - std::sqrt(0.6)))).epsilon(1e-6));
}

TEST_CASE("a flat slider pressed beyond the air bearing's capacity settles where air and GW contact carry the load",
          "[simulation][contact][steady]") {
  FlatSlider f;
  const auto gg = airbearing::build_grid_geometry(*f.surface, f.grid);
  airbearing::DiskMotion m{10.0 / 1000.0, 1000.0, 0.0, f.g.length / 2, f.g.width / 2};  // 10 m/s, uniform
  airbearing::SteadySolver solver(gg, f.g, m, airbearing::GasParams{},
                                  airbearing::FlowFactor(airbearing::FlowModel::FukuiKaneko));
  airbearing::SuspensionLoad load;
  load.x = f.g.length / 2, load.y = f.g.width / 2;
  // pitch and roll held near 100 urad and 0 by a stiff suspension: "at a given attitude"
  load.use_stiffness = true;
  load.pitch_stiffness = load.roll_stiffness = 100.0;
  load.pitch_static = 100e-6;
  std::vector<double> P;
  const double air_capacity = solver.loads_at({0.2e-9, 100e-6, 0.0}, load, P, {}).force;  // 0.2 nm from the disk
  load.force = 2.0 * air_capacity;
  ContactLoads cl(*f.surface, f.grid, gw(2e-9));
  solver.set_extra_loads(cl.model(), cl.settings());
  airbearing::SteadyOptions opt;
  opt.load_tolerance = 1e-6;
  const auto rep = solver.solve({5e-9, 100e-6, 0.0}, load, opt);
  INFO(rep.message);
  REQUIRE(rep.converged());
  CHECK(rep.attitude.hm < 0);                  // pressed into the asperities at the trailing edge
  CHECK(rep.loads.film_clamped > 0);           // the Reynolds film was held at its floor there
  CHECK(rep.loads.contact_force > 0);
  CHECK(rep.loads.force < load.force);
  // force balance at the solution, re-evaluated from a cold start: load tolerance plus the Reynolds residual
  std::vector<double> P2;
  const auto b = solver.loads_at(rep.attitude, load, P2, opt.reynolds);
  REQUIRE(b.ok);
  CHECK(std::abs(b.force + b.contact_force + b.imf_force - load.force) < 2e-5 * load.force);
  CHECK(b.imf_force == 0);
  const double tp = load.pitch_stiffness * (load.pitch_static - rep.attitude.pitch);
  CHECK(std::abs(b.total_moment_x() - tp) < 2e-5 * load.force * f.g.length);
}

TEST_CASE("run.dat partial contact fields map to libcontact and invalid ones name the field",
          "[simulation][contact][errors]") {
  RunFile run;
  std::vector<std::string> warnings;
  CHECK_FALSE(contact_load_params(run, "run.dat", warnings).active());  // icmodel 0, use_imf 0
  run.icmodel = 2, run.stdasp = 3e-9, run.dnsasp = 1e12, run.rdsasp = 1e-6, run.eyoung = 1e11, run.yldstr = 5e9;
  run.pratio = 0.25, run.frcoe = 0.2;
  auto p = contact_load_params(run, "run.dat", warnings);
  CHECK(p.asperity);
  CHECK_FALSE(p.surface_forces);
  CHECK(p.asperity_params.model == contact::AsperityModel::ChangEtsionBogy);
  CHECK(p.asperity_params.zones.at(0).sigma == 3e-9);
  CHECK(p.asperity_params.zones.at(0).density == 1e12);
  CHECK(p.asperity_params.zones.at(0).radius == 1e-6);
  CHECK(p.asperity_params.material.elastic_modulus == 1e11);
  CHECK(p.asperity_params.material.friction_coefficient == 0.2);
  run.use_imf = 1, run.elecpot = 0.5;
  p = contact_load_params(run, "run.dat", warnings);
  CHECK(p.surface_forces);
  CHECK(p.surface_params.potential == 0.5);
  auto field_of = [&](RunFile r) {
    try {
      contact_load_params(r, "run.dat", warnings);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  RunFile bad = run;
  bad.stdasp = 0;  // as in the manual's sample run.dat
  CHECK(field_of(bad) == "stdasp");
  bad = run, bad.icmodel = 3;
  CHECK(field_of(bad) == "icmodel");
  bad = run, bad.const_a = -1;
  CHECK(field_of(bad) == "ConstantA");
}

TEST_CASE("with icmodel 0 a tfc3 fly-height run carries the load by air alone and its contact files are zero",
          "[simulation][contact][fly]") {
  auto dir = tfc3_case("nocontact", 97);
  FlyJobOptions opt;
  opt.folder = dir.string();
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  const auto& c = res.cases[0];
  REQUIRE(c.ok);
  // run.dat: 0.8 g and 0.32 uN m, load error 1e-4: the air bearing alone balances them
  CHECK(c.force / 9.81e-3 == Approx(0.8).epsilon(1.5e-4));
  CHECK(c.total_force() == c.force);
  CHECK(c.contact_force == 0);
  CHECK(c.imf_force == 0);
  CHECK_FALSE(c.has_contact);
  // the manual's four files per run are there (isave = 1); with the models off the contact and intermolecular
  // pressures are zero
  for (const char* f : {"cprss01.dat", "imf01.dat"}) {
    std::ifstream z(dir / f);
    REQUIRE(z);
    std::size_t n = 0;
    for (double v; z >> v; ++n) CHECK(v == 0.0);
    CHECK(n > 0);
  }
  std::ifstream in(dir / "result.dat");
  std::stringstream s;
  s << in.rdbuf();
  CHECK(s.str().find("cforce") == std::string::npos);  // result.dat layout unchanged
}

TEST_CASE("a tfc3 fly-height run with GW contact and intermolecular forces balances the load and writes the maps",
          "[simulation][contact][fly]") {
  auto dir = tfc3_case("contact", 65);
  auto run = read_run_file((dir / "run.dat").string());
  run.icmodel = 1, run.stdasp = 1e-9, run.dnsasp = 1e12, run.rdsasp = 1e-6, run.eyoung = 1e11, run.yldstr = 1e10;
  run.f0 = 3e-3;  // 3 g: the trailing pad comes down into the asperities
  // intermolecular force with A = 1e-20 J: with 1e-19 J the attraction at this load (~1.3 nm minimum spacing)
  // exceeds what the air bearing can resist on this slider and the run reports that no equilibrium was found
  run.use_imf = 1, run.has_additional = true, run.const_a = 1e-20;
  run.isave = 1;
  write_run_file((dir / "run.dat").string(), run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  const auto& c = res.cases[0];
  INFO(c.status);
  REQUIRE(c.ok);
  CHECK(c.has_contact);
  CHECK(c.has_imf);
  CHECK(c.contact_force > 0);
  CHECK(c.imf_force < 0);
  CHECK(c.total_force() == Approx(3.0 * gram).epsilon(1.5e-4));  // emax 1e-4
  CHECK(c.pitch_torque + c.shear_pitch_torque + c.contact_pitch_torque + c.imf_pitch_torque ==
        Approx(0.32e-6).margin(1.5e-4 * 3.0 * gram * 0.85e-3));
  // cprss01.dat holds kgf/m^2 per node: integrated over the control volumes it gives the contact force
  REQUIRE(fs::exists(dir / "cprss01.dat"));
  REQUIRE(fs::exists(dir / "imf01.dat"));
  const auto gx = core::read_grid_file((dir / "x.dat").string(), 0.85e-3);
  const auto gy = core::read_grid_file((dir / "y.dat").string(), 0.85e-3);
  const auto cp = core::read_matrix_file((dir / "cprss01.dat").string(), gx.size(), gy.size());
  const auto ex = gx.dual_edges(), ey = gy.dual_edges();
  double F = 0;
  for (std::size_t j = 0; j < gy.size(); ++j)
    for (std::size_t i = 0; i < gx.size(); ++i) F += cp(i, j) * 9.80665 * (ex[i + 1] - ex[i]) * (ey[j + 1] - ey[j]);
  CHECK(F == Approx(c.contact_force).epsilon(1e-8));  // the file holds 11 digits
  std::ifstream in(dir / "result.dat");
  std::stringstream s;
  s << in.rdbuf();
  CHECK(s.str().find("cforce(g)") != std::string::npos);
}

TEST_CASE("a fixed attitude into the disk is solved with GW contact and a clamped film instead of failing",
          "[simulation][contact][fly]") {
  auto dir = tfc3_case("intodisk", 33);
  auto run = read_run_file((dir / "run.dat").string());
  run.icmodel = 1, run.stdasp = 1e-9, run.dnsasp = 1e12, run.rdsasp = 1e-6, run.eyoung = 1e11, run.yldstr = 1e10;
  write_run_file((dir / "run.dat").string(), run);
  FlyJobOptions opt;
  opt.folder = dir.string();
  opt.force_fixed_attitude = true;
  opt.override_attitude = true;
  opt.attitude = {-1e-9, 100e-6, 0.0};  // the trailing edge 1 nm into the asperities
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  const auto& c = res.cases[0];
  INFO(c.status);
  REQUIRE(c.ok);
  CHECK(c.min_fh < 0);
  CHECK(c.contact_force > 0);
  CHECK(c.force > 0);
  CHECK(c.friction_force == Approx(0.3 * c.contact_force).epsilon(1e-3));  // frcoe 0.3, nearly uniform direction
  bool warned = false;
  for (const auto& w : res.warnings) warned = warned || w.find("0.1 nm floor") != std::string::npos;
  CHECK(warned);
}

TEST_CASE("asperity friction and air drag turn about the load point through the pivot height", "[simulation][contact][fly]") {
  // The same contact attitude with the load point on the slider's back (default: the thickness, 0.23 mm) and in the
  // ABS plane (TOML pivot_height 0): the pitch torques differ by 0.23 mm times the drag and the friction along x.
  auto dir = tfc3_case("pivot", 33);
  auto run = read_run_file((dir / "run.dat").string());
  run.icmodel = 1, run.stdasp = 1e-9, run.dnsasp = 1e12, run.rdsasp = 1e-6, run.eyoung = 1e11, run.yldstr = 1e10;
  run.isolv = 0;
  run.hm = -0.5e-9, run.pitch = 100e-6, run.roll = 0;
  write_run_file((dir / "run.dat").string(), run);
  run.pivot_height = 0;
  write_case_toml((dir / "planar.toml").string(), CaseFile{run, "rail.dat", (dir / "rail.dat").string()});
  auto fly = [&](const fs::path& where, const std::string& out) {
    FlyJobOptions opt;
    opt.folder = where.string();
    opt.output_dir = (dir / out).string();
    return run_fly_job(opt);
  };
  const auto back = fly(dir, "back"), planar = fly(dir / "planar.toml", "planar");
  REQUIRE(back.cases.at(0).ok);
  REQUIRE(planar.cases.at(0).ok);
  const auto &b = back.cases[0], &p = planar.cases[0];
  CHECK(b.force == Approx(p.force).epsilon(1e-9));  // the pressure does not depend on the pivot
  CHECK(p.shear_pitch_torque == 0.0);
  CHECK(b.drag_x == Approx(p.drag_x).epsilon(1e-9));  // the film's drag does not depend on the pivot either
  REQUIRE(b.friction_force > 0);
  // friction along the local disk velocity, skewed by 5.5 deg and a little across the slider: cos between 0.98 and 1
  const double friction_x = (b.contact_pitch_torque - p.contact_pitch_torque) / 0.23e-3;
  CHECK(friction_x / b.friction_force > 0.98);
  CHECK(friction_x / b.friction_force < 1.0 + 1e-9);
}

TEST_CASE("contact loads refuse a grid that does not cover the slider in metres, and a non-finite attitude",
          "[simulation][contact][errors]") {
  FlatSlider f;
  ContactLoadParams p;
  p.surface_forces = true;
  // The same grid normalized by the length (a common slip): [0, 1] x [0, 0.8] instead of metres.
  const core::Grid2D normalized{core::make_uniform_grid(0, 1.0, 33), core::make_uniform_grid(0, 0.8, 25)};
  CHECK_THROWS_AS(ContactLoads(*f.surface, normalized, p), ConfigError);
  CHECK_THROWS_AS(ContactLoads(*f.surface, core::Grid2D{}, p), ConfigError);
  ContactLoads cl(*f.surface, f.grid, p);
  CHECK_THROWS_AS(cl.evaluate(Attitude{std::nan(""), 0, 0}, 0.5e-3, 0.4e-3), ConfigError);
  CHECK_THROWS_AS(cl.evaluate(Attitude{5e-9, 0, 0}, std::nan(""), 0.4e-3), ConfigError);
}
