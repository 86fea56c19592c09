#include "hdi/simulation/model_choices.hpp"
#include "hdi/simulation/dynamics_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"
#include "hdi/core/units.hpp"
#include "legacy_sections.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;
using core::TextReader;
using detail::check_count;
using detail::code_of;
using detail::RunReader;

namespace {

// Section titles of both layouts (lower case), for the reader's "unknown block" rule.
const std::vector<std::string> kTitles = {
    "problem definition", "suspension",        "initial flying condition", "solution control",
    "grid control",       "point by point",    "disk surface topography",  "slider surface topography",
    "track seeking",      "track accessing",   "disk velocity",            "disk flutter",
    "intermolecular",     "asperity contact",  "shock",                    "additional parameters",
    "end of input data",  "load/unload"};

// The sign of roll and skew in a layout relative to ours (docs/formats.md "dynamics.def").
double roll_sign(DynamicsLayout l) { return l == DynamicsLayout::Dyn421 ? -1.0 : 1.0; }
double skew_sign(DynamicsLayout l) { return l == DynamicsLayout::Dyn421 ? -1.0 : 1.0; }
GradientWeight decode_ipmax(int code, DynamicsLayout l) {
  if (l == DynamicsLayout::Dyn421) return code == 0 ? GradientWeight::Average : GradientWeight::Maximum;
  return code == 0 ? GradientWeight::Maximum : GradientWeight::Average;
}
int encode_ipmax(GradientWeight w, DynamicsLayout l) {
  if (l == DynamicsLayout::Dyn421) return w == GradientWeight::Average ? 0 : 1;
  return w == GradientWeight::Maximum ? 0 : 1;
}

class DefReader {
 public:
  DefReader(const std::string& name, const std::string& text, DynamicCaseFile& out)
      : rr_(name, text, kTitles), out_(out) {}
  RunReader& rr() { return rr_; }
  TextReader& r() { return rr_.r(); }
  void section(const std::string& title, bool optional = false) { rr_.section(title, out_.warnings, optional); }
  // A record of reals after its label line; every field's line is noted.
  std::vector<double> record(std::initializer_list<std::string_view> names, const std::string& what,
                             std::initializer_list<std::string_view> label_names = {}) {
    rr_.labels(what, true, label_names.size() ? label_names : names, true);
    return values(names);
  }
  std::vector<double> values(std::initializer_list<std::string_view> names, const std::string& prefix = {}) {
    std::vector<std::string> fields;
    for (auto n : names) fields.push_back(prefix.empty() ? std::string(n) : prefix + " " + std::string(n));
    auto v = r().read_reals(fields);
    for (const auto& f : fields) note(f);
    return v;
  }
  void note(const std::string& field) { out_.sources[field] = {field, r().line_number()}; }
  void set_line(const std::string& field, int line) { out_.sources[field] = {field, line}; }
  int line_of(const std::string& field) const {
    auto k = out_.sources.find(field);
    return k == out_.sources.end() ? 0 : k->second.second;
  }
  // A count the file gives (nsx, nwave, ...): a whole number in [lo, hi].
  // (at most 1e6: no limit a case can reach, but a bound on what a mistyped count makes the reader attempt)
  int count(double v, long lo, const std::string& field, long hi = 1000000) { return code_of(r(), v, lo, hi, field); }
  int code(double v, long lo, long hi, const std::string& field) { return code_of(r(), v, lo, hi, field); }
  bool flag(double v, const std::string& field) { return code_of(r(), v, 0, 1, field) == 1; }
  // A list of n values after its label; with n = 0 the line the reference reads and discards (the 4.21 sample's
  // "0.0" under xnt(i) with nsx = 1) or a blank line may stand there.
  std::vector<double> list(long n, std::initializer_list<std::string_view> label, const std::string& field) {
    rr_.labels(field, n > 0, label, true);
    if (n == 0) {
      auto k = rr_.peek();
      if (k < rr_.lines().size() && !detail::is_section(rr_.lines()[k]) && detail::starts_numeric(rr_.lines()[k])) {
        while (static_cast<std::size_t>(r().line_number()) <= k) r().read_line(field);
      }
      return {};
    }
    auto v = r().read_reals(static_cast<int>(n), [&](int i) { return fmt::format("{}({})", field, i + 1); });
    note(field);
    return v;
  }
  // Whether the next non-blank line is a value line (not a label, not a section).
  bool next_is_values() {
    auto k = rr_.peek();
    return k < rr_.lines().size() && !detail::is_section(rr_.lines()[k]) && detail::starts_numeric(rr_.lines()[k]);
  }
  // The next non-blank line (lower case): the label line read next, for the yf0 normalization.
  std::string line_ahead() {
    const std::size_t k = rr_.peek();
    return k < rr_.lines().size() ? detail::lower(rr_.lines()[k]) : std::string();
  }
  InputError error(const std::string& field, const std::string& problem) { return r().error(field, problem); }

