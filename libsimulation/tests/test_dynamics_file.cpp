#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "hdi/core/error.hpp"
#include "hdi/simulation/dynamic_case_file.hpp"
#include "temp_folder.hpp"
#include "hdi/simulation/dynamics_file.hpp"
#include "hdi/suspension/modal_suspension.hpp"

using namespace hdi::simulation;
using Catch::Detail::Approx;

namespace {
std::string src(const std::string& rel) { return std::string(HDI_SOURCE_DIR) + "/" + rel; }
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
const std::string k421 = "libsimulation/tests/data/dyn421_manual_sample_dynamics.def";
const std::string k4039 = "libsimulation/tests/data/cmlair4039_manual_sample_dynamics.def";
constexpr double kDeg = std::numbers::pi / 180, kRpm = 2 * std::numbers::pi / 60,
                 kGravity = 9.81;  // legacy files' kg at the reference's g (model_choices.hpp)
// Relative 1e-15: the expected values are the manual's numbers put through the documented conversion (one product
// or quotient each), which the reader may evaluate in another order: a few ulp.
Approx same(double v) { return Approx(v).epsilon(1e-15).margin(1e-300); }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}
std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}
// The 1-based line of the first line containing `needle` (for edits of the sample).
int line_with(const std::vector<std::string>& lines, const std::string& needle, int from = 1) {
  for (int i = from - 1; i < static_cast<int>(lines.size()); ++i)
    if (lines[static_cast<std::size_t>(i)].find(needle) != std::string::npos) return i + 1;
  FAIL("no line holds " << needle);
  return 0;
}
}  // namespace

TEST_CASE("the 4.21 manual's sample dynamics.def reads into the manual's values", "[simulation][dynamics]") {
  const auto f = read_dynamics_file(src(k421));
  const DynamicCase& c = f.dyn;
  CHECK(c.layout == DynamicsLayout::Dyn421);
  const double xl = 2.05e-3, W = 0.7805 * 2.05e-3;
  CHECK(c.length == xl);
  CHECK(c.width == same(W));
  CHECK(c.cg_x == same(0.5 * xl));
  CHECK(c.cg_y == same(W / 2));
  CHECK(c.cg_depth == same(0.105 * xl));
  CHECK(c.altitude == 0);
  CHECK(c.load == same(3.0e-3 * kGravity));
  CHECK(c.load_x == same(0.5 * xl));
  CHECK(c.load_y == same(W / 2));
  CHECK(c.mass == 6.0e-6);
  CHECK(c.pitch_inertia == 2.18e-10);
  CHECK(c.roll_inertia == 1.36e-10);
  CHECK(c.disk_speed == same(5400 * kRpm));
  CHECK(c.time_step == 1e-6);
  CHECK(c.end_time == 0.001);
  CHECK(c.radius == 23.0e-3);
  CHECK(c.inner_radius == 10.0e-3);
  CHECK(c.outer_radius == 30.0e-3);
  CHECK(c.inline_actuator);
  CHECK(c.arm_length == 38.0e-3);
  CHECK(c.skew == same(9.1 * kDeg));  // 4.21's -9.1 deg (air from the inner to the outer rail) is IDEMA's +9.1
  CHECK(c.suspension == SuspensionModel::SpringDamper);
  CHECK(c.modes == 10);
  CHECK(c.centre_node == 2149);
  CHECK(c.rayleigh_alpha == 60.0);
  CHECK(c.rayleigh_beta == 1.0e-5);
  CHECK(c.vertical_stiffness == 18.0);
  CHECK(c.pitch_stiffness == 1.146e-2);
  CHECK(c.roll_stiffness == 1.432e-2);
  CHECK(c.vertical_damping == 0.002);
  CHECK(c.pitch_damping == 1.58e-6);
  CHECK(c.roll_damping == 1.4e-6);
  CHECK(c.hm == 2.9e-7);
  CHECK(c.pitch == 165.0e-6);
  CHECK(c.roll == -158.0e-9);  // 4.21: + = outer rail higher; ours: + = inner edge higher
  CHECK(c.slip == SlipModel::FukuiKaneko);
  CHECK(c.reynolds_tolerance == 1.0e-7);
  CHECK(c.coupling_tolerance == 1.0e-4);
  CHECK(c.coupling_measure == CouplingMeasure::AttitudeChange);
  CHECK(c.convection_scheme == 1);
  CHECK(c.adaptive_grid);
  CHECK_FALSE(c.symmetric_grid);
  CHECK_FALSE(c.old_grid);
  CHECK(c.nx == 98);
  CHECK(c.ny == 98);
  CHECK(c.x_sections.empty());
  CHECK(c.x_ratios == std::vector<double>{1.0});
  CHECK(c.y_ratios == std::vector<double>{1.0});
  CHECK(c.difmax == 40.0);
  CHECK(c.decay == 40.0);
  CHECK(c.gradient_weight == GradientWeight::Average);  // 4.21's ipmax 0 = averaged gradient
  CHECK_FALSE(c.track_profile);
  CHECK(c.track_points == 1009);
  CHECK(c.track_offset == same(3.2 * xl));
  CHECK(c.disk_waves.empty());
  CHECK(c.zones.empty());
  REQUIRE(c.disk_asperities.size() == 2);
  CHECK(c.disk_asperities[0].shape == hdi::disk::FeatureShape::Rectangular);
  CHECK(c.disk_asperities[0].height == 10.e-9);
  CHECK(c.disk_asperities[0].x == 0.5e-3);
  CHECK(c.disk_asperities[0].size_x == 0.5e-4);
  CHECK(c.disk_asperities[0].size_y == 2.0e-3);
  CHECK(c.disk_asperities[1].shape == hdi::disk::FeatureShape::Profile);
  CHECK(c.disk_asperities[1].profile == 1);  // aamp 1.0 names a1.dat
  CHECK(c.disk_asperities[1].x == 1.0e-3);
  CHECK(c.disk_asperities[1].size_y == 0.5e-4);
  CHECK(c.snapshot_times == std::vector<double>{0.08e-3, 0.11e-3, 0.3e-3});
  CHECK(c.slider_waves.empty());
  CHECK(c.slider_asperities.empty());
  CHECK(c.seek_times.empty());
  CHECK(c.speed_times.empty());
  CHECK_FALSE(c.flutter);
  CHECK(c.flutter_end == 0.003);
  CHECK(c.flutter_frequency == 100000.0);
  CHECK(c.flutter_amplitude == 10.0e-9);
  CHECK(c.contact_model == 2);
  CHECK(c.elastic_modulus == 9.7135e+10);
  CHECK(c.yield_strength == 1.0e+10);
  CHECK(c.poisson_ratio == 0.3);
  CHECK(c.friction == 0.3);
  REQUIRE(c.contact_zones.size() == 1);
  CHECK(c.contact_zones[0] == ContactZoneLine{3.0e-9, 2.0e+12, 10.0e-9, 10.0e-3, 30.0e-3, 0.0});
  CHECK_FALSE(c.has_air);
  CHECK(f.warnings.empty());
  CHECK(f.sources.at("dt").second == 7);
  CHECK(f.sources.at("disk asperity 2").second == 47);
}

