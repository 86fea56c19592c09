#pragma once
/// \file A dynamic flying case (issue 20): everything dynamics.def holds, in SI units and hdisim's sign
/// conventions, filled by the dynamics.def reader (4.21 and CML Air 4.039 layouts, dynamics_file.hpp) and by the
/// TOML dynamic case reader (dynamic_case_file.hpp). Conventions (docs/formats.md "dynamics.def"):
///  - slider frame of docs/geometry.md: x from the leading edge, y from the inner edge, lengths in metres;
///  - roll positive when the inner edge spacing is larger (CML Air static, docs/geometry.md);
///  - skew positive when the air flows from the outer leading edge to the inner trailing edge (CML Air static and
///    IDEMA, docs/reynolds.md). libdisk's Actuator takes the dynamic simulator's sign: pass -skew to it.
///  - loads in newtons, masses in kilograms, times in seconds, speeds in rad/s.
/// The auxiliary files (wave.def, a#.dat / w#.dat, fmodes.ext / fmesh.inp, x.dat / y.dat, shock_data.dat) are
/// named, not held: load_dynamic_data() reads them with the libdisk / libsuspension / libcore readers.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hdi/contact/asperity.hpp"
#include "hdi/contact/surface_forces.hpp"
#include "hdi/core/grid.hpp"
#include "hdi/disk/actuator.hpp"
#include "hdi/disk/disk_speed.hpp"
#include "hdi/disk/disk_surface.hpp"
#include "hdi/disk/topography.hpp"
#include "hdi/suspension/modal_suspension.hpp"
#include "hdi/suspension/multistate.hpp"
#include "hdi/suspension/spring_damper.hpp"

