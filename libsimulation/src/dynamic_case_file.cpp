#include "hdi/simulation/model_choices.hpp"
#include "hdi/simulation/dynamic_case_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>

#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/units.hpp"
#include "hdi/simulation/case_file.hpp"
#include "toml_detail.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;
using namespace detail;

namespace {

// A dimensional scalar of the case: its table and key, the member, its kind and the unit it is written in, and
// the dynamics.def field it stands for (the name the validation uses).
struct Scalar {
  const char* table;
  const char* key;
  double DynamicCase::*member;
  Kind kind;
  const char* si;       // the member's unit (SI)
  const char* display;  // the unit it is written in (same factor: a power of ten on the digits)
  const char* def;      // dynamics.def name
};
// clang-format off
const Scalar kScalars[] = {
    {"slider", "length", &DynamicCase::length, Kind::Length, "m", "mm", "xl"},
    {"slider", "width", &DynamicCase::width, Kind::Length, "m", "mm", "yl"},
    {"slider", "cg_x", &DynamicCase::cg_x, Kind::Length, "m", "mm", "xg"},
    {"slider", "cg_y", &DynamicCase::cg_y, Kind::Length, "m", "mm", "yg"},
    {"slider", "cg_depth", &DynamicCase::cg_depth, Kind::Length, "m", "mm", "zg"},
    {"slider", "mass", &DynamicCase::mass, Kind::Mass, "kg", "mg", "amz"},
    {"slider", "pitch_inertia", &DynamicCase::pitch_inertia, Kind::Inertia, "kg*m^2", "kg*m^2", "aip"},
    {"slider", "roll_inertia", &DynamicCase::roll_inertia, Kind::Inertia, "kg*m^2", "kg*m^2", "air"},
    {"slider", "yaw_inertia", &DynamicCase::yaw_inertia, Kind::Inertia, "kg*m^2", "kg*m^2", "yaw_inertia"},
    {"load", "load", &DynamicCase::load, Kind::Force, "N", "mN", "f0"},
    {"load", "x", &DynamicCase::load_x, Kind::Length, "m", "mm", "xf0"},
    {"load", "y", &DynamicCase::load_y, Kind::Length, "m", "mm", "yf0"},
    {"load", "static_pitch", &DynamicCase::static_pitch, Kind::Angle, "rad", "urad", "psa"},
    {"load", "static_roll", &DynamicCase::static_roll, Kind::Angle, "rad", "urad", "rsa"},
    {"air", "altitude", &DynamicCase::altitude, Kind::Length, "m", "m", "halt"},
    {"disk", "rpm", &DynamicCase::disk_speed, Kind::AngularVelocity, "rad/s", "rad/s", "rpm"},
    {"disk", "radius", &DynamicCase::radius, Kind::Length, "m", "mm", "ra"},
    {"disk", "inner_radius", &DynamicCase::inner_radius, Kind::Length, "m", "mm", "rif"},
    {"disk", "outer_radius", &DynamicCase::outer_radius, Kind::Length, "m", "mm", "rof"},
    {"actuator", "arm_length", &DynamicCase::arm_length, Kind::Length, "m", "mm", "xact"},
    {"actuator", "arm_angle", &DynamicCase::arm_angle, Kind::Angle, "rad", "rad", "dact"},
    {"actuator", "arm_velocity", &DynamicCase::arm_velocity, Kind::AngularVelocity, "rad/s", "rad/s", "vact"},
    {"actuator", "skew", &DynamicCase::skew, Kind::Angle, "rad", "rad", "ske"},
    {"suspension", "rayleigh_alpha", &DynamicCase::rayleigh_alpha, Kind::Frequency, "1/s", "1/s", "alfa"},
    {"suspension", "rayleigh_beta", &DynamicCase::rayleigh_beta, Kind::Time, "s", "s", "beta"},
    {"suspension", "vertical_stiffness", &DynamicCase::vertical_stiffness, Kind::Stiffness, "N/m", "N/m", "skz"},
    {"suspension", "pitch_stiffness", &DynamicCase::pitch_stiffness, Kind::AngularStiffness, "N*m/rad", "N*m/rad", "skp"},
    {"suspension", "roll_stiffness", &DynamicCase::roll_stiffness, Kind::AngularStiffness, "N*m/rad", "N*m/rad", "skr"},
    {"suspension", "vertical_damping", &DynamicCase::vertical_damping, Kind::Damping, "N*s/m", "N*s/m", "scz"},
    {"suspension", "pitch_damping", &DynamicCase::pitch_damping, Kind::AngularDamping, "N*m*s/rad", "N*m*s/rad", "scp"},
    {"suspension", "roll_damping", &DynamicCase::roll_damping, Kind::AngularDamping, "N*m*s/rad", "N*m*s/rad", "scr"},
    {"suspension", "damping_a", &DynamicCase::damping_a, Kind::Percent, "%", "%", "damping_a"},
    {"suspension", "frequency_a", &DynamicCase::frequency_a, Kind::Frequency, "Hz", "Hz", "frequency_a"},
    {"suspension", "damping_b", &DynamicCase::damping_b, Kind::Percent, "%", "%", "damping_b"},
    {"suspension", "frequency_b", &DynamicCase::frequency_b, Kind::Frequency, "Hz", "Hz", "frequency_b"},
    {"initial", "hm", &DynamicCase::hm, Kind::Length, "m", "nm", "hm"},
    {"initial", "pitch", &DynamicCase::pitch, Kind::Angle, "rad", "urad", "hp"},
    {"initial", "roll", &DynamicCase::roll, Kind::Angle, "rad", "urad", "hr"},
    {"initial", "vz", &DynamicCase::vz, Kind::Velocity, "m/s", "m/s", "vz"},
    {"initial", "pitch_rate", &DynamicCase::pitch_rate, Kind::AngularVelocity, "rad/s", "rad/s", "vp"},
    {"initial", "roll_rate", &DynamicCase::roll_rate, Kind::AngularVelocity, "rad/s", "rad/s", "vr"},
    {"initial", "x", &DynamicCase::x0, Kind::Length, "m", "m", "init_disp_x"},
    {"initial", "y", &DynamicCase::y0, Kind::Length, "m", "m", "init_disp_y"},
    {"initial", "yaw", &DynamicCase::yaw0, Kind::Angle, "rad", "rad", "init_disp_yaw"},
    {"initial", "vx", &DynamicCase::vx0, Kind::Velocity, "m/s", "m/s", "init_vel_x"},
    {"initial", "vy", &DynamicCase::vy0, Kind::Velocity, "m/s", "m/s", "init_vel_y"},
    {"initial", "yaw_rate", &DynamicCase::yaw_rate0, Kind::AngularVelocity, "rad/s", "rad/s", "init_vel_yaw"},
    {"time", "step", &DynamicCase::time_step, Kind::Time, "s", "us", "dt"},
    {"time", "end", &DynamicCase::end_time, Kind::Time, "s", "ms", "tf"},
    {"track_profile", "offset", &DynamicCase::track_offset, Kind::Length, "m", "mm", "dinit"},
    {"flutter", "start", &DynamicCase::flutter_start, Kind::Time, "s", "s", "tsft"},
    {"flutter", "end", &DynamicCase::flutter_end, Kind::Time, "s", "s", "teft"},
    {"flutter", "frequency", &DynamicCase::flutter_frequency, Kind::Frequency, "Hz", "Hz", "fqft"},
    {"flutter", "amplitude", &DynamicCase::flutter_amplitude, Kind::Length, "m", "nm", "amft"},
    {"intermolecular", "hamaker_a", &DynamicCase::hamaker_a, Kind::Energy, "J", "J", "ConstantA"},
    {"intermolecular", "hamaker_b", &DynamicCase::hamaker_b, Kind::EnergyLength6, "J*m^6", "J*m^6", "ConstantB"},
    {"intermolecular", "potential", &DynamicCase::electric_potential, Kind::Voltage, "V", "V", "elecpot"},
    {"contact", "elastic_modulus", &DynamicCase::elastic_modulus, Kind::Pressure, "Pa", "Pa", "ey"},
    {"contact", "yield_strength", &DynamicCase::yield_strength, Kind::Pressure, "Pa", "Pa", "ydst"},
    {"shock", "force", &DynamicCase::shock_force, Kind::Force, "N", "N", "normal"},
    {"shock", "pitch_moment", &DynamicCase::shock_pitch_moment, Kind::Torque, "N*m", "N*m", "pitch"},
    {"shock", "roll_moment", &DynamicCase::shock_roll_moment, Kind::Torque, "N*m", "N*m", "roll"},
    {"shock", "start", &DynamicCase::shock_start, Kind::Time, "s", "s", "tstart"},
    {"shock", "end", &DynamicCase::shock_end, Kind::Time, "s", "s", "tend"},
    {"air", "pressure", &DynamicCase::p0, Kind::Pressure, "Pa", "Pa", "p0"},
    {"air", "mean_free_path", &DynamicCase::mean_free_path, Kind::Length, "m", "nm", "al"},
    {"air", "viscosity", &DynamicCase::viscosity, Kind::Viscosity, "Pa*s", "Pa*s", "vis"},
};
// Dimensionless scalars.
struct Number {
  const char* table;
  const char* key;
  double DynamicCase::*member;
  const char* def;
};
const Number kNumbers[] = {
    {"solution", "reynolds_tolerance", &DynamicCase::reynolds_tolerance, "akmax"},
    {"solution", "coupling_tolerance", &DynamicCase::coupling_tolerance, "emax"},
    {"grid", "difmax", &DynamicCase::difmax, "difmax"},
    {"grid", "decay", &DynamicCase::decay, "decay"},
    {"contact", "poisson_ratio", &DynamicCase::poisson_ratio, "pratio"},
    {"contact", "friction", &DynamicCase::friction, "frcoe"},
};
// clang-format on
const Unit& si_of(const Scalar& s) { return unit(s.si, s.kind); }
const Unit& display_of(const Scalar& s) { return unit(s.display, s.kind); }
bool is_scalar(const Scalar& s) { return s.si[0] != '\0'; }

const std::vector<std::string_view> kLayout = {"4.21", "4.039"};
const std::vector<std::string_view> kLulModes = {"settle", "load", "unload"};
const std::vector<std::string_view> kSuspension = {"spring_damper", "modal", "finite_element"};
const std::vector<std::string_view> kMeasure = {"attitude_change", "load_error"};
const std::vector<std::string_view> kWeight = {"maximum", "average"};
const std::vector<std::string_view> kSlipWords = {"continuum", "first_order", "second_order", "fukui_kaneko"};
// iqpo 0, 1, 2, 5 <-> the words' indices 0, 1, 2, 3
int slip_index(SlipModel m) { return m == SlipModel::FukuiKaneko ? 3 : static_cast<int>(m); }
SlipModel slip_of(int index) { return index == 3 ? SlipModel::FukuiKaneko : static_cast<SlipModel>(index); }
const std::vector<std::string_view> kScheme = {"power_law", "central", "upwind", "hybrid"};  // idisc 1-4
const std::vector<std::string_view> kShapes = {"sinusoidal", "ellipsoidal", "cylindrical", "rectangular", "profile"};
const std::vector<std::string_view> kContactModel = {"none", "greenwood_williamson", "elastic_plastic"};
const std::vector<std::string_view> kShock = {"none", "half_sine", "file"};

// The TOML key of each dynamics.def field, for messages about values that are wrong or missing.
std::string toml_key_of(const std::string& def) {
  for (const auto& s : kScalars)
    if (is_scalar(s) && def == s.def) return fmt::format("{}.{}", s.table, s.key);
  for (const auto& n : kNumbers)
    if (def == n.def) return fmt::format("{}.{}", n.table, n.key);
  static const std::pair<const char*, const char*> other[] = {
      {"nx", "grid.nx"}, {"ny", "grid.ny"}, {"nmodes", "suspension.modes"}, {"ncg", "suspension.centre_node"},
      {"num_susp_nodes", "suspension.nodes"}, {"slider_node", "suspension.slider_node"}, {"idisc", "solution.convection"},
      {"nfx", "track_profile.points"}, {"nfy", "track_profile.radial_points"}, {"output times", "output.snapshot_times"},
      {"seek profile", "actuator.seek_profile"}, {"speed profile", "disk.speed_profile"}, {"iflut", "flutter"},
      {"icmod", "contact.model"}, {"useshock", "shock.mode"}, {"xnt", "grid.x_section_ends"},
      {"nxt", "grid.x_section_nodes"}, {"dxr", "grid.x_ratios"}, {"ynt", "grid.y_section_ends"},
      {"nyt", "grid.y_section_nodes"}, {"dyr", "grid.y_ratios"}, {"L/UL", "load_unload.mode"},
      {"kz1", "load_unload.tab_stiffness"}, {"AccL/UL", "load_unload.acceleration"}, {"v", "load_unload.speed"},
      {"N_Par", "load_unload.parameters"}, {"N_Sta", "load_unload.states"}, {"I_ey", "load_unload.impact_modulus"},
      {"I_ydst", "load_unload.impact_yield"}, {"I_rad", "load_unload.impact_radius"}};
  for (auto [d, t] : other)
    if (def == d) return t;
  if (def.rfind("p@t", 0) == 0) return "load_unload.pressure_times";
  if (def.rfind("State_", 0) == 0) {  // "State_3 f31" -> load_unload.states[2]
    const auto sp = def.find(' ');
    const int k = std::atoi(def.substr(6, sp - 6).c_str());
    return fmt::format("load_unload.states[{}]", k - 1);
  }
  for (auto [prefix, table] : {std::pair{"disk wave ", "disk_waves"}, {"zone ", "zones"},
                               {"disk asperity ", "disk_asperities"}, {"slider wave ", "slider_waves"},
                               {"slider asperity ", "slider_asperities"}, {"contact zone ", "contact.zones"}})
    if (def.rfind(prefix, 0) == 0) return fmt::format("{}[{}]", table, def.substr(std::string(prefix).size()));
  return def;
}

void choice(Section& s, std::string_view key, const std::vector<std::string_view>& words, auto& out) {
  int v = static_cast<int>(out);
  s.choice(key, v, words, true);
  out = static_cast<std::remove_reference_t<decltype(out)>>(v);
}
void boolean(Section& s, std::string_view key, bool& out) {
  int v = out ? 1 : 0;
  s.flag(key, v);
  if (v != 0 && v != 1) throw s.error(*s.get(key), key, "expected true or false");
  out = v == 1;
}

// Fills a case from a steady case (run.dat content and its rail): geometry, load, air, the first radius / skew /
// rpm, the initial attitude, the grid, the slip model and the Reynolds tolerance, the contact model.
void from_steady(DynamicCase& c, const CaseFile& steady) {
  const RunFile& r = steady.run;
  const auto rail = airbearing::read_rail_file(steady.rail_path);
  c.layout = DynamicsLayout::CmlAir4039;
  c.length = rail.geometry.length, c.width = rail.geometry.width;
  c.cg_x = c.length / 2, c.cg_y = c.width / 2;
  c.load = r.f0 * r.models.gravity, c.load_x = c.length / 2 + r.xf0, c.load_y = c.width / 2 + r.yf0;
  if (r.usestiff != 0) c.static_pitch = r.psa, c.static_roll = r.rsa;
  c.pitch_stiffness = r.skp, c.roll_stiffness = r.skr;
  c.has_air = true, c.p0 = r.p0, c.mean_free_path = r.mean_free_path, c.viscosity = r.viscosity;
  c.altitude = r.altitudes.empty() ? 0.0 : r.altitudes.front();
  c.radius = r.radii.front(), c.skew = r.skews_deg.front() * units::deg, c.disk_speed = r.rpms.front() * units::rpm;
  c.inner_radius = 0, c.outer_radius = 1e6;
  c.hm = r.hm, c.pitch = r.pitch, c.roll = r.roll;
  c.nx = r.nx, c.ny = r.ny, c.adaptive_grid = r.iadpt != 0, c.symmetric_grid = r.isymm != 0;
  c.x_sections = r.xnt, c.x_section_nodes = r.nxt, c.x_ratios = r.dxr;
  c.y_sections = r.ynt, c.y_section_nodes = r.nyt, c.y_ratios = r.dyr;
  c.difmax = r.difmax_x, c.decay = r.decay_x;
  c.gradient_weight = r.ipmax_x == 0 ? GradientWeight::Maximum : GradientWeight::Average;
  static const SlipModel slip[] = {SlipModel::Continuum, SlipModel::FirstOrder, SlipModel::SecondOrder,
                                   SlipModel::FukuiKaneko};
  c.slip = slip[std::clamp(r.imodel, 0, 3)];
  c.reynolds_tolerance = r.akmax;
  c.coupling_measure = CouplingMeasure::LoadError;
  c.coupling_tolerance = r.emax;
  c.intermolecular = r.use_imf != 0, c.hamaker_a = r.const_a, c.hamaker_b = r.const_b;
  c.electric_potential = r.elecpot;
  c.contact_model = r.icmodel;
  c.elastic_modulus = r.eyoung, c.yield_strength = r.yldstr, c.poisson_ratio = r.pratio, c.friction = r.frcoe;
  c.contact_zones.clear();
  if (r.icmodel > 0) c.contact_zones.push_back({r.stdasp, r.dnsasp, r.rdsasp, 0.0, 1e6, 0.0});
}

template <class Line, class F>
std::vector<Line> table_array(Section& root, std::string_view key, const std::string& name, F&& read) {
  std::vector<Line> out;
  for_each_table(root, root.array(key), key, name, [&](Section& s, const toml::node&) {
    Line l;
    read(s, l);
    out.push_back(l);
  });
  return out;
}

void shape_of(Section& s, disk::FeatureShape& shape, bool allow_profile) {
  int v = static_cast<int>(shape);
  s.choice("shape", v, kShapes, true);
  if (!allow_profile && v == 4) throw s.error(*s.get("shape"), "shape", "a profile shape is for the disk only");
  shape = static_cast<disk::FeatureShape>(v);
}

}  // namespace

