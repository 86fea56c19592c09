#pragma once
/// \file 3-D Euler-Bernoulli frame elements and a generator of a physically sensible example suspension (load
/// beam, hinge, flexure with gimbal, dimple, limiters, L/UL tab), Guyan-reduced and written in the 5.1 files.
/// No real suspension data ships with the reference tools: this generator provides our test data.
#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "hdi/suspension/fe_suspension.hpp"
#include "hdi/suspension/modal_suspension.hpp"
#include "hdi/suspension/structural.hpp"

namespace hdi::suspension {

/// Isotropic linear elastic material.
struct Material {
  double young = 193e9;     ///< Young's modulus [Pa] (stainless steel 304)
  double poisson = 0.3;     ///< Poisson ratio [-]
  double density = 7900.0;  ///< [kg/m^3]
};

/// Cross-section of a frame element (principal axes: local y in the plane of the suspension, local z normal).
struct Section {
  double area = 0;  ///< A [m^2]
  double iy = 0;    ///< second moment for bending out of plane (about local y) [m^4]
  double iz = 0;    ///< second moment for bending in plane (about local z) [m^4]
  double j = 0;     ///< torsion constant [m^4]
  /// Thin rectangular strip of width w (in plane) and thickness t (out of plane).
  static Section strip(double width, double thickness);
  /// Strip with two side flanges (rails) of height h and the same thickness (a formed load beam).
  static Section flanged(double width, double thickness, double flange_height);
};

/// Assembles 3-D frame models (6 DOFs per node: ux, uy, uz, rx, ry, rz) with consistent mass.
class FrameModel {
 public:
  /// Adds a node at x [m]; returns its index.
  int add_node(const std::array<double, 3>& x);
  /// Adds an Euler-Bernoulli beam between two nodes; the local z axis is the global z unless the beam is
  /// vertical (then global x). Throws ConfigError for bad nodes or a non-positive section.
  void add_beam(int n1, int n2, const Section& s, const Material& m);
  /// Adds a lumped mass [kg] and rotational inertias about x, y, z [kg m^2] at a node.
  void add_lumped(int node, double mass, const std::array<double, 3>& inertia);
  /// Removes all six DOFs of a node (clamp).
  void clamp(int node);
  int node_count() const { return static_cast<int>(nodes_.size()); }
  const std::array<double, 3>& node(int i) const { return nodes_[static_cast<std::size_t>(i)]; }
  /// Index of DOF `type` (1..6) of a node in the assembled (unclamped) numbering, or -1 if clamped.
  int dof(int node, int type) const;
  /// Assembled mass and stiffness over free DOFs, with the coordinates and types of each DOF.
  FeModelData assemble() const;

 private:
  struct Beam {
    int n1, n2;
    Section s;
    Material m;
  };
  std::vector<std::array<double, 3>> nodes_;
  std::vector<Beam> beams_;
  std::vector<std::pair<int, std::array<double, 4>>> lumped_;
  std::vector<bool> clamped_;
};

/// Parameters of the example suspension (SI). Defaults: a 2.5 gf class pico suspension.
struct ExampleSuspensionParams {
  Material steel;                       ///< load beam, hinge and flexure material
  double hinge_length = 0.8e-3;         ///< spring (hinge) region length from the mount [m]
  double hinge_width = 1.6e-3;          ///< total width of the hinge legs [m]
  double hinge_thickness = 44e-6;       ///< [m]
  double load_beam_length = 11e-3;      ///< hinge end to the dimple (slider centre) [m]
  double load_beam_width = 1.2e-3;      ///< [m]
  double load_beam_thickness = 64e-6;   ///< [m]
  double flange_height = 0.25e-3;       ///< side rails of the load beam [m]
  double tab_length = 1.5e-3;           ///< dimple to L/UL tab point [m]
  double tab_width = 0.4e-3;            ///< [m]
  double flexure_thickness = 25e-6;     ///< [m]
  double outrigger_width = 0.10e-3;     ///< [m]
  double gimbal_half_width = 0.55e-3;   ///< lateral position of the outriggers [m]
  double weld_offset = 2.0e-3;          ///< weld point behind the dimple (toward the mount) [m]
  double outrigger_overhang = 0.9e-3;   ///< outrigger end beyond the dimple (toward the tab) [m]
  double neck_length = 0.25e-3;         ///< flexible tongue neck between cross piece and slider pad [m]
  double neck_width = 0.40e-3;          ///< [m]
  double dimple_height = 50e-6;         ///< flexure plane below the load beam (coordinates only) [m]
  double slider_mass = 1.6e-6;          ///< pico slider [kg]
  std::array<double, 3> slider_inertia{1.0e-13, 1.6e-13, 2.6e-13};  ///< about x (roll), y (pitch), z [kg m^2]
  double dimple_preload = 2e-3 * 9.80665e-3;  ///< [N] (the 421.40 manual's 2e-3 g)
  double limiter_gap = 50e-6;           ///< limiter clearance [m]
  double contact_stiffness = 1e5;       ///< penalty stiffness of dimple and limiters [N/m]
  int elements_per_mm = 4;              ///< mesh density along beams, >= 1
  double damping_ratio = 0.02;          ///< Rayleigh damping ratio at the two frequencies [-]
  double damping_f1 = 1e3, damping_f2 = 50e3;  ///< [Hz]
  /// Lists every problem (empty if valid).
  std::vector<std::string> validate() const;
};

/// The generated suspension: the full frame model, its reduction and figures.
struct GeneratedSuspension {
  FeModelData full;                 ///< unreduced model (mount clamped)
  std::vector<int> masters;         ///< master DOFs (indices into `full`)
  FeSuspensionParams reduced;       ///< Guyan-reduced model with DOF map and contact elements
  double vertical_stiffness = 0;    ///< at the slider, dimple closed, tab free [N/m]
  double pitch_stiffness = 0;       ///< at the slider, dimple closed [N m/rad]
  double roll_stiffness = 0;        ///< at the slider, dimple closed [N m/rad]
  double flexure_stiffness = 0;     ///< k_f: slider z, dimple open, tab held (421.40 manual) [N/m]
  Eigen::VectorXd free_frequencies;    ///< first modes, dimple closed, slider free [Hz]
  Eigen::VectorXd pinned_frequencies;  ///< first modes, dimple closed, slider z held (air bearing) [Hz]
};

/// Builds, reduces and characterizes the example suspension. Throws ConfigError on invalid params.
GeneratedSuspension generate_example_suspension(const ExampleSuspensionParams& params = {});

/// Writes mass.txt, stiffness.txt, coords.txt, the CMLAir-named copies, dof_map.txt (5.1 DynLULS.def values,
/// 1-based, preload in mN) and modes.txt (plain mode file) into `directory`.
void write_example_suspension(const GeneratedSuspension& s, const std::string& directory);

}  // namespace hdi::suspension
