#pragma once
/// \file Modal truncation of the head-suspension assembly (CML dynamic simulator 4.21, isusp = 1, nmodes, ncg,
/// alfa, beta; files fmodes.ext and fmesh.inp). The slider moves with the assembly:
///     q_i'' + (alpha + beta w_i^2) q_i' + w_i^2 q_i = phi_i . F,     slider displacement = sum_i phi_i q_i,
/// with phi_i the mass-normalized shape of mode i at the slider's six DOFs and the tab, F the loads
/// (preload f0 added toward the disk), alfa [1/s] and beta [s] the Rayleigh coefficients (CMLAir 8.01
/// manual: "alfa: Alpha [1/s]. beta: Beta [s]"), so the modal damping ratio is alpha/(2 w) + beta w/2.
#include <Eigen/Dense>
#include <array>
#include <string>
#include <vector>

#include "hdi/suspension/structural.hpp"
#include "hdi/suspension/suspension.hpp"

namespace hdi::suspension {

/// One mode of the assembly, mass-normalized (generalized mass 1).
struct SuspensionMode {
  double frequency = 0.0;            ///< [Hz], > 0
  std::array<double, 6> slider{};    ///< shape at the slider DOFs x, y, z, roll, pitch, yaw [m/sqrt(kg), rad/sqrt(kg m^2)...]
  double tab = 0.0;                  ///< shape at the tab z DOF
};

/// Parameters of the modal suspension.
struct ModalSuspensionParams {
  std::vector<SuspensionMode> modes;  ///< nmodes modes, frequencies > 0
  RayleighDamping damping;            ///< alfa, beta
  double preload = 0.0;               ///< f0 toward the disk [N], >= 0
  double static_pitch = 0.0;          ///< added to the reported pitch [rad]
  double static_roll = 0.0;           ///< added to the reported roll [rad]
  NewmarkParams newmark;              ///< time integration of the modal coordinates
  /// Lists every problem (empty if valid).
  std::vector<std::string> validate() const;
};

/// Suspension represented by truncated modes.
class ModalSuspension final : public Suspension {
 public:
  /// Throws ConfigError naming every invalid field.
  explicit ModalSuspension(ModalSuspensionParams params);
  StepReport step(const SliderLoads& loads, double dt) override;
  SliderMotion motion() const override;
  double time() const override { return t_; }
  /// Modal coordinates q_i.
  const Eigen::VectorXd& modal_coordinates() const { return integ_.u(); }
  /// Sets modal coordinates and rates; accelerations from equilibrium with `loads`.
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const SliderLoads& loads = {});

 private:
  Eigen::VectorXd modal_force(const SliderLoads& loads) const;
  ModalSuspensionParams p_;
  Eigen::MatrixXd phi_;  // 7 x nmodes: slider 6 DOFs and tab
  NewmarkIntegrator integ_;
  double t_ = 0.0;
};

/// Modes from a full model: `dofs` maps slider x, y, z, roll, pitch, yaw and tab (7 entries, 0-based, -1 absent).
std::vector<SuspensionMode> modes_from_model(const ModalResult& modal, const std::array<int, 7>& dofs);

/// Reads the plain documented mode file (docs/suspension.md): header text, then "nmodes", then nmodes lines
/// "f[Hz] ux uy uz rx ry rz tab" (mass-normalized, SI). Throws InputError on a wrong count or value.
std::vector<SuspensionMode> read_modes_plain(const std::string& path);
/// Writes the plain mode file.
void write_modes_plain(const std::string& path, const std::vector<SuspensionMode>& modes);

/// Nodes of an ABAQUS input file (*NODE blocks: "id, x, y, z").
struct AbaqusNode {
  long id = 0;
  std::array<double, 3> x{};
};
/// Reads the *NODE blocks of fmesh.inp (other keywords and ** comments skipped).
std::vector<AbaqusNode> read_abaqus_nodes(const std::string& path);

/// Reads the modes of fmodes.ext at the slider centre node `ncg` (and the tab node if `tab_node` > 0), the
/// first `nmodes` of them (all if nmodes <= 0). Layout (docs/suspension.md): header text; "nmodes nnodes";
/// per mode a line "mode frequency[Hz] generalized_mass", then nnodes lines "node u1 u2 u3 ur1 ur2 ur3".
/// Shapes are divided by sqrt(generalized mass). Nodes must exist in fmesh.inp.
std::vector<SuspensionMode> read_abaqus_modes(const std::string& fmesh_path, const std::string& fmodes_path,
                                              long ncg, long tab_node = 0, int nmodes = 0);
/// Writes fmesh.inp (*NODE block) and fmodes.ext for the given nodes; `shapes[m][node]` = 6 values.
void write_abaqus_modes(const std::string& fmesh_path, const std::string& fmodes_path,
                        const std::vector<AbaqusNode>& nodes, const std::vector<double>& frequencies,
                        const std::vector<std::vector<std::array<double, 6>>>& shapes);

}  // namespace hdi::suspension