 private:
  RunReader rr_;
  DynamicCaseFile& out_;
};

disk::FeatureShape shape_of(DefReader& d, double code, long hi, const std::string& field) {
  return static_cast<disk::FeatureShape>(d.code(code, 0, hi, field));
}
int profile_of(DefReader& d, double encoded, const std::string& field) {
  if (!(encoded >= 1) || encoded != std::floor(encoded) || encoded > 1e6)
    throw d.error(field, fmt::format("expected the profile file number for type 4 (1 for a1.dat / w1.dat, 2, ...), "
                                     "found {:g}",
                                     encoded));
  return static_cast<int>(encoded);
}

// The Dynamic Load/Unload section of 421.40 (its manual, section 4.2): three records and the State_i blocks.
void read_load_unload(DefReader& d, DynamicCase& c, DynamicsLayout conv) {
  d.section("Load/Unload");
  LoadUnloadSection l;
  auto a = d.record({"L/UL", "n/a (L/UL line 2)", "kz1", "n/a (L/UL line 4)", "AccL/UL", "v"}, "L/UL kz1 AccL/UL v",
                    {"l/ul", "kz1", "accl/ul", "v"});
  l.mode = static_cast<LulMode>(d.code(a[0], 0, 2, "L/UL"));
  l.unused[0] = a[1], l.tab_stiffness = a[2], l.unused[1] = a[3], l.acceleration = a[4], l.speed = a[5];
  auto b = d.record({"N_Sta", "N_Par", "n/a (N_Sta line 3)", "n/a (N_Sta line 4)", "n/a (N_Sta line 5)", "OutPr5",
                     "p@t1", "p@t2", "p@t3", "p@t4"},
                    "N_Sta N_Par OutPr5 p@t1..p@t4", {"n_sta", "n_par", "outpr5"});
  const int nsta = d.code(b[0], 2, 5, "N_Sta");
  l.parameters = d.code(b[1], 4, 4, "N_Par");
  l.unused[2] = b[2], l.unused[3] = b[3], l.unused[4] = b[4];
  l.pressure_output = d.flag(b[5], "OutPr5");
  for (std::size_t i = 0; i < 4; ++i) l.pressure_times[i] = b[6 + i] * 1e-3;  // ms
  auto e = d.record({"n/a (S.pitch line 1)", "n/a (S.pitch line 2)", "n/a (S.pitch line 3)", "S.pitch", "S.roll",
                     "I_ey", "I_ydst", "I_rad", "n/a (S.pitch line 9)", "n/a (S.pitch line 10)"},
                    "S.pitch S.roll I_ey I_ydst I_rad", {"s.pitch", "s.roll", "i_ey"});
  l.unused[5] = e[0], l.unused[6] = e[1], l.unused[7] = e[2], l.unused[8] = e[8], l.unused[9] = e[9];
  c.static_pitch = e[3], c.static_roll = roll_sign(conv) * e[4];
  d.note("psa"), d.note("rsa");
  l.impact_modulus = e[5], l.impact_yield = e[6], l.impact_radius = e[7];
  std::vector<int> lines;
  l.states = suspension::read_contact_states(d.r(), nsta, ModelChoices::reference_gravity * 1e-3, &lines);
  // The roll DOF (row and column 4) into our sign; the blocks' lines for the case's checks.
  const double rs = roll_sign(conv);
  for (std::size_t i = 0; i < l.states.size(); ++i) {
    auto& K = l.states[i].stiffness;
    K.row(3) *= rs, K.col(3) *= rs;
    const std::string tag = fmt::format("State_{}", i + 2);
    for (const auto& f : {tag + " stiffness", fmt::format("{} f{}1", tag, i + 2), fmt::format("{} f{}2", tag, i + 2)})
      d.set_line(f, f == tag + " stiffness" ? lines[i] + 2 : lines[i] + 1);
  }
  c.load_unload = l;
}

}  // namespace

bool looks_like_dynamics_file(const std::string& text) {
  // The first non-blank line: the 4.039 header ("CML Version 4.039 DYNAMICS.DEF") or, in 4.21, the Problem
  // Definition section; a 4.039 header of another wording is followed by that section.
  std::istringstream in(text);
  int seen = 0;
  for (std::string l; std::getline(in, l) && seen < 2;) {
    const auto t = TextReader::split(l);
    if (t.empty()) continue;
    ++seen;
    if (t[0][0] == '#' || t[0][0] == '[') return false;  // TOML
    const auto low = detail::lower(l);
    if (detail::is_section(l)) return low.find("problem definition") != std::string::npos;
    if (seen == 1 && low.find("dynamics.def") != std::string::npos) return true;
  }
  return false;
}

