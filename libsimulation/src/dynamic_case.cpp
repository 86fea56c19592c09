#include "hdi/simulation/model_choices.hpp"
#include "hdi/simulation/dynamic_case.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>

#include "hdi/core/error.hpp"
#include "hdi/core/grid_io.hpp"
#include "hdi/core/text_reader.hpp"
#include "hdi/core/units.hpp"
#include "hdi/disk/profile_files.hpp"
#include "hdi/simulation/dynamics_file.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;

const char* to_string(LulMode m) {
  switch (m) {
    case LulMode::Settle: return "settle";
    case LulMode::Load: return "load";
    case LulMode::Unload: break;
  }
  return "unload";
}

const char* to_string(DynamicsLayout layout) {
  return layout == DynamicsLayout::Dyn421 ? "4.21" : "4.039";
}

namespace {
struct Problem {
  std::string field, message;
};

// Every problem of a case as (field, message); the field is the dynamics.def name the readers note lines under.
std::vector<Problem> problems_of(const DynamicCase& c) {
  std::vector<Problem> out;
  auto need = [&](bool ok, const std::string& field, const std::string& expected, double found) {
    if (!ok) out.push_back({field, fmt::format("expected {}, found {:g}", expected, found)});
  };
  auto fin = [](double v) { return std::isfinite(v); };
  // Bounds far beyond any drive: a unit slip or a misplaced value, not a design.
  need(fin(c.length) && c.length >= 1e-5 && c.length <= 0.1, "xl", "a slider length in [10 um, 10 cm]", c.length);
  need(fin(c.width) && c.width >= 1e-5 && c.width <= 0.1, "yl", "a slider width in [10 um, 10 cm]", c.width);
  need(fin(c.cg_x) && c.cg_x >= 0 && c.cg_x <= c.length, "xg", "a gravity centre on the slider (0 <= x <= xl)",
       c.cg_x);
  need(fin(c.cg_y) && c.cg_y >= 0 && c.cg_y <= c.width, "yg", "a gravity centre on the slider (|yg| <= yl/2)",
       c.cg_y);
  need(fin(c.cg_depth) && c.cg_depth >= 0 && c.cg_depth <= 0.1, "zg", "a gravity centre depth in [0, 10 cm]",
       c.cg_depth);
  need(fin(c.altitude) && c.altitude >= -500 && c.altitude <= 11000, "halt", "an altitude in [-500, 11000] m",
       c.altitude);
  need(fin(c.load) && c.load >= 0 && c.load <= ModelChoices::reference_gravity, "f0", "a load in [0, 1] kg", c.load);
  need(fin(c.load_x) && std::abs(c.load_x - c.length / 2) <= c.length, "xf0",
       "a load point within a slider length of the centre", c.load_x);
  need(fin(c.load_y) && std::abs(c.load_y - c.width / 2) <= c.length, "yf0",
       "a load point within a slider length of the centre", c.load_y);
  need(fin(c.mass) && c.mass > 0 && c.mass <= 1, "amz", "a slider mass in (0, 1] kg", c.mass);
  need(fin(c.pitch_inertia) && c.pitch_inertia > 0 && c.pitch_inertia <= 1, "aip",
       "a pitch moment of inertia in (0, 1] kg m^2", c.pitch_inertia);
  need(fin(c.roll_inertia) && c.roll_inertia > 0 && c.roll_inertia <= 1, "air",
       "a roll moment of inertia in (0, 1] kg m^2", c.roll_inertia);
  need(fin(c.yaw_inertia) && c.yaw_inertia >= 0 && c.yaw_inertia <= 1, "yaw_inertia",
       "a yaw moment of inertia in [0, 1] kg m^2", c.yaw_inertia);
  need(fin(c.disk_speed) && c.disk_speed >= 0 && c.disk_speed <= 1e6 * units::rpm, "rpm",
       "a disk speed in [0, 1e6] rpm", c.disk_speed / units::rpm);
  need(fin(c.time_step) && c.time_step > 0 && c.time_step <= 1, "dt", "a time step in (0, 1] s", c.time_step);
  need(fin(c.end_time) && c.end_time >= c.time_step && c.end_time <= 1e4, "tf",
       "a duration of at least one time step (and at most 1e4 s)", c.end_time);
  if (fin(c.time_step) && c.time_step > 0 && fin(c.end_time))
    need(c.end_time / c.time_step <= 1e10, "tf", "at most 1e10 time steps", c.end_time / c.time_step);
  need(fin(c.radius) && c.radius >= 1e-4 && c.radius <= 1e6, "ra", "a radius in [0.1 mm, 1000 km]", c.radius);
  need(fin(c.inner_radius) && c.inner_radius >= 0, "rif", "a flyable inner radius >= 0", c.inner_radius);
  need(fin(c.outer_radius) && c.outer_radius >= c.inner_radius, "rof", "a flyable outer radius >= rif",
       c.outer_radius);
  if (c.inline_actuator) {
    need(fin(c.arm_length) && c.arm_length > 0 && c.arm_length <= 10, "xact", "an arm length in (0, 10] m",
         c.arm_length);
    need(c.radius >= c.inner_radius && c.radius <= c.outer_radius, "ra",
         fmt::format("a start inside the flyable band [{:g}, {:g}] m", c.inner_radius, c.outer_radius), c.radius);
  }
  need(fin(c.arm_angle) && std::abs(c.arm_angle) < std::numbers::pi, "dact", "an arm angle below pi in size",
       c.arm_angle);
  need(fin(c.arm_velocity), "vact", "a finite arm velocity", c.arm_velocity);
  need(fin(c.skew) && std::abs(c.skew) < 90 * units::deg, "ske", "a skew in (-90, 90) deg", c.skew / units::deg);
  for (auto [v, n] : {std::pair{c.vertical_stiffness, "skz"}, {c.pitch_stiffness, "skp"}, {c.roll_stiffness, "skr"},
                      {c.vertical_damping, "scz"}, {c.pitch_damping, "scp"}, {c.roll_damping, "scr"}})
    need(fin(v) && v >= 0, n, "a suspension stiffness or damping >= 0", v);
  if (c.suspension == SuspensionModel::Modal) {
    need(c.modes >= 1, "nmodes", "at least one mode for the modal suspension (isusp = 1)", c.modes);
    need(c.centre_node >= 1, "ncg", "the slider centre node of fmesh.inp (>= 1)", c.centre_node);
    need(fin(c.rayleigh_alpha) && c.rayleigh_alpha >= 0, "alfa", "a Rayleigh alpha >= 0 [1/s]", c.rayleigh_alpha);
    need(fin(c.rayleigh_beta) && c.rayleigh_beta >= 0, "beta", "a Rayleigh beta >= 0 [s]", c.rayleigh_beta);
  }
  if (c.suspension == SuspensionModel::FiniteElement) {
    need(c.suspension_nodes >= 1, "num_susp_nodes", "at least one suspension node (isusp = 2)", c.suspension_nodes);
    need(c.slider_node >= 1 && c.slider_node <= c.suspension_nodes, "slider_node",
         fmt::format("a node in [1, {}]", c.suspension_nodes), c.slider_node);
    for (auto [v, n] : {std::pair{c.damping_a, "damping_a"}, {c.damping_b, "damping_b"}})
      need(fin(v) && v >= 0 && v < 100, n, "a damping percentage in [0, 100)", v);
    for (auto [v, n] : {std::pair{c.frequency_a, "frequency_a"}, {c.frequency_b, "frequency_b"}})
      need(fin(v) && v > 0, n, "a frequency > 0 Hz", v);
    need(c.frequency_a != c.frequency_b, "frequency_b", "two different Rayleigh frequencies", c.frequency_b);
  }
  for (auto [v, n] : {std::pair{c.static_pitch, "psa"}, {c.static_roll, "rsa"}})
    need(fin(v) && std::abs(v) < 0.1, n, "a static angle below 0.1 rad in size", v);
  need(fin(c.hm) && std::abs(c.hm) < 1e-3, "hm", "an initial spacing below 1 mm in size", c.hm);
  need(fin(c.pitch) && std::abs(c.pitch) < 0.1, "hp", "an initial pitch below 0.1 rad in size", c.pitch);
  need(fin(c.roll) && std::abs(c.roll) < 0.1, "hr", "an initial roll below 0.1 rad in size", c.roll);
  for (auto [v, n] : {std::pair{c.vz, "vz"}, {c.pitch_rate, "vp"}, {c.roll_rate, "vr"}})
    need(fin(v) && std::abs(v) <= 1e3, n, "an initial velocity within 1e3 (m/s or rad/s)", v);
  for (auto [v, n] : {std::pair{c.x0, "init_disp_x"}, {c.y0, "init_disp_y"}})
    need(fin(v) && std::abs(v) <= 0.1, n, "an initial displacement within 0.1 m", v);
  need(fin(c.yaw0) && std::abs(c.yaw0) < 0.5, "init_disp_yaw", "an initial yaw below 0.5 rad in size", c.yaw0);
  for (auto [v, n] : {std::pair{c.vx0, "init_vel_x"}, {c.vy0, "init_vel_y"}, {c.yaw_rate0, "init_vel_yaw"}})
    need(fin(v) && std::abs(v) <= 1e3, n, "an initial velocity within 1e3", v);
  need(fin(c.reynolds_tolerance) && c.reynolds_tolerance > 0 && c.reynolds_tolerance < 1, "akmax",
       "a Reynolds tolerance in (0, 1)", c.reynolds_tolerance);
  need(fin(c.coupling_tolerance) && c.coupling_tolerance > 0 && c.coupling_tolerance <= 1, "emax",
       "a coupling tolerance in (0, 1]", c.coupling_tolerance);
  need(c.convection_scheme >= 1 && c.convection_scheme <= 4, "idisc", "a scheme code 1-4", c.convection_scheme);
  need(c.nx >= 3 && c.nx <= 100000, "nx", "a grid size in [3, 100000]", c.nx);
  need(c.ny >= 3 && c.ny <= 100000, "ny", "a grid size in [3, 100000]", c.ny);
  auto sections = [&](const std::vector<double>& at, const std::vector<long>& nodes, const std::vector<double>& ratio,
                      double extent, int n, const char* axis) {
    const std::string t = fmt::format("{}nt", axis), k = fmt::format("{}nt", axis == std::string("x") ? "nx" : "ny"),
                      dr = fmt::format("d{}r", axis);
    need(!ratio.empty(), dr, "at least one grid section", static_cast<double>(ratio.size()));
    need(at.size() + 1 == ratio.size(), t, fmt::format("{} section ends (one fewer than the ratios)", ratio.size() - 1),
         static_cast<double>(at.size()));
    need(nodes.size() == at.size(), k, fmt::format("{} section end nodes", at.size()),
         static_cast<double>(nodes.size()));
    for (std::size_t i = 0; i < at.size(); ++i)
      need(fin(at[i]) && at[i] > (i ? at[i - 1] : 0.0) && at[i] < extent, t,
           "section ends increasing inside the slider", at[i]);
    for (std::size_t i = 0; i < nodes.size(); ++i)
      need(nodes[i] > (i ? nodes[i - 1] : 1) && nodes[i] < n, k,
           fmt::format("section end nodes increasing inside (1, {})", n), static_cast<double>(nodes[i]));
    for (double v : ratio) need(fin(v) && v > 0 && v <= 1e3, dr, "grid ratios in (0, 1e3]", v);
  };
  sections(c.x_sections, c.x_section_nodes, c.x_ratios, c.length, c.nx, "x");
  sections(c.y_sections, c.y_section_nodes, c.y_ratios, c.length, c.ny, "y");
  if (c.adaptive_grid) {
    need(fin(c.difmax) && c.difmax >= 1 && c.difmax <= 1e6, "difmax", "a density ratio in [1, 1e6]", c.difmax);
    need(fin(c.decay) && c.decay >= 0 && c.decay <= 1e6, "decay", "a decay in [0, 1e6]", c.decay);
  }
  need(c.track_points >= 0, "nfx", "a point count >= 0", c.track_points);
  need(c.track_radial_points == 0 || c.track_radial_points >= 2, "nfy", "0 (a 1-D profile) or at least 2",
       c.track_radial_points);
  if (c.track_profile && c.track_radial_points > 0)
    need(c.track_points >= 2, "nfx", "at least 2 track points for a 2-D profile", c.track_points);
  need(fin(c.track_offset), "dinit", "a finite initial track location", c.track_offset);
  auto wave = [&](const WaveLine& w, const std::string& f, bool on_disk) {
    need(fin(w.amplitude) && std::abs(w.amplitude) <= 1e-3, f, "an amplitude within 1 mm", w.amplitude);
    need(fin(w.angle), f, "a finite angle", w.angle);
    for (double v : {w.wavelength_x, w.wavelength_y, w.pulse_x, w.pulse_y})
      need(fin(v) && v >= 0 && v <= 10, f, "wavelengths and pulse widths in [0, 10] m (0: infinite)", v);
    need(w.shape != disk::FeatureShape::Profile || (on_disk && w.profile >= 1), f,
         "a profile file number >= 1 for type 4 (disk waves only)", w.profile);
    if (on_disk)
      need(fin(w.start_radius) && fin(w.end_radius) && w.start_radius >= 0 && w.end_radius > w.start_radius, f,
           "a radius band wrs < wre", w.end_radius);
  };
  auto asperity = [&](const AsperityLine& a, const std::string& f, bool on_disk) {
    need(fin(a.height) && std::abs(a.height) <= 1e-3, f, "a height within 1 mm", a.height);
    for (double v : {a.angle, a.x, a.y}) need(fin(v) && std::abs(v) <= 10, f, "a finite angle and position", v);
    for (double v : {a.size_x, a.size_y}) need(fin(v) && v >= 0 && v <= 10, f, "sizes in [0, 10] m (0: infinite)", v);
    need(a.shape != disk::FeatureShape::Profile || (on_disk && a.profile >= 1), f,
         "a profile file number >= 1 for type 4 (disk asperities only)", a.profile);
  };
  for (std::size_t i = 0; i < c.disk_waves.size(); ++i) wave(c.disk_waves[i], fmt::format("disk wave {}", i + 1), true);
  for (std::size_t i = 0; i < c.zones.size(); ++i) {
    const auto& z = c.zones[i];
    const std::string f = fmt::format("zone {}", i + 1);
    need(fin(z.r1) && fin(z.r2) && fin(z.r3) && z.r1 >= 0 && z.r1 < z.r2 && z.r2 < z.r3, f,
         "radii zr1 < zr2 < zr3", z.r2);
    for (double h : {z.h1, z.h2, z.h3}) need(fin(h) && std::abs(h) <= 1e-3, f, "heights within 1 mm", h);
  }
  for (std::size_t i = 0; i < c.disk_asperities.size(); ++i)
    asperity(c.disk_asperities[i], fmt::format("disk asperity {}", i + 1), true);
  need(c.snapshot_times.empty() || c.snapshot_times.size() == 3, "output times", "three output times",
       static_cast<double>(c.snapshot_times.size()));
  for (double t : c.snapshot_times) need(fin(t) && t >= 0, "output times", "output times >= 0 s", t);
  for (std::size_t i = 0; i < c.slider_waves.size(); ++i)
    wave(c.slider_waves[i], fmt::format("slider wave {}", i + 1), false);
  for (std::size_t i = 0; i < c.slider_asperities.size(); ++i)
    asperity(c.slider_asperities[i], fmt::format("slider asperity {}", i + 1), false);
  auto profile = [&](const std::vector<double>& t, const std::vector<double>& v, const char* field, bool positive) {
    need(t.size() == v.size(), field, fmt::format("{} values, one per time", t.size()), static_cast<double>(v.size()));
    for (std::size_t i = 0; i < t.size(); ++i) {
      need(fin(t[i]) && t[i] >= 0 && (i == 0 || t[i] > t[i - 1]), field, "times >= 0 s, increasing strictly", t[i]);
      if (i < v.size()) need(fin(v[i]) && (!positive || v[i] >= 0), field, positive ? "speeds >= 0" : "finite values", v[i]);
    }
  };
  profile(c.seek_times, c.seek_accelerations, "seek profile", false);
  profile(c.speed_times, c.speeds, "speed profile", true);
  if (c.flutter) {
    need(fin(c.flutter_start) && c.flutter_start >= 0, "iflut", "a flutter start time >= 0", c.flutter_start);
    need(fin(c.flutter_end) && c.flutter_end >= c.flutter_start, "iflut", "a flutter end time >= its start",
         c.flutter_end);
    need(fin(c.flutter_frequency) && c.flutter_frequency >= 0, "iflut", "a flutter frequency >= 0 Hz",
         c.flutter_frequency);
    need(fin(c.flutter_amplitude) && std::abs(c.flutter_amplitude) <= 1e-3, "iflut", "an amplitude within 1 mm",
         c.flutter_amplitude);
  }
  for (auto [v, n] : {std::pair{c.hamaker_a, "ConstantA"}, {c.hamaker_b, "ConstantB"}, {c.electric_potential, "elecpot"}})
    need(fin(v), n, "a finite value", v);
  need(c.contact_model >= 0 && c.contact_model <= 2, "icmod", "0, 1 (GW) or 2 (elastic-plastic)", c.contact_model);
  if (c.contact_model > 0 && !c.contact_zones.empty()) {
    need(fin(c.elastic_modulus) && c.elastic_modulus > 0, "ey", "a composite modulus > 0 Pa", c.elastic_modulus);
    need(fin(c.yield_strength) && c.yield_strength > 0, "ydst", "a yield strength > 0 Pa", c.yield_strength);
    need(fin(c.poisson_ratio) && c.poisson_ratio > -1 && c.poisson_ratio < 0.5, "pratio",
         "a Poisson ratio in (-1, 0.5)", c.poisson_ratio);
    need(fin(c.friction) && c.friction >= 0, "frcoe", "a friction coefficient >= 0", c.friction);
  }
  for (std::size_t i = 0; i < c.contact_zones.size(); ++i) {
    const auto& z = c.contact_zones[i];
    const std::string f = fmt::format("contact zone {}", i + 1);
    need(fin(z.sigma) && z.sigma > 0 && z.sigma <= 1e-3, f, "a summit height deviation sikm in (0, 1 mm]", z.sigma);
    need(fin(z.density) && z.density > 0, f, "a summit density ceta > 0", z.density);
    need(fin(z.summit_radius) && z.summit_radius > 0, f, "a summit radius rasper > 0", z.summit_radius);
    need(fin(z.start_radius) && fin(z.end_radius) && z.start_radius >= 0 && z.end_radius > z.start_radius, f,
         "a zone rcts < rcte", z.end_radius);
    need(fin(z.glide_height) && z.glide_height >= 0, f, "a glide height >= 0 (0: no gating)", z.glide_height);
  }
  need(c.shock >= 0 && c.shock <= 2, "useshock", "0, 1 (half sine) or 2 (user file)", c.shock);
  for (auto [v, n] : {std::pair{c.shock_force, "normal"}, {c.shock_pitch_moment, "pitch"}, {c.shock_roll_moment, "roll"}})
    need(fin(v), n, "a finite shock amplitude", v);
  if (c.shock == 1)
    need(fin(c.shock_start) && fin(c.shock_end) && c.shock_start >= 0 && c.shock_end > c.shock_start, "tend",
         "a half-sine shock with 0 <= tstart < tend", c.shock_end);
  if (c.has_air) {
    need(fin(c.p0) && c.p0 > 0 && c.p0 <= 1e8, "p0", "an ambient pressure in (0, 1e8] Pa", c.p0);
    need(fin(c.mean_free_path) && c.mean_free_path > 0 && c.mean_free_path <= 1e-3, "al",
         "a mean free path in (0, 1 mm]", c.mean_free_path);
    need(fin(c.viscosity) && c.viscosity > 0 && c.viscosity <= 1, "vis", "a viscosity in (0, 1] Pa s", c.viscosity);
  }
  if (c.load_unload) {
    const auto& l = *c.load_unload;
    need(fin(l.tab_stiffness) && l.tab_stiffness >= 0, "kz1", "a stiffness >= 0 N/m", l.tab_stiffness);
    need(fin(l.acceleration) && l.acceleration >= 0, "AccL/UL", "an acceleration >= 0 m/s^2", l.acceleration);
    // (10 m/s is a hundred times the manual's 100 mm/s: a unit slip, not a drive)
    need(fin(l.speed) && (l.mode == LulMode::Settle ? l.speed >= 0 : l.speed > 0) && l.speed <= 10, "v",
         l.mode == LulMode::Settle ? "a speed in [0, 10] m/s" : "an L/UL speed in (0, 10] m/s", l.speed);
    need(l.parameters == 4, "N_Par", "4 (the manual fixes it)", l.parameters);
    const int nsta = static_cast<int>(l.states.size()) + 1;
    need(nsta >= 2 && nsta <= 5, "N_Sta", "2 <= N_Sta <= 5", nsta);
    for (std::size_t i = 0; i < 4; ++i)
      need(fin(l.pressure_times[i]) && l.pressure_times[i] >= 0, fmt::format("p@t{}", i + 1), "a time >= 0",
           l.pressure_times[i] * 1e3);
    need(fin(l.impact_modulus) && l.impact_modulus >= 0, "I_ey", "a modulus >= 0 Pa", l.impact_modulus);
    need(fin(l.impact_yield) && l.impact_yield >= 0, "I_ydst", "a yield strength >= 0 Pa", l.impact_yield);
    need(fin(l.impact_radius) && l.impact_radius >= 0 && l.impact_radius <= 1e-2, "I_rad",
         "a radius in [0, 1 cm]", l.impact_radius);
    constexpr double g = ModelChoices::reference_gravity * 1e-3;  // the file's gram
    for (std::size_t i = 0; i < l.states.size(); ++i) {
      const auto& st = l.states[i];
      const std::size_t k = i + 2;
      const std::string tag = fmt::format("State_{}", k);
      need(fin(st.upper_force) && fin(st.lower_force) && st.lower_force < st.upper_force,
           fmt::format("{} f{}2", tag, k), fmt::format("f{}2 below f{}1 = {:g} g", k, k, st.upper_force / g),
           st.lower_force / g);
      if (i > 0) {
        const double a = l.states[i - 1].lower_force, b = st.upper_force;
        need(std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)), fmt::format("{} f{}1", tag, k),
             fmt::format("f{}1 equal to f{}2 = {:g} g of the previous state (the states are contiguous)", k, k - 1,
                         a / g),
             b / g);
      }
      const auto& K = st.stiffness;
      const double scale = K.cwiseAbs().maxCoeff();
      const bool symmetric = K.allFinite() && (K - K.transpose()).cwiseAbs().maxCoeff() <= 1e-3 * scale;
      need(symmetric, tag + " stiffness", "a finite symmetric matrix (largest asymmetry / entry)",
           K.allFinite() && scale > 0 ? (K - K.transpose()).cwiseAbs().maxCoeff() / scale : K(0, 0));
      if (symmetric)
        need(K(0, 0) > 0 && Eigen::LDLT<Eigen::Matrix3d>(K.bottomRightCorner<3, 3>()).isPositive() &&
                 Eigen::LDLT<Eigen::Matrix3d>(K.bottomRightCorner<3, 3>()).info() == Eigen::Success,
             tag + " stiffness", "K(1,1) > 0 and a positive definite slider block (rows 2-4)", K(0, 0));
    }
  }
  return out;
}
}  // namespace

