#include <catch2/catch.hpp>

#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/error.hpp"
#include "hdi/simulation/sensitivity.hpp"

using namespace hdi::simulation;
using hdi::airbearing::SliderGeometry;
using hdi::airbearing::WallProfile;
using Catch::Detail::Approx;

namespace {
SliderGeometry plain_slider() {
  SliderGeometry s;
  s.length = 1e-3, s.width = 0.7e-3, s.base_recess = 2e-6, s.crown = 10e-9, s.taper_length = 0.1e-3;
  WallProfile to_base;  // from the rail top (0) down to the base recess
  to_base.distance = {0, 5e-6, 10e-6}, to_base.recess = {0, 1e-6, 2e-6};
  WallProfile other;  // ends at 0.5 um: not tied to the base recess
  other.distance = {0, 4e-6}, other.recess = {0, 0.5e-6};
  s.wall_profiles = {to_base, other};
  return s;
}
}  // namespace

TEST_CASE("no increment gives the base case only", "[simulation][sensitivity]") {
  RunFile run;
  run.f0 = 2.5e-3;
  auto cases = sensitivity_cases(run, plain_slider());
  REQUIRE(cases.size() == 1);
  CHECK(cases[0].sign == 0);
  CHECK(cases[0].label() == "base");
}

TEST_CASE("each increment adds a minus and a plus case in run.dat order", "[simulation][sensitivity]") {
  RunFile run;
  run.f0 = 2.5e-3, run.xfs = 0.3, run.yfs = -0.1;
  run.crowninc = 2e-9, run.loadinc = 0.5e-3, run.rtrqinc = 0.05, run.tlnginc = 10e-6;
  auto cases = sensitivity_cases(run, plain_slider());
  REQUIRE(cases.size() == 9);
  // the manual's example: base crown 10 nm, increment 2 nm -> 10, 8 and 12 nm (the reference's result.dat runs
  // SENSI. NO. -1 before +1)
  CHECK(cases[0].slider.crown == Approx(10e-9));
  CHECK(cases[1].parameter == "crown");
  CHECK(cases[1].sign == -1);
  CHECK(cases[1].slider.crown == Approx(8e-9));
  CHECK(cases[2].slider.crown == Approx(12e-9));
  CHECK(cases[3].parameter == "taper_length");
  CHECK(cases[3].slider.taper_length == Approx(0.09e-3));
  CHECK(cases[4].slider.taper_length == Approx(0.11e-3));
  CHECK(cases[5].f0 == Approx(2.0e-3));
  CHECK(cases[6].f0 == Approx(3.0e-3));
  CHECK(cases[7].parameter == "roll_torque");
  CHECK(cases[7].yfs == Approx(-0.15));
  CHECK(cases[8].yfs == Approx(-0.05));
  // the other parameters are untouched in every case
  for (const auto& c : cases) CHECK(c.xfs == Approx(0.3));
  CHECK(cases[6].slider.crown == Approx(10e-9));
}

TEST_CASE("a base recess change moves the walls that end at the base recess", "[simulation][sensitivity]") {
  const auto s = plain_slider();
  SECTION("fixed width scales depths only") {
    auto t = with_base_recess(s, 3e-6, false);
    CHECK(t.base_recess == Approx(3e-6));
    REQUIRE(t.wall_profiles[0].recess.size() == 3);
    CHECK(t.wall_profiles[0].recess[1] == Approx(1.5e-6));
    CHECK(t.wall_profiles[0].recess[2] == Approx(3e-6));
    CHECK(t.wall_profiles[0].distance[2] == Approx(10e-6));
    CHECK(t.wall_profiles[1].recess[1] == Approx(0.5e-6));  // not tied to the base recess
  }
  SECTION("proportional keeps the wall angle") {
    auto t = with_base_recess(s, 3e-6, true);
    CHECK(t.wall_profiles[0].distance[2] == Approx(15e-6));
    CHECK(t.wall_profiles[0].recess[2] == Approx(3e-6));
    const double slope0 = s.wall_profiles[0].recess[1] / s.wall_profiles[0].distance[1];
    const double slope1 = t.wall_profiles[0].recess[1] / t.wall_profiles[0].distance[1];
    CHECK(slope1 == Approx(slope0));
  }
  SECTION("a base recess above the wall top is refused") {
    CHECK_THROWS_AS(with_base_recess(s, -1e-6, false), hdi::ConfigError);
  }
}

TEST_CASE("sensitivity cases of the tfc3 slider keep a valid geometry", "[simulation][sensitivity]") {
  auto slider = hdi::airbearing::read_rail_file(std::string(HDI_SOURCE_DIR) + "/examples/tfc3/rail.dat").geometry;
  RunFile run;
  run.f0 = 0.8e-3;
  run.recessinc = 0.1e-6, run.twistinc = 1e-9, run.iwscale = 1;
  auto cases = sensitivity_cases(run, slider);
  REQUIRE(cases.size() == 5);
  for (const auto& c : cases) CHECK(c.slider.validate().empty());
  CHECK(cases[4].slider.base_recess == Approx(slider.base_recess + 0.1e-6));
  CHECK(cases[2].slider.twist == Approx(slider.twist + 1e-9));
}
