#pragma once
/// \file Asperity contact and intermolecular / electrostatic forces of a steady solve, from run.dat's "Partial
/// Contact" section (CML Air 8.01 manual 4.1.2: icmodel, stdasp, dnsasp, ConstantA, ConstantB, rdsasp, eyoung,
/// yldstr, elecpot, frcoe, pratio) and use_imf of its Additional Parameters, evaluated with libcontact and handed
/// to the air bearing as an airbearing::ExtraLoadModel (libairbearing does not depend on libcontact).
///
/// Discretization: every node-centred control volume of the grid (the cells pressNN.dat belongs to) is sampled at
/// n x n Gauss-Legendre points; the spacing there is the exact one of the slider surface,
/// h = hm + pitch (L - x) + roll (W/2 - y) + g(x, y) (airbearing::SurfaceModel; g is evaluated once, the attitude
/// adds a plane). The contact and surface-force pressures are evaluated at every sample point and integrated with
/// the Gauss weights into force and moments about the load point (moment_x = integral p (x - xl) dA,
/// moment_y = integral p (y - yl) dA, the air bearing's conventions); a control volume's pressure is its mean.
/// Signs (libcontact): positive pressure pushes the slider away from the disk; the asperity pressure is >= 0,
/// the intermolecular pressure attractive (< 0) above (2B / 15A)^(1/6) = 0.226 nm for the default constants.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "hdi/airbearing/bearing.hpp"
#include "hdi/airbearing/steady.hpp"
#include "hdi/airbearing/surface.hpp"
#include "hdi/contact/asperity.hpp"
#include "hdi/contact/surface_forces.hpp"
#include "hdi/core/field.hpp"
#include "hdi/core/grid.hpp"
#include "hdi/simulation/run_file.hpp"

namespace hdi::simulation {

/// What to evaluate, and how finely.
struct ContactLoadParams {
  bool asperity = false;                          ///< asperity contact (run.dat icmodel 1 GW or 2 CEB)
  contact::AsperityContactParams asperity_params; ///< model, material and one roughness zone (no glide gating)
  bool surface_forces = false;                    ///< intermolecular + electrostatic pressure (use_imf = 1)
  contact::SurfaceForceParams surface_params;     ///< A, B, potential, clearance floor
  /// Gauss-Legendre points per control-volume side, in [1, 8]. 3 (default): exact for pressures of degree 5 in
  /// each direction; a rail edge inside a control volume is resolved to about a third of it.
  int samples = 3;
  /// Height of the load point above the contact plane [m], >= 0: the moment arm of the asperity friction
  /// (mu times the contact force along the local disk velocity), added to the pitch and roll moments as
  /// libcontact defines it. 0 (default): friction is reported but does not enter the moment balance. The fly job
  /// sets it to the pivot height (the slider thickness unless the TOML case says otherwise), the air drag's arm.
  double friction_arm = 0.0;
  /// true when anything is switched on.
  bool active() const { return asperity || surface_forces; }
  /// Lists every problem (empty when valid).
  std::vector<std::string> validate() const;
};

/// Maps run.dat's Partial Contact fields: icmodel 1 -> Greenwood-Williamson, 2 -> Chang-Etsion-Bogy; stdasp ->
/// sigma, dnsasp -> summit density, rdsasp -> summit radius, eyoung -> the composite modulus E of the formulas
/// (used as given, as the CML dynamic simulator's ey), yldstr, pratio, frcoe; one zone over the whole disk, no
/// glide gating. use_imf = 1 switches on the intermolecular pressure (ConstantA, ConstantB) and, when elecpot != 0,
/// the electrostatic pressure. Invalid values of a switched-on model throw InputError naming the run.dat field,
/// the allowed range and the fix; `warnings` receives notes on ignored fields.
ContactLoadParams contact_load_params(const RunFile& run, const std::string& path, std::vector<std::string>& warnings);

/// Loads and diagnostics at one attitude.
struct ContactEvaluation {
  airbearing::ExtraLoads loads;    ///< force and moments about the load point (see the file comment)
  double friction_x = 0, friction_y = 0;  ///< asperity friction on the slider [N] (mu p A along the disk velocity)
  double real_area = 0;            ///< real contact area [m^2]
  double contact_p_max = 0;        ///< largest control-volume mean contact pressure [Pa]
  double min_spacing = 0;          ///< smallest spacing over the sample points [m]
  std::size_t contact_cells = 0;   ///< control volumes with non-zero contact pressure
  /// Control-volume mean pressures at the nodes [Pa] (node (i, j) at i + nx j), filled on request only.
  core::Field2D contact_pressure, imf_pressure;
};

/// The extra loads of one slider on one grid.
class ContactLoads {
 public:
  /// Validates (ConfigError listing every problem) and samples the surface offset g at every point (once).
  /// Friction points along +x until set_disk_motion is called.
  ContactLoads(const airbearing::SurfaceModel& surface, const core::Grid2D& grid, ContactLoadParams params);
  ~ContactLoads();
  ContactLoads(ContactLoads&&) noexcept;
  ContactLoads& operator=(ContactLoads&&) noexcept;

  /// The disk motion of the run: friction follows the local disk velocity.
  void set_disk_motion(const airbearing::DiskMotion& disk);
  /// Force and moments about the load point (x_load, y_load) at an attitude; with `fields` also the pressure maps.
  ContactEvaluation evaluate(const airbearing::Attitude& attitude, double x_load, double y_load,
                             bool fields = false) const;
  /// The hook for airbearing::SteadySolver::set_extra_loads. It refers to this object, which must outlive it.
  airbearing::ExtraLoadModel model() const;
  /// The settings that go with the model: contact allowed (spacing <= 0) only with asperity contact on.
  airbearing::ExtraLoadSettings settings() const;
  /// The parameters in use.
  const ContactLoadParams& params() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hdi::simulation