TEST_CASE("CML Air's 4.039 sample dynamics.def reads into the manual's values", "[simulation][dynamics]") {
  const auto f = read_dynamics_file(src(k4039));
  const DynamicCase& c = f.dyn;
  CHECK(c.layout == DynamicsLayout::CmlAir4039);
  CHECK(c.header == "CML Version 4.039 DYNAMICS.DEF");
  const double xl = 0.00085, W = 0.823529 * 0.00085;
  CHECK(c.length == xl);
  CHECK(c.width == same(W));
  CHECK(c.cg_depth == same(0.135294 * xl));
  CHECK(c.load == same(0.0008 * kGravity));
  CHECK(c.mass == 1.0722E-006);
  CHECK(c.pitch_inertia == 1.75841E-013);
  CHECK(c.roll_inertia == 1.28664E-013);
  CHECK(c.disk_speed == same(10000 * kRpm));
  CHECK(c.time_step == 1E-007);
  CHECK(c.end_time == 0.003);
  CHECK(c.radius == 0.0171);
  CHECK(c.inner_radius == 0.015);
  CHECK(c.outer_radius == 0.045);
  CHECK(c.arm_length == 0.038);
  CHECK(c.skew == same(1.1 * kDeg));  // 4.039 follows IDEMA, as we do
  CHECK(c.rayleigh_beta == 1E-005);
  CHECK(c.pitch_stiffness == 1.745E-005);
  CHECK(c.vertical_damping == 1E-010);
  CHECK(c.roll_damping == 1E-017);
  CHECK(c.static_pitch == 0);
  CHECK(c.hm == 4.4380E-009);
  CHECK(c.pitch == 1.6310E-004);
  CHECK(c.roll == 1.8330E-006);  // CML Air's roll sign is ours
  CHECK(c.roll_rate == 0);       // read from the wrapped line
  CHECK(c.coupling_tolerance == 0.0001);
  CHECK(c.coupling_measure == CouplingMeasure::LoadError);
  CHECK(c.nx == 306);
  CHECK(c.ny == 306);
  CHECK(c.x_ratios == std::vector<double>{1.0});
  CHECK(c.difmax == 40.0);
  CHECK(c.decay == 50.0);
  CHECK(c.gradient_weight == GradientWeight::Maximum);  // CML Air's ipmax 0 = maximum gradient
  CHECK(c.track_radial_points == 0);
  CHECK(c.snapshot_times.empty());
  CHECK(c.flutter_end == 0.003);
  CHECK(c.flutter_frequency == 100.0);
  CHECK(c.flutter_amplitude == 1E-008);
  CHECK_FALSE(c.intermolecular);
  CHECK(c.hamaker_a == 1.0E-019);
  CHECK(c.hamaker_b == 1.0E-076);
  CHECK(c.contact_model == 2);
  CHECK(c.elastic_modulus == 1E+010);
  CHECK(c.yield_strength == 1E+012);
  CHECK(c.contact_zones.empty());
  CHECK(c.shock == 0);
  CHECK(c.has_air);
  CHECK(c.p0 == 1.0135E+005);
  CHECK(c.mean_free_path == 6.3500E-008);
  CHECK(c.viscosity == 1.8060E-005);
  CHECK(c.yaw_inertia == 2.3400E-012);
  CHECK(c.suspension_nodes == 6);
  CHECK(c.slider_node == 3);
  CHECK(c.damping_a == 10.0);
  CHECK(c.frequency_b == 50000.0);
  CHECK(f.warnings.empty());
}

