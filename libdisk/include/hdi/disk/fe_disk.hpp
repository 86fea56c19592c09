#pragma once
/// \file Finite-element spinning disk: an annular Kirchhoff plate clamped at the inner radius and free at the
/// outer radius, spinning at a constant angular speed, under base (shock) acceleration and slider loads
/// (L/UL/S simulator 5.1 section 5.2.7; CML Air 8.01 manual 4.5 "Disk Modeling"; docs/disk.md "FE disk").
///
/// Elements: Bogner-Fox-Schmit rectangles in the polar coordinates (r, theta): bicubic Hermite interpolation
/// with the nodal values w, dw/dr, dw/dtheta, d2w/(dr dtheta); C1-conforming on the polar mesh, so the
/// frequencies converge from above at order h^4. The model lives in the disk-fixed (rotating) frame, where a
/// transverse motion has no Coriolis force; a stationary slider maps to the disk angle theta_s - phi(t), which
/// splits each n-nodal-diameter mode of frequency f into the stationary-frame waves f + n Omega / 2 pi
/// (forward) and |f - n Omega / 2 pi| (backward).
#include <Eigen/Sparse>
#include <memory>
#include <string>
#include <vector>

namespace hdi::disk {

/// Parameters of the FE disk (SI; the DynLULS.def disk section gives ri_disk ... disk_K_damp).
struct FeDiskParams {
  double inner_radius = 10.01e-3;    ///< ri_disk: clamped radius [m], > 0
  double outer_radius = 32.5e-3;     ///< ro_disk: free edge [m], > inner_radius
  double thickness = 0.635e-3;       ///< th_disk [m], > 0 (thin plate: Kirchhoff)
  double youngs_modulus = 7.5e10;    ///< E_disk [Pa], > 0
  double poisson_ratio = 0.3;        ///< nu_disk [-], in (-1, 0.5)
  double density = 2710.0;           ///< den_disk [kg/m^3], > 0
  int radial_elements = 10;          ///< rad_elem: elements along the radius (uniform), >= 1
  int angular_elements = 36;         ///< ang_elem: elements around (uniform), >= 3; at most 250000 elements
  double angular_speed = 0.0;        ///< Omega [rad/s], >= 0, constant (rpm * units::rpm)
  /// Rayleigh damping C = alpha M + beta K (K at the speed). A mode of angular frequency w = 2 pi f [rad/s]
  /// gets the damping ratio alpha / (2 w) + beta w / 2: alpha [1/s] and beta [s] are used as given, the
  /// frequency in the formula is angular (CML's disk_M_damp 25, disk_K_damp 1e-7 give 0.23 % at 1 kHz).
  double rayleigh_alpha = 0.0;       ///< mass coefficient [1/s], >= 0
  double rayleigh_beta = 0.0;        ///< stiffness coefficient [s], >= 0
  /// Newmark parameters in the standard form (CML Air's disk_nb_1 = gamma, disk_nb_2 = 2 beta).
  double newmark_gamma = 0.5;        ///< [-], in [0.5, 1]
  double newmark_beta = 0.25;        ///< [-], in (0, 0.5], >= (gamma + 1/2)^2 / 4 (unconditionally stable)
  /// Lists every problem (empty when valid).
  std::vector<std::string> validate() const;
};

/// Plane-stress membrane stresses of the spinning disk at a radius (Timoshenko & Goodier, Theory of
/// Elasticity, 3rd ed., section 32, with u_r = 0 at the clamp and sigma_r = 0 at the free edge).
struct MembraneStress {
  double radial = 0.0;        ///< sigma_r [Pa]
  double circumferential = 0.0;  ///< sigma_theta [Pa]
};

/// One natural mode in the disk-fixed frame.
struct DiskMode {
  double frequency = 0.0;    ///< [Hz] in the rotating frame
  int nodal_diameters = 0;   ///< n: dominant harmonic cos(n theta) around the outer edge
  int nodal_circles = 0;     ///< sign changes of that harmonic along the radius (clamp excluded)
  /// Stationary-frame frequencies of its travelling waves [Hz]: f + n Omega / 2 pi and f - n Omega / 2 pi
  /// (the backward one is negative above the critical speed: the wave then travels forward).
  double forward_frequency = 0.0;
  double backward_frequency = 0.0;
};

/// Result of a modal analysis: modes ascending in frequency, shapes mass-normalized as columns.
struct DiskModalResult {
  std::vector<DiskMode> modes;
  Eigen::MatrixXd shapes;    ///< dof_count() x modes.size()
  int iterations = 0;        ///< subspace iterations used
  bool converged = false;    ///< every requested frequency settled to 1e-10 relative
};

/// A transverse point force on the disk, at disk-fixed polar coordinates.
struct DiskLoad {
  double radius = 0.0;  ///< [m], in [inner_radius, outer_radius]
  double angle = 0.0;   ///< disk-fixed angle [rad] (any value; wrapped)
  double force = 0.0;   ///< [N], positive toward the slider (+z, the sign of the displacement)
};

/// Disk displacement under a point: value, time derivative and slopes.
struct DiskPointMotion {
  double w = 0.0;         ///< transverse displacement relative to the base [m], positive toward the slider
  double w_dot = 0.0;     ///< its rate in the disk-fixed frame [m/s]
  double slope_r = 0.0;   ///< dw/dr [-] (outward)
  double slope_t = 0.0;   ///< (1/r) dw/dtheta [-] (along the rotation direction)
};

/// The steady response to loads fixed in the stationary frame, in the disk-fixed frame at the instant the
/// loads' disk angles are given for.
struct DiskSteadyState {
  bool ok = false;
  std::string message;   ///< why not (at or above the lowest critical speed)
  Eigen::VectorXd u;     ///< displacement
  Eigen::VectorXd v;     ///< its rate in the disk-fixed frame, Omega dw/dtheta (projected on the elements)
};

/// Outcome of a time step.
struct DiskStepReport {
  bool ok = true;
  std::string message;
};

/// The FE disk: matrices, modes, critical speeds and Newmark time integration in relative coordinates (the
/// displacement relative to the rigid base, so a base acceleration a(t) loads it with -M e a(t), e the rigid
/// translation of the whole mesh: the clamped ring moves with the base).
class FeDisk {
 public:
  /// Assembles the mesh; throws ConfigError listing every problem of invalid params.
  explicit FeDisk(FeDiskParams params);
  ~FeDisk();
  FeDisk(FeDisk&&) noexcept;
  FeDisk& operator=(FeDisk&&) noexcept;