bool looks_like_dynamic_toml(const std::string& text) {
  return text.find("kind = \"dynamic\"") != std::string::npos || text.find("\n[time]") != std::string::npos ||
         text.find("\n[steady]") != std::string::npos || text.rfind("[time]", 0) == 0 || text.rfind("[steady]", 0) == 0;
}

DynamicCaseFile parse_dynamic_case_toml(const std::string& name, const std::string& text) {
  toml::table doc = parse_toml_document(name, text);
  DynamicCaseFile out;
  DynamicCase& c = out.dyn;
  c.layout = DynamicsLayout::CmlAir4039;
  c.coupling_measure = CouplingMeasure::LoadError;
  out.folder = fs::path(name).parent_path().string();
  Section root(name, &doc, "");
  std::string steady_rail;  // the steady case's rail, used when [slider] names none

  {
    Section s = root.table("steady");
    std::string steady;
    s.text("case", steady);
    if (s.present() && steady.empty()) throw s.missing("case", "the steady case (TOML or run.dat) to start from");
    if (!steady.empty()) {
      const std::string path = resolve_beside(name, steady);
      const CaseFile steady_case = read_case(path);
      from_steady(c, steady_case);
      steady_rail = fs::absolute(steady_case.rail_path).lexically_normal().string();
    }
    s.finish();
  }
  std::map<std::string, Section> tables;
  auto table = [&](const char* t) -> Section& {
    auto k = tables.find(t);
    if (k == tables.end()) k = tables.emplace(t, root.table(t)).first;
    return k->second;
  };
  {
    Section& s = table("case");
    std::string kind;
    s.text("kind", kind);
    if (!kind.empty() && kind != "dynamic")
      throw s.error(*s.get("kind"), "kind", fmt::format("expected \"dynamic\", found \"{}\"", kind));
    choice(s, "layout", kLayout, c.layout);
    s.text("header", c.header);
  }
  {
    Section& s = table("slider");
    if (!steady_rail.empty()) out.rail_file = steady_rail;
    s.text("rail", out.rail_file);
    s.text("modes_file", c.modes_file);
  }
  for (const auto& q : kScalars) {
    if (!is_scalar(q)) continue;
    Section& s = table(q.table);
    if (const toml::node* n = s.get(q.key)) c.*q.member = s.quantity_of(*n, q.key, si_of(q));
  }
  for (const auto& q : kNumbers) {
    Section& s = table(q.table);
    if (const toml::node* n = s.get(q.key)) c.*q.member = s.number_of(*n, q.key);
  }
  {
    Section& s = table("actuator");
    boolean(s, "inline", c.inline_actuator);
    const toml::array* a = s.array("seek_profile");
    if (a) {
      c.seek_times.clear(), c.seek_accelerations.clear();
      for_each_table(s, a, "seek_profile", name, [&](Section& p, const toml::node& n) {
        const toml::node* t = p.get("time");
        const toml::node* v = p.get("acceleration");
        if (!t || !v) throw p.error(n, "time", "each seek point needs a time and an acceleration");
        c.seek_times.push_back(p.quantity_of(*t, "time", unit("s", Kind::Time)));
        c.seek_accelerations.push_back(p.quantity_of(*v, "acceleration", unit("rad/s^2", Kind::AngularAcceleration)));
      });
    }
  }
  {
    Section& s = table("disk");
    if (const toml::array* a = s.array("speed_profile")) {
      c.speed_times.clear(), c.speeds.clear();
      for_each_table(s, a, "speed_profile", name, [&](Section& p, const toml::node& n) {
        const toml::node* t = p.get("time");
        const toml::node* v = p.get("rpm");
        if (!t || !v) throw p.error(n, "time", "each speed point needs a time and an rpm");
        c.speed_times.push_back(p.quantity_of(*t, "time", unit("s", Kind::Time)));
        c.speeds.push_back(p.quantity_of(*v, "rpm", unit("rad/s", Kind::AngularVelocity)));
      });
    }
  }
  {
    Section& s = table("suspension");
    choice(s, "model", kSuspension, c.suspension);
    s.integer("modes", c.modes, 0);
    s.integer("centre_node", c.centre_node, 0);
    s.text("modes_file", c.modes_file);
    s.text("mesh_file", c.mesh_file);
    s.integer("nodes", c.suspension_nodes, 0);
    s.integer("slider_node", c.slider_node, 0);
    s.integer("airflow_lines", c.airflow_lines, 0);
  }
  {
    Section& s = table("solution");
    int slip = slip_index(c.slip);
    s.choice("slip", slip, kSlipWords, true);
    c.slip = slip_of(slip);
    choice(s, "coupling_measure", kMeasure, c.coupling_measure);
    int scheme = c.convection_scheme - 1;
    s.choice("convection", scheme, kScheme, true);
    c.convection_scheme = scheme + 1;
  }
  {
    Section& s = table("grid");
    boolean(s, "adaptive", c.adaptive_grid);
    boolean(s, "symmetric", c.symmetric_grid);
    boolean(s, "old_grid", c.old_grid);
    s.integer("nx", c.nx, 3);
    s.integer("ny", c.ny, 3);
    if (s.get("x_section_ends")) c.x_sections = s.quantities("x_section_ends", "m", false, "");
    if (s.get("x_section_nodes")) c.x_section_nodes = s.integers("x_section_nodes");
    if (s.get("x_ratios")) c.x_ratios = s.numbers("x_ratios");
    if (s.get("y_section_ends")) c.y_sections = s.quantities("y_section_ends", "m", false, "");
    if (s.get("y_section_nodes")) c.y_section_nodes = s.integers("y_section_nodes");
    if (s.get("y_ratios")) c.y_ratios = s.numbers("y_ratios");
    if (c.x_ratios.empty()) c.x_ratios = {1.0};
    if (c.y_ratios.empty()) c.y_ratios = {1.0};
    choice(s, "gradient", kWeight, c.gradient_weight);
  }
  {
    Section& s = table("track_profile");
    boolean(s, "enabled", c.track_profile);
    s.integer("points", c.track_points, 0);
    s.integer("radial_points", c.track_radial_points, 0);
    s.text("file", c.track_file);
  }
  auto wave = [&](Section& s, WaveLine& w, bool disk) {
    shape_of(s, w.shape, disk);
    s.quantity("amplitude", "m", w.amplitude);
    s.integer("profile", w.profile, 0);
    s.quantity("angle", "rad", w.angle);
    s.quantity("wavelength_x", "m", w.wavelength_x);
    s.quantity("wavelength_y", "m", w.wavelength_y);
    s.quantity("pulse_x", "m", w.pulse_x);
    s.quantity("pulse_y", "m", w.pulse_y);
    if (disk) s.quantity("start_radius", "m", w.start_radius), s.quantity("end_radius", "m", w.end_radius);
  };
  auto asperity = [&](Section& s, AsperityLine& a, bool disk) {
    shape_of(s, a.shape, disk);
    s.quantity("height", "m", a.height);
    s.integer("profile", a.profile, 0);
    s.quantity("angle", "rad", a.angle);
    s.quantity("x", "m", a.x);
    s.quantity("y", "m", a.y);
    s.quantity("size_x", "m", a.size_x);
    s.quantity("size_y", "m", a.size_y);
  };
  c.disk_waves = table_array<WaveLine>(root, "disk_waves", name, [&](Section& s, WaveLine& w) { wave(s, w, true); });
  c.zones = table_array<ZoneLine>(root, "zones", name, [&](Section& s, ZoneLine& z) {
    for (auto [k, m] : {std::pair{"r1", &ZoneLine::r1}, {"h1", &ZoneLine::h1}, {"r2", &ZoneLine::r2},
                        {"h2", &ZoneLine::h2}, {"r3", &ZoneLine::r3}, {"h3", &ZoneLine::h3}})
      s.quantity(k, "m", z.*m);
  });
  c.disk_asperities = table_array<AsperityLine>(root, "disk_asperities", name,
                                                [&](Section& s, AsperityLine& a) { asperity(s, a, true); });
  c.slider_waves = table_array<WaveLine>(root, "slider_waves", name, [&](Section& s, WaveLine& w) { wave(s, w, false); });
  c.slider_asperities = table_array<AsperityLine>(root, "slider_asperities", name,
                                                  [&](Section& s, AsperityLine& a) { asperity(s, a, false); });
  {
    Section& s = table("output");
    if (s.get("snapshot_times")) c.snapshot_times = s.quantities("snapshot_times", "s", false, "");
  }
  boolean(table("flutter"), "enabled", c.flutter);
  boolean(table("intermolecular"), "enabled", c.intermolecular);
  {
    Section& s = table("contact");
    s.choice("model", c.contact_model, kContactModel, true);
    if (const toml::array* a = s.array("zones")) {
      c.contact_zones.clear();
      for_each_table(s, a, "zones", name, [&](Section& z, const toml::node&) {
        ContactZoneLine l;
        z.quantity("sigma", "m", l.sigma);
        z.quantity("density", "m^-2", l.density);
        z.quantity("summit_radius", "m", l.summit_radius);
        z.quantity("start_radius", "m", l.start_radius);
        z.quantity("end_radius", "m", l.end_radius);
        z.quantity("glide_height", "m", l.glide_height);
        c.contact_zones.push_back(l);
      });
    }
  }
  {
    // 421.40's Dynamic Load/Unload section (docs/lul.md): SI with units; the n/a fields have no place here
    Section& s = table("load_unload");
    if (s.present()) {
      LoadUnloadSection l;
      int mode = static_cast<int>(l.mode);
      s.choice("mode", mode, kLulModes, true);
      l.mode = static_cast<LulMode>(mode);
      s.quantity("tab_stiffness", "N/m", l.tab_stiffness);
      s.quantity("acceleration", "m/s^2", l.acceleration);
      s.quantity("speed", "m/s", l.speed);
      s.integer("parameters", l.parameters, 4, 4);
      boolean(s, "pressure_output", l.pressure_output);
      if (s.get("pressure_times")) {
        const auto t = s.quantities("pressure_times", "s", false, "");
        if (t.size() != 4)
          throw s.error(*s.get("pressure_times"), "pressure_times",
                        fmt::format("expected the four times p@t1..p@t4, found {}", t.size()));
        std::copy(t.begin(), t.end(), l.pressure_times.begin());
      }
      s.quantity("impact_modulus", "Pa", l.impact_modulus);
      s.quantity("impact_yield", "Pa", l.impact_yield);
      s.quantity("impact_radius", "m", l.impact_radius);
      for_each_table(s, s.array("states"), "states", name, [&](Section& p, const toml::node& n) {
        suspension::ContactStateParams st;
        p.quantity("upper_force", "N", st.upper_force);
        p.quantity("lower_force", "N", st.lower_force);
        const toml::node* k = p.get("stiffness");
        const toml::array* rows = k ? k->as_array() : nullptr;
        const char* what = "expected the 4 x 4 stiffness (tab z, slider z, pitch, roll) as 4 rows of 4 numbers in SI "
                           "(N/m, N/rad, N*m/m, N*m/rad)";
        if (!rows || rows->size() != 4) throw p.error(k ? *k : n, "stiffness", what);
        for (std::size_t i = 0; i < 4; ++i) {
          const toml::array* row = rows->get(i)->as_array();
          if (!row || row->size() != 4) throw p.error(*rows->get(i), "stiffness", what);
          for (std::size_t j = 0; j < 4; ++j)
            st.stiffness(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
                p.number_of(*row->get(j), fmt::format("stiffness[{}][{}]", i + 1, j + 1));
        }
        l.states.push_back(st);
      });
      c.load_unload = l;
    }
  }
  {
    Section& s = table("shock");
    s.choice("mode", c.shock, kShock, true);
    s.text("file", c.shock_file);
  }
  {
    Section& s = table("air");
    if (s.get("pressure") || s.get("mean_free_path") || s.get("viscosity")) c.has_air = true;
  }
  for (auto& [k, s] : tables) s.finish();
  root.finish();
  out.rail_path = resolve_beside(name, out.rail_file);
  // The line of every key (tables, their keys, the elements of arrays of tables as key[i]), for the messages
  // about values that are wrong together (a duration below the step, sections that disagree with their ratios).
  std::map<std::string, int> key_lines;
  for (auto&& [tk, tv] : doc) {
    const std::string t(tk.str());
    key_lines[t] = line_of(tv.source());
    if (const toml::table* tt = tv.as_table()) {
      for (auto&& [k, v] : *tt) {
        key_lines[t + "." + std::string(k.str())] = line_of(v.source());
        if (const toml::array* a = v.as_array())
          for (std::size_t i = 0; i < a->size(); ++i)
            key_lines[fmt::format("{}.{}[{}]", t, k.str(), i + 1)] = line_of(a->get(i)->source());
      }
    } else if (const toml::array* a = tv.as_array()) {
      for (std::size_t i = 0; i < a->size(); ++i) key_lines[fmt::format("{}[{}]", t, i + 1)] = line_of(a->get(i)->source());
    }
  }
  auto key_line = [&](const std::string& def) {
    std::string key = toml_key_of(def);
    for (;;) {  // the key, else its table
      if (auto k = key_lines.find(key); k != key_lines.end()) return k->second;
      const auto dot = key.rfind('.');
      if (dot == std::string::npos) return 0;
      key.resize(dot);
    }
  };
  // sources: by dynamics.def name, as the dynamics.def reader gives them
  std::vector<std::string> defs = {"nx", "ny", "nmodes", "ncg", "num_susp_nodes", "slider_node", "idisc", "nfx",
                                   "nfy", "output times", "seek profile", "speed profile", "icmod", "useshock",
                                   "xnt", "nxt", "dxr", "ynt", "nyt", "dyr"};
  for (const auto& q : kScalars) defs.emplace_back(q.def);
  for (const auto& q : kNumbers) defs.emplace_back(q.def);
  for (const auto& d : defs)
    if (auto k = key_lines.find(toml_key_of(d)); k != key_lines.end()) out.sources[d] = {k->first, k->second};
  try {
    check_dynamic_case(c, name, key_line);
  } catch (const InputError& e) {
    throw InputError(name, e.line(), toml_key_of(e.field()), e.problem());
  }
  return out;
}

DynamicCaseFile read_dynamic_case_toml(const std::string& path) {
  return parse_dynamic_case_toml(path, slurp(path, "dynamic case"));
}

std::string format_dynamic_case_toml(const DynamicCase& c, const std::string& rail_file) {
  if (auto p = c.validate(); !p.empty()) throw ConfigError(fmt::format("dynamic case: {}", p.front()));

  Writer w;
  w.comment("hdisim dynamic case: the content of a dynamics.def (4.21 or CML Air 4.039) with explicit units");
  w.comment("(docs/formats.md \"TOML dynamic cases\"). Frame: x from the leading edge, y from the inner edge; roll +");
  w.comment("when the inner edge spacing is larger; skew + when the air flows from the outer leading edge (IDEMA).");
  std::string current;
  auto open = [&](const char* t) {
    if (current != t) w.table(t), current = t;
  };
  open("case");
  w.line("kind", "\"dynamic\"");
  w.line("layout", Writer::word(c.layout == DynamicsLayout::Dyn421 ? 0 : 1, kLayout), "dynamics.def layout to write");
  w.line("header", toml_string(c.header), "the 4.039 header line (empty for 4.21)");
  auto scalars = [&](const char* t) {
    for (const auto& q : kScalars)
      if (is_scalar(q) && std::string_view(q.table) == t) {
        open(t);
        if (std::string_view(t) == "air" && !c.has_air && std::string_view(q.key) != "altitude") continue;
        std::string note = q.def;  // the human value beside what the exact SI value does not show
        if (q.member == &DynamicCase::disk_speed) note += fmt::format(" ({:.10g} rpm)", c.disk_speed / units::rpm);
        if (q.member == &DynamicCase::skew) note += fmt::format(" ({:.10g} deg)", c.skew / units::deg);
        w.line(q.key, Writer::quantity(c.*q.member, si_of(q), display_of(q), q.key), note);
      }
    for (const auto& q : kNumbers)
      if (std::string_view(q.table) == t) {
        open(t);
        w.line(q.key, Writer::number(c.*q.member, q.key), q.def);
      }
  };
  open("slider");
  w.line("rail", toml_string(rail_file));
  scalars("slider");
  scalars("load");
  scalars("air");
  scalars("time");
  scalars("disk");
  if (!c.speed_times.empty()) {
    std::string s;
    for (std::size_t i = 0; i < c.speed_times.size(); ++i)
      s += fmt::format("{}{{ time = {}, rpm = {} }}", i ? ",\n  " : "\n  ",
                       Writer::quantity(c.speed_times[i], "s", "s", "time"),
                       Writer::quantity(c.speeds[i], unit("rad/s", Kind::AngularVelocity),
                                        unit("rad/s", Kind::AngularVelocity), "rpm"));
    w.line("speed_profile", "[" + s + "\n]", "nvp, tvp vtd");
  }
  open("actuator");
  w.line("inline", Writer::flag(c.inline_actuator ? 1 : 0), "iact");
  scalars("actuator");
  if (!c.seek_times.empty()) {
    std::string s;
    for (std::size_t i = 0; i < c.seek_times.size(); ++i)
      s += fmt::format("{}{{ time = {}, acceleration = {} }}", i ? ",\n  " : "\n  ",
                       Writer::quantity(c.seek_times[i], "s", "s", "time"),
                       Writer::quantity(c.seek_accelerations[i], unit("rad/s^2", Kind::AngularAcceleration),
                                        unit("rad/s^2", Kind::AngularAcceleration), "acceleration"));
    w.line("seek_profile", "[" + s + "\n]", "nap, tac aac");
  }
  open("suspension");
  w.line("model", Writer::word(static_cast<int>(c.suspension), kSuspension), "isusp");
  w.line("modes", std::to_string(c.modes), "nmodes");
  w.line("centre_node", std::to_string(c.centre_node), "ncg");
  w.line("modes_file", toml_string(c.modes_file));
  w.line("mesh_file", toml_string(c.mesh_file));
  w.line("nodes", std::to_string(c.suspension_nodes), "num_susp_nodes");
  w.line("slider_node", std::to_string(c.slider_node), "slider_node");
  w.line("airflow_lines", std::to_string(c.airflow_lines), "nairflow");
  scalars("suspension");
  scalars("initial");
  open("solution");
  w.line("slip", Writer::word(slip_index(c.slip), kSlipWords), "iqpo");
  w.line("coupling_measure", Writer::word(static_cast<int>(c.coupling_measure), kMeasure), "what emax measures");
  w.line("convection", Writer::word(c.convection_scheme - 1, kScheme), "idisc");
  scalars("solution");
  open("grid");
  w.line("adaptive", Writer::flag(c.adaptive_grid), "iadpt");
  w.line("symmetric", Writer::flag(c.symmetric_grid), "isymmetry");
  w.line("old_grid", Writer::flag(c.old_grid), "ioldgrid (x.dat, y.dat)");
  w.line("nx", std::to_string(c.nx));
  w.line("ny", std::to_string(c.ny));
  w.line("x_section_ends", Writer::quantities(c.x_sections, "m", "mm", "x_section_ends"), "xnt xl");
  w.line("x_section_nodes", Writer::integers(c.x_section_nodes), "nxt");
  w.line("x_ratios", Writer::numbers(c.x_ratios, "x_ratios"), "dxr");
  w.line("y_section_ends", Writer::quantities(c.y_sections, "m", "mm", "y_section_ends"), "ynt xl");
  w.line("y_section_nodes", Writer::integers(c.y_section_nodes), "nyt");
  w.line("y_ratios", Writer::numbers(c.y_ratios, "y_ratios"), "dyr");
  w.line("gradient", Writer::word(static_cast<int>(c.gradient_weight), kWeight), "ipmax, decoded");
  scalars("grid");
  open("track_profile");
  w.line("enabled", Writer::flag(c.track_profile), "ims");
  w.line("points", std::to_string(c.track_points), "nfx");
  w.line("radial_points", std::to_string(c.track_radial_points), "nfy");
  w.line("file", toml_string(c.track_file));
  scalars("track_profile");
  open("flutter");
  w.line("enabled", Writer::flag(c.flutter), "iflut");
  scalars("flutter");
  open("intermolecular");
  w.line("enabled", Writer::flag(c.intermolecular), "imfmode");
  scalars("intermolecular");
  open("contact");
  w.line("model", Writer::word(c.contact_model, kContactModel), "icmod");
  scalars("contact");
  open("shock");
  w.line("mode", Writer::word(c.shock, kShock), "useshock");
  w.line("file", toml_string(c.shock_file));
  scalars("shock");
  open("output");
  w.line("snapshot_times", Writer::quantities(c.snapshot_times, "s", "s", "snapshot_times"), "disktop1..3.dat");
  auto len = [](double v, const char* k) { return Writer::quantity(v, "m", "m", k); };
  for (const auto& z : c.contact_zones) {
    w.out += "\n[[contact.zones]]\n";
    w.line("sigma", len(z.sigma, "sigma"), "sikm");
    w.line("density", Writer::quantity(z.density, "m^-2", "m^-2", "density"), "ceta");
    w.line("summit_radius", len(z.summit_radius, "summit_radius"), "rasper");
    w.line("start_radius", len(z.start_radius, "start_radius"), "rcts");
    w.line("end_radius", len(z.end_radius, "end_radius"), "rcte");
    w.line("glide_height", len(z.glide_height, "glide_height"), "glidh");
  }
  if (c.load_unload) {
    const auto& l = *c.load_unload;
    open("load_unload");
    w.line("mode", Writer::word(static_cast<int>(l.mode), kLulModes), "L/UL (421.40)");
    w.line("tab_stiffness", Writer::quantity(l.tab_stiffness, "N/m", "N/m", "tab_stiffness"), "kz1");
    w.line("acceleration", Writer::quantity(l.acceleration, "m/s^2", "m/s^2", "acceleration"), "AccL/UL");
    w.line("speed", Writer::quantity(l.speed, "m/s", "mm/s", "speed"), "v");
    w.line("parameters", std::to_string(l.parameters), "N_Par");
    w.line("pressure_output", Writer::flag(l.pressure_output ? 1 : 0), "OutPr5");
    w.line("pressure_times",
           Writer::quantities(std::vector<double>(l.pressure_times.begin(), l.pressure_times.end()), "s", "s",
                              "pressure_times"),
           "p@t1..p@t4");
    w.line("impact_modulus", Writer::quantity(l.impact_modulus, "Pa", "Pa", "impact_modulus"), "I_ey");
    w.line("impact_yield", Writer::quantity(l.impact_yield, "Pa", "Pa", "impact_yield"), "I_ydst");
    w.line("impact_radius", Writer::quantity(l.impact_radius, "m", "m", "impact_radius"), "I_rad");
    for (std::size_t i = 0; i < l.states.size(); ++i) {
      const auto& st = l.states[i];
      w.out += "\n[[load_unload.states]]\n";
      w.line("upper_force", Writer::quantity(st.upper_force, "N", "N", "upper_force"), fmt::format("f{}1", i + 2));
      w.line("lower_force", Writer::quantity(st.lower_force, "N", "N", "lower_force"), fmt::format("f{}2", i + 2));
      std::string m = "[";
      for (int r = 0; r < 4; ++r) {
        std::vector<double> row;
        for (int q = 0; q < 4; ++q) row.push_back(st.stiffness(r, q));
        m += (r ? ",\n  " : "\n  ") + Writer::numbers(row, "stiffness");
      }
      w.line("stiffness", m + "\n]", fmt::format("State_{}: tab z, slider z, pitch, roll; SI", i + 2));
    }
  }
  auto waves = [&](const std::vector<WaveLine>& v, const char* t, bool disk) {
    for (const auto& x : v) {
      w.out += fmt::format("\n[[{}]]\n", t);
      w.line("shape", Writer::word(static_cast<int>(x.shape), kShapes));
      w.line("amplitude", len(x.amplitude, "amplitude"));
      w.line("profile", std::to_string(x.profile), "w#.dat for shape \"profile\"");
      w.line("angle", Writer::quantity(x.angle, "rad", "rad", "angle"));
      w.line("wavelength_x", len(x.wavelength_x, "wavelength_x"));
      w.line("wavelength_y", len(x.wavelength_y, "wavelength_y"));
      w.line("pulse_x", len(x.pulse_x, "pulse_x"));
      w.line("pulse_y", len(x.pulse_y, "pulse_y"));
      if (disk) w.line("start_radius", len(x.start_radius, "start_radius")), w.line("end_radius", len(x.end_radius, "end_radius"));
    }
  };
  auto asperities = [&](const std::vector<AsperityLine>& v, const char* t) {
    for (const auto& x : v) {
      w.out += fmt::format("\n[[{}]]\n", t);
      w.line("shape", Writer::word(static_cast<int>(x.shape), kShapes));
      w.line("height", len(x.height, "height"));
      w.line("profile", std::to_string(x.profile), "a#.dat for shape \"profile\"");
      w.line("angle", Writer::quantity(x.angle, "rad", "rad", "angle"));
      w.line("x", len(x.x, "x"));
      w.line("y", len(x.y, "y"));
      w.line("size_x", len(x.size_x, "size_x"));
      w.line("size_y", len(x.size_y, "size_y"));
    }
  };
  waves(c.disk_waves, "disk_waves", true);
  for (const auto& z : c.zones) {
    w.out += "\n[[zones]]\n";
    for (auto [k, m] : {std::pair{"r1", &ZoneLine::r1}, {"h1", &ZoneLine::h1}, {"r2", &ZoneLine::r2},
                        {"h2", &ZoneLine::h2}, {"r3", &ZoneLine::r3}, {"h3", &ZoneLine::h3}})
      w.line(k, len(z.*m, k));
  }
  asperities(c.disk_asperities, "disk_asperities");
  waves(c.slider_waves, "slider_waves", false);
  asperities(c.slider_asperities, "slider_asperities");
  return w.out;
}

void write_dynamic_case_toml(const std::string& path, const DynamicCase& c, const std::string& rail_file) {
  const std::string text = format_dynamic_case_toml(c, rail_file);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, 0, "", "cannot open the file for writing");
  out << text;
  if (!out) throw InputError(path, 0, "", "write failed");
}

DynamicCaseFile read_dynamic_case(const std::string& path, const DynamicsReadOptions& options) {
  const std::string text = core::read_text_file(path, "dynamic case");
  if (!looks_like_dynamic_toml(text) && looks_like_dynamics_file(text)) return parse_dynamics_file(path, text, options);
  return parse_dynamic_case_toml(path, text);
}

}  // namespace hdi::simulation