TEST_CASE("the yf0 normalization follows the label and can be overridden", "[simulation][dynamics]") {
  auto lines = lines_of(slurp(src(k4039)));
  const int v = line_with(lines, "0.0008     0.5");
  lines[static_cast<std::size_t>(v - 1)] = "  0.0008     0.5        0.1          1.0722E-006 1.75841E-013 1.28664E-013";
  const double xl = 0.00085, W = 0.823529 * 0.00085;
  // Relative 1e-14: one product and one sum of the manual's numbers.
  CHECK(parse_dynamics_file("a.def", join(lines)).dyn.load_y == Approx(W / 2 + 0.1 * W).epsilon(1e-14));
  DynamicsReadOptions o;
  o.yf0_over_width = false;
  CHECK(parse_dynamics_file("a.def", join(lines), o).dyn.load_y == Approx(W / 2 + 0.1 * xl).epsilon(1e-14));
  lines[static_cast<std::size_t>(v - 2)] = "  f0(kg)     xf0(/xl)    yf0(/xl)   amz        aip        air";
  CHECK(parse_dynamics_file("a.def", join(lines)).dyn.load_y == Approx(W / 2 + 0.1 * xl).epsilon(1e-14));
}

TEST_CASE("the conventions option reads a 4.21 file with CML Air's signs and codes", "[simulation][dynamics]") {
  DynamicsReadOptions o;
  o.conventions = DynamicsLayout::CmlAir4039;
  const auto c = read_dynamics_file(src(k421), o).dyn;
  CHECK(c.roll == 158.0e-9);
  CHECK(c.skew == same(-9.1 * kDeg));
  CHECK(c.gradient_weight == GradientWeight::Maximum);
  CHECK(c.coupling_measure == CouplingMeasure::LoadError);
}

TEST_CASE("bad dynamics.def input in every section names the file, line and field", "[simulation][dynamics]") {
  const auto base = lines_of(slurp(src(k421)));
  struct Edit {
    std::string what, needle;  // the line to change (first line holding needle)
    std::string replacement;   // empty: delete the line
    std::string field;         // expected field (substring)
  };
  const std::vector<Edit> edits = {
      {"missing problem definition line", "2.05e-3     0.7805", "", ""},
      {"negative mass", "3.0e-3      0.5", "3.0e-3 0.5 0.0 -6.0e-6 2.18e-10 1.36e-10", "amz"},
      {"NaN inertia", "3.0e-3      0.5", "3.0e-3 0.5 0.0 6.0e-6 NaN 1.36e-10", "aip"},
      {"negative dt", "5400.0      1.0e-6", "5400.0 -1.0e-6 0.001 23.0e-3 10.0e-3 30.0e-3", "dt"},
      {"tf below dt", "5400.0      1.0e-6", "5400.0 1.0e-6 1e-7 23.0e-3 10.0e-3 30.0e-3", "tf"},
      {"missing suspension line", "18.0        1.146e-2", "", ""},
      {"isusp out of range", "0           10          2149", "7 10 2149 60.0 1.0e-5", "isusp"},
      {"NaN skew", "1           38.0e-3", "1 38.0e-3 0.0 0.0 NaN", "ske"},
      {"missing initial condition", "2.9e-7      165.0e-6", "", ""},
      {"huge pitch", "2.9e-7      165.0e-6", "2.9e-7 0.5 0 0 0 0", "hp"},
      {"bad slip model", "5           1.0e-7", "4 1.0e-7 1.0e-4 1", "iqpo"},
      {"negative emax", "5           1.0e-7", "5 1.0e-7 -1.0e-4 1", "emax"},
      {"grid size too small", "1           0           0           98", "1 0 0 2 98 1 1", "nx"},
      {"two sections, one ratio", "1           0           0           98", "1 0 0 98 98 2 1", ""},
      {"bad ipmax", "40.0        40.0        0", "40.0 40.0 3", "ipmax"},
      {"missing track profile line", "0           1009        3.2", "", ""},
      {"wrong asperity count", "0           0           2", "0 0 3", ""},
      {"bad asperity type", "3           10.e-9", "9 10.e-9 0.0 0.5e-3 0 0.5e-4 2e-3", "iatype"},
      {"missing output times", "0.08e-03    0.11e-03", "", "output times"},
      {"wrong slider count", "nswave      nsasper", "nswave nsasper\n2 0", ""},
      {"wrong seek count", "tac         aac", "tac aac", ""},
      {"nap with no points", "nap", "nap\n1", ""},
      {"negative nvp", "tvp         vtd", "tvp vtd", ""},
      {"flutter NaN", "0           0           0.003", "0 0 0.003 NaN 10.0e-9", "fqft"},
      {"bad contact model", "2           9.7135e+10", "5 9.7135e+10 1.0e+10 0.3 0.3", "icmod"},
      {"wrong zone count", "ncz", "ncz\n2", ""},
      {"negative sigma", "3.0e-9      2.0e+12", "-3.0e-9 2.0e+12 10.0e-9 10.0e-3 30.0e-3", "contact zone 1"},
      {"missing end", "End of Input Data", "", "End of Input Data"},
  };
  for (const auto& e : edits) {
    auto lines = base;
    const int at = line_with(lines, e.needle);
    std::string text;
    if (e.what == "wrong slider count" || e.what == "nap with no points" || e.what == "wrong zone count") {
      // replace the label line and its value line with the two given
      lines.erase(lines.begin() + at - 1, lines.begin() + at + 1);
      lines.insert(lines.begin() + at - 1, e.replacement);
    } else if (e.what == "wrong seek count" || e.what == "negative nvp") {
      lines[static_cast<std::size_t>(at - 2)] = e.what == "negative nvp" ? "-1" : "2";
    } else if (e.replacement.empty()) {
      lines.erase(lines.begin() + at - 1);
    } else {
      lines[static_cast<std::size_t>(at - 1)] = e.replacement;
    }
    text = join(lines);
    INFO(e.what);
    try {
      (void)parse_dynamics_file("bad.def", text);
      FAIL("accepted: " << e.what);
    } catch (const hdi::InputError& err) {
      INFO(err.what());
      CHECK(err.file() == "bad.def");
      CHECK(err.line() > 0);
      CHECK_FALSE(err.field().empty());
      if (!e.field.empty()) CHECK(err.field().find(e.field) != std::string::npos);
    }
  }
}