DynamicCaseFile parse_dynamics_file(const std::string& name, const std::string& text,
                                    const DynamicsReadOptions& options) {
  DynamicCaseFile out;
  DynamicCase& c = out.dyn;
  out.folder = fs::path(name).parent_path().string();
  out.rail_file = "rail.dat";
  out.rail_path = (fs::path(out.folder) / "rail.dat").string();
  DefReader d(name, text, out);
  auto& r = d.r();
  if (r.at_end()) throw InputError(name, 0, "", "the file is empty (expected a dynamics.def)");

  // Layout: the 4.039 file opens with a header line; the 4.21 file with the Problem Definition section.
  {
    const auto k = d.rr().peek();
    const std::string first = d.rr().lines()[k];
    if (detail::is_section(first)) {
      c.layout = DynamicsLayout::Dyn421;
      c.header.clear();
    } else {
      c.layout = DynamicsLayout::CmlAir4039;
      c.header = std::string(r.read_line("header"));
      while (!c.header.empty() && (c.header.back() == ' ' || c.header.back() == '\t')) c.header.pop_back();
      if (detail::lower(c.header).find("4.039") == std::string::npos)
        out.warnings.push_back(fmt::format("{}:{}: header '{}' read as CML Air's 4.039 layout (a 4.21 file opens "
                                           "with the Problem Definition section)",
                                           name, r.line_number(), c.header));
    }
  }
  const bool v4039 = c.layout == DynamicsLayout::CmlAir4039;
  // The L/UL simulator 421.40 writes the 4.21 layout with glide heights on its contact zones and a Dynamic
  // Load/Unload section after them (its manual, section 4.2).
  bool lul = false;
  if (!v4039)
    for (const auto& l : d.rr().lines()) lul = lul || (detail::is_section(l) && detail::lower(l).find("load/unload") != std::string::npos);
  const DynamicsLayout conv = options.conventions.value_or(c.layout);
  c.coupling_measure = conv == DynamicsLayout::Dyn421 ? CouplingMeasure::AttitudeChange : CouplingMeasure::LoadError;

  d.section("Problem Definition");
  auto p1 = d.record({"xl", "yl", "xg", "yg", "zg", "halt"}, "xl yl xg yg zg halt");
  const double xl = p1[0];
  if (!(std::isfinite(xl) && xl >= 1e-5 && xl <= 0.1))
    throw InputError(name, d.line_of("xl"), "xl", fmt::format("expected a slider length in [10 um, 10 cm], found {:g}", xl));
  c.length = xl, c.width = p1[1] * xl, c.cg_x = p1[2] * xl, c.cg_y = c.width / 2 + p1[3] * xl, c.cg_depth = p1[4] * xl;
  c.altitude = p1[5];
  const std::string yf0_label = d.line_ahead();
  auto p2 = d.record({"f0", "xf0", "yf0", "amz", "aip", "air"}, "f0 xf0 yf0 amz aip air");
  const bool yf0_width = options.yf0_over_width.value_or(yf0_label.find("yf0(/yl)") != std::string::npos);
  c.load = p2[0] * ModelChoices::reference_gravity;  // kg at the reference's g, as run.dat's f0
  c.load_x = p2[1] * xl, c.load_y = c.width / 2 + p2[2] * (yf0_width ? c.width : xl);
  c.mass = p2[3], c.pitch_inertia = p2[4], c.roll_inertia = p2[5];
  auto p3 = d.record({"rpm", "dt", "tf", "ra", "rif", "rof"}, "rpm dt tf ra rif rof");
  c.disk_speed = p3[0] * units::rpm, c.time_step = p3[1], c.end_time = p3[2], c.radius = p3[3];
  c.inner_radius = p3[4], c.outer_radius = p3[5];

  d.section("Suspension");
  auto s1 = d.record({"iact", "xact", "dact", "vact", "ske"}, "iact xact dact vact ske");
  c.inline_actuator = d.flag(s1[0], "iact");
  c.arm_length = s1[1], c.arm_angle = s1[2], c.arm_velocity = s1[3];
  c.skew = skew_sign(conv) * s1[4] * units::deg;
  auto s2 = d.record({"isusp", "nmodes", "ncg", "alfa", "beta"}, "isusp nmodes ncg alfa beta");
  c.suspension = static_cast<SuspensionModel>(d.code(s2[0], 0, v4039 ? 2 : 1, "isusp"));
  c.modes = d.count(s2[1], 0, "nmodes"), c.centre_node = d.count(s2[2], 0, "ncg");
  c.rayleigh_alpha = s2[3], c.rayleigh_beta = s2[4];
  auto s3 = d.record({"skz", "skp", "skr", "scz", "scp", "scr"}, "skz skp skr scz scp scr");
  c.vertical_stiffness = s3[0], c.pitch_stiffness = s3[1], c.roll_stiffness = s3[2];
  c.vertical_damping = s3[3], c.pitch_damping = s3[4], c.roll_damping = s3[5];
  if (v4039) {
    auto s4 = d.record({"psa", "rsa"}, "psa rsa");
    c.static_pitch = s4[0], c.static_roll = roll_sign(conv) * s4[1];
  }

  d.section("Initial Flying Condition");
  auto ic = d.record({"hm", "hp", "hr", "vz", "vp", "vr"}, "hm hp hr vz vp vr");
  c.hm = ic[0], c.pitch = ic[1], c.roll = roll_sign(conv) * ic[2];
  c.vz = ic[3], c.pitch_rate = ic[4], c.roll_rate = roll_sign(conv) * ic[5];

  d.section("Solution Control");
  auto sc = d.record({"iqpo", "akmax", "emax", "idisc"}, "iqpo akmax emax idisc");
  {
    const int q = d.code(sc[0], 0, 5, "iqpo");
    if (q == 3 || q == 4)
      throw InputError(name, d.line_of("iqpo"), "iqpo",
                       fmt::format("expected 0 (continuum), 1, 2 (first, second order slip) or 5 (Fukui-Kaneko), "
                                   "found {}", q));
    c.slip = static_cast<SlipModel>(q);
  }
  c.reynolds_tolerance = sc[1], c.coupling_tolerance = sc[2];
  c.convection_scheme = d.code(sc[3], 1, 4, "idisc");


  d.section("Grid Control");
  auto g = d.record({"iadpt", "isymmetry", "ioldgrid", "nx", "ny", "nsx", "nsy"},
                    "iadpt isymmetry ioldgrid nx ny nsx nsy",
                    {"iadpt", "iadapt", "isymmetry", "ioldgrid", "nx", "ny", "nsx", "nsy"});
  c.adaptive_grid = d.flag(g[0], "iadpt"), c.symmetric_grid = d.flag(g[1], "isymmetry");
  c.old_grid = d.flag(g[2], "ioldgrid");
  c.nx = d.count(g[3], 3, "nx"), c.ny = d.count(g[4], 3, "ny");
  const int nsx = d.count(g[5], 1, "nsx", 100000), nsy = d.count(g[6], 1, "nsy", 100000);
  for (double& v : c.x_sections = d.list(nsx - 1, {"xnt"}, "xnt")) v *= xl;
  for (double v : d.list(nsx - 1, {"nxt"}, "nxt")) c.x_section_nodes.push_back(d.count(v, 1, "nxt"));
  c.x_ratios = d.list(nsx, {"dxr"}, "dxr");
  for (double& v : c.y_sections = d.list(nsy - 1, {"ynt"}, "ynt")) v *= xl;
  for (double v : d.list(nsy - 1, {"nyt"}, "nyt")) c.y_section_nodes.push_back(d.count(v, 1, "nyt"));
  c.y_ratios = d.list(nsy, {"dyr"}, "dyr");
  auto ad = d.record({"difmax", "decay", "ipmax"}, "difmax decay ipmax");
  c.difmax = ad[0], c.decay = ad[1], c.gradient_weight = decode_ipmax(d.code(ad[2], 0, 1, "ipmax"), conv);

  d.section("Point by Point");
  if (v4039) {
    auto t = d.record({"ims", "nfx", "dinit", "nfy"}, "ims nfx dinit nfy");
    c.track_profile = d.flag(t[0], "ims"), c.track_points = d.count(t[1], 0, "nfx"), c.track_offset = t[2] * xl;
    c.track_radial_points = d.count(t[3], 0, "nfy");
  } else {
    auto t = d.record({"ims", "nfx", "dinit"}, "ims nfx dinit");
    c.track_profile = d.flag(t[0], "ims"), c.track_points = d.count(t[1], 0, "nfx"), c.track_offset = t[2] * xl;
  }

  d.section("Disk Surface Topography");
  auto nt = d.record({"nwave", "nzone", "nasper"}, "nwave nzone nasper");
  const int nwave = d.count(nt[0], 0, "nwave"), nzone = d.count(nt[1], 0, "nzone"), nasper = d.count(nt[2], 0, "nasper");
  d.rr().labels("iwtype line", nwave > 0, {"iwtype", "wamp", "wang", "wthx", "wthy", "wpdx", "wpdy", "wrs", "wre"}, true);
  for (int i = 0; i < nwave; ++i) {
    const std::string f = fmt::format("disk wave {}", i + 1);
    auto v = d.values({"iwtype", "wamp", "wang", "wthx", "wthy", "wpdx", "wpdy", "wrs", "wre"}, f);
    d.note(f);
    WaveLine w;
    w.shape = shape_of(d, v[0], 4, f + " iwtype");
    if (w.shape == disk::FeatureShape::Profile)
      w.profile = profile_of(d, v[1], f + " wamp");
    else
      w.amplitude = v[1];
    w.angle = v[2] * units::deg, w.wavelength_x = v[3], w.wavelength_y = v[4], w.pulse_x = v[5], w.pulse_y = v[6];
    w.start_radius = v[7], w.end_radius = v[8];
    c.disk_waves.push_back(w);
  }
  d.rr().labels("zr1 line", nzone > 0, {"zr1", "zh1", "zr2", "zh2", "zr3", "zh3"}, true);
  for (int i = 0; i < nzone; ++i) {
    const std::string f = fmt::format("zone {}", i + 1);
    auto v = d.values({"zr1", "zh1", "zr2", "zh2", "zr3", "zh3"}, f);
    d.note(f);
    c.zones.push_back({v[0], v[1], v[2], v[3], v[4], v[5]});
  }
  d.rr().labels("iatype line", nasper > 0, {"iatype", "aamp", "aang", "alocx", "alocy", "asizx", "asizy"}, true);
  for (int i = 0; i < nasper; ++i) {
    const std::string f = fmt::format("disk asperity {}", i + 1);
    auto v = d.values({"iatype", "aamp", "aang", "alocx", "alocy", "asizx", "asizy"}, f);
    d.note(f);
    AsperityLine a;
    a.shape = shape_of(d, v[0], 4, f + " iatype");
    if (a.shape == disk::FeatureShape::Profile)
      a.profile = profile_of(d, v[1], f + " aamp");
    else
      a.height = v[1];
    a.angle = v[2] * units::deg, a.x = v[3], a.y = v[4], a.size_x = v[5], a.size_y = v[6];
    c.disk_asperities.push_back(a);
  }
  // The three output times: the 4.21 manual asks for them when nwave >= 1 or nasper >= 1, the CML Air manual
  // always, but its own sample (no waves, no asperities) has none; so: required with features, taken if present.
  if (d.next_is_values()) {
    c.snapshot_times = d.values({"time 1", "time 2", "time 3"}, "output");
    d.note("output times");
  } else if (nwave + nasper > 0) {
    throw d.error("output times", "expected the line of three disk topography output times [s] (required with "
                                  "waves or asperities) before the slider topography section");
  }

  d.section("Slider Surface Topography");
  auto ns = d.record({"nswave", "nsasper"}, "nswave nsasper");
  const int nswave = d.count(ns[0], 0, "nswave"), nsasper = d.count(ns[1], 0, "nsasper");
  d.rr().labels("iswtype line", nswave > 0, {"iswtype", "istype", "swamp", "swang", "swng", "swthx", "swthy", "swpdx", "swpdy"}, true);
  for (int i = 0; i < nswave; ++i) {
    const std::string f = fmt::format("slider wave {}", i + 1);
    auto v = d.values({"iswtype", "swamp", "swang", "swthx", "swthy", "swpdx", "swpdy"}, f);
    d.note(f);
    WaveLine w;
    w.shape = shape_of(d, v[0], 3, f + " iswtype");
    w.amplitude = v[1], w.angle = v[2] * units::deg, w.wavelength_x = v[3], w.wavelength_y = v[4];
    w.pulse_x = v[5], w.pulse_y = v[6];
    c.slider_waves.push_back(w);
  }
  d.rr().labels("isatype line", nsasper > 0, {"isatype", "saamp", "saang", "salocx", "salocy", "sasizx", "sasizy"}, true);
  for (int i = 0; i < nsasper; ++i) {
    const std::string f = fmt::format("slider asperity {}", i + 1);
    auto v = d.values({"isatype", "saamp", "saang", "salocx", "salocy", "sasizx", "sasizy"}, f);
    d.note(f);
    AsperityLine a;
    a.shape = shape_of(d, v[0], 3, f + " isatype");
    a.height = v[1], a.angle = v[2] * units::deg, a.x = v[3], a.y = v[4], a.size_x = v[5], a.size_y = v[6];
    c.slider_asperities.push_back(a);
  }

  // (421.40's sample titles it "Track Accessing Motion", as CML Air does)
  d.section(v4039 || d.rr().at_section("Track Accessing") ? "Track Accessing" : "Track Seeking");
  const int nap = d.count(d.record({"nap"}, "nap")[0], 0, "nap");
  d.rr().labels("tac aac", nap > 0, {"tac", "aac"}, true);
  for (int i = 0; i < nap; ++i) {
    auto v = d.values({"tac", "aac"}, fmt::format("seek point {}", i + 1));
    c.seek_times.push_back(v[0]), c.seek_accelerations.push_back(v[1]);
  }
  if (nap > 0) d.note("seek profile");

  d.section("Disk Velocity");
  const int nvp = d.count(d.record({"nvp"}, "nvp")[0], 0, "nvp");
  d.rr().labels("tvp vtd", nvp > 0, {"tvp", "vtd"}, true);
  for (int i = 0; i < nvp; ++i) {
    auto v = d.values({"tvp", "vtd"}, fmt::format("speed point {}", i + 1));
    c.speed_times.push_back(v[0]), c.speeds.push_back(v[1] * units::rpm);
  }
  if (nvp > 0) d.note("speed profile");

  d.section("Disk Flutter");
  auto fl = d.record({"iflut", "tsft", "teft", "fqft", "amft"}, "iflut tsft teft fqft amft");
  c.flutter = d.flag(fl[0], "iflut"), c.flutter_start = fl[1], c.flutter_end = fl[2];
  c.flutter_frequency = fl[3], c.flutter_amplitude = fl[4];

  if (v4039) {
    d.section("Intermolecular");
    auto im = d.record({"imfmode", "ConstantA", "ConstantB", "elecpot"}, "imfmode ConstantA ConstantB elecpot",
                       {"imfmode", "constanta", "constantb", "elecpot"});
    c.intermolecular = d.flag(im[0], "imfmode"), c.hamaker_a = im[1], c.hamaker_b = im[2];
    c.electric_potential = im[3];
  }

  d.section("Asperity Contact");
  auto ac = d.record({"icmod", "ey", "ydst", "pratio", "frcoe"}, "icmod ey ydst pratio frcoe");
  c.contact_model = d.code(ac[0], 0, 2, "icmod");
  c.elastic_modulus = ac[1], c.yield_strength = ac[2], c.poisson_ratio = ac[3], c.friction = ac[4];
  const int ncz = d.count(d.record({"ncz"}, "ncz")[0], 0, "ncz");
  d.rr().labels("sikm line", ncz > 0, {"sikm", "ceta", "rasper", "rcts", "rcte", "glidh"}, true);
  for (int i = 0; i < ncz; ++i) {
    const std::string f = fmt::format("contact zone {}", i + 1);
    ContactZoneLine z;
    if (v4039 || lul) {
      auto v = d.values({"sikm", "ceta", "rasper", "rcts", "rcte", "glidh"}, f);
      z = {v[0], v[1], v[2], v[3], v[4], v[5]};
    } else {
      auto v = d.values({"sikm", "ceta", "rasper", "rcts", "rcte"}, f);
      z = {v[0], v[1], v[2], v[3], v[4], 0.0};
    }
    d.note(f);
    c.contact_zones.push_back(z);
  }

  if (v4039) {
    d.section("Shock");
    auto sh = d.record({"useshock", "normal", "pitch", "roll", "tstart", "tend"},
                       "useshock normal pitch roll tstart tend");
    c.shock = d.code(sh[0], 0, 2, "useshock");
    c.shock_force = sh[1], c.shock_pitch_moment = sh[2], c.shock_roll_moment = roll_sign(conv) * sh[3];
    c.shock_start = sh[4], c.shock_end = sh[5];

    d.section("Additional Parameters");
    auto air = d.record({"p0", "al", "vis"}, "p0 al vis");
    c.has_air = true, c.p0 = air[0], c.mean_free_path = air[1], c.viscosity = air[2];
    auto x0 = d.record({"init_disp_x", "init_disp_y", "init_disp_yaw"}, "init_disp_x init_disp_y init_disp_yaw");
    c.x0 = x0[0], c.y0 = x0[1], c.yaw0 = x0[2];
    auto v0 = d.record({"init_vel_x", "init_vel_y", "init_vel_yaw"}, "init_vel_x init_vel_y init_vel_yaw");
    c.vx0 = v0[0], c.vy0 = v0[1], c.yaw_rate0 = v0[2];
    auto fe = d.record({"yaw_inertia", "num_susp_nodes", "slider_node", "nairflow"},
                       "yaw_inertia num_susp_nodes slider_node nairflow");
    c.yaw_inertia = fe[0], c.suspension_nodes = d.count(fe[1], 0, "num_susp_nodes");
    c.slider_node = d.count(fe[2], 0, "slider_node"), c.airflow_lines = d.count(fe[3], 0, "nairflow");
    auto dm = d.record({"damping_a", "frequency_a", "damping_b", "frequency_b"},
                       "damping_a frequency_a damping_b frequency_b");
    c.damping_a = dm[0], c.frequency_a = dm[1], c.damping_b = dm[2], c.frequency_b = dm[3];
  }

  if (lul) read_load_unload(d, c, conv);

  d.section("End of Input Data", lul);  // (421.40's sample ends with its L/UL section)
  if (d.rr().peek() < d.rr().lines().size()) {
    const auto k = d.rr().peek();
    out.warnings.push_back(fmt::format("{}:{}: ignored what follows 'End of Input Data' (the reference stops "
                                       "reading there): '{}'",
                                       name, k + 1, d.rr().lines()[k].substr(0, 40)));
  }
  for (const auto& w : r.warnings()) out.warnings.push_back(w);
  check_dynamic_case(c, name, [&](const std::string& field) { return d.line_of(field); });
  return out;
}

