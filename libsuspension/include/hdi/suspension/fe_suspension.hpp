#pragma once
/// \file Guyan-reduced finite-element suspension of the CML L/UL/Shock simulator 5.1 (manual sec. 4, 5.2.2,
/// 5.2.6, 5.3): mass and stiffness matrices of the free state (dimple open, limiters open), a DOF map to the
/// slider's six DOFs and the L/UL tab, node-to-node contact elements (dimple, limiters) on top of the
/// matrices, Rayleigh damping, Newmark integration and time-step reduction when a contact changes.
///
/// Contact element between an upper DOF u_u and a lower DOF u_d (both z translations): spacing
/// s = gap + u_u - u_d. Closed, it transmits the compressive force f = preload - k s (> 0), pushing the upper
/// node up and the lower down; the structure carries the matching pre-stress (-preload on the upper node,
/// +preload on the lower), so that u = 0 is in equilibrium with a closed preloaded element and the element
/// opens when the pull across it exceeds the preload (stiff load beam). Energy: 0.5 k (s - preload/k)^2 while
/// closed plus the pre-stress potential preload (u_u - u_d): conservative, so the model creates no energy.
#include <Eigen/Dense>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "hdi/suspension/structural.hpp"
#include "hdi/suspension/suspension.hpp"

namespace hdi::suspension {

/// One node-to-node contact element (5.1 dynamics.def: dofcu, dofcd, constat, preload).
struct ContactElementParams {
  std::string name;              ///< label for reports ("dimple", "limiter 1")
  int upper_dof = -1;            ///< dofcu, 0-based DOF of the node above (z translation)
  int lower_dof = -1;            ///< dofcd, 0-based DOF of the node below (z translation)
  double gap = 0.0;              ///< spacing at u = 0 [m], >= 0 (limiter clearance; 0 for a dimple)
  double preload = 0.0;          ///< force through the closed element at u = 0 [N], >= 0 (dimple preload)
  bool initially_closed = false; ///< constat: must agree with gap and preload (closed iff preload > 0 or gap = 0)
  double stiffness = 1e4;        ///< penalty stiffness of the closed element [N/m], > 0
};

/// Parameters of the FE suspension.
struct FeSuspensionParams {
  Eigen::MatrixXd mass;       ///< reduced mass matrix [kg, kg m, kg m^2], symmetric positive definite
  Eigen::MatrixXd stiffness;  ///< reduced stiffness matrix of the free state, symmetric positive semi-definite
  std::vector<std::array<double, 3>> coords;  ///< position of each DOF's node [m] (may be empty)
  std::vector<int> dof_types;  ///< per DOF 1, 2, 3: x, y, z translation; 4, 5, 6: rotation (may be empty)
  std::array<int, 6> slider_dofs{-1, -1, -1, -1, -1, -1};  ///< dofux..dofrotz, 0-based (-1: absent)
  int tab_dof = -1;                                        ///< doftab, 0-based (-1: no tab)
  std::vector<ContactElementParams> contacts;              ///< dimple and limiters
  RayleighDamping damping;                                 ///< C = alpha M + beta K
  NewmarkParams newmark;                                   ///< time integration
  int step_reduction = 10;       ///< dtfac: sub-steps per step when a contact changes status, >= 1
  int max_contact_iterations = 30;  ///< active-set iterations per (sub-)step, >= 1
  double static_pitch = 0.0;     ///< added to the reported slider pitch [rad]
  double static_roll = 0.0;      ///< added to the reported slider roll [rad]
  /// Lists every problem (empty if valid).
  std::vector<std::string> validate() const;
};

/// State of one contact element.
struct ContactElementState {
  bool closed = false;
  double spacing = 0.0;  ///< s = gap + u_u - u_d [m]
  double force = 0.0;    ///< compressive force [N] (0 when open)
};

/// Result of a static solve.
struct StaticSolution {
  StepStatus status = StepStatus::Ok;
  Eigen::VectorXd u;                          ///< displacements
  std::vector<ContactElementState> contacts;  ///< element states at u
  int iterations = 0;
};

/// The FE suspension model.
class FeSuspension final : public Suspension {
 public:
  /// Throws ConfigError naming every invalid field.
  explicit FeSuspension(FeSuspensionParams params);
  StepReport step(const SliderLoads& loads, double dt) override;
  /// Advances by dt [s] with a full force vector (one entry per DOF) at the end of the step.
  StepReport step_full(const Eigen::VectorXd& force, double dt);
  SliderMotion motion() const override;
  double time() const override { return t_; }
  /// Sets displacements and velocities; acceleration from equilibrium with `force`; statuses from u.
  void set_state(const Eigen::VectorXd& u, const Eigen::VectorXd& v, const Eigen::VectorXd& force);
  /// Static equilibrium under a full force vector (contacts by active set, starting from initial states).
  StaticSolution static_solve(const Eigen::VectorXd& force) const;
  /// Full force vector of slider and tab loads and of the base acceleration (-M e_z a, which needs dof_types;
  /// throws ConfigError without them). The reduced matrices are those of the free DOFs: the mount is the base.
  Eigen::VectorXd force_vector(const SliderLoads& loads) const;
  /// Stiffness with the given contact elements closed (as bilateral springs) [SI].
  Eigen::MatrixXd stiffness_with(const std::vector<bool>& closed) const;
  /// Total mechanical energy: kinetic + strain + contact and pre-stress potentials [J].
  double energy() const;
  const Eigen::VectorXd& u() const { return u_; }
  const Eigen::VectorXd& v() const { return v_; }
  std::vector<ContactElementState> contact_states() const;
  const FeSuspensionParams& params() const { return p_; }
  int size() const { return static_cast<int>(u_.size()); }