std::vector<std::string> DynamicCase::validate() const {
  std::vector<std::string> out;
  for (const auto& p : problems_of(*this)) out.push_back(p.field + ": " + p.message);
  return out;
}

void check_dynamic_case(const DynamicCase& c, const std::string& path,
                        const std::function<int(const std::string&)>& line_of) {
  const auto p = problems_of(c);
  if (p.empty()) return;
  throw InputError(path, line_of ? line_of(p.front().field) : 0, p.front().field, p.front().message);
}

// -------------------- auxiliary files
namespace {
std::string beside(const DynamicCaseFile& c, const std::string& file) {
  if (fs::path(file).is_absolute() || c.folder.empty()) return file;
  return (fs::path(c.folder) / file).string();
}
// shock_data.dat (CML Air 8.01 manual 3.2.3.6.6): no header, four columns per line: time [s], normal force [N],
// pitch torque [N m], roll torque [N m]; times increasing.
void read_shock_file(const std::string& path, DynamicData& d, double roll_sign) {
  auto r = core::TextReader::from_file(path);
  while (!r.at_end()) {
    auto v = r.read_reals({"time", "normal force", "pitch torque", "roll torque"});
    if (!d.shock_times.empty() && !(v[0] > d.shock_times.back()))
      throw r.error("time", fmt::format("expected times increasing strictly, found {:g} after {:g}", v[0],
                                        d.shock_times.back()));
    d.shock_times.push_back(v[0]), d.shock_forces.push_back(v[1]), d.shock_pitch_moments.push_back(v[2]);
    d.shock_roll_moments.push_back(roll_sign * v[3]);
  }
  if (d.shock_times.size() < 2) throw InputError(path, r.line_number(), "time", "expected at least 2 shock points");
}
}  // namespace