TEST_CASE("the errors of bad values point at the value's own line", "[simulation][dynamics]") {
  auto lines = lines_of(slurp(src(k421)));
  lines[4] = "3.0e-3 0.5 0.0 -6.0e-6 2.18e-10 1.36e-10";  // line 5: amz < 0
  try {
    (void)parse_dynamics_file("bad.def", join(lines));
    FAIL("a negative mass was accepted");
  } catch (const hdi::InputError& e) {
    CHECK(e.line() == 5);
    CHECK(e.field() == "amz");
  }
}

namespace {
// A case with every list and option filled, in the 4.039 layout: waves of every type, zones, asperities, slider
// features, seek and speed profiles, flutter, contact zones with glide heights, shock, FE suspension.
DynamicCase full_case() {
  DynamicCase c = read_dynamics_file(src(k4039)).dyn;
  c.disk_waves = {{hdi::disk::FeatureShape::Sinusoidal, 2e-9, 0, 0.3, 1.5e-3, 0, 0, 0, 0.015, 0.03},
                  {hdi::disk::FeatureShape::Profile, 0, 2, 0, 1e-3, 0, 0, 0, 0.016, 0.02}};
  c.zones = {{0.015, 1e-9, 0.016, 2e-9, 0.017, 0.5e-9}};
  c.disk_asperities = {{hdi::disk::FeatureShape::Ellipsoidal, 5e-9, 0, 0.2, 0.4e-3, 1e-5, 3e-5, 2e-5}};
  c.snapshot_times = {1e-4, 2e-4, 3e-4};
  c.slider_waves = {{hdi::disk::FeatureShape::Rectangular, 1e-9, 0, 0.1, 1e-4, 2e-4, 3e-5, 4e-5, 0, 0}};
  c.slider_asperities = {{hdi::disk::FeatureShape::Cylindrical, 3e-9, 0, 0, 0.8e-3, 0.35e-3, 1e-5, 1e-5}};
  c.seek_times = {0, 1e-3, 2e-3}, c.seek_accelerations = {0, 500, -500};
  c.speed_times = {0, 1e-3}, c.speeds = {0, 1047.1975511965976};
  c.flutter = true, c.flutter_start = 1e-4;
  c.intermolecular = true;
  c.contact_zones = {{3e-9, 2e12, 1e-8, 0.01, 0.03, 4e-9}, {1e-9, 1e12, 2e-8, 0.03, 0.05, 0}};
  c.shock = 1, c.shock_force = 0.02, c.shock_pitch_moment = -1e-5, c.shock_roll_moment = 2e-6;
  c.shock_start = 5e-7, c.shock_end = 1.5e-6;
  c.suspension = SuspensionModel::FiniteElement;
  c.x0 = 1e-6, c.vy0 = 0.01, c.yaw0 = 1e-3;
  c.static_pitch = 2e-2, c.static_roll = -1e-3;
  c.nx = 129, c.x_sections = {0.2e-3}, c.x_section_nodes = {40}, c.x_ratios = {1.0, 1.1};
  c.track_profile = true, c.track_points = 100, c.track_radial_points = 5, c.track_offset = 1e-4;
  return c;
}
}  // namespace

TEST_CASE("a dynamics.def case written as TOML reads back equal", "[simulation][dynamics][toml]") {
  for (const auto& c : {read_dynamics_file(src(k421)).dyn, read_dynamics_file(src(k4039)).dyn, full_case()}) {
    const std::string text = format_dynamic_case_toml(c, "rail.dat");
    INFO(text);
    const auto back = parse_dynamic_case_toml("case.toml", text);
    CHECK(back.dyn == c);  // exact: the TOML holds the SI values in units a power of ten apart
    CHECK(back.rail_file == "rail.dat");
  }
}