  const FeDiskParams& params() const noexcept;
  /// Free DOFs: 4 per node off the clamp, radial_elements * angular_elements * 4.
  int dof_count() const noexcept;
  /// Bending rigidity E h^3 / (12 (1 - nu^2)) [N m].
  double flexural_rigidity() const noexcept;

  /// Consistent mass matrix [kg].
  const Eigen::SparseMatrix<double>& mass() const noexcept;
  /// Bending stiffness [N/m] (speed independent).
  const Eigen::SparseMatrix<double>& bending_stiffness() const noexcept;
  /// Membrane (geometric) stiffness of the spinning stresses per Omega^2 [N s^2 / m].
  const Eigen::SparseMatrix<double>& stress_stiffness_per_speed2() const noexcept;
  /// Stiffness at the params' speed: bending + Omega^2 stress stiffness.
  const Eigen::SparseMatrix<double>& stiffness() const noexcept;
  /// M e for the rigid unit translation e of the whole mesh, clamped ring included (w = 1 at every node):
  /// int rho h N dA on the free DOFs [kg]. A base acceleration a loads the relative motion with -a times it.
  const Eigen::VectorXd& inertia_per_acceleration() const noexcept;

  /// Membrane stresses at radius r for angular speed omega [rad/s].
  MembraneStress membrane_stress(double r, double omega) const;

  /// Lowest `count` modes at angular speed omega [rad/s] by shift-invert subspace iteration.
  DiskModalResult modes(int count, double omega) const;
  /// Lowest mode with n nodal diameters and no nodal circle at speed omega (searches the lowest modes).
  /// Throws NumericalError when no such mode is among them.
  DiskMode fundamental_mode(int nodal_diameters, double omega) const;
  /// Critical speed [rad/s] of the n-nodal-diameter, 0-nodal-circle mode: the speed at which its backward
  /// wave stands still in the stationary frame, f(Omega) = n Omega / 2 pi (n >= 1).
  double critical_speed(int nodal_diameters) const;