namespace hdi::simulation {

/// Which dynamics.def layout a case came from (and is written in by default).
enum class DynamicsLayout {
  Dyn421,      ///< CML Air Bearing Dynamic Simulator 4.21 (its manual's section 3.1)
  CmlAir4039,  ///< CML Air 8.01's Dyn 4.039 (header "CML Version 4.039 DYNAMICS.DEF", CML Air manual 4.3)
};
const char* to_string(DynamicsLayout layout);

/// Suspension model (isusp).
enum class SuspensionModel {
  SpringDamper = 0,   ///< skz skp skr scz scp scr
  Modal = 1,          ///< modal truncation from fmodes.ext / fmesh.inp (4.21; "depreciated" in CML Air)
  FiniteElement = 2,  ///< CML Air's reduced finite element suspension (4.039 only)
};

/// What the coupling tolerance of a time step (emax) measures; the two manuals disagree (docs/formats.md).
enum class CouplingMeasure {
  AttitudeChange = 0,  ///< 4.21: normalized change of the flying heights between coupling iterations
  LoadError = 1,       ///< CML Air: the load error (force and moment imbalance, normalized by the load)
};

/// Line weight of the adaptive grid (ipmax), in libairbearing's AdaptiveGridParams coding.
enum class GradientWeight {
  Maximum = 0,  ///< the maximum pressure gradient along the line (CML Air's ipmax = 0, 4.21's ipmax = 1)
  Average = 1,  ///< the averaged pressure gradient (CML Air's ipmax = 1, 4.21's ipmax = 0)
};

/// Slip flow model (iqpo codes 0, 1, 2, 5).
enum class SlipModel { Continuum = 0, FirstOrder = 1, SecondOrder = 2, FukuiKaneko = 5 };

/// One disk or slider waviness line (iwtype wamp wang wthx wthy wpdx wpdy wrs wre; iswtype ... swpdy).
struct WaveLine {
  disk::FeatureShape shape = disk::FeatureShape::Sinusoidal;
  double amplitude = 0;         ///< wamp [m] (type 4: unused, see profile)
  int profile = 0;              ///< type 4: the number of its w#.dat (wamp in the file), else 0
  double angle = 0;             ///< wang [rad]
  double wavelength_x = 0, wavelength_y = 0;  ///< wthx, wthy [m], 0 = infinite
  double pulse_x = 0, pulse_y = 0;            ///< wpdx, wpdy [m], 0 = infinite
  double start_radius = 0, end_radius = 0;    ///< wrs, wre [m] (disk only)
  bool operator==(const WaveLine&) const = default;
};

/// One disk or slider asperity line (iatype aamp aang alocx alocy asizx asizy; isatype ...).
struct AsperityLine {
  disk::FeatureShape shape = disk::FeatureShape::Rectangular;
  double height = 0;  ///< aamp [m] (type 4: unused)
  int profile = 0;    ///< type 4: the number of its a#.dat, else 0
  double angle = 0;   ///< aang [rad]
  /// Disk: alocx, alocy from the gravity centre at t = 0 (along the track, radially outward) [m].
  /// Slider: salocx, salocy in the slider frame [m].
  double x = 0, y = 0;
  double size_x = 0, size_y = 0;  ///< asizx, asizy [m], 0 = infinite
  bool operator==(const AsperityLine&) const = default;
};

/// One radial zone profile (zr1 zh1 zr2 zh2 zr3 zh3) [m].
struct ZoneLine {
  double r1 = 0, h1 = 0, r2 = 0, h2 = 0, r3 = 0, h3 = 0;
  bool operator==(const ZoneLine&) const = default;
};

/// One radial contact zone (sikm ceta rasper rcts rcte [glidh]).
struct ContactZoneLine {
  double sigma = 0;         ///< sikm [m]
  double density = 0;       ///< ceta [1/m^2]
  double summit_radius = 0; ///< rasper [m]
  double start_radius = 0, end_radius = 0;  ///< rcts, rcte [m]
  double glide_height = 0;  ///< glidh [m] (4.039); 0: no gating (4.21 has none)
  bool operator==(const ContactZoneLine&) const = default;
};

/// What a load / unload run does (421.40's L/UL).
enum class LulMode {
  Settle = 0,  ///< no L/UL: the steady attitude with the static pitch and roll imposed
  Load = 1,    ///< the ramp lowers the tab from the parked state until the slider flies
  Unload = 2,  ///< the ramp lifts the tab from the steady flying state until the slider is off the disk
};
const char* to_string(LulMode m);

/// The Dynamic Load/Unload section of the L/UL simulator 421.40's dynamics.def (its manual, section 4.2): SI, our
/// roll sign (the 4.21 file's roll is turned, in the angles and in the roll row and column of each matrix). The
/// static pitch and roll (S.pitch, S.roll) are the case's static_pitch / static_roll.
struct LoadUnloadSection {
  LulMode mode = LulMode::Unload;  ///< L/UL: 0 settle, 1 load, 2 unload
  double tab_stiffness = 0;        ///< kz1: estimated vertical stiffness at the slider centre, tab on the ramp [N/m]
  double acceleration = 0;         ///< AccL/UL: initial vertical acceleration of the tab [m/s^2], >= 0 (0: at once)
  double speed = 0;                ///< v: the steady vertical L/UL speed of the tab [m/s], > 0 for load / unload
  int parameters = 4;              ///< N_Par (fixed at 4 by the manual)
  bool pressure_output = false;    ///< OutPr5: pressure profiles at the four times
  std::array<double, 4> pressure_times{};  ///< p@t1..p@t4 [s] (the file's ms)
  double impact_modulus = 0;       ///< I_ey: composite elastic modulus of the impact model [Pa]
  double impact_yield = 0;         ///< I_ydst: yield strength of the impact model [Pa]
  double impact_radius = 0;        ///< I_rad: radius of the impact region [m]
  /// State_2 .. State_N_Sta: f_i1 > F_S >= f_i2 [N] (the file's gram at the reference's g, as f0) and the 4 x 4
  /// stiffness (tab z, slider z, pitch, roll) in SI; N_Sta = states.size() + 1.
  std::vector<suspension::ContactStateParams> states;
  /// The n/a fields as read (kept so that a file written back holds them): line 1's two, line 2's three, line 3's
  /// first three and last two.
  std::array<double, 10> unused{};
  bool operator==(const LoadUnloadSection&) const = default;
};

/// A dynamic flying case: SI, hdisim's frame and signs (see the file comment).
struct DynamicCase {
  DynamicsLayout layout = DynamicsLayout::CmlAir4039;  ///< the layout it came from / is written in
  std::string header = "CML Version 4.039 DYNAMICS.DEF";  ///< the 4.039 header line (kept verbatim)