TEST_CASE("a case written as dynamics.def reads back equal in either layout", "[simulation][dynamics]") {
  // Exact: the writer picks for every normalized or human value (yl, xf0, f0 in kg, ske in deg, ...) the shortest
  // decimal that the reader's conversion maps back to the same double.
  auto check = [](const DynamicCase& c, DynamicsLayout layout) {
    const std::string text = format_dynamics_file(c, layout);
    INFO(text);
    const DynamicCase back = parse_dynamics_file("back.def", text).dyn;
    DynamicCase expected = c;
    expected.layout = layout;
    CHECK(back == expected);
    CHECK(format_dynamics_file(back, layout) == text);
  };
  check(read_dynamics_file(src(k421)).dyn, DynamicsLayout::Dyn421);
  check(read_dynamics_file(src(k4039)).dyn, DynamicsLayout::CmlAir4039);
  check(read_dynamics_file(src("examples/tfc3-dynamic/dynamics.def")).dyn, DynamicsLayout::Dyn421);
  check(full_case(), DynamicsLayout::CmlAir4039);
}

TEST_CASE("the writer prints the manual's own digits for values it converts", "[simulation][dynamics]") {
  const std::string text = format_dynamics_file(read_dynamics_file(src("examples/tfc3-dynamic/dynamics.def")).dyn);
  CHECK(text.find(" 8.0000E-004 ") != std::string::npos);   // f0 0.8 g, not 7.999999999999999E-004
  CHECK(text.find(" -5.5000E+000") != std::string::npos);   // ske
  CHECK(text.find(" 1.0000E+004 ") != std::string::npos);   // rpm
}

TEST_CASE("the 4.21 layout refuses what it cannot hold", "[simulation][dynamics]") {
  CHECK_THROWS_AS(format_dynamics_file(full_case(), DynamicsLayout::Dyn421), hdi::ConfigError);
  // a 4.039 case with emax as a load error cannot become a 4.21 file whose emax is an attitude change
  CHECK_THROWS_WITH(format_dynamics_file(read_dynamics_file(src(k4039)).dyn, DynamicsLayout::Dyn421),
                    Catch::Contains("4.21 cannot hold"));
}

TEST_CASE("a TOML dynamic case refuses bad keys and values naming the line and key", "[simulation][dynamics][toml]") {
  const std::string good = format_dynamic_case_toml(read_dynamics_file(src(k421)).dyn);
  auto lines = lines_of(good);
  auto refused = [&](const std::string& needle, const std::string& replacement, const std::string& key) {
    auto l = lines;
    const int at = line_with(l, needle);
    l[static_cast<std::size_t>(at - 1)] = replacement;
    INFO(needle << " -> " << replacement);
    try {
      (void)parse_dynamic_case_toml("bad.toml", join(l));
      FAIL("accepted");
    } catch (const hdi::InputError& e) {
      INFO(e.what());
      CHECK(e.file() == "bad.toml");
      CHECK(e.line() == at);
      CHECK(e.field() == key);
    }
  };
  refused("mass = ", "mass = \"-0.6 mg\"", "slider.mass");
  refused("mass = ", "mass = \"0.6 mN\"", "slider.mass");
  refused("mass = ", "mass = 0.6", "slider.mass");
  refused("step = ", "step = \"-1 us\"", "time.step");
  refused("step = ", "step = \"nan us\"", "time.step");
  refused("nx = ", "nx = 2", "grid.nx");
  refused("slip = ", "slip = \"fast\"", "solution.slip");
  refused("hm = ", "hmm = \"5 nm\"", "initial.hmm");
  refused("end = ", "end = \"0.01 us\"", "time.end");  // a duration below the sample's 1 us step
  // values wrong together are named at one of them: two ratios and no section end
  auto l = lines;
  l[static_cast<std::size_t>(line_with(l, "x_ratios = ") - 1)] = "x_ratios = [1, 1.1]";
  try {
    (void)parse_dynamic_case_toml("bad.toml", join(l));
    FAIL("accepted");
  } catch (const hdi::InputError& e) {
    CHECK(e.field() == "grid.x_section_ends");
    CHECK(e.line() == line_with(l, "x_section_ends = "));
  }
}

TEST_CASE("a TOML dynamic case starts from a steady case plus a time section", "[simulation][dynamics][toml]") {
  namespace fs = std::filesystem;
  const fs::path dir = hdi::test::temp_folder("hdi_dyninput_steady");
  fs::create_directories(dir);
  const std::string text = "[steady]\ncase = \"" + src("examples/tfc3/run.dat") +
                           "\"\n[slider]\nmass = \"0.575 mg\"\npitch_inertia = \"3.7e-14 kg*m^2\"\n"
                           "roll_inertia = \"2.5e-14 kg*m^2\"\ncg_depth = \"0.115 mm\"\n"
                           "[suspension]\nvertical_stiffness = \"18 N/m\"\n[time]\nstep = \"0.1 us\"\nend = \"1 ms\"\n";
  const auto c = parse_dynamic_case_toml((dir / "dyn.toml").string(), text).dyn;
  // tfc3's run.dat: 27 mm, 5.5 deg, 10000 rpm, 0.8 g at 63 um behind the centre; rail.dat: 0.85 x 0.70 mm
  CHECK(c.radius == 0.027);
  CHECK(c.skew == same(5.5 * kDeg));
  CHECK(c.disk_speed == same(10000 * kRpm));
  CHECK(c.load == same(8e-4 * kGravity));
  CHECK(c.length == 8.5e-4);
  CHECK(c.width == 7e-4);
  CHECK(c.load_x == same(8.5e-4 / 2 + 6.3e-5));
  CHECK(c.hm == 5e-9);
  CHECK(c.pitch == 1e-4);
  CHECK(c.nx == 193);
  CHECK(c.adaptive_grid);
  CHECK(c.mean_free_path == 5.53e-8);
  CHECK(c.time_step == same(1e-7));
  CHECK(c.end_time == same(1e-3));
  CHECK(c.mass == same(0.575e-6));
  CHECK(c.vertical_stiffness == 18);
  CHECK(c.pitch_stiffness == 1.745e-5);  // the run.dat's skp
  fs::remove_all(dir);
}