  /// Consistent nodal force of point loads (added to `f`, size dof_count()).
  void add_loads(const std::vector<DiskLoad>& loads, Eigen::VectorXd& f) const;
  /// Static displacement K u = f - M e a for loads and a steady base acceleration a [m/s^2].
  Eigen::VectorXd static_response(const std::vector<DiskLoad>& loads, double base_acceleration) const;

  /// Steady response to loads fixed in the stationary frame (their disk angles at the present instant) and a
  /// steady base acceleration, undamped: in the stationary frame the disk is at rest, so with w(theta_d, t) =
  /// w_s(theta_d + Omega t) the rotating-frame equation becomes (K(Omega) - Omega^2 M_theta) u = f,
  /// M_theta = rho h int (dN/dtheta)(dN/dtheta)' dA (the Eulerian Omega^2 d2w/dtheta2 term). The start of a
  /// flying disk: a quasi-static K^-1 f start would ring at the mode frequencies.
  DiskSteadyState steady_state(const std::vector<DiskLoad>& loads, double base_acceleration) const;
  /// Sets time, displacement and velocity (zero vectors by default); the acceleration follows from
  /// equilibrium with the given loads and base acceleration. Also resets the rotation angle to 0.
  void set_state(double t, const Eigen::VectorXd& u, const Eigen::VectorXd& v, const std::vector<DiskLoad>& loads,
                 double base_acceleration);
  /// Advances by dt [s] with the loads and base acceleration at the end of the step (Newmark; one sparse
  /// LDL' factorization per distinct dt, cached). The rotation angle advances by Omega dt.
  DiskStepReport step(double dt, const std::vector<DiskLoad>& loads_end, double base_acceleration_end);
  double time() const noexcept;
  /// Rotation angle phi(t) of the disk since set_state [rad]: stationary angle = disk angle + phi.
  double rotation_angle() const noexcept;
  const Eigen::VectorXd& displacement() const noexcept;
  const Eigen::VectorXd& velocity() const noexcept;
  const Eigen::VectorXd& acceleration() const noexcept;
  /// Kinetic plus strain energy 0.5 v'Mv + 0.5 u'Ku [J] (relative motion).
  double energy() const;

  /// Motion of the current state at disk-fixed (r, theta); r is clamped into the disk.
  DiskPointMotion sample(double r, double angle) const;
  /// Motion of the current state under a stationary point (r, stationary angle theta_s = disk angle + phi).
  DiskPointMotion sample_stationary(double r, double stationary_angle) const;
  /// Motion of a given displacement vector (and optional velocity) at disk-fixed (r, theta).
  DiskPointMotion sample(const Eigen::VectorXd& u, const Eigen::VectorXd* v, double r, double angle) const;
  /// Writes the current state as a legacy VTK unstructured grid (ASCII) for ParaView: the nodes (the clamped
  /// ring included) at (r cos t, r sin t, w) [m] with t the stationary angle (disk angle + phi: the slider's frame
  /// stays put), the elements as quads, point data w [m] and w_dot [m/s], field TIME. Throws hdi::Error if the
  /// file cannot be written.
  void write_vtk(const std::string& path) const;
  /// Nodal vector interpolating a field given by its value and derivatives at every node: fills w,
  /// dw/dr, dw/dtheta, d2w/dr dtheta from f(r, theta) -> {w, w_r, w_t, w_rt}.
  template <class F>
  Eigen::VectorXd interpolate(F&& field) const;
  /// Nodal coordinates of free node k: radius and angle; DOF of node k, component c (0 w, 1 w_r, 2 w_theta,
  /// 3 w_r theta) is 4 k + c.
  int node_count() const noexcept;
  double node_radius(int node) const;
  double node_angle(int node) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> d_;
};

template <class F>
Eigen::VectorXd FeDisk::interpolate(F&& field) const {
  Eigen::VectorXd u(dof_count());
  for (int k = 0; k < node_count(); ++k) {
    const auto q = field(node_radius(k), node_angle(k));
    for (int c = 0; c < 4; ++c) u[4 * k + c] = q[c];
  }
  return u;
}

}  // namespace hdi::disk