 private:
  struct Attempt {
    Eigen::VectorXd u, v, a;
    std::vector<bool> closed;
    int iterations = 0;
    bool converged = true;
  };
  Attempt attempt(const Eigen::VectorXd& force, double dt, const std::vector<bool>& start) ;
  Eigen::VectorXd contact_constant_force(const std::vector<bool>& closed) const;
  ContactElementState element_state(std::size_t i, const Eigen::VectorXd& u) const;
  FeSuspensionParams p_;
  Eigen::MatrixXd c_;
  Eigen::VectorXd u_, v_, a_;
  Eigen::VectorXd base_inertia_;  // M e_z (empty without dof_types)
  std::vector<bool> closed_;
  double t_ = 0.0;
  std::map<std::pair<double, std::vector<bool>>, Eigen::PartialPivLU<Eigen::MatrixXd>> lu_cache_;
};

/// Matrices and DOF description of an FE suspension as stored in files.
struct FeModelData {
  Eigen::MatrixXd mass;
  Eigen::MatrixXd stiffness;
  std::vector<std::array<double, 3>> coords;  ///< [m]
  std::vector<int> dof_types;                 ///< 1..6
};

/// Names of the three files of an FE suspension.
struct FeFileNames {
  std::string mass, stiffness, coords;
  /// mass.txt, stiffness.txt, coords.txt (5.1 fileproc output).
  static FeFileNames fileproc() { return {"mass.txt", "stiffness.txt", "coords.txt"}; }
  /// susp_M.dat, susp_K.dat, susp_cords.dat (the CMLAir import names).
  static FeFileNames cmlair() { return {"susp_M.dat", "susp_K.dat", "susp_cords.dat"}; }
};

/// Reads the three files from `directory` (layout in docs/suspension.md: n rows "x y z type" in the coords
/// file; n x n numbers, row by row, in each matrix file; leading header text and blank lines tolerated).
/// Throws InputError naming file, line and field for a wrong count, a non-number, a bad type or asymmetry.
FeModelData read_fe_model(const std::string& directory, const FeFileNames& names = FeFileNames::fileproc());
/// Writes the three files (17 significant digits) into `directory`.
void write_fe_model(const std::string& directory, const FeModelData& data,
                    const FeFileNames& names = FeFileNames::fileproc());

}  // namespace hdi::suspension