namespace {
// One corrupted variant of a file: each call applies one mutation chosen by the generator (as the rail.dat fuzz).
std::string mutate(const std::string& text, std::mt19937& rng) {
  auto lines = lines_of(text);
  auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
  static const char* garbage[] = {"abc", "1e999", "-1", "0", "99999999", "1.5", "-7", "NaN", "", "1e-300",
                                  "3", "2147483648", "-0.0", "1,2", "*", "1.0E-3 4", "0.5", "4", "2"};
  constexpr std::size_t ngarbage = sizeof garbage / sizeof *garbage;
  switch (pick(7)) {
    case 0:
      lines.erase(lines.begin() + static_cast<std::ptrdiff_t>(pick(lines.size())));
      return join(lines);
    case 1: {
      auto i = pick(lines.size());
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(i), lines[i]);
      return join(lines);
    }
    case 2:
      return text.substr(0, pick(text.size()));
    case 3: {
      auto i = pick(lines.size());
      std::istringstream in(lines[i]);
      std::vector<std::string> tok;
      for (std::string w; in >> w;) tok.push_back(w);
      if (tok.empty()) return text;
      tok[pick(tok.size())] = garbage[pick(ngarbage)];
      std::string l;
      for (auto& t : tok) l += " " + t;
      lines[i] = l;
      return join(lines);
    }
    case 4:
      std::swap(lines[pick(lines.size())], lines[pick(lines.size())]);
      return join(lines);
    case 5:
      lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(pick(lines.size())), garbage[pick(ngarbage)]);
      return join(lines);
    default: {
      std::string s = text;
      s[pick(s.size())] = static_cast<char>(std::uniform_int_distribution<int>(32, 255)(rng));
      return s;
    }
  }
}
}  // namespace

TEST_CASE("hundreds of corrupted dynamics.def variants parse or are refused naming the file, line and field",
          "[simulation][dynamics][mutation]") {
  std::mt19937 rng(20261222);
  int parsed = 0, refused = 0;
  for (const auto& path : {k421, k4039}) {
    const std::string text = slurp(src(path));
    for (int k = 0; k < 200; ++k) {
      std::string variant = mutate(text, rng);
      if (k % 3 == 0) variant = mutate(variant, rng);
      try {
        const auto f = parse_dynamics_file("variant.def", variant);
        CHECK(f.dyn.validate().empty());  // what parses is a valid case
        CHECK_NOTHROW(format_dynamic_case_toml(f.dyn));
        ++parsed;
      } catch (const hdi::InputError& e) {
        const std::string what = e.what();
        INFO(what);
        CHECK(e.file() == "variant.def");
        CHECK(what.rfind("variant.def", 0) == 0);
        CHECK((e.line() > 0 || !e.field().empty()));
        ++refused;
      }
    }
  }
  INFO("parsed " << parsed << ", refused " << refused);
  CHECK(parsed + refused == 400);
  CHECK(refused > 250);  // most corruptions are detected
}

TEST_CASE("the tfc3-dynamic example holds the same flight in its two forms", "[simulation][dynamics][toml]") {
  const auto def = read_dynamic_case(src("examples/tfc3-dynamic/dynamics.def")).dyn;
  const auto toml = read_dynamic_case(src("examples/tfc3-dynamic/dynamic.toml")).dyn;
  for (const auto* c : {&def, &toml}) {
    CHECK(c->radius == 0.027);
    CHECK(c->skew == same(5.5 * kDeg));  // IDEMA's sign in both (the 4.21 file says -5.5)
    CHECK(c->disk_speed == same(10000 * kRpm));
    CHECK(c->load == same(8e-4 * kGravity));
    CHECK(c->load_x == same(0.425e-3 + 63e-6));
    CHECK(c->time_step == same(1e-7));
    CHECK(c->end_time == same(1e-3));
    CHECK(c->slip == SlipModel::FukuiKaneko);
    CHECK(c->suspension == SuspensionModel::SpringDamper);
    CHECK(c->vz == same(5e-4));
    CHECK(c->hm == same(6.8718e-9));
    CHECK(c->roll == same(-2.175e-6));
    CHECK(c->adaptive_grid);
    CHECK(c->gradient_weight == GradientWeight::Maximum);
    // Relative 1e-4: the files give the box's mass and inertias to 5 digits.
    const double m = 4200.0 * 0.85e-3 * 0.70e-3 * 0.23e-3;
    CHECK(c->mass == Approx(m).epsilon(1e-4));
    CHECK(c->pitch_inertia == Approx(m * (0.85e-3 * 0.85e-3 + 0.23e-3 * 0.23e-3) / 12).epsilon(1e-4));
    CHECK(c->roll_inertia == Approx(m * (0.70e-3 * 0.70e-3 + 0.23e-3 * 0.23e-3) / 12).epsilon(1e-4));
    CHECK(c->cg_depth == same(0.115e-3));
  }
  CHECK(def.nx == 194);   // 16n + 2, as the 4.21 manual asks
  CHECK(toml.nx == 193);  // the steady case's grid
}

