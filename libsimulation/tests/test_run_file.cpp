#include <catch2/catch.hpp>
#include <fstream>
#include <sstream>

#include "hdi/core/error.hpp"
#include "hdi/simulation/run_file.hpp"

using namespace hdi::simulation;

namespace {
std::string src(const std::string& rel) { return std::string(HDI_SOURCE_DIR) + "/" + rel; }
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST_CASE("tfc3 run.dat parses with every section", "[simulation][run]") {
  auto f = read_run_file(src("examples/tfc3/run.dat"));
  CHECK(f.istiff == 1);
  CHECK(f.isolv == 1);
  CHECK(f.iadpt == 1);
  CHECK(f.hm == 5e-9);
  CHECK(f.pitch == 1e-4);
  REQUIRE(f.radii.size() == 1);
  CHECK(f.radii[0] == 0.027);
  CHECK(f.skews_deg[0] == 5.5);
  CHECK(f.rpms[0] == 1e4);
  CHECK(f.altitudes == std::vector<double>{0.0});
  CHECK(f.f0 == 8e-4);
  CHECK(f.xf0 == 6.3e-5);
  CHECK(f.xfs == 0.32);
  CHECK(f.nx == 193);
  CHECK(f.ny == 193);
  CHECK(f.dxr == std::vector<double>{1.0});
  CHECK(f.difmax_x == 100);
  CHECK(f.iadaptmode_x == 1);
  CHECK(f.ischeme == 2);
  CHECK(f.imodel == 3);
  CHECK(f.mgnest == 4);
  CHECK(f.stdasp == 3e-10);
  CHECK(f.pratio == 0.3);
  CHECK(f.iwscale == 1);
  CHECK(f.has_additional);
  CHECK(f.use_standard_air == 1);
  CHECK(f.has_humidity);
  CHECK(f.temperature == 25.0);
  CHECK(f.comments.find("PTorque value changed") != std::string::npos);
  CHECK(f.warnings.empty());
}

TEST_CASE("the manual's run.dat sample parses despite its wrapped lines", "[simulation][run]") {
  auto f = read_run_file(src("libsimulation/tests/data/cmlair_manual_sample_run.dat"));
  CHECK(f.hm == 5e-8);
  CHECK(f.altitudes.empty());
  CHECK(f.f0 == 3.5e-3);
  CHECK(f.usestiff == 0);
  CHECK(f.skr == 1.745e-5);
  CHECK(f.nx == 145);
  CHECK(f.accommodation == 1.0);
  CHECK(f.mgnest == 4);
  CHECK(f.icmodel == 1);
  CHECK_FALSE(f.has_use_standard_air);
  CHECK(f.comments == "\"This is a test case.\"");
}

TEST_CASE("an unknown block after frcoe and pratio is skipped with a warning", "[simulation][run]") {
  std::string text = slurp(src("examples/tfc3/run.dat"));
  const std::string anchor = " 0.3            0.3           \n";
  auto pos = text.find(anchor);
  REQUIRE(pos != std::string::npos);
  text.insert(pos + anchor.size(), "SBL_params\n 1  2.5E-9  0.5\n");
  auto f = parse_run_file("sbl.dat", text);
  REQUIRE(f.warnings.size() == 1);
  CHECK(f.warnings[0].find("SBL_params") != std::string::npos);
  CHECK(f.crowninc == 0.0);
  CHECK(f.iwscale == 1);
}

TEST_CASE("run.dat round trip keeps every value", "[simulation][run]") {
  for (auto path : {src("examples/tfc3/run.dat"), src("libsimulation/tests/data/cmlair_manual_sample_run.dat")}) {
    auto a = read_run_file(path);
    auto b = parse_run_file("roundtrip", format_run_file(a));
    INFO(path);
    CHECK(b.hm == a.hm);
    CHECK(b.radii == a.radii);
    CHECK(b.skews_deg == a.skews_deg);
    CHECK(b.altitudes == a.altitudes);
    CHECK(b.f0 == a.f0);
    CHECK(b.usestiff == a.usestiff);
    CHECK(b.xfs == a.xfs);
    CHECK(b.nx == a.nx);
    CHECK(b.dyr == a.dyr);
    CHECK(b.iadaptmode_x == a.iadaptmode_x);
    CHECK(b.akmax == a.akmax);
    CHECK(b.const_b == a.const_b);
    CHECK(b.frcoe == a.frcoe);
    CHECK(b.recessinc == a.recessinc);
    CHECK(b.use_standard_air == a.use_standard_air);
    CHECK(b.has_humidity == a.has_humidity);
    CHECK(b.comments == a.comments);
  }
}

TEST_CASE("a bad run.dat value names the file the line and the field", "[simulation][run][errors]") {
  std::string text = slurp(src("examples/tfc3/run.dat"));
  auto pos = text.find("1.0135E+005");
  text.replace(pos, 11, "1.0l35E+005");
  try {
    parse_run_file("bad_run.dat", text);
    FAIL("expected an InputError");
  } catch (const hdi::InputError& e) {
    CHECK(e.line() == 22);
    CHECK(e.field() == "p0");
  }
  // Mistyped numbers that start with a letter are values, not label lines: the error names their own line, field
  // and token (they used to be taken for a label, and the error named the next section header instead).
  struct Typo {
    std::string from, to, field;
    int line;
  };
  for (const Typo& t : {Typo{"1.0135E+005", "NaN", "p0", 22}, Typo{"3.2000E-001", "O.3200E+000", "xfs", 27},
                        Typo{"2.7000E-002", "e.7000E-002", "radius 1", 13}, Typo{" 193     193", " x     193", "nx", 30},
                        Typo{"1.0135E+005", "x", "p0", 22},
                        // a lone word in place of a whole value line (it used to be taken for a second label line)
                        Typo{" 193     193", "abc", "nx", 30}, Typo{"2.7000E-002", "abc", "radius 1", 13},
                        Typo{"8.0000E-004    6.3000E-005    0.0000E+000    0.0000E+000    0.0000E+000    0", "fzero",
                             "f0", 25},
                        Typo{" 2              3             1.0000E-007    6.0000E+000    6.0000E+000    1.0000E+000   4",
                             "two", "ischeme", 60}}) {
    std::string typo = slurp(src("examples/tfc3/run.dat"));
    typo.replace(typo.find(t.from), t.from.size(), t.to);
    try {
      parse_run_file("typo.dat", typo);
      FAIL("expected an InputError for " + t.to);
    } catch (const hdi::InputError& e) {
      CHECK(e.line() == t.line);
      CHECK(e.field() == t.field);
      std::istringstream first(t.to);
      std::string token;
      first >> token;  // the mistyped token itself
      CHECK(std::string(e.what()).find("found '" + token + "'") != std::string::npos);
    }
  }
  // Values left over on a record's line are dropped, as the reference does, but said.
  std::string extra = slurp(src("examples/tfc3/run.dat"));
  const std::string att = "5.0000E-009    1.0000E-004    0.0000E+000   \n";
  REQUIRE(extra.find(att) != std::string::npos);
  extra.replace(extra.find(att), att.size(), "5.0000E-009    1.0000E-004    0.0000E+000   7.7\n");
  const auto ef = parse_run_file("extra.dat", extra);
  CHECK(ef.roll == 0.0);
  REQUIRE(ef.warnings.size() == 1);
  CHECK(ef.warnings[0].rfind("extra.dat:8: 1 value(s) after field 'roll' ignored ('7.7')", 0) == 0);
  CHECK(parse_run_file("plain.dat", slurp(src("examples/tfc3/run.dat"))).warnings.empty());
  // Label lines with spaced units or an '=' stay labels (words, not numbers, are the majority of their tokens).
  std::string spaced = slurp(src("examples/tfc3/run.dat"));
  const std::string lab = "xfs(\xB5NM)       yfs(\xB5NM)";  // Latin-1 micro signs, as in the file
  REQUIRE(spaced.find(lab) != std::string::npos);
  spaced.replace(spaced.find(lab), lab.size(), "xfs (uNM) = yfs (uNM)");
  CHECK(parse_run_file("spaced.dat", spaced).xfs == 0.32);
  // A Fortran repeat count reads as the values it stands for.
  std::string repeated = slurp(src("examples/tfc3/run.dat"));
  const std::string sens = "0.0000E+000    0.0000E+000    0.0000E+000   \ntlnginc";
  REQUIRE(repeated.find(sens) != std::string::npos);
  repeated.replace(repeated.find(sens), sens.size(), "2*1.5E-9 0.0\ntlnginc");
  const auto rf = parse_run_file("repeat.dat", repeated);
  CHECK(rf.crowninc == 1.5e-9);
  CHECK(rf.camberinc == 1.5e-9);
  CHECK(rf.twistinc == 0.0);
  std::string missing = slurp(src("examples/tfc3/run.dat"));
  missing.erase(missing.find("***************Air Parameters"), 0);
  auto cut = missing.find("***************Air Parameters");
  missing = missing.substr(0, cut);
  CHECK_THROWS_AS(parse_run_file("short.dat", missing), hdi::InputError);
}

TEST_CASE("an unknown section with its own header line is skipped with a warning", "[simulation][run]") {
  std::string text = slurp(src("examples/tfc3/run.dat"));
  const std::string anchor = " 0.3            0.3           \n";
  auto pos = text.find(anchor);
  REQUIRE(pos != std::string::npos);
  text.insert(pos + anchor.size(), "***************SBL_params***************\nnsbl  hsbl(m)  ratio\n 1  2.5E-9  0.5\n");
  auto f = parse_run_file("sbl_header.dat", text);
  REQUIRE(f.warnings.size() == 1);
  CHECK(f.warnings[0].find("SBL_params") != std::string::npos);
  CHECK(f.warnings[0].find("68-70") != std::string::npos);  // the header and its two lines
  CHECK(f.iwscale == 1);
  CHECK(f.use_standard_air == 1);  // the sections after it are still read
  // a known section out of its place is not skipped: it is an error naming what was expected there
  std::string swapped = slurp(src("examples/tfc3/run.dat"));
  swapped.insert(swapped.find(anchor) + anchor.size(), "***************Runs***************\n");
  try {
    parse_run_file("swapped.dat", swapped);
    FAIL("expected an InputError");
  } catch (const hdi::InputError& e) {
    CHECK(e.field() == "Sensitivities");
    CHECK(e.line() == 68);
  }
  // nor after the sensitivities, where the rest of the file would otherwise be dropped
  std::string late = slurp(src("examples/tfc3/run.dat"));
  late.insert(late.find("***********************Additional"), "***************Runs***************\n");
  try {
    parse_run_file("late.dat", late);
    FAIL("expected an InputError");
  } catch (const hdi::InputError& e) {
    CHECK(e.line() == 77);
    CHECK(std::string(e.what()).find("Runs") != std::string::npos);
  }
}

TEST_CASE("run.dat values the reference cannot use are refused with their line and field", "[simulation][run][errors]") {
  auto expect_error = [](std::string text, const std::string& from, const std::string& to, int line,
                         const std::string& field) {
    const auto pos = text.find(from);
    REQUIRE(pos != std::string::npos);
    text.replace(pos, from.size(), to);
    try {
      parse_run_file("bad.dat", text);
      FAIL("expected an InputError for " << field);
    } catch (const hdi::InputError& e) {
      CHECK(e.line() == line);
      CHECK(e.field() == field);
    }
  };
  const std::string tfc3 = slurp(src("examples/tfc3/run.dat"));
  // an altitude above the troposphere of the standard atmosphere the air is taken from
  expect_error(tfc3, "altitudes(m)\n   0.0000E+000", "altitudes(m)\n   2.0000E+004", 19, "altitude 1");
  // a Sort Runs code that is none of the manual's orders
  expect_error(tfc3, " 1             1              1              0 ", " 1             1              1              7 ",
               11, "sort");
  // flags are 0 or 1, codes whole numbers in their range (checked before any conversion), and the values every
  // run needs are usable
  expect_error(tfc3, "istiff isolv   ioldg   iadpt   isave\n 1 ", "istiff isolv   ioldg   iadpt   isave\n 2 ", 5,
               "istiff");
  expect_error(tfc3, "8.0000E-004    6.3000E-005    0.0000E+000    0.0000E+000    0.0000E+000    0",
               "8.0000E-004    6.3000E-005    0.0000E+000    0.0000E+000    0.0000E+000    1e30", 25, "usestiff");
  expect_error(tfc3, "1.0000E-004    1.7450E-005", "0.0000E+000    1.7450E-005", 27, "emax");
  expect_error(tfc3, " 0             3.0000E-010", " 1e30          3.0000E-010", 63, "icmodel");
  expect_error(tfc3, "radii(m)\n   2.7000E-002", "radii(m)\n   0.0000E+000", 13, "radii");
  expect_error(tfc3, "RPMs\n   1.0000E+004", "RPMs\n  -1.0000E+004", 17, "rpms");
  // finite but absurd values that used to reach the solver and come back as NaN loads
  expect_error(tfc3, "radii(m)\n   2.7000E-002", "radii(m)\n   2.7000E+300", 13, "radii");
  expect_error(tfc3, "RPMs\n   1.0000E+004", "RPMs\n   1.0000E-300", 17, "rpms");  // 3e-302 m/s at 27 mm
  expect_error(tfc3, "1.0135E+005    5.5300E-008", "1.0135E+300    5.5300E-008", 22, "p0");
  expect_error(tfc3, "3.2000E-001    0.0000E+000    1.0000E-004", "3.2000E+300    0.0000E+000    1.0000E-004", 27,
               "xfs");
  expect_error(tfc3, "8.0000E-004    6.3000E-005", "8.0000E+300    6.3000E-005", 25, "f0");
  expect_error(tfc3, " 100            50 ", " 1e300          50 ", 47, "difmax_x");
  expect_error(tfc3, "  0              25.000000", "  0              -300.00000", 81, "temperature");
}

TEST_CASE("a run.dat that ends its Sensitivities block without iwscale keeps the proportional default",
          "[simulation][run]") {
  std::string text = slurp(src("examples/tfc3/run.dat"));
  const auto pos = text.find("iwscale\n 1\n");
  REQUIRE(pos != std::string::npos);
  text.erase(pos, std::string("iwscale\n 1\n").size());
  auto f = parse_run_file("noiw.dat", text);
  CHECK(f.iwscale == 1);
  CHECK(f.warnings.empty());  // no base recess sensitivity: nothing depends on it
  CHECK(f.use_standard_air == 1);
  // with a base recess sensitivity the default matters: it is said
  const auto label = text.find("recessinc(m)");
  REQUIRE(label != std::string::npos);
  const auto line = text.find('\n', label) + 1;
  text.replace(line, text.find('\n', line) - line, "0.0000E+000    0.0000E+000    1.0000E-007");
  auto g = parse_run_file("noiw2.dat", text);
  CHECK(g.recessinc == 1e-7);
  REQUIRE(g.warnings.size() == 1);
  CHECK(g.warnings[0].find("iwscale") != std::string::npos);
}

TEST_CASE("run.dat round trip keeps every field of a file that sets them all", "[simulation][run]") {
  RunFile a;
  a.header1 = "CML Version 7.0  RUN.DAT  4.24", a.header2 = "a header with \xB5m (Latin-1)";
  a.istiff = 1, a.isolv = 0, a.ioldg = 1, a.iadpt = 1, a.isave = 1;
  a.hm = 12.5e-9, a.pitch = 150e-6, a.roll = -3e-6;
  a.radii = {15e-3, 22.5e-3, 30e-3}, a.skews_deg = {-8.25, 1.5, 12.0}, a.rpms = {5400, 7200}, a.altitudes = {0, 1500};
  a.sort = 2;
  a.p0 = 1.0e5, a.mean_free_path = 60e-9, a.viscosity = 1.81e-5;
  a.f0 = 2.5e-3, a.xf0 = 1.5e-5, a.yf0 = -2e-6, a.psa = 1e-3, a.rsa = -2e-4, a.usestiff = 1;
  a.xfs = 0.25, a.yfs = -0.125, a.emax = 2e-4, a.skp = 2e-5, a.skr = 3e-5;
  a.nx = 161, a.ny = 97, a.nsx = 3, a.nsy = 2, a.isymm = 0;
  a.xnt = {0.2e-3, 0.8e-3}, a.nxt = {40, 140}, a.dxr = {1.0, 1.05, 0.95};
  a.ynt = {0.35e-3}, a.nyt = {49}, a.dyr = {1.1, 0.9};
  a.difmax_x = 80, a.decay_x = 30, a.ipmax_x = 1, a.iadaptmode_x = 0;
  a.difmax_y = 20, a.decay_y = 40, a.ipmax_y = 1;
  a.x_regions = {{0.1e-3, 0.2e-3, 2.0}, {0.7e-3, 0.8e-3, 3.0}}, a.y_regions = {{0.3e-3, 0.4e-3, 1.5}};
  a.ischeme = 1, a.imodel = 2, a.mgnest = 3, a.akmax = 1e-8, a.beta = 5, a.gamma = 7, a.accommodation = 0.9;
  a.icmodel = 2, a.stdasp = 3.5e-10, a.dnsasp = 2e12, a.const_a = 2e-19, a.const_b = 3e-76;
  a.rdsasp = 2e-8, a.eyoung = 1.1e11, a.yldstr = 5e9, a.elecpot = 0.25, a.frcoe = 0.2, a.pratio = 0.25;
  a.crowninc = 1e-9, a.camberinc = 2e-9, a.twistinc = 3e-9, a.tlnginc = 1e-5, a.tanginc = 1e-3, a.loadinc = 1e-4;
  a.ptrqinc = 0.05, a.rtrqinc = 0.06, a.recessinc = 1e-7, a.iwscale = 0;
  a.has_additional = true, a.output_shear = 1, a.use_imf = 1, a.has_use_standard_air = true, a.use_standard_air = 1;
  a.has_humidity = true, a.do_humidity = 1, a.temperature = 45.5, a.humidity = 30.25;
  a.comments = "two lines\nof comment";
  const auto b = parse_run_file("all.dat", format_run_file(a));
  CHECK(b.warnings.empty());
  CHECK(b.header1 == a.header1);
  CHECK(b.header2 == a.header2);
  CHECK((std::vector<int>{b.istiff, b.isolv, b.ioldg, b.iadpt, b.isave}) == std::vector<int>{1, 0, 1, 1, 1});
  CHECK((std::vector<double>{b.hm, b.pitch, b.roll}) == std::vector<double>{a.hm, a.pitch, a.roll});
  CHECK(b.radii == a.radii);
  CHECK(b.skews_deg == a.skews_deg);
  CHECK(b.rpms == a.rpms);
  CHECK(b.altitudes == a.altitudes);
  CHECK(b.sort == 2);
  CHECK((std::vector<double>{b.p0, b.mean_free_path, b.viscosity}) ==
        std::vector<double>{a.p0, a.mean_free_path, a.viscosity});
  CHECK((std::vector<double>{b.f0, b.xf0, b.yf0, b.psa, b.rsa, b.xfs, b.yfs, b.emax, b.skp, b.skr}) ==
        std::vector<double>{a.f0, a.xf0, a.yf0, a.psa, a.rsa, a.xfs, a.yfs, a.emax, a.skp, a.skr});
  CHECK(b.usestiff == 1);
  CHECK((std::vector<int>{b.nx, b.ny, b.nsx, b.nsy, b.isymm}) == std::vector<int>{161, 97, 3, 2, 0});
  CHECK(b.xnt == a.xnt);
  CHECK(b.nxt == a.nxt);
  CHECK(b.dxr == a.dxr);
  CHECK(b.ynt == a.ynt);
  CHECK(b.nyt == a.nyt);
  CHECK(b.dyr == a.dyr);
  CHECK((std::vector<double>{b.difmax_x, b.decay_x, b.difmax_y, b.decay_y}) ==
        std::vector<double>{80, 30, 20, 40});
  CHECK((std::vector<int>{b.ipmax_x, b.iadaptmode_x, b.ipmax_y}) == std::vector<int>{1, 0, 1});
  REQUIRE(b.x_regions.size() == 2);
  REQUIRE(b.y_regions.size() == 1);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(b.x_regions[k].lower == a.x_regions[k].lower);
    CHECK(b.x_regions[k].upper == a.x_regions[k].upper);
    CHECK(b.x_regions[k].amount == a.x_regions[k].amount);
  }
  CHECK(b.y_regions[0].amount == 1.5);
  CHECK((std::vector<int>{b.ischeme, b.imodel, b.mgnest}) == std::vector<int>{1, 2, 3});
  CHECK((std::vector<double>{b.akmax, b.beta, b.gamma, b.accommodation}) == std::vector<double>{1e-8, 5, 7, 0.9});
  CHECK(b.icmodel == 2);
  CHECK((std::vector<double>{b.stdasp, b.dnsasp, b.const_a, b.const_b, b.rdsasp, b.eyoung, b.yldstr, b.elecpot,
                             b.frcoe, b.pratio}) ==
        std::vector<double>{a.stdasp, a.dnsasp, a.const_a, a.const_b, a.rdsasp, a.eyoung, a.yldstr, a.elecpot,
                            a.frcoe, a.pratio});
  CHECK((std::vector<double>{b.crowninc, b.camberinc, b.twistinc, b.tlnginc, b.tanginc, b.loadinc, b.ptrqinc,
                             b.rtrqinc, b.recessinc}) ==
        std::vector<double>{a.crowninc, a.camberinc, a.twistinc, a.tlnginc, a.tanginc, a.loadinc, a.ptrqinc,
                            a.rtrqinc, a.recessinc});
  CHECK(b.iwscale == 0);
  CHECK(b.has_additional);
  CHECK((std::vector<int>{b.output_shear, b.use_imf, b.use_standard_air, b.do_humidity}) ==
        std::vector<int>{1, 1, 1, 1});
  CHECK(b.has_humidity);
  CHECK(b.temperature == 45.5);
  CHECK(b.humidity == 30.25);
  CHECK(b.comments == a.comments);
}

TEST_CASE("a RunFile with a skew count unlike its radius count is refused by the check and the writer",
          "[simulation][run][errors]") {
  RunFile f = parse_run_file("tfc3", slurp(src("examples/tfc3/run.dat")));
  f.radii.push_back(30e-3);  // two radii, one skew: the file written would not read back
  CHECK_THROWS_AS(check_run_values(f, "made.dat", {}), hdi::InputError);
  CHECK_THROWS_AS(format_run_file(f), hdi::ConfigError);
  f.skews_deg.push_back(6.0);
  CHECK_NOTHROW(check_run_values(f, "made.dat", {}));
  const RunFile back = parse_run_file("back.dat", format_run_file(f));
  CHECK(back.radii.size() == 2);
  CHECK(back.skews_deg.size() == 2);
}
