// tfc3's solved attitude pinned against independent figures: the reference solver's grid-converged attitude
// (../shared/cases/tfc3/README.md: 7.00 nm / 123.6 urad / -6.1 urad, from its 769^2 and 993^2 uniform grids) for the
// reference's model set, and our own grid-converged estimate for the consistent set (docs/validation.md: adapted
// grids up to 1537^2 plus their Richardson correction).
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>

#include "case_folder.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/fly_job.hpp"

using namespace hdi::simulation;
namespace fs = std::filesystem;

namespace {
FlyCaseResult fly(const fs::path& where) {
  FlyJobOptions opt;
  opt.folder = where.string();
  auto res = run_fly_job(opt);
  REQUIRE(res.cases.size() == 1);
  INFO(res.cases[0].status);
  REQUIRE(res.cases[0].ok);
  return res.cases[0];
}
}  // namespace

TEST_CASE("tfc3 with the reference's choices flies within 1 % and 0.5 urad of the reference's converged attitude",
          "[simulation][fly][validation]") {
  // run.dat as shipped but 385^2 adapted once (our first grid within 0.5 % of our converged 7.039 / 123.5 / -6.3):
  // issue 19's targets against the reference's converged attitude are 1 % in hm and pitch and 0.5 urad in roll.
  auto run = read_run_file(hdi::test::src("examples/tfc3/run.dat"));
  run.nx = run.ny = 385;
  const auto c = fly(hdi::test::case_folder("pin_reference", run));
  CHECK(c.models == ModelChoices::reference());
  CHECK(c.attitude.hm == Approx(7.00e-9).epsilon(0.01));
  CHECK(c.attitude.pitch == Approx(123.6e-6).epsilon(0.01));
  CHECK(c.attitude.roll == Approx(-6.1e-6).margin(0.5e-6));
  // Its own error estimate is of the size of the distance to our converged estimate (0.016 nm, 0.45 urad):
  // within 0.1 nm and 2 urad.
  CHECK(std::abs(c.err_hm) < 0.1e-9);
  CHECK(std::abs(c.err_pitch) < 2e-6);
}

TEST_CASE("tfc3 with the consistent choices at 385^2 adapted is within 0.5 % of our converged estimate",
          "[simulation][fly][validation]") {
  // Our converged estimate with the consistent drag (docs/validation.md): 7.120 nm / 121.4 urad / -5.84 urad, each
  // uncertain by about 0.005 nm / 0.2 urad / 0.16 urad (the 1537^2 estimate). 0.5 % in hm and pitch (issue 19's
  // figure for the 1-s benchmark grid); roll within 0.5 urad plus that uncertainty.
  auto run = read_run_file(hdi::test::src("examples/tfc3/run.dat"));
  run.nx = run.ny = 385;
  const auto dir = hdi::test::case_folder("pin_consistent", run);
  CaseFile cf;
  cf.run = run;
  cf.run.models = ModelChoices::consistent();
  write_case_toml((dir / "case.toml").string(), cf);
  const auto c = fly(dir / "case.toml");
  CHECK(c.models == ModelChoices::consistent());
  CHECK(c.attitude.hm == Approx(7.120e-9).epsilon(0.005));
  CHECK(c.attitude.pitch == Approx(121.4e-6).epsilon(0.005));
  CHECK(c.attitude.roll == Approx(-5.84e-6).margin(0.66e-6));
}