TEST_CASE("the auxiliary files are read from the case's folder and named when bad", "[simulation][dynamics]") {
  namespace fs = std::filesystem;
  const fs::path dir = hdi::test::temp_folder("hdi_dyninput_aux");
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(src(k421), dir / "dynamics.def");
  const auto c = read_dynamics_file((dir / "dynamics.def").string());
  CHECK_THROWS_WITH(load_dynamic_data(c), Catch::Contains("a1.dat"));  // the type 4 asperity's profile
  std::ofstream(dir / "a1.dat") << "3\n0 1e-8\n1e-5 5e-9\n2e-5 0\n";
  const auto data = load_dynamic_data(c);
  REQUIRE(data.asperity_profiles.count(1) == 1);
  CHECK(data.asperity_profiles.at(1).height == std::vector<double>{1e-8, 5e-9, 0});
  const auto surface = disk_surface_params(c.dyn, data);
  REQUIRE(surface.asperities.size() == 2);
  CHECK(surface.asperities[1].profile.radius == std::vector<double>{0, 1e-5, 2e-5});
  CHECK(surface.snapshot_times == c.dyn.snapshot_times);
  std::ofstream(dir / "a1.dat") << "3\n0 1e-8\n1e-5 abc\n";
  try {
    (void)load_dynamic_data(c);
    FAIL("a bad a1.dat was read");
  } catch (const hdi::InputError& e) {
    CHECK(e.file().find("a1.dat") != std::string::npos);
    CHECK(e.line() == 3);
  }
  fs::remove_all(dir);
}

TEST_CASE("a TOML dynamic case names a steady case that is missing", "[simulation][dynamics][toml]") {
  try {
    (void)parse_dynamic_case_toml("dyn.toml", "[steady]\ncase = \"no-such-case.toml\"\n");
    FAIL("accepted");
  } catch (const hdi::InputError& e) {
    CHECK(e.file().find("no-such-case.toml") != std::string::npos);
  }
}

TEST_CASE("the modal suspension, old grid, 2-D track profile and shock files are read with the case",
          "[simulation][dynamics]") {
  namespace fs = std::filesystem;
  const fs::path dir = hdi::test::temp_folder("hdi_dyninput_aux2");
  fs::remove_all(dir);
  fs::create_directories(dir);
  DynamicCaseFile f;
  f.folder = dir.string();
  DynamicCase& c = f.dyn;
  c = read_dynamics_file(src(k4039)).dyn;
  // modal suspension: two modes at 3 kHz and 7 kHz, written with libsuspension's own writer, slider node 12
  c.suspension = SuspensionModel::Modal, c.modes = 2, c.centre_node = 12;
  hdi::suspension::write_abaqus_modes((dir / "fmesh.inp").string(), (dir / "fmodes.ext").string(),
                                      {{11, {0, 0, 0}}, {12, {1e-3, 0, 0}}}, {3000.0, 7000.0},
                                      {{{0, 0, 1, 0, 0, 0}, {0, 0, 2, 0, 0, 0}}, {{0, 0, 0, 1, 0, 0}, {0, 0, 0, 0, 3, 0}}});
  // x.dat / y.dat normalized by xl
  c.old_grid = true;
  std::ofstream(dir / "x.dat") << "0 0.5 1\n";
  std::ofstream(dir / "y.dat") << "0 0.411764 0.823529\n";
  // 2-D wave.def, heights in nm (CML Air manual 3.2.3.7.1.5): x(1) h(1,1) h(1,2) x(2) h(2,1) h(2,2) y(1) y(2)
  c.track_profile = true, c.track_points = 2, c.track_radial_points = 2;
  std::ofstream(dir / "wave.def") << "0 1 2\n1e-3 3 4\n0.017 0.018\n";
  // shock_data.dat: time, normal force, pitch and roll torques
  c.shock = 2;
  std::ofstream(dir / "shock_data.dat") << "0 0 0 0\n1e-6 0.02 -1e-5 0\n2e-6 0 0 0\n";
  const auto d = load_dynamic_data(f);
  REQUIRE(d.modes.size() == 2);
  CHECK(d.modes[1].frequency == 7000.0);
  CHECK(d.x_grid.size() == 3);
  CHECK(d.x_grid[1] == Approx(0.5 * 0.00085).epsilon(1e-15));  // x.dat is normalized by xl
  CHECK(d.track_profile.is_two_dimensional());
  CHECK(d.track_profile.height(1e-3, 0.018) == Approx(4e-9).epsilon(1e-12));  // nm in the file
  CHECK(d.shock_forces == std::vector<double>{0, 0.02, 0});
  CHECK(d.shock_pitch_moments[1] == -1e-5);
  std::ofstream(dir / "shock_data.dat") << "0 0 0 0\n0 0.02 -1e-5 0\n";
  CHECK_THROWS_WITH(load_dynamic_data(f), Catch::Contains("shock_data.dat:2") && Catch::Contains("increasing"));
  fs::remove_all(dir);
}