  // Slider and load (Problem Definition)
  double length = 0;         ///< xl [m], > 0
  double width = 0;          ///< yl * xl [m], > 0
  double cg_x = 0, cg_y = 0; ///< gravity centre in the slider frame [m] (xg xl; W/2 + yg xl)
  double cg_depth = 0;       ///< zg xl: from the slider's back (top) down to the gravity centre [m], >= 0
  double altitude = 0;       ///< halt [m]
  double load = 0;           ///< f0 [N] (the file's kilogram-force times g), >= 0
  double load_x = 0, load_y = 0;  ///< load point in the slider frame [m] (xf0 xl; W/2 + yf0 * xl or yl)
  double mass = 0;           ///< amz [kg], > 0
  double pitch_inertia = 0, roll_inertia = 0;  ///< aip, air [kg m^2], > 0
  double yaw_inertia = 0;    ///< yaw_inertia [kg m^2] (4.039), >= 0
  double disk_speed = 0;     ///< rpm as [rad/s] (initial when the speed profile is given), >= 0
  double time_step = 0;      ///< dt [s], > 0
  double end_time = 0;       ///< tf [s], >= dt
  double radius = 0;         ///< ra: gravity centre radius at t = 0 [m], > 0
  double inner_radius = 0, outer_radius = 0;  ///< rif, rof: flyable band [m]

  // Actuator (Suspension section, first line)
  bool inline_actuator = false;  ///< iact
  double arm_length = 0;         ///< xact [m]
  double arm_angle = 0;          ///< dact [rad], + toward the ID
  double arm_velocity = 0;       ///< vact [rad/s], + = the slider moves from the OD to the ID
  double skew = 0;               ///< ske [rad] in our sign (see the file comment)

  // Suspension
  SuspensionModel suspension = SuspensionModel::SpringDamper;  ///< isusp
  int modes = 0;                 ///< nmodes (modal)
  int centre_node = 0;           ///< ncg: node of the slider centre in fmesh.inp (modal)
  double rayleigh_alpha = 0;     ///< alfa [1/s] (modal)
  double rayleigh_beta = 0;      ///< beta [s] (modal)
  double vertical_stiffness = 0, pitch_stiffness = 0, roll_stiffness = 0;  ///< skz [N/m], skp, skr [N m/rad]
  double vertical_damping = 0, pitch_damping = 0, roll_damping = 0;  ///< scz [N s/m], scp, scr [N m s/rad]
  double static_pitch = 0, static_roll = 0;  ///< psa, rsa [rad] (4.039), our roll sign
  std::string modes_file = "fmodes.ext", mesh_file = "fmesh.inp";  ///< modal suspension files (beside the case)
  // FE suspension (4.039 Additional Parameters)
  int suspension_nodes = 0;      ///< num_susp_nodes
  int slider_node = 0;           ///< slider_node (1-based)
  int airflow_lines = 0;         ///< nairflow
  double damping_a = 0, frequency_a = 0;  ///< percent of critical damping wanted at frequency_a [Hz]
  double damping_b = 0, frequency_b = 0;  ///< same at frequency_b [Hz]

  // Initial flying condition
  double hm = 0;                 ///< nominal trailing edge centre spacing [m]
  double pitch = 0, roll = 0;    ///< [rad], our roll sign
  double vz = 0;                 ///< vertical impulse velocity at the gravity centre [m/s] (+ away from the disk)
  double pitch_rate = 0, roll_rate = 0;  ///< vp, vr [rad/s], our roll sign
  double x0 = 0, y0 = 0, yaw0 = 0;       ///< init_disp_x, _y [m], _yaw [rad] (4.039)
  double vx0 = 0, vy0 = 0, yaw_rate0 = 0;  ///< init_vel_x, _y [m/s], _yaw [rad/s] (4.039)