DynamicData load_dynamic_data(const DynamicCaseFile& cf) {
  const DynamicCase& c = cf.dyn;
  DynamicData d;
  auto wrap = [&](const std::string& path, auto&& f) {
    try {
      f();
    } catch (const InputError&) {
      throw;
    } catch (const ConfigError& e) {
      throw InputError(path, 0, "", e.what());
    }
  };
  if (c.track_profile) {
    const std::string path = beside(cf, c.track_file);
    wrap(path, [&] {
      d.track_profile = c.track_radial_points > 0
                            ? disk::read_track_profile_2d(path, c.track_points, c.track_radial_points, units::nm)
                            : disk::read_track_profile(path, c.track_points);
    });
  }
  for (const auto& w : c.disk_waves)
    if (w.shape == disk::FeatureShape::Profile && !d.wave_profiles.count(w.profile)) {
      const std::string path = disk::profile_file_path(cf.folder, 'w', w.profile);
      wrap(path, [&] { d.wave_profiles[w.profile] = disk::read_radial_profile(path); });
    }
  for (const auto& a : c.disk_asperities)
    if (a.shape == disk::FeatureShape::Profile && !d.asperity_profiles.count(a.profile)) {
      const std::string path = disk::profile_file_path(cf.folder, 'a', a.profile);
      wrap(path, [&] { d.asperity_profiles[a.profile] = disk::read_radial_profile(path); });
    }
  if (c.suspension == SuspensionModel::Modal) {
    const std::string mesh = beside(cf, c.mesh_file), modes = beside(cf, c.modes_file);
    wrap(modes, [&] { d.modes = suspension::read_abaqus_modes(mesh, modes, c.centre_node, 0, c.modes); });
  }
  if (c.old_grid) {
    const std::string x = beside(cf, "x.dat"), y = beside(cf, "y.dat");
    wrap(x, [&] { d.x_grid = core::read_grid_file(x, c.length); });
    wrap(y, [&] { d.y_grid = core::read_grid_file(y, c.length); });
  }
  if (c.shock == 2) {
    const std::string path = beside(cf, c.shock_file);
    wrap(path, [&] { read_shock_file(path, d, 1.0); });
  }
  return d;
}

