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
  std::string missing = slurp(src("examples/tfc3/run.dat"));
  missing.erase(missing.find("***************Air Parameters"), 0);
  auto cut = missing.find("***************Air Parameters");
  missing = missing.substr(0, cut);
  CHECK_THROWS_AS(parse_run_file("short.dat", missing), hdi::InputError);
}