TEST_CASE("hundreds of corrupted TOML dynamic cases parse or are refused naming the file and key",
          "[simulation][dynamics][toml][mutation]") {
  std::mt19937 rng(20261223);
  int parsed = 0, refused = 0;
  const std::string text = format_dynamic_case_toml(full_case());
  for (int k = 0; k < 300; ++k) {
    std::string variant = mutate(text, rng);
    if (k % 3 == 0) variant = mutate(variant, rng);
    try {
      const auto f = parse_dynamic_case_toml("variant.toml", variant);
      CHECK(f.dyn.validate().empty());
      ++parsed;
    } catch (const hdi::InputError& e) {
      INFO(e.what());
      CHECK(e.file() == "variant.toml");
      CHECK((e.line() > 0 || !e.field().empty()));
      ++refused;
    }
  }
  INFO("parsed " << parsed << ", refused " << refused);
  CHECK(parsed + refused == 300);
  CHECK(refused > 100);
}

TEST_CASE("bad input in the 4.039 sections names the file, line and field", "[simulation][dynamics]") {
  const auto base = lines_of(slurp(src(k4039)));
  struct Edit {
    std::string needle, replacement, field;  // replacement empty: delete the line
  };
  const std::vector<Edit> edits = {
      {"psa        rsa", "", ""},
      {"0          1.0000E-019", "", ""},
      {"0          1.0000E-019", "0 1.0000E-019 NaN 0", "ConstantB"},
      {"useshock normal", "", ""},
      {"0         0         0         0         0         0", "3 0 0 0 0 0", "useshock"},
      {"0         0         0         0         0         0", "1 0.02 0 0 2e-6 1e-6", "tend"},
      {"1.0135E+005     6.3500E-008", "-1.0135E+005 6.3500E-008 1.8060E-005", "p0"},
      {"2.3400E-012     6", "2.3400E-012 -6 3 0", "num_susp_nodes"},
      {"10.000000        10.000000", "", ""},
      {"0          0          0.000000   0", "0 0 0.0 1", "nfy"},
  };
  for (const auto& e : edits) {
    auto lines = base;
    auto it = std::find_if(lines.begin(), lines.end(), [&](const std::string& l) { return l.find(e.needle) != std::string::npos; });
    REQUIRE(it != lines.end());
    if (e.replacement.empty())
      lines.erase(it);
    else
      *it = e.replacement;
    INFO(e.needle << " -> " << e.replacement);
    try {
      (void)parse_dynamics_file("bad.def", join(lines));
      FAIL("accepted");
    } catch (const hdi::InputError& err) {
      INFO(err.what());
      CHECK(err.file() == "bad.def");
      CHECK(err.line() > 0);
      if (!e.field.empty()) CHECK(err.field().find(e.field) != std::string::npos);
    }
  }
}

TEST_CASE("the case maps onto the libraries' parameters with their signs", "[simulation][dynamics]") {
  const auto c = read_dynamics_file(src(k421)).dyn;
  const auto a = actuator_params(c);
  CHECK(a.reference_skew == same(-9.1 * kDeg));  // libdisk takes the 4.21 file's own sign
  CHECK(a.arm_length == 38.0e-3);
  CHECK(a.validate().empty());
  const auto s = spring_damper_params(c);
  CHECK(s.mass == 6.0e-6);
  CHECK(s.preload == same(3.0e-3 * kGravity));
  CHECK(s.vertical_stiffness == 18.0);
  CHECK(s.validate().empty());
  CHECK(disk_speed_params(c).speed == same(5400 * kRpm));
  const auto k = asperity_contact_params(c);
  CHECK(k.model == hdi::contact::AsperityModel::ChangEtsionBogy);  // icmod 2: elastic-plastic
  REQUIRE(k.zones.size() == 1);
  CHECK(k.zones[0].sigma == 3.0e-9);
  CHECK(std::isinf(k.zones[0].glide_height));  // 4.21 has no glide height: no gating
  CHECK(k.validate().empty());
  const auto f = surface_force_params(read_dynamics_file(src(k4039)).dyn);
  CHECK_FALSE(f.intermolecular);
  CHECK(f.constant_b == 1.0e-76);
}

TEST_CASE("the FE suspension's Rayleigh damping follows the CML Air manual's example", "[simulation][dynamics]") {
  DynamicCase c = read_dynamics_file(src(k4039)).dyn;
  c.damping_a = 5, c.frequency_a = 10, c.damping_b = 5, c.frequency_b = 50000;
  // CML Air 8.01 manual 3.2.3.6.1: "for 5% damping at 10Hz and 50 KHz we would have a1 = 0.9998 a2 = 2.0e-6"
  // (printed to 4 and 2 digits: the tolerances)
  const auto cml = fe_rayleigh_damping(c, hdi::suspension::RayleighConvention::CmlHertz);
  CHECK(cml.alpha == Approx(0.9998).margin(5e-5));
  CHECK(cml.beta == Approx(2.0e-6).margin(5e-8));
  // physical reading: the damping ratio at 2 pi f is the one asked for (relative 1e-12: a 2 x 2 solve)
  const auto phys = fe_rayleigh_damping(c, hdi::suspension::RayleighConvention::AngularFrequency);
  CHECK(phys.damping_ratio(2 * std::numbers::pi * 10) == Approx(0.05).epsilon(1e-12));
  CHECK(phys.damping_ratio(2 * std::numbers::pi * 50000) == Approx(0.05).epsilon(1e-12));
}