disk::DiskSurfaceParams disk_surface_params(const DynamicCase& c, const DynamicData& data) {
  disk::DiskSurfaceParams p;
  p.reference_radius = c.radius;
  auto profile = [](const std::map<int, disk::RadialProfile>& m, int n, const char* what) {
    auto k = m.find(n);
    if (k == m.end()) throw ConfigError(fmt::format("{}{}.dat was not loaded (load_dynamic_data)", what, n));
    return k->second;
  };
  for (const auto& w : c.disk_waves) {
    disk::WavinessParams q;
    q.shape = w.shape, q.amplitude = w.amplitude, q.angle = w.angle, q.wavelength_x = w.wavelength_x;
    q.wavelength_y = w.wavelength_y, q.pulse_x = w.pulse_x, q.pulse_y = w.pulse_y;
    q.start_radius = w.start_radius, q.end_radius = w.end_radius;
    if (w.shape == disk::FeatureShape::Profile) q.profile = profile(data.wave_profiles, w.profile, "w");
    p.waves.push_back(q);
  }
  for (const auto& z : c.zones) p.zones.push_back({z.r1, z.h1, z.r2, z.h2, z.r3, z.h3});
  for (const auto& a : c.disk_asperities) {
    disk::AsperityParams q;
    q.shape = a.shape, q.height = a.height, q.angle = a.angle, q.x = a.x, q.y = a.y;
    q.size_x = a.size_x, q.size_y = a.size_y;
    if (a.shape == disk::FeatureShape::Profile) q.profile = profile(data.asperity_profiles, a.profile, "a");
    p.asperities.push_back(q);
  }
  p.track_profile = data.track_profile;
  p.track_profile_offset = c.track_offset;
  p.flutter = {c.flutter, c.flutter_start, c.flutter_end, c.flutter_frequency, c.flutter_amplitude};
  p.snapshot_times = c.snapshot_times;
  return p;
}

