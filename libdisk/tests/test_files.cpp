// Readers of a#.dat / w#.dat and wave.def: values, and errors that name file, line and field.
#include <catch2/catch.hpp>

#include "hdi/core/error.hpp"
#include "hdi/core/units.hpp"
#include "hdi/disk/profile_files.hpp"
#include "test_util.hpp"

using namespace hdi::disk;
using hdi::test::disk_data;

namespace {
template <class F>
hdi::InputError input_error(F&& f) {
  try {
    f();
  } catch (const hdi::InputError& e) {
    return e;
  }
  FAIL("no InputError");
  return hdi::InputError("", 0, "", "");
}
}  // namespace

TEST_CASE("Asperity profile file a1.dat gives its radii and heights", "[disk][files]") {
  auto p = read_radial_profile(disk_data("a1.dat"));
  CHECK(p.radius == std::vector<double>{0.0, 1e-6, 2e-6});
  CHECK(p.height == std::vector<double>{5e-9, 2.5e-9, 0.0});
  CHECK(p(0.5e-6) == Approx(3.75e-9));
  CHECK(profile_file_path("case", 'a', 1) == "case/a1.dat");
  CHECK(profile_number(2.0, "aamp") == 2);
  CHECK_THROWS_WITH(profile_number(1.5, "aamp"), Catch::Contains("aamp"));
}

TEST_CASE("Profile files with too few or unordered points are refused with file line and field", "[disk][files]") {
  auto e = input_error([] { read_radial_profile(disk_data("a_short.dat")); });
  CHECK_THAT(e.file(), Catch::Contains("a_short.dat"));
  CHECK(e.line() == 1);
  CHECK(e.field() == "number of points");
  e = input_error([] { read_radial_profile(disk_data("a_unsorted.dat")); });
  CHECK(e.line() == 4);
  CHECK(e.field() == "point 3 radius");
  e = input_error([] { read_radial_profile(disk_data("a_truncated.dat")); });
  CHECK(e.field() == "point 3 radius");
}

TEST_CASE("One dimensional wave.def gives the track profile", "[disk][files][track]") {
  auto t = read_track_profile(disk_data("wave1d.def"));
  CHECK(t.first_position() == 0.0);
  CHECK(t.height(1.5e-3, 0.0) == Approx(0.5e-9));
  CHECK(t.height(2.5e-3, 1.0) == Approx(-0.5e-9));
  auto t3 = read_track_profile(disk_data("wave1d.def"), 3);
  CHECK(t3.height(5e-3, 0) == Approx(-1e-9));  // nfx = 3 stops at the third point; end value holds
  auto e = input_error([] { read_track_profile(disk_data("wave1d.def"), 6); });
  CHECK(e.field() == "point 5 position");
}

TEST_CASE("Two dimensional wave.def reads heights in nm across line breaks", "[disk][files][track]") {
  auto t = read_track_profile_2d(disk_data("wave2d.def"), 3, 3);
  REQUIRE(t.is_two_dimensional());
  CHECK(t.height(1e-3, 20.1e-3) == Approx(5e-9));
  CHECK(t.height(2e-3, 20.2e-3) == Approx(9e-9));
  CHECK(t.height(0.5e-3, 20.0e-3) == Approx(2.5e-9));  // between x(1) and x(2)
  auto e = input_error([] { read_track_profile_2d(disk_data("wave2d.def"), 3, 4); });
  CHECK_THAT(e.field(), Catch::Contains("y("));
}
