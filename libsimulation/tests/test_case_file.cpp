#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "hdi/core/error.hpp"
#include "hdi/simulation/case_file.hpp"
#include "hdi/simulation/run_file.hpp"
#include "temp_folder.hpp"

using namespace hdi::simulation;

namespace {
std::string src(const std::string& rel) {
  return std::string(HDI_SOURCE_DIR) + "/" + rel;
}

// Relative 1e-12: the converter shifts decimal digits (exact), so only the non-decimal factors (gram-force to
// newton, degree to radian) may round, by a few ulp.
bool close(double a, double b) {
  return a == b || std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
}

#define CHECK_REAL(field)                                 \
  do {                                                    \
    INFO(#field << ": " << a.field << " vs " << b.field); \
    CHECK(close(a.field, b.field));                       \
  } while (0)
#define CHECK_REALS(field)                                                                 \
  do {                                                                                     \
    INFO(#field);                                                                          \
    REQUIRE(a.field.size() == b.field.size());                                             \
    for (std::size_t i = 0; i < a.field.size(); ++i) CHECK(close(a.field[i], b.field[i])); \
  } while (0)
#define CHECK_SAME(field)      \
  do {                         \
    INFO(#field);              \
    CHECK(a.field == b.field); \
  } while (0)

// Every field of RunFile but the reader's warnings.
void check_same_run(const RunFile& a, const RunFile& b) {
  CHECK_SAME(header1);
  CHECK_SAME(header2);
  CHECK_SAME(istiff);
  CHECK_SAME(isolv);
  CHECK_SAME(ioldg);
  CHECK_SAME(iadpt);
  CHECK_SAME(isave);
  CHECK_REAL(hm);
  CHECK_REAL(pitch);
  CHECK_REAL(roll);
  CHECK_REALS(radii);
  CHECK_REALS(skews_deg);
  CHECK_REALS(rpms);
  CHECK_REALS(altitudes);
  CHECK_SAME(sort);
  CHECK_REAL(p0);
  CHECK_REAL(mean_free_path);
  CHECK_REAL(viscosity);
  CHECK_REAL(f0);
  CHECK_REAL(xf0);
  CHECK_REAL(yf0);
  CHECK_REAL(psa);
  CHECK_REAL(rsa);
  CHECK_SAME(usestiff);
  CHECK_REAL(xfs);
  CHECK_REAL(yfs);
  CHECK_REAL(emax);
  CHECK_REAL(skp);
  CHECK_REAL(skr);
  CHECK_SAME(nx);
  CHECK_SAME(ny);
  CHECK_SAME(nsx);
  CHECK_SAME(nsy);
  CHECK_SAME(isymm);
  CHECK_REALS(xnt);
  CHECK_REALS(ynt);
  CHECK_SAME(nxt);
  CHECK_SAME(nyt);
  CHECK_REALS(dxr);
  CHECK_REALS(dyr);
  CHECK_REAL(difmax_x);
  CHECK_REAL(decay_x);
  CHECK_REAL(difmax_y);
  CHECK_REAL(decay_y);
  CHECK_SAME(ipmax_x);
  CHECK_SAME(iadaptmode_x);
  CHECK_SAME(ipmax_y);
  CHECK_SAME(has_iadaptmode);
  for (int dir = 0; dir < 2; ++dir) {
    const auto& ra = dir == 0 ? a.x_regions : a.y_regions;
    const auto& rb = dir == 0 ? b.x_regions : b.y_regions;
    REQUIRE(ra.size() == rb.size());
    for (std::size_t i = 0; i < ra.size(); ++i) {
      CHECK(close(ra[i].lower, rb[i].lower));
      CHECK(close(ra[i].upper, rb[i].upper));
      CHECK(close(ra[i].amount, rb[i].amount));
    }
  }
  CHECK_SAME(ischeme);
  CHECK_SAME(imodel);
  CHECK_SAME(mgnest);
  CHECK_REAL(akmax);
  CHECK_REAL(beta);
  CHECK_REAL(gamma);
  CHECK_REAL(accommodation);
  CHECK_SAME(icmodel);
  CHECK_REAL(stdasp);
  CHECK_REAL(dnsasp);
  CHECK_REAL(const_a);
  CHECK_REAL(const_b);
  CHECK_REAL(rdsasp);
  CHECK_REAL(eyoung);
  CHECK_REAL(yldstr);
  CHECK_REAL(elecpot);
  CHECK_REAL(frcoe);
  CHECK_REAL(pratio);
  CHECK_REAL(crowninc);
  CHECK_REAL(camberinc);
  CHECK_REAL(twistinc);
  CHECK_REAL(tlnginc);
  CHECK_REAL(tanginc);
  CHECK_REAL(loadinc);
  CHECK_REAL(ptrqinc);
  CHECK_REAL(rtrqinc);
  CHECK_REAL(recessinc);
  CHECK_SAME(iwscale);
  CHECK_SAME(has_additional);
  CHECK_SAME(output_shear);
  CHECK_SAME(use_imf);
  CHECK_SAME(use_standard_air);
  CHECK_SAME(has_use_standard_air);
  CHECK_SAME(has_humidity);
  CHECK_SAME(do_humidity);
  CHECK_REAL(temperature);
  CHECK_REAL(humidity);
  CHECK_SAME(comments);
}

// The smallest valid case: everything else takes RunFile's defaults.
const std::string kMinimal =
    "[runs]\n"
    "positions = [{ radius = \"27 mm\", skew = \"5.5 deg\" }]\n"
    "rpms = [\"10000 rpm\"]\n"
    "\n"
    "[grid.x]\n"
    "nodes = 193\n"
    "\n"
    "[grid.y]\n"
    "nodes = 193\n";
constexpr int kMinimalLines = 9;

// kMinimal plus a table with one key; the key is on line kMinimalLines + 3.
std::string with_entry(const std::string& table, const std::string& entry) {
  return kMinimal + "\n[" + table + "]\n" + entry + "\n";
}

hdi::InputError error_of(const std::string& text) {
  try {
    parse_case_toml("case.toml", text);
  } catch (const hdi::InputError& e) {
    return e;
  }
  FAIL("expected an InputError");
  return hdi::InputError("", 0, "", "");
}
bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}
}  // namespace

TEST_CASE("run.dat converted to TOML reads back as the same RunFile", "[simulation][case]") {
  for (auto path :
       {src("examples/tfc3/run.dat"), src("libsimulation/tests/data/cmlair_manual_sample_run.dat")}) {
    INFO(path);
    const RunFile a = read_run_file(path);
    const std::string toml = format_case_toml(a);
    const CaseFile c = parse_case_toml("roundtrip.toml", toml);
    const RunFile& b = c.run;
    check_same_run(a, b);
    CHECK(c.rail_file == "rail.dat");
  }
}

TEST_CASE("a TOML case written as run.dat and read back gives the identical TOML", "[simulation][case]") {
  const std::string toml1 = format_case_toml(read_run_file(src("examples/tfc3/run.dat")));
  const CaseFile c1 = parse_case_toml("case.toml", toml1);
  const RunFile via_dat = parse_run_file("run.dat", format_run_file(c1.run));
  const std::string toml2 = format_case_toml(via_dat);
  CHECK(toml1 == toml2);
}

TEST_CASE("the TOML of tfc3 writes every value with its unit", "[simulation][case]") {
  const std::string t = format_case_toml(read_run_file(src("examples/tfc3/run.dat")));
  CHECK(contains(t, "hm = \"5 nm\""));
  CHECK(contains(t, "pitch = \"100 urad\""));
  CHECK(contains(t, "{ radius = \"27 mm\", skew = \"5.5 deg\" }"));
  CHECK(contains(t, "rpms = [\"10000 rpm\"]"));
  CHECK(contains(t, "load = \"0.8 g\""));
  CHECK(contains(t, "x_offset = \"63 um\""));
  CHECK(contains(t, "pitch_torque = \"0.32 uN*m\""));
  CHECK(contains(t, "pitch_stiffness = \"17.45 uN*m/rad\""));
  CHECK(contains(t, "mean_free_path = \"55.3 nm\""));
  CHECK(contains(t, "viscosity = \"1.806e-5 Pa*s\""));
  CHECK(contains(t, "solve = \"fly_height\""));
  CHECK(contains(t, "slip = \"fukui_kaneko\""));
  CHECK(contains(t, "scheme = \"power_law\""));
}

TEST_CASE("units convert to the run.dat units as computed by hand", "[simulation][case][units]") {
  auto run_with = [](const std::string& table, const std::string& entry) {
    return parse_case_toml("units.toml", with_entry(table, entry)).run;
  };
  // Decimal prefixes shift the digits: the result is the double nearest the decimal value, so == holds.
  CHECK(run_with("load", "load = \"0.8 g\"").f0 == 0.8e-3);
  CHECK(run_with("load", "load = \"0.0008 kg\"").f0 == 0.8e-3);
  CHECK(run_with("initial_attitude", "hm = \"5 nm\"").hm == 5e-9);
  CHECK(run_with("initial_attitude", "hm = \"5nm\"").hm == 5e-9);
  CHECK(run_with("initial_attitude", "hm = \"0.005 um\"").hm == 5e-9);
  CHECK(run_with("initial_attitude", "hm = \"0.005 \xC2\xB5m\"").hm == 5e-9);  // micro sign
  CHECK(run_with("initial_attitude", "pitch = \"100 urad\"").pitch == 1e-4);
  CHECK(run_with("initial_attitude", "pitch = \"100 \xCE\xBCrad\"").pitch == 1e-4);  // Greek mu
  CHECK(run_with("initial_attitude", "pitch = \"0.1 mrad\"").pitch == 1e-4);
  CHECK(run_with("load", "pitch_torque = \"0.32 uN*m\"").xfs == 0.32);
  CHECK(run_with("load", "pitch_torque = \"0.32 uNm\"").xfs == 0.32);
  CHECK(run_with("load", "pitch_torque = \"0.32 uN m\"").xfs == 0.32);
  CHECK(run_with("load", "pitch_torque = \"3.2e-7 N*m\"").xfs == 0.32);
  CHECK(run_with("load", "pitch_stiffness = \"17.45 uN*m/rad\"").skp == 1.745e-5);
  CHECK(run_with("air", "pressure = \"101.35 kPa\"").p0 == 101350.0);
  CHECK(run_with("air", "viscosity = \"18.06 uPa*s\"").viscosity == 1.806e-5);
  CHECK(run_with("contact", "asperity_density = \"1 um^-2\"").dnsasp == 1e12);
  CHECK(run_with("contact", "youngs_modulus = \"10 GPa\"").eyoung == 1e10);
  CHECK(run_with("sensitivities", "load = \"-0.1 g\"").loadinc == -1e-4);
  {
    std::string text = kMinimal;
    text.insert(text.find("\n\n[grid.x]"), "\naltitudes = [\"0 m\", \"3 km\"]");
    const auto r = parse_case_toml("units.toml", text).run;
    REQUIRE(r.altitudes.size() == 2);
    CHECK(r.altitudes[1] == 3000.0);
  }
  {
    const auto r = parse_case_toml("units.toml", kMinimal).run;
    CHECK(r.radii == std::vector<double>{0.027});
    CHECK(r.skews_deg == std::vector<double>{5.5});
    CHECK(r.rpms == std::vector<double>{10000.0});
  }
  // Non-decimal factors, against values worked out by hand (tolerance: one rounding of the factor).
  CHECK(run_with("load", "load = \"7.84532 mN\"").f0 == Approx(0.8e-3).epsilon(1e-14));  // 0.8 g * 9.80665
  CHECK(run_with("load", "load = \"1 N\"").f0 == Approx(1.0 / 9.80665).epsilon(1e-14));
  CHECK(run_with("initial_attitude", "pitch = \"0.01 deg\"").pitch ==
        Approx(0.01 * std::numbers::pi / 180.0).epsilon(1e-14));
  CHECK(run_with("initial_attitude", "roll = \"-5.5 deg\"").roll ==
        Approx(-0.095993108859688).epsilon(1e-13));
  CHECK(run_with("air", "pressure = \"1 atm\"").p0 == 101325.0);
  CHECK(run_with("options.humidity", "temperature = \"30 degC\"").temperature == 30.0);
}

TEST_CASE("missing keys take the RunFile defaults", "[simulation][case]") {
  const CaseFile c = parse_case_toml("dir/case.toml", kMinimal);
  RunFile a;  // the defaults, with what kMinimal sets
  a.radii = {0.027}, a.skews_deg = {5.5}, a.rpms = {1e4}, a.nx = 193, a.ny = 193, a.dxr = {1.0},
  a.dyr = {1.0};
  const RunFile& b = c.run;
  check_same_run(a, b);
  CHECK(c.rail_file == "rail.dat");
  CHECK(c.rail_path == (std::filesystem::path("dir") / "rail.dat").string());
}

TEST_CASE("a rail file named in the case resolves against the case folder", "[simulation][case]") {
  const CaseFile c =
      parse_case_toml("cases/a/case.toml", "[slider]\nrail = \"../geom/rail7.dat\"\n" + kMinimal);
  CHECK(c.rail_file == "../geom/rail7.dat");
  CHECK(c.rail_path == (std::filesystem::path("cases/a") / "../geom/rail7.dat").string());
}

TEST_CASE("a plain number for a dimensional key is refused naming the key and the line",
          "[simulation][case][errors]") {
  const auto e = error_of(with_entry("initial_attitude", "hm = 5"));
  CHECK(e.file() == "case.toml");
  CHECK(e.line() == kMinimalLines + 3);
  CHECK(e.field() == "initial_attitude.hm");
  CHECK(contains(e.what(), "case.toml:12: field 'initial_attitude.hm'"));
  CHECK(contains(e.problem(), "without a unit"));
  CHECK(contains(e.problem(), "a length"));
  const auto e2 = error_of(with_entry("load", "load = \"0.8\""));
  CHECK(e2.line() == kMinimalLines + 3);
  CHECK(e2.field() == "load.load");
  CHECK(contains(e2.problem(), "no unit"));
  CHECK(contains(e2.problem(), "a force"));
}

TEST_CASE("a unit of the wrong kind is refused naming the key and the line", "[simulation][case][errors]") {
  const auto e = error_of(with_entry("initial_attitude", "hm = \"5 deg\""));
  CHECK(e.line() == kMinimalLines + 3);
  CHECK(e.field() == "initial_attitude.hm");
  CHECK(contains(e.problem(), "'deg' is an angle unit"));
  CHECK(contains(e.problem(), "is a length"));
  const auto e2 = error_of(with_entry("load", "load = \"0.8 nmm\""));
  CHECK(e2.field() == "load.load");
  CHECK(contains(e2.problem(), "unknown unit 'nmm'"));
  // An element of an array is named with its index.
  std::string text = kMinimal;
  text.replace(text.find("\"10000 rpm\""), 11, "\"10000 rpm\", \"5 mm\"");
  const auto e3 = error_of(text);
  CHECK(e3.line() == 3);
  CHECK(e3.field() == "runs.rpms[2]");
}

TEST_CASE("an unknown key is refused naming the key and the line", "[simulation][case][errors]") {
  const auto e = error_of(with_entry("initial_attitude", "hmm = \"5 nm\""));
  CHECK(e.line() == kMinimalLines + 3);
  CHECK(e.field() == "initial_attitude.hmm");
  CHECK(contains(e.problem(), "unknown key"));
  CHECK(contains(e.problem(), "did you mean 'hm'?"));
  const auto e2 = error_of(kMinimal + "\n[solutions]\nsolve = \"fly_height\"\n");
  CHECK(e2.line() == kMinimalLines + 2);
  CHECK(e2.field() == "solutions");
  CHECK(contains(e2.problem(), "did you mean 'solution'?"));
  const auto e3 = error_of(with_entry("adaptive_grid.y", "mode = 1"));  // mode exists for x only
  CHECK(e3.line() == kMinimalLines + 3);
  CHECK(e3.field() == "adaptive_grid.y.mode");
}

TEST_CASE("malformed TOML is refused naming the key and the line", "[simulation][case][errors]") {
  const auto e = error_of(with_entry("initial_attitude", "hm = \"5 nm"));
  CHECK(e.line() == kMinimalLines + 3);
  CHECK(e.field() == "initial_attitude.hm");
  CHECK(contains(e.problem(), "malformed TOML"));
  const auto e2 = error_of(with_entry("load", "load = \"0.8 g\"\nload = \"0.9 g\""));
  CHECK(e2.line() == kMinimalLines + 4);
  CHECK(e2.field() == "load.load");
  const auto e3 = error_of("[runs\n");
  CHECK(e3.line() == 1);
  CHECK(contains(std::string(e3.what()), "case.toml:1"));
}

TEST_CASE("wrong types and bad values are refused naming the key and the line",
          "[simulation][case][errors]") {
  const auto e = error_of(with_entry("reynolds", "slip = \"first-order\""));
  CHECK(e.field() == "reynolds.slip");
  CHECK(e.line() == kMinimalLines + 3);
  CHECK(contains(e.problem(), "\"first_order\""));
  const auto e2 = error_of(with_entry("load", "load_error = \"1e-4 g\""));
  CHECK(e2.field() == "load.load_error");
  CHECK(contains(e2.problem(), "plain number"));
  std::string text = kMinimal;
  text.replace(text.find("nodes = 193"), 11, "nodes = 2");
  const auto e3 = error_of(text);
  CHECK(e3.field() == "grid.x.nodes");
  CHECK(e3.line() == 6);
  const auto e4 = error_of(with_entry("solution", "solve = 3"));
  CHECK(e4.field() == "solution.solve");
  const auto e5 = error_of(with_entry("solution", "stiffness = \"yes\""));
  CHECK(e5.field() == "solution.stiffness");
  CHECK(contains(e5.problem(), "true or false"));
  const auto e6 = error_of(with_entry("initial_attitude", "hm = \"1e999 nm\""));
  CHECK(contains(e6.problem(), "out of range"));
}

TEST_CASE("inconsistent or missing run and grid lists are refused", "[simulation][case][errors]") {
  const auto e = error_of("[grid.x]\nnodes = 193\n[grid.y]\nnodes = 193\n");
  CHECK(e.field() == "runs.positions");
  CHECK(contains(e.problem(), "required"));
  std::string text = kMinimal;
  text.insert(text.find("\n\n[grid.y]"), "\nratios = [1.0, 1.1]\ncontrol_points = []");
  const auto e2 = error_of(text);
  CHECK(e2.field() == "grid.x.control_points");
  CHECK(e2.line() == 8);
  const auto e3 = error_of("[runs]\npositions = [{ radius = \"27 mm\" }]\nrpms = [\"1 rpm\"]\n");
  CHECK(e3.field() == "runs.positions[1].skew");
  CHECK(e3.line() == 2);
  const auto e4 = error_of(kMinimal.substr(0, kMinimal.find("[grid.y]")));
  CHECK(e4.field() == "grid.y.nodes");
}

TEST_CASE("geometric series sections and refinement regions are read", "[simulation][case]") {
  std::string text = kMinimal;
  text.insert(
      text.find("\n\n[grid.y]"),
      "\nratios = [1.0, 1.05, 0.95]\ncontrol_points = [\"0.3 mm\", \"0.9 mm\"]\ncontrol_indices = [60, 140]");
  text +=
      "\n[adaptive_grid.x]\nrefinement = [\n  { lower = \"0.1 mm\", upper = \"0.2 mm\", amount = 2 },\n"
      "  { lower = \"1.1 mm\", upper = \"1.2 mm\" },\n]\n";
  const RunFile r = parse_case_toml("grid.toml", text).run;
  CHECK(r.nsx == 3);
  CHECK(r.dxr == std::vector<double>{1.0, 1.05, 0.95});
  CHECK(r.xnt == std::vector<double>{0.3e-3, 0.9e-3});
  CHECK(r.nxt == std::vector<long>{60, 140});
  REQUIRE(r.x_regions.size() == 2);
  CHECK(r.x_regions[0].lower == 1e-4);
  CHECK(r.x_regions[0].amount == 2.0);
  CHECK(r.x_regions[1].amount == 1.0);
  // ... and survive the way to run.dat and back.
  const RunFile back = parse_run_file("run.dat", format_run_file(r));
  const RunFile& a = r;
  const RunFile& b = back;
  check_same_run(a, b);
}

TEST_CASE("the tfc3 example case.toml holds the content of its run.dat", "[simulation][case]") {
  const CaseFile c = read_case_toml(src("examples/tfc3/case.toml"));
  const RunFile a = read_run_file(src("examples/tfc3/run.dat"));
  const RunFile& b = c.run;
  check_same_run(a, b);
  CHECK(c.rail_file == "rail.dat");
  CHECK(std::filesystem::exists(c.rail_path));
}

TEST_CASE("read_case tells run.dat from TOML by name and content", "[simulation][case]") {
  const CaseFile dat = read_case(src("examples/tfc3/run.dat"));
  CHECK(dat.run.nx == 193);
  CHECK(dat.rail_path == src("examples/tfc3/rail.dat"));
  const CaseFile toml = read_case(src("examples/tfc3/case.toml"));
  CHECK(toml.run.nx == 193);
  // A TOML case under another name is recognized by its content.
  const auto tmp = hdi::test::temp_path("case.txt");
  {
    std::ofstream out(tmp, std::ios::binary);
    out << "# a case\n" << kMinimal;
  }
  CHECK(read_case(tmp.string()).run.radii == std::vector<double>{0.027});
  std::filesystem::remove(tmp);
  CHECK(is_run_dat_name("run.dat"));
  CHECK(is_run_dat_name("out/RUN2.DAT"));
  CHECK_FALSE(is_run_dat_name("case.toml"));
  CHECK(is_toml_name("a/b.TOML"));
  CHECK_THROWS_AS(read_case("no/such/case.toml"), hdi::InputError);
}

TEST_CASE("Latin-1 text of a run.dat becomes UTF-8 in the TOML and Latin-1 again in the run.dat",
          "[simulation][case]") {
  RunFile r = read_run_file(src("examples/tfc3/run.dat"));
  r.comments = "load 0.8 g \xB1 5 %\nline \"two\" with ''' quotes";
  r.header2 = "x\xB5y";
  const std::string t = format_case_toml(r);
  CHECK(t.find("load 0.8 g \xC2\xB1 5 %") != std::string::npos);  // TOML is UTF-8
  CHECK(t.find("x\xC2\xB5y") != std::string::npos);
  const CaseFile c = parse_case_toml("latin1.toml", t);
  // the run.dat written from it holds the reference's one-byte characters
  CHECK(c.run.comments == r.comments);
  CHECK(c.run.header2 == r.header2);
  CHECK(format_run_file(c.run).find("x\xB5y\n") != std::string::npos);
  // text with a character beyond Latin-1 stays UTF-8
  RunFile e = r;
  e.header2 = "cost \xE2\x82\xAC 5, \xC2\xB5m";
  CHECK(parse_case_toml("euro.toml", format_case_toml(e)).run.header2 == e.header2);
}

TEST_CASE("the pivot height (hdisim extension) reads with units, round-trips, and must not be negative",
          "[simulation][case]") {
  CHECK(parse_case_toml("case.toml", kMinimal).run.pivot_height < 0);  // absent: the slider thickness
  const auto run = parse_case_toml("case.toml", with_entry("load", "pivot_height = \"0.23 mm\"")).run;
  CHECK(run.pivot_height == 0.23e-3);
  CHECK(parse_case_toml("again.toml", format_case_toml(run)).run.pivot_height == Approx(0.23e-3).epsilon(1e-12));
  const auto e = error_of(with_entry("load", "pivot_height = \"-1 um\""));
  CHECK(e.line() == kMinimalLines + 3);
  CHECK(e.field() == "load.pivot_height");
  CHECK(contains(e.problem(), ">= 0"));
}

TEST_CASE("a TOML case gets run.dat's value checks, reported at its own key and line", "[simulation][case][errors]") {
  auto e = error_of(with_entry("load", "load_error = 0"));
  CHECK(e.field() == "load.load_error");
  CHECK(e.line() == kMinimalLines + 3);
  CHECK(contains(e.what(), "load error in (0, 0.1]"));
  e = error_of(with_entry("initial_attitude", "pitch = \"2 rad\""));
  CHECK(e.field() == "initial_attitude.pitch");
  CHECK(e.line() == kMinimalLines + 3);
  // so a converted TOML case never becomes a run.dat the reader refuses
  CHECK_NOTHROW(parse_case_toml("case.toml", with_entry("load", "load_error = 1e-3")));
}

namespace {
bool any_warning(const RunFile& f, const std::string& part) {
  for (const auto& w : f.warnings)
    if (contains(w, part)) return true;
  return false;
}
}  // namespace

TEST_CASE("a converted case cut short is warned about; the whole one is not", "[simulation][case][errors]") {
  const std::string whole = format_case_toml(read_run_file(src("examples/tfc3/run.dat")));
  const CaseFile full = parse_case_toml("case.toml", whole);
  INFO(full.run.warnings.size() << " warnings");
  CHECK(full.run.warnings.empty());
  CHECK(read_case_toml(src("examples/tfc3/case.toml")).run.warnings.empty());  // the shipped example is whole
  CHECK(parse_case_toml("case.toml", whole + "\n\n").run.warnings.empty());   // trailing blank lines are no cut
  // cut after the [grid.y] table: every table from [adaptive_grid.x] on (and the closing line) is gone
  const std::string cut = whole.substr(0, whole.find("[adaptive_grid.x]"));
  const CaseFile c = parse_case_toml("case.toml", cut);
  CHECK(any_warning(c.run, "closing line '# end of case' is missing: if the file was cut short"));
  CHECK(any_warning(c.run, "no [reynolds] table: the defaults are used (power-law scheme, Fukui-Kaneko flow"));
  // cut inside the last table: no table is missing, the closing line is
  const std::string mid = whole.substr(0, whole.rfind("relative_humidity"));
  const CaseFile m = parse_case_toml("case.toml", mid);
  REQUIRE(m.run.warnings.size() == 1);
  CHECK(contains(m.run.warnings[0], "closing line"));
  // lines added after the closing line are the user's, not a cut
  const CaseFile added = parse_case_toml("case.toml", whole + "# a note of the user's\n");
  CHECK(added.run.warnings.empty());
}

TEST_CASE("a hand-written case without the tables of air, load and attitude is told which defaults it flies on",
          "[simulation][case]") {
  const CaseFile c = parse_case_toml("case.toml", kMinimal);
  const RunFile& f = c.run;
  CHECK_FALSE(any_warning(f, "closing line"));  // not written by hdi convert: no closing line expected
  CHECK(any_warning(f, "no [air] table and no [options] standard_air: the defaults are used (pressure 101350 Pa, "
                       "mean free path 63.5 nm"));
  CHECK(any_warning(f, "no [load] table: the defaults are used (load 0 g"));
  CHECK(any_warning(f, "no [initial_attitude] table: the defaults are used (hm 0 nm"));
  CHECK(any_warning(f, "no [solution] table"));
  // a geometry-only case uses none of them
  const CaseFile geo = parse_case_toml("case.toml", std::string(kMinimal) + "\n[solution]\nsolve = \"geometry\"\n");
  CHECK(geo.run.warnings.empty());
  // with standard air asked for, the missing [air] is no loss
  const CaseFile s = parse_case_toml("case.toml", std::string(kMinimal) + "\n[options]\nstandard_air = true\n");
  CHECK_FALSE(any_warning(s.run, "no [air] table"));
}