disk::ActuatorParams actuator_params(const DynamicCase& c) {
  disk::ActuatorParams p;
  p.inline_actuator = c.inline_actuator, p.arm_length = c.arm_length, p.initial_angle = c.arm_angle;
  p.initial_velocity = c.arm_velocity, p.reference_radius = c.radius;
  p.reference_skew = -c.skew;  // libdisk: + = air from the inner to the outer rail (docs/disk.md)
  p.inner_radius = c.inner_radius, p.outer_radius = c.outer_radius;
  p.seek_times = c.seek_times, p.seek_accelerations = c.seek_accelerations;
  return p;
}

disk::DiskSpeedParams disk_speed_params(const DynamicCase& c) {
  disk::DiskSpeedParams p;
  p.speed = c.disk_speed, p.times = c.speed_times, p.speeds = c.speeds;
  return p;
}

suspension::SpringDamperParams spring_damper_params(const DynamicCase& c) {
  suspension::SpringDamperParams p;
  p.mass = c.mass, p.pitch_inertia = c.pitch_inertia, p.roll_inertia = c.roll_inertia, p.preload = c.load;
  p.vertical_stiffness = c.vertical_stiffness, p.pitch_stiffness = c.pitch_stiffness;
  p.roll_stiffness = c.roll_stiffness, p.vertical_damping = c.vertical_damping;
  p.pitch_damping = c.pitch_damping, p.roll_damping = c.roll_damping;
  p.static_pitch = c.static_pitch, p.static_roll = c.static_roll;
  return p;
}

