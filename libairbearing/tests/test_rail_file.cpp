#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/error.hpp"
#include "test_util.hpp"

using namespace hdi::airbearing;
using hdi::InputError;

namespace {
using hdi::test::slurp;
void require_same(const SliderGeometry& a, const SliderGeometry& b, double rel = 1e-15) {
  auto near = [rel](double x, double y) { return x == Approx(y).epsilon(rel).margin(1e-300); };
  REQUIRE(near(a.length, b.length));
  REQUIRE(near(a.width, b.width));
  REQUIRE(near(a.thickness, b.thickness));
  REQUIRE(a.rails.size() == b.rails.size());
  for (std::size_t k = 0; k < a.rails.size(); ++k) {
    const auto &r = a.rails[k], &s = b.rails[k];
    REQUIRE(r.kind == s.kind);
    REQUIRE(r.vertices.size() == s.vertices.size());
    for (std::size_t i = 0; i < r.vertices.size(); ++i) {
      CHECK(near(r.vertices[i].x, s.vertices[i].x));
      CHECK(near(r.vertices[i].y, s.vertices[i].y));
    }
    // wall indices may be renumbered by a layout; the profiles they point at must agree
    for (std::size_t i = 0; i < r.wall.size(); ++i) {
      REQUIRE((r.wall[i] == 0) == (s.wall[i] == 0));
      if (r.wall[i] == 0) continue;
      const auto &p = a.wall_profiles[static_cast<std::size_t>(r.wall[i] - 1)],
                 &q = b.wall_profiles[static_cast<std::size_t>(s.wall[i] - 1)];
      REQUIRE(p.distance.size() == q.distance.size());
      for (std::size_t j = 0; j < p.distance.size(); ++j) {
        CHECK(near(p.distance[j], q.distance[j]));
        CHECK(near(p.recess[j], q.recess[j]));
      }
    }
    for (int j = 0; j < (r.kind == RailKind::Ramp ? 3 : 1); ++j) CHECK(near(r.recess[j], s.recess[j]));
  }
  CHECK(near(a.base_recess, b.base_recess));
  CHECK(near(a.taper_length, b.taper_length));
  CHECK(a.taper_angle == Approx(b.taper_angle).epsilon(1e-12).margin(1e-300));
  CHECK(near(a.crown, b.crown));
  CHECK(near(a.camber, b.camber));
  CHECK(near(a.twist, b.twist));
  REQUIRE(a.points_of_interest.size() == b.points_of_interest.size());
  for (std::size_t i = 0; i < a.points_of_interest.size(); ++i) {
    CHECK(near(a.points_of_interest[i].x, b.points_of_interest[i].x));
    CHECK(near(a.points_of_interest[i].y, b.points_of_interest[i].y));
  }
}
const RailReadOptions q300{1.25e-3, 1.0e-3, 0.3e-3};
}  // namespace

TEST_CASE("tfc3 rail.dat parses as CML 7 with 8 rails, 4 wall profiles and its 4 points", "[airbearing][rail]") {
  auto f = read_rail_file(hdi::test::tfc3_rail());
  const auto& g = f.geometry;
  CHECK(f.layout == RailLayout::Cml7);
  CHECK(g.length == 8.5e-4);
  CHECK(g.width == 7.0e-4);
  CHECK(g.thickness == 2.3e-4);
  REQUIRE(g.rails.size() == 8);
  REQUIRE(g.wall_profiles.size() == 4);
  CHECK(g.rails[0].vertices.size() == 40);
  CHECK(g.rails[2].vertices.size() == 21);
  CHECK(g.rails[4].vertices.size() == 16);
  CHECK(g.rails[0].recess[0] == 1e-7);
  CHECK(g.rails[3].recess[0] == 2e-8);
  CHECK(g.rails[3].wall == std::vector<int>{0, 0, 2, 2, 2, 2, 2, 2, 0});
  CHECK(g.wall_profiles[2].distance.size() == 9);
  CHECK(g.wall_profiles[2].recess.back() == 1.6e-6);
  CHECK(g.base_recess == 1.6e-6);
  CHECK(g.taper_length == 0.0);
  CHECK(g.crown == 1.5e-8);
  CHECK(g.camber == 5e-9);
  CHECK(g.twist == 0.0);
  REQUIRE(g.points_of_interest.size() == 4);
  const double px[4] = {8.3e-4, 8.2e-4, 8.1e-4, 7.0e-4}, py[4] = {3.5e-4, 3.5e-4, 3.5e-4, 4.0e-5};
  for (int i = 0; i < 4; ++i) {
    CHECK(g.points_of_interest[static_cast<std::size_t>(i)].x == px[i]);
    CHECK(g.points_of_interest[static_cast<std::size_t>(i)].y == py[i]);
  }
  CHECK(f.warnings.empty());
}