  // Solution control
  SlipModel slip = SlipModel::FukuiKaneko;  ///< iqpo
  double reynolds_tolerance = 1e-7;         ///< akmax: normalized residual of the Reynolds equation
  double coupling_tolerance = 1e-4;         ///< emax
  CouplingMeasure coupling_measure = CouplingMeasure::LoadError;  ///< what emax measures (4.21's: AttitudeChange)
  int convection_scheme = 1;  ///< idisc: 1 power law, 2 central, 3 upwind, 4 hybrid

  // Grid control
  bool adaptive_grid = false;  ///< iadpt
  bool symmetric_grid = false; ///< isymmetry
  bool old_grid = false;       ///< ioldgrid: x.dat / y.dat beside the case
  int nx = 0, ny = 0;          ///< grid size, >= 3 (no 16n+1 / 16n+2 rule)
  std::vector<double> x_sections;   ///< xnt(i) xl, i = 2..nsx [m]
  std::vector<long> x_section_nodes;  ///< nxt(i)
  std::vector<double> x_ratios;     ///< dxr(i), i = 1..nsx
  std::vector<double> y_sections;   ///< ynt(i) xl [m]
  std::vector<long> y_section_nodes;
  std::vector<double> y_ratios;
  double difmax = 40, decay = 40;   ///< adaptive grid density ratio and decay
  GradientWeight gradient_weight = GradientWeight::Maximum;  ///< ipmax, decoded

  // Point-by-point track profile
  bool track_profile = false;  ///< ims
  int track_points = 0;        ///< nfx (0: every record of wave.def)
  int track_radial_points = 0; ///< nfy (4.039; 0: the 1-D profile)
  double track_offset = 0;     ///< dinit xl: the gravity centre's track position at t = 0 [m]
  std::string track_file = "wave.def";

  // Disk and slider topography
  std::vector<WaveLine> disk_waves;
  std::vector<ZoneLine> zones;
  std::vector<AsperityLine> disk_asperities;
  std::vector<double> snapshot_times;  ///< the three output times [s] (empty when the file gives none)
  std::vector<WaveLine> slider_waves;
  std::vector<AsperityLine> slider_asperities;

  // Seek and speed profiles, flutter
  std::vector<double> seek_times, seek_accelerations;  ///< tac [s], aac [rad/s^2] (+ toward the ID)
  std::vector<double> speed_times, speeds;              ///< tvp [s], vtd as [rad/s]
  bool flutter = false;                ///< iflut
  double flutter_start = 0, flutter_end = 0;  ///< tsft, teft [s]
  double flutter_frequency = 0;        ///< fqft [Hz]
  double flutter_amplitude = 0;        ///< amft [m]

  // Intermolecular forces (4.039)
  bool intermolecular = false;       ///< imfmode
  double hamaker_a = 1e-19;          ///< ConstantA [J]
  double hamaker_b = 1e-76;          ///< ConstantB [J m^6]
  double electric_potential = 0;     ///< elecpot [V]

  // Asperity contact
  int contact_model = 0;             ///< icmod: 1 GW, 2 elastic-plastic (0 in a file without contact)
  double elastic_modulus = 0;        ///< ey [Pa]
  double yield_strength = 0;         ///< ydst [Pa]
  double poisson_ratio = 0.3;        ///< pratio
  double friction = 0;               ///< frcoe
  std::vector<ContactZoneLine> contact_zones;

  // Shock (4.039)
  int shock = 0;                      ///< useshock: 0 none, 1 half sine, 2 user file
  double shock_force = 0;             ///< normal [N], + toward the disk (lowers the spacing)
  double shock_pitch_moment = 0;      ///< pitch [N m], + raises the pitch
  double shock_roll_moment = 0;       ///< roll [N m], + raises the roll (our sign)
  double shock_start = 0, shock_end = 0;  ///< tstart, tend [s]
  std::string shock_file = "shock_data.dat";