DynamicCaseFile read_dynamics_file(const std::string& path, const DynamicsReadOptions& options) {
  return parse_dynamics_file(path, core::read_text_file(path, "dynamics.def"), options);
}

// -------------------- writing
namespace {
std::string row(std::initializer_list<double> v) {
  std::string s;
  for (double x : v) s += fmt::format(" {:<15}", airbearing::format_cml_real(x));
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s + "\n";
}
std::string row(const std::vector<double>& v, double scale = 1) {
  std::string s;
  for (double x : v) s += fmt::format(" {:<15}", airbearing::format_cml_real(x / scale));
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s + "\n";
}
std::string ints(std::initializer_list<long> v) {
  std::string s;
  for (long x : v) s += fmt::format(" {:<10}", x);
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s + "\n";
}
// The file value x that the reader turns back into `target` (forward(x) == target), with the fewest digits: the
// reader multiplies normalized and human values by xl, the kilogram-force, a degree, ...; the naive inverse can
// miss by an ulp (8e-4 kg written as 7.999999999999999E-004). Falls back to the naive inverse when none of 1-17
// digits maps back exactly.
template <class F>
double file_value(double naive, double target, F&& forward) {
  if (!std::isfinite(naive)) return naive;
  for (int p = 1; p <= 17; ++p) {
    const double x = std::strtod(fmt::format("{:.{}e}", naive, p - 1).c_str(), nullptr);
    if (forward(x) == target) return x;
  }
  return naive;
}
std::string header(std::string_view title) { return fmt::format("**********************{}**********************\n", title); }
}  // namespace