TEST_CASE("the CML Air manual's sample rail.dat parses", "[airbearing][rail]") {
  auto f = read_rail_file(hdi::test::data("cmlair_manual_sample_rail.dat"));
  const auto& g = f.geometry;
  CHECK(g.length == 2.05e-3);
  CHECK(g.width == 1.6e-3);
  REQUIRE(g.rails.size() == 4);
  REQUIRE(g.wall_profiles.size() == 2);
  CHECK(g.wall_profiles[1].distance == std::vector<double>{-1e-5, -5e-6, 0.0, 5e-6, 1e-5});
  CHECK(g.taper_length == 2e-4);
  CHECK(g.taper_angle == 1e-2);
  CHECK(g.base_recess == 4e-6);
  CHECK(g.crown == 2e-8);
  CHECK(g.camber == 2e-8);
  CHECK(g.points_of_interest.size() == 4);
}

TEST_CASE("a quick300 rail.dat parses with normalized coordinates and its recess table", "[airbearing][rail]") {
  auto f = read_rail_file(hdi::test::data("quick300_sample_rail.dat"), q300);
  const auto& g = f.geometry;
  CHECK(f.layout == RailLayout::Quick300);
  REQUIRE(g.rails.size() == 3);
  CHECK(g.rails[0].vertices[1].x == Approx(1.25e-3));
  CHECK(g.rails[0].vertices[2].y == Approx(0.3 * 1.25e-3));
  CHECK(g.rails[0].recess[0] == 0.0);
  CHECK(g.rails[1].recess[0] == 2e-7);
  CHECK(g.rails[2].kind == RailKind::Ramp);
  CHECK(g.rails[2].recess[0] == 2e-6);
  REQUIRE(g.wall_profiles.size() == 1);  // the one rail with a wall profile
  CHECK(g.rails[1].wall == std::vector<int>{1, 1, 1, 1});
  CHECK(g.wall_profiles[0].distance[2] == Approx(0.01 * 1.25e-3));
  CHECK(g.base_recess == 2.5e-6);
  CHECK(g.taper_length == Approx(0.02 * 1.25e-3));
  CHECK(std::tan(g.taper_angle) * g.taper_length == Approx(1e-6));  // depth at the leading edge
  CHECK(g.crown == 1e-8);
  CHECK(g.twist == 2e-9);   // quick300 order: crown, twist, camber
  CHECK(g.camber == 3e-9);
  CHECK(g.points_of_interest[1].y == Approx(0.7 * 1.25e-3));
}

TEST_CASE("a quick300 file without the slider size is refused with a clear message", "[airbearing][rail]") {
  try {
    read_rail_file(hdi::test::data("quick300_sample_rail.dat"));
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("quick300") != std::string::npos);
    CHECK(std::string(e.what()).find("length") != std::string::npos);
  }
}

TEST_CASE("read -> write -> read keeps the geometry in every layout", "[airbearing][rail]") {
  struct Case {
    std::string path;
    RailReadOptions opt;
  };
  for (const auto& c : {Case{hdi::test::tfc3_rail(), {}}, Case{hdi::test::data("cmlair_manual_sample_rail.dat"), {}},
                        Case{hdi::test::data("quick300_sample_rail.dat"), q300}}) {
    auto a = read_rail_file(c.path, c.opt);
    for (auto layout : {RailLayout::Quick300, RailLayout::Quick400, RailLayout::Cml7}) {
      std::string text;
      try {
        text = layout == a.layout ? format_rail_file(a.geometry, layout, a.header1, a.header2)
                                   : format_rail_file(a.geometry, layout);
      } catch (const hdi::ConfigError&) {
        // tfc3 uses several wall profiles within one rail, which quick300 cannot express
        CHECK(layout == RailLayout::Quick300);
        CHECK(c.path == hdi::test::tfc3_rail());
        continue;
      }
      auto b = parse_rail_file("roundtrip", text, {a.geometry.length, a.geometry.width, a.geometry.thickness});
      INFO(c.path << " as " << to_string(layout));
      CHECK(b.layout == layout);
      require_same(a.geometry, b.geometry);
    }
  }
}

TEST_CASE("writing tfc3 unchanged reproduces the reference's numbers and layout", "[airbearing][rail]") {
  auto a = read_rail_file(hdi::test::tfc3_rail());
  std::string text = format_rail_file(a.geometry, RailLayout::Cml7, a.header1, a.header2);
  // Compare token by token with the original file: same values in the same order.
  auto tokens = [](const std::string& s) {
    std::vector<std::string> t;
    std::istringstream in(s);
    for (std::string w; in >> w;) t.push_back(w);
    return t;
  };
  auto orig = tokens(slurp(hdi::test::tfc3_rail())), mine = tokens(text);
  REQUIRE(orig.size() == mine.size());
  for (std::size_t i = 0; i < orig.size(); ++i) {
    INFO("token " << i);
    CHECK(orig[i] == mine[i]);
  }
}