  // Air (4.039 Additional Parameters; 4.21 takes them from halt)
  bool has_air = false;               ///< p0 al vis given
  double p0 = 1.0135e5, mean_free_path = 6.35e-8, viscosity = 1.806e-5;  ///< [Pa], [m], [Pa s]

  /// The L/UL simulator 421.40's Dynamic Load/Unload section (4.21 layout only); its contact zones carry glide
  /// heights (gldht).
  std::optional<LoadUnloadSection> load_unload;

  bool operator==(const DynamicCase&) const = default;

  /// Lists every problem (empty when valid): sizes, signs, ranges, counts that disagree.
  std::vector<std::string> validate() const;
};

/// A dynamic case with where it came from: its rail file and the line of each field.
struct DynamicCaseFile {
  DynamicCase dyn;
  std::string rail_file = "rail.dat";  ///< as written (relative to the case's folder)
  std::string rail_path;               ///< resolved against the case's folder
  std::string folder;                  ///< the case's folder (auxiliary files are read from it)
  /// Field (dynamics.def name, e.g. "dt", "nx", "disk asperity 2") -> (its name in the file, line).
  std::map<std::string, std::pair<std::string, int>> sources;
  std::vector<std::string> warnings;
};

/// What the auxiliary files of a case hold.
struct DynamicData {
  disk::TrackProfile track_profile;                          ///< wave.def (ims = 1)
  std::map<int, disk::RadialProfile> wave_profiles;          ///< w#.dat by number
  std::map<int, disk::RadialProfile> asperity_profiles;      ///< a#.dat by number
  std::vector<suspension::SuspensionMode> modes;             ///< fmodes.ext at ncg (isusp = 1)
  core::Grid1D x_grid, y_grid;                               ///< x.dat, y.dat [m] (ioldgrid = 1)
  std::vector<double> shock_times, shock_forces, shock_pitch_moments, shock_roll_moments;  ///< shock_data.dat
};

/// Reads the auxiliary files the case asks for from its folder. Throws InputError naming the file and line.
DynamicData load_dynamic_data(const DynamicCaseFile& c);

/// The disk surface of a case (waves, zones, asperities with their profiles, track profile, flutter, snapshots).
disk::DiskSurfaceParams disk_surface_params(const DynamicCase& c, const DynamicData& data);

// The case onto the libraries' parameters (the sign changes in one place; the solver builds its own from these).
/// Actuator and seek profile; the skew in libdisk's (dynamic simulator's) sign, -c.skew.
disk::ActuatorParams actuator_params(const DynamicCase& c);
/// Disk speed: the constant rpm, or the speed profile when it is given.
disk::DiskSpeedParams disk_speed_params(const DynamicCase& c);
/// Spring-damper suspension (isusp = 0): mass, inertias, the preload f0, stiffness, damping, psa / rsa.
suspension::SpringDamperParams spring_damper_params(const DynamicCase& c);
/// Modal suspension (isusp = 1): the modes read by load_dynamic_data, alfa / beta, the preload, psa / rsa.
suspension::ModalSuspensionParams modal_suspension_params(const DynamicCase& c, const DynamicData& data);
/// Rayleigh damping of the FE suspension (isusp = 2) from damping_a % at frequency_a and damping_b % at
/// frequency_b; `CmlHertz` reproduces the reference's coefficients (docs/formats.md "dynamics.def").
suspension::RayleighDamping fe_rayleigh_damping(const DynamicCase& c, suspension::RayleighConvention convention);
/// Asperity contact (icmod, material, zones; a zero glide height means no gating of that zone).
contact::AsperityContactParams asperity_contact_params(const DynamicCase& c);
/// Intermolecular and electrostatic forces (imfmode, ConstantA, ConstantB, elecpot).
contact::SurfaceForceParams surface_force_params(const DynamicCase& c);

}  // namespace hdi::simulation