std::string format_dynamics_file(const DynamicCase& c, std::optional<DynamicsLayout> layout_opt) {
  const DynamicsLayout layout = layout_opt.value_or(c.layout);
  const bool v4039 = layout == DynamicsLayout::CmlAir4039;
  if (auto problems = c.validate(); !problems.empty())
    throw ConfigError(fmt::format("dynamics.def: the case is not valid: {}", problems.front()));
  if (!v4039) {
    auto refuse = [](bool bad, const char* what) {
      if (bad) throw ConfigError(fmt::format("dynamics.def 4.21 cannot hold {}; write the CML Air 4.039 layout", what));
    };
    refuse(!c.load_unload && (c.static_pitch != 0 || c.static_roll != 0),
           "static attitudes (psa, rsa) without the L/UL section of 421.40 (S.pitch, S.roll)");
    refuse(c.x0 != 0 || c.y0 != 0 || c.yaw0 != 0 || c.vx0 != 0 || c.vy0 != 0 || c.yaw_rate0 != 0,
           "initial x, y, yaw displacements or velocities");
    refuse(c.suspension == SuspensionModel::FiniteElement, "the finite element suspension (isusp = 2)");
    refuse(c.intermolecular, "intermolecular forces");
    refuse(c.shock != 0, "a shock");
    refuse(c.track_radial_points != 0, "a 2-D track profile (nfy)");
    refuse(c.coupling_measure != CouplingMeasure::AttitudeChange, "emax as a load error (4.21's is an attitude change)");
    refuse(c.has_air, "air properties (p0, al, vis; 4.21 takes them from the altitude)");
    for (const auto& z : c.contact_zones)
      refuse(!c.load_unload && z.glide_height != 0, "glide heights without the L/UL section of 421.40");
  } else if (c.load_unload) {
    throw ConfigError("dynamics.def 4.039 cannot hold the Dynamic Load/Unload section (421.40 writes the 4.21 layout)");
  } else if (c.coupling_measure != CouplingMeasure::LoadError) {
    throw ConfigError("dynamics.def 4.039 cannot hold emax as an attitude change (its emax is a load error)");
  }
  const double xl = c.length, W = c.width;
  const double rs = roll_sign(layout), ss = skew_sign(layout);
  std::string s;
  if (v4039) s += (c.header.empty() ? std::string("CML Version 4.039 DYNAMICS.DEF") : c.header) + "\n";
  s += header("Problem Definition");
  s += v4039 ? "xl(m)          yl(/xl)        xg(/xl)        yg(/xl)        zg(/xl)        halt\n"
             : "xl             yl             xg             yg             zg             halt\n";
  const double yl = file_value(W / xl, W, [&](double x) { return x * xl; });
  const double Wf = yl * xl;  // the width the reader will see
  auto norm = [&](double v) { return file_value(v / xl, v, [&](double x) { return x * xl; }); };
  auto centred = [&](double v) { return file_value((v - Wf / 2) / xl, v, [&](double x) { return Wf / 2 + x * xl; }); };
  auto scaled = [](double v, double unit) { return file_value(v / unit, v, [&](double x) { return x * unit; }); };
  s += row({xl, yl, norm(c.cg_x), centred(c.cg_y), norm(c.cg_depth), c.altitude});
  s += v4039 ? "f0(kg)         xf0(/xl)       yf0(/xl)       amz            aip            air\n"
             : "f0             xf0            yf0            amz            aip            air\n";
  s += row({scaled(c.load, ModelChoices::reference_gravity), norm(c.load_x), centred(c.load_y), c.mass, c.pitch_inertia,
            c.roll_inertia});
  s += "rpm            dt(s)          tf(s)          ra             rif            rof\n";
  s += row({scaled(c.disk_speed, units::rpm), c.time_step, c.end_time, c.radius, c.inner_radius, c.outer_radius});
  s += header("Suspension");
  s += "iact           xact(m)        dact           vact           ske(deg)\n";
  s += fmt::format(" {:<15}", c.inline_actuator ? 1 : 0) +
       row({c.arm_length, c.arm_angle, c.arm_velocity, scaled(ss * c.skew, units::deg)});
  s += "isusp          nmodes         ncg            alfa           beta\n";
  s += fmt::format(" {:<15}{:<15}{:<15}", static_cast<int>(c.suspension), c.modes, c.centre_node) +
       row({c.rayleigh_alpha, c.rayleigh_beta});
  s += "skz            skp            skr            scz            scp            scr\n";
  s += row({c.vertical_stiffness, c.pitch_stiffness, c.roll_stiffness, c.vertical_damping, c.pitch_damping,
            c.roll_damping});
  if (v4039) s += "psa            rsa\n" + row({c.static_pitch, rs * c.static_roll});
  s += header("Initial Flying Condition");
  s += "hm(m)          hp(rad)        hr(rad)        vz(m/s)        vp(rad/s)      vr(rad/s)\n";
  s += row({c.hm, c.pitch, rs * c.roll, c.vz, c.pitch_rate, rs * c.roll_rate});
  s += header("Solution Control");
  s += "iqpo           akmax          emax           idisc\n";
  s += fmt::format(" {:<15}", static_cast<int>(c.slip)) + row({c.reynolds_tolerance, c.coupling_tolerance}).substr(0, row({c.reynolds_tolerance, c.coupling_tolerance}).size() - 1) +
       fmt::format("  {}\n", c.convection_scheme);
  s += header("Grid Control");
  s += "iadpt      isymmetry  ioldgrid   nx         ny         nsx        nsy\n";
  s += ints({c.adaptive_grid ? 1 : 0, c.symmetric_grid ? 1 : 0, c.old_grid ? 1 : 0, c.nx, c.ny,
             static_cast<long>(c.x_ratios.size()), static_cast<long>(c.y_ratios.size())});
  auto irow = [](const std::vector<long>& v) {
    std::string t;
    for (long x : v) t += fmt::format(" {}", x);
    return t + "\n";
  };
  auto norms = [&](const std::vector<double>& v) {
    std::vector<double> out;
    for (double x : v) out.push_back(norm(x));
    return out;
  };
  s += "xnt(i), i = 2, nsx\n" + row(norms(c.x_sections)) + "nxt(i), i = 2, nsx\n" + irow(c.x_section_nodes) +
       "dxr(i), i = 1, nsx\n" + row(c.x_ratios);
  s += "ynt(i), i = 2, nsy\n" + row(norms(c.y_sections)) + "nyt(i), i = 2, nsy\n" + irow(c.y_section_nodes) +
       "dyr(i), i = 1, nsy\n" + row(c.y_ratios);
  s += "difmax         decay          ipmax\n";
  s += row({c.difmax, c.decay}).substr(0, row({c.difmax, c.decay}).size() - 1) +
       fmt::format("  {}\n", encode_ipmax(c.gradient_weight, layout));
  s += header("Point by Point Disk Track Profile");
  if (v4039)
    s += "ims            nfx            dinit          nfy\n" +
         fmt::format(" {:<15}{:<15}{} {}\n", c.track_profile ? 1 : 0, c.track_points,
                     airbearing::format_cml_real(norm(c.track_offset)), c.track_radial_points);
  else
    s += "ims            nfx            dinit\n" + fmt::format(" {:<15}{:<15}{}\n", c.track_profile ? 1 : 0,
                                                            c.track_points,
                                                            airbearing::format_cml_real(norm(c.track_offset)));
  s += header("Numerical Generation of Disk Surface Topography");
  s += "nwave          nzone          nasper\n" +
       ints({static_cast<long>(c.disk_waves.size()), static_cast<long>(c.zones.size()),
             static_cast<long>(c.disk_asperities.size())});
  s += "iwtype wamp(m) wang(dg) wthx(m) wthy(m) wpdx(m) wpdy(m) wrs(m) wre(m)\n";
  for (const auto& w : c.disk_waves)
    s += fmt::format(" {:<6}", static_cast<int>(w.shape)) +
         row({w.shape == disk::FeatureShape::Profile ? static_cast<double>(w.profile) : w.amplitude,
              scaled(w.angle, units::deg), w.wavelength_x, w.wavelength_y, w.pulse_x, w.pulse_y, w.start_radius,
              w.end_radius});
  s += "zr1(m)         zh1(m)         zr2(m)         zh2(m)         zr3(m)         zh3(m)\n";
  for (const auto& z : c.zones) s += row({z.r1, z.h1, z.r2, z.h2, z.r3, z.h3});
  s += "iatype aamp(m) aang(dg) alocx(m) alocy(m) asizx(m) asizy(m)\n";
  for (const auto& a : c.disk_asperities)
    s += fmt::format(" {:<6}", static_cast<int>(a.shape)) +
         row({a.shape == disk::FeatureShape::Profile ? static_cast<double>(a.profile) : a.height,
              scaled(a.angle, units::deg), a.x, a.y, a.size_x, a.size_y});
  if (!c.snapshot_times.empty()) s += row(c.snapshot_times);
  s += header("Numerical Generation of Slider Surface Topography");
  s += "nswave         nsasper\n" +
       ints({static_cast<long>(c.slider_waves.size()), static_cast<long>(c.slider_asperities.size())});
  s += "iswtype swamp(m) swang(dg) swthx(m) swthy(m) swpdx(m) swpdy(m)\n";
  for (const auto& w : c.slider_waves)
    s += fmt::format(" {:<6}", static_cast<int>(w.shape)) +
         row({w.amplitude, scaled(w.angle, units::deg), w.wavelength_x, w.wavelength_y, w.pulse_x, w.pulse_y});
  s += "isatype saamp(m) saang(dg) salocx(m) salocy(m) sasizx(m) sasizy(m)\n";
  for (const auto& a : c.slider_asperities)
    s += fmt::format(" {:<6}", static_cast<int>(a.shape)) +
         row({a.height, scaled(a.angle, units::deg), a.x, a.y, a.size_x, a.size_y});
  s += header(v4039 ? "Track Accessing Motion" : "Track Seeking Motion");
  s += fmt::format("nap\n {}\ntac(s)         aac(rad/s^2)\n", c.seek_times.size());
  for (std::size_t i = 0; i < c.seek_times.size(); ++i) s += row({c.seek_times[i], c.seek_accelerations[i]});
  s += header(v4039 ? "Time-Dependent Disk Velocity" : "Time-Dependent Disk Velocity Profile");
  s += fmt::format("nvp\n {}\ntvp(s)         vtd(RPM)\n", c.speed_times.size());
  for (std::size_t i = 0; i < c.speed_times.size(); ++i) s += row({c.speed_times[i], scaled(c.speeds[i], units::rpm)});
  s += header("Sinusoidal Disk Flutter");
  s += "iflut          tsft           teft           fqft           amft\n";
  s += fmt::format(" {:<15}", c.flutter ? 1 : 0) +
       row({c.flutter_start, c.flutter_end, c.flutter_frequency, c.flutter_amplitude});
  if (v4039) {
    s += header("Intermolecular Forces");
    s += "imfmode        ConstantA      ConstantB      elecpot\n";
    s += fmt::format(" {:<15}", c.intermolecular ? 1 : 0) + row({c.hamaker_a, c.hamaker_b, c.electric_potential});
  }
  s += header("Asperity Contact");
  s += "icmod          ey             ydst           pratio         frcoe\n";
  s += fmt::format(" {:<15}", c.contact_model) + row({c.elastic_modulus, c.yield_strength, c.poisson_ratio, c.friction});
  s += fmt::format("ncz\n {}\n", c.contact_zones.size());
  const bool glide = v4039 || c.load_unload.has_value();
  s += v4039 ? "sikm(m)        ceta(/m/m)     rasper(m)      rcts(m)        rcte(m)        glidh(m)\n"
       : glide ? "sikm(m)        ceta(/m/m)     rasper(m)      rcts(m)        rcte(m)        gldht\n"
               : "sikm           ceta           rasper         rcts           rcte\n";
  for (const auto& z : c.contact_zones)
    s += glide ? row({z.sigma, z.density, z.summit_radius, z.start_radius, z.end_radius, z.glide_height})
               : row({z.sigma, z.density, z.summit_radius, z.start_radius, z.end_radius});
  if (v4039) {
    s += header("Shock");
    s += "useshock       normal         pitch          roll           tstart         tend\n";
    s += fmt::format(" {:<15}", c.shock) +
         row({c.shock_force, c.shock_pitch_moment, rs * c.shock_roll_moment, c.shock_start, c.shock_end});
    s += header("Additional Parameters");
    s += "p0(pa)         al(m)          vis(nsm-2)\n" + row({c.p0, c.mean_free_path, c.viscosity});
    s += "init_disp_x    init_disp_y    init_disp_yaw\n" + row({c.x0, c.y0, c.yaw0});
    s += "init_vel_x     init_vel_y     init_vel_yaw\n" + row({c.vx0, c.vy0, c.yaw_rate0});
    s += "yaw_inertia    num_susp_nodes slider_node    nairflow\n";
    s += row({c.yaw_inertia}).substr(0, row({c.yaw_inertia}).size() - 1) +
         fmt::format("  {:<15}{:<15}{}\n", c.suspension_nodes, c.slider_node, c.airflow_lines);
    s += "damping_a      frequency_a    damping_b      frequency_b\n" +
         row({c.damping_a, c.frequency_a, c.damping_b, c.frequency_b});
  }
  if (c.load_unload && !v4039) {
    const auto& l = *c.load_unload;
    const double g = ModelChoices::reference_gravity * 1e-3;
    s += header("Dynamic Load/Unload ");
    s += "L/UL, n/a      kz1            n/a            AccL/UL(m/ss)  v(L/ULspeed,m/s)\n";
    s += fmt::format(" {:<15}", static_cast<int>(l.mode)) +
         row({l.unused[0], l.tab_stiffness, l.unused[1], l.acceleration, l.speed});
    s += "N_Sta, N_Par, n/a, n/a, n/a OutPr5, p@t1(ms), p@t2, p@t3, p@t4\n";
    s += fmt::format(" {:<6}{:<6}", l.states.size() + 1, l.parameters) + row({l.unused[2], l.unused[3], l.unused[4]}).substr(0, row({l.unused[2], l.unused[3], l.unused[4]}).size() - 1) +
         fmt::format("  {}", l.pressure_output ? 1 : 0) +
         row({scaled(l.pressure_times[0], 1e-3), scaled(l.pressure_times[1], 1e-3), scaled(l.pressure_times[2], 1e-3),
              scaled(l.pressure_times[3], 1e-3)});
    s += "n/a,  n/a      n/a      S.pitch, S.roll, I_ey  I_ydst I_rad n/a n/a\n";
    s += row({l.unused[5], l.unused[6], l.unused[7], c.static_pitch, rs * c.static_roll, l.impact_modulus, l.impact_yield,
              l.impact_radius, l.unused[8], l.unused[9]});
    for (std::size_t i = 0; i < l.states.size(); ++i) {
      const auto& st = l.states[i];
      const std::size_t k = i + 2;
      s += fmt::format("State_{} f{}1(gram) f{}2      n/a n/a      Stiffness matrix\n", k, k, k);
      s += row({scaled(st.upper_force, g), scaled(st.lower_force, g), 0.0, 0.0});
      for (int r = 0; r < 4; ++r) {
        std::vector<double> v;
        for (int q = 0; q < 4; ++q) v.push_back((r == 3 ? rs : 1.0) * (q == 3 ? rs : 1.0) * st.stiffness(r, q));
        s += row(v);
      }
    }
    return s;  // (421.40's sample ends with its L/UL section)
  }
  s += header("End of Input Data");
  return s;
}

void write_dynamics_file(const std::string& path, const DynamicCase& c, std::optional<DynamicsLayout> layout) {
  const std::string text = format_dynamics_file(c, layout);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, 0, "", "cannot open the file for writing");
  out << text;
  if (!out) throw InputError(path, 0, "", "write failed");
}

}  // namespace hdi::simulation