TEST_CASE("numbers are written as the CML tools write them", "[airbearing][rail]") {
  CHECK(format_cml_real(1.5e-6) == "1.5000E-006");
  CHECK(format_cml_real(0.0) == "0.0000E+000");
  CHECK(format_cml_real(-3.29e-5) == "-3.2900E-005");
  CHECK(format_cml_real(1.0 / 3.0) == "3.333333333333333E-001");
}

namespace {
std::string tfc3_with(const std::string& from, const std::string& to) {
  std::string text = slurp(hdi::test::tfc3_rail());
  auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}
void check_error(const std::string& text, int line, const std::string& field, const std::string& fragment) {
  try {
    parse_rail_file("bad.dat", text);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    INFO(e.what());
    CHECK(e.file() == "bad.dat");
    CHECK(e.line() == line);
    CHECK(e.field() == field);
    CHECK(std::string(e.what()).find(fragment) != std::string::npos);
  }
}
}  // namespace

TEST_CASE("malformed rail.dat files name the file the line and the field", "[airbearing][rail][errors]") {
  SECTION("a non-number") {
    check_error(tfc3_with("8.3790E-004      3.2900E-005      3", "8.3790E-004      3.29OOE-005      3"), 12,
                "rail 1 point 7 y", "expected a finite real number, found '3.29OOE-005'");
  }
  SECTION("a slider size that is no slider's") {
    check_error(tfc3_with("8.5000E-004      7.0000E-004", "8.5000E+026      7.0000E-004"), 3, "slider length",
                "expected a size in [1e-5, 0.1] m");
    check_error(tfc3_with("8.5000E-004      7.0000E-004", "8.5000E-004      0.0000E+000"), 3, "slider width",
                "expected a size in [1e-5, 0.1] m");
  }
  SECTION("a wrong rail count runs into the next section") {
    check_error(tfc3_with(" 8                4", " 9                4"), 143, "rail 9 style",
                "expected 1 (step) or 0 (ramp), found 7");
  }
  SECTION("a wall profile index beyond the profiles") {
    check_error(tfc3_with("1.5000E-006      2.7300E-005      3", "1.5000E-006      2.7300E-005      7"), 7,
                "rail 1 point 2 wall profile index", "expected 0 (vertical wall) to 4");
  }
  SECTION("a truncated file") {
    std::string text = slurp(hdi::test::tfc3_rail());
    text.resize(text.find(" 5 7 9 7"));
    check_error(text, 142, "wall profile 1 number of points", "unexpected end of file");
  }
  SECTION("a self-intersecting rail") {
    // swap two vertices of rail 6 (a 9-point polygon whose header is line 110) to make a bow tie
    auto text = tfc3_with("5.6000E-004      1.5000E-005      0             \n6.9910E-004      1.5000E-005      2",
                          "6.9910E-004      1.5000E-005      0             \n5.6000E-004      1.5000E-005      2");
    check_error(text, 110, "rail 6", "self-intersects");
  }
  SECTION("a degenerate rail") {
    std::string text = "CML Version 7.0  RAIL.DAT  4.26\nREPORT\n1e-3 1e-3 2e-4\n 1 0\n 3 1\n"
                       "1e-4 1e-4 0\n2e-4 2e-4 0\n3e-4 3e-4 0\n0\n\n0 0 1e-6\n0 0 0\n0.5e-3\n0.5e-3\n";
    check_error(text, 5, "rail 1", "degenerate");
  }
  SECTION("a rail outside the slider") {
    check_error(tfc3_with("8.3970E-004      4.0300E-005      3", "8.6970E-004      4.0300E-005      3"), 13,
                "rail 1 point 8", "lies outside the slider");
  }
  SECTION("heights no slider has (they used to give infinite offsets and NaN loads)") {
    check_error(tfc3_with("1.0000E-007\n 9                1", "1.0000E+300\n 9                1"), 0, "geometry",
                "recess 1e+300 m is beyond 1 mm");
    check_error(tfc3_with("1.5000E-008      5.0000E-009", "1.5000E+300      5.0000E-009"), 0, "geometry",
                "crown, camber and twist must be finite and within 1 mm");
  }
  SECTION("trailing garbage after the points of interest") {
    check_error(slurp(hdi::test::tfc3_rail()) + "1 2 3\n", 156, "end of file", "extra data");
  }
  SECTION("mismatched point-of-interest lines") {
    check_error(tfc3_with(" 3.5000E-004  3.5000E-004  3.5000E-004  4.0000E-005", " 3.5000E-004  3.5000E-004"), 155,
                "points of interest y", "expected 4 y coordinates");
  }
}
