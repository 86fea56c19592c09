#pragma once
/// \file Structural dynamics building blocks: Newmark integration of M a + C v + K u = f, Rayleigh damping,
/// modal analysis and Guyan reduction (physics.md "Structures"; Guyan, AIAA J. 3:380, 1965).
#include <Eigen/Dense>
#include <string>
#include <vector>

namespace hdi::suspension {

/// Parameters of the Newmark-beta family (Newmark 1959). gamma 1/2, beta 1/4 (average acceleration) is
/// unconditionally stable, second order and conserves energy of a linear undamped system exactly.
struct NewmarkParams {
  double gamma = 0.5;  ///< velocity weight [-], in [0.5, 1]; > 0.5 adds numerical damping and drops to first order
  double beta = 0.25;  ///< displacement weight [-], in (0, 0.5]; beta >= (gamma + 1/2)^2 / 4 is unconditionally stable
  /// Lists every problem (empty if valid).
  std::vector<std::string> validate() const;
};

/// Implicit Newmark integrator for a linear system M a + C v + K u = f(t) with dense matrices.
/// Cost: one LU factorization of K + gamma/(beta dt) C + 1/(beta dt^2) M per distinct dt (cached), then
/// O(n^2) per step.
class NewmarkIntegrator {
 public:
  /// Takes the system matrices (square, same size); throws ConfigError on bad sizes or parameters.
  NewmarkIntegrator(Eigen::MatrixXd mass, Eigen::MatrixXd damping, Eigen::MatrixXd stiffness,
                    NewmarkParams params = {});
  /// Sets displacement and velocity; the acceleration follows from equilibrium with force f.
  void set_state(const Eigen::VectorXd& u, const Eigen::VectorXd& v, const Eigen::VectorXd& f);
  /// Advances by dt [s] with the force f at the end of the step.
  void step(const Eigen::VectorXd& f_end, double dt);
  const Eigen::VectorXd& u() const { return u_; }  ///< displacement
  const Eigen::VectorXd& v() const { return v_; }  ///< velocity
  const Eigen::VectorXd& a() const { return a_; }  ///< acceleration
  /// Kinetic plus strain energy 0.5 v'Mv + 0.5 u'Ku [J].
  double energy() const;
  int size() const { return static_cast<int>(u_.size()); }

 private:
  Eigen::MatrixXd m_, c_, k_;
  NewmarkParams p_;
  Eigen::VectorXd u_, v_, a_;
  double dt_cached_ = -1.0;
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;
};

/// One Newmark step for given effective data: solves (K + a0 M + a1 C) u1 = f1 + M(...) + C(...), updates
/// u, v, a in place. `lu` must factor K + M/(beta dt^2) + gamma C/(beta dt). Shared by the models.
void newmark_update(const Eigen::MatrixXd& m, const Eigen::MatrixXd& c, const Eigen::PartialPivLU<Eigen::MatrixXd>& lu,
                    const Eigen::VectorXd& f_end, double dt, const NewmarkParams& p, Eigen::VectorXd& u,
                    Eigen::VectorXd& v, Eigen::VectorXd& a);
/// Effective matrix K + M/(beta dt^2) + gamma C/(beta dt) of a Newmark step.
Eigen::MatrixXd newmark_effective_matrix(const Eigen::MatrixXd& m, const Eigen::MatrixXd& c,
                                         const Eigen::MatrixXd& k, double dt, const NewmarkParams& p);

/// How the two frequencies of a Rayleigh damping specification are read.
enum class RayleighConvention {
  /// Physical: zeta(w) = alpha/(2 w) + beta w / 2 with w = 2 pi f [rad/s]; the damping ratio of a mode of
  /// frequency f is then exactly the requested one at the two frequencies. Our default.
  AngularFrequency,
  /// The CML manuals' formula with f in Hz put where w belongs (CMLAir 8.01 manual: "5% at 10 Hz and 50 kHz:
  /// a1 = 0.9998, a2 = 2.0e-6"); kept to reproduce the reference's alpha, beta. The actual modal damping ratio
  /// then differs from the request (see docs/suspension.md).
  CmlHertz,
};

/// Rayleigh damping C = alpha M + beta K.
struct RayleighDamping {
  double alpha = 0.0;  ///< mass coefficient [1/s], >= 0
  double beta = 0.0;   ///< stiffness coefficient [s], >= 0
  /// Modal damping ratio of an undamped mode of angular frequency omega [rad/s]: alpha/(2 w) + beta w / 2.
  double damping_ratio(double omega) const;
  /// Lists every problem (empty if valid).
  std::vector<std::string> validate() const;
};

/// Rayleigh coefficients giving ratios zeta1 at f1 and zeta2 at f2 ([-], frequencies in Hz, f1 != f2).
/// Throws ConfigError for non-positive frequencies, equal frequencies or negative resulting coefficients.
RayleighDamping rayleigh_from_ratios(double zeta1, double f1_hz, double zeta2, double f2_hz,
                                     RayleighConvention convention = RayleighConvention::AngularFrequency);

/// Undamped modes of K x = w^2 M x.
struct ModalResult {
  Eigen::VectorXd omega;      ///< angular frequencies [rad/s], ascending
  Eigen::VectorXd frequency;  ///< frequencies [Hz]
  Eigen::MatrixXd shapes;     ///< mode shapes as columns, mass-normalized (shapes' M shapes = I)
};

/// Lowest `count` modes of (M, K) (all if count <= 0 or larger than n). M must be symmetric positive definite
/// and K symmetric positive semi-definite; throws NumericalError otherwise. Rigid-body modes give omega 0.
ModalResult modal_analysis(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& stiffness, int count = 0);

/// Result of a Guyan (static) reduction onto a set of master DOFs.
struct GuyanResult {
  Eigen::MatrixXd mass;            ///< reduced mass T' M T
  Eigen::MatrixXd stiffness;       ///< reduced stiffness Kmm - Kms Kss^-1 Ksm
  Eigen::MatrixXd transformation;  ///< T (n x m): full displacements = T * master displacements
  std::vector<int> masters;        ///< master DOFs (0-based indices into the full model), in reduced order
};

/// Guyan reduction: T = [I; -Kss^-1 Ksm] with rows permuted back to the full order (physics.md).
/// `masters` are 0-based, distinct, in range; their order defines the reduced order. Kss must be
/// non-singular (every slave DOF restrained through the structure); throws ConfigError / NumericalError.
GuyanResult guyan_reduce(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& stiffness,
                         const std::vector<int>& masters);

}  // namespace hdi::suspension