suspension::ModalSuspensionParams modal_suspension_params(const DynamicCase& c, const DynamicData& data) {
  suspension::ModalSuspensionParams p;
  p.modes = data.modes;
  p.damping.alpha = c.rayleigh_alpha, p.damping.beta = c.rayleigh_beta;
  p.preload = c.load, p.static_pitch = c.static_pitch, p.static_roll = c.static_roll;
  return p;
}

suspension::RayleighDamping fe_rayleigh_damping(const DynamicCase& c, suspension::RayleighConvention convention) {
  return suspension::rayleigh_from_ratios(c.damping_a / 100, c.frequency_a, c.damping_b / 100, c.frequency_b,
                                          convention);
}

contact::AsperityContactParams asperity_contact_params(const DynamicCase& c) {
  contact::AsperityContactParams p;
  p.model = c.contact_model == 2 ? contact::AsperityModel::ChangEtsionBogy : contact::AsperityModel::GreenwoodWilliamson;
  p.material.elastic_modulus = c.elastic_modulus, p.material.poisson_ratio = c.poisson_ratio;
  p.material.yield_strength = c.yield_strength, p.material.friction_coefficient = c.friction;
  p.zones.clear();
  for (const auto& z : c.contact_zones) {
    contact::RoughnessZone r;
    r.sigma = z.sigma, r.density = z.density, r.radius = z.summit_radius;
    r.start_radius = z.start_radius, r.end_radius = z.end_radius;
    r.glide_height = z.glide_height > 0 ? z.glide_height : std::numeric_limits<double>::infinity();
    p.zones.push_back(r);
  }
  return p;
}

contact::SurfaceForceParams surface_force_params(const DynamicCase& c) {
  contact::SurfaceForceParams p;
  p.intermolecular = c.intermolecular, p.hamaker_a = c.hamaker_a, p.constant_b = c.hamaker_b;
  p.potential = c.electric_potential;
  return p;
}

}  // namespace hdi::simulation
