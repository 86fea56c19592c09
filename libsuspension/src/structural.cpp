#include "hdi/suspension/structural.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hdi/core/error.hpp"

namespace hdi::suspension {

namespace {
std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v) s += (s.empty() ? "" : "; ") + e;
  return s;
}
void check_square(const Eigen::MatrixXd& a, Eigen::Index n, const char* name) {
  if (a.rows() != n || a.cols() != n)
    throw ConfigError(fmt::format("{}: expected a {}x{} matrix, got {}x{}", name, n, n, a.rows(), a.cols()));
}
}  // namespace

std::vector<std::string> NewmarkParams::validate() const {
  std::vector<std::string> e;
  if (!(gamma >= 0.5 && gamma <= 1.0)) e.push_back(fmt::format("gamma = {} must be in [0.5, 1]", gamma));
  if (!(beta > 0.0 && beta <= 0.5)) e.push_back(fmt::format("beta = {} must be in (0, 0.5]", beta));
  return e;
}

Eigen::MatrixXd newmark_effective_matrix(const Eigen::MatrixXd& m, const Eigen::MatrixXd& c,
                                         const Eigen::MatrixXd& k, double dt, const NewmarkParams& p) {
  return k + m / (p.beta * dt * dt) + c * (p.gamma / (p.beta * dt));
}

void newmark_update(const Eigen::MatrixXd& m, const Eigen::MatrixXd& c, const Eigen::PartialPivLU<Eigen::MatrixXd>& lu,
                    const Eigen::VectorXd& f_end, double dt, const NewmarkParams& p, Eigen::VectorXd& u,
                    Eigen::VectorXd& v, Eigen::VectorXd& a) {
  // Newmark: u1 = u0 + v0 dt + [(1/2 - beta) a0 + beta a1] dt^2, v1 = v0 + [(1 - gamma) a0 + gamma a1] dt,
  // solved for u1 from M a1 + C v1 + K u1 = f1 (physics.md, "Structures").
  const double b = p.beta, g = p.gamma;
  const Eigen::VectorXd rhs = f_end + m * (u / (b * dt * dt) + v / (b * dt) + (0.5 / b - 1.0) * a) +
                              c * (u * (g / (b * dt)) + v * (g / b - 1.0) + a * (dt * (0.5 * g / b - 1.0)));
  const Eigen::VectorXd u1 = lu.solve(rhs);
  const Eigen::VectorXd a1 = (u1 - u) / (b * dt * dt) - v / (b * dt) - (0.5 / b - 1.0) * a;
  v = v + dt * ((1.0 - g) * a + g * a1);
  a = a1;
  u = u1;
}

NewmarkIntegrator::NewmarkIntegrator(Eigen::MatrixXd mass, Eigen::MatrixXd damping, Eigen::MatrixXd stiffness,
                                     NewmarkParams params)
    : m_(std::move(mass)), c_(std::move(damping)), k_(std::move(stiffness)), p_(params) {
  if (auto e = p_.validate(); !e.empty()) throw ConfigError("NewmarkParams: " + join(e));
  const Eigen::Index n = m_.rows();
  if (n == 0) throw ConfigError("NewmarkIntegrator: mass matrix is empty");
  check_square(m_, n, "NewmarkIntegrator mass");
  check_square(c_, n, "NewmarkIntegrator damping");
  check_square(k_, n, "NewmarkIntegrator stiffness");
  u_ = v_ = a_ = Eigen::VectorXd::Zero(n);
}

void NewmarkIntegrator::set_state(const Eigen::VectorXd& u, const Eigen::VectorXd& v, const Eigen::VectorXd& f) {
  if (u.size() != u_.size() || v.size() != u_.size() || f.size() != u_.size())
    throw ConfigError(fmt::format("NewmarkIntegrator::set_state: vectors must have size {}", u_.size()));
  u_ = u;
  v_ = v;
  a_ = m_.ldlt().solve(f - c_ * v - k_ * u);
}

void NewmarkIntegrator::step(const Eigen::VectorXd& f_end, double dt) {
  if (!(dt > 0.0)) throw ConfigError(fmt::format("NewmarkIntegrator::step: dt = {} must be > 0", dt));
  if (f_end.size() != u_.size())
    throw ConfigError(fmt::format("NewmarkIntegrator::step: force must have size {}", u_.size()));
  if (dt != dt_cached_) {
    lu_.compute(newmark_effective_matrix(m_, c_, k_, dt, p_));
    dt_cached_ = dt;
  }
  newmark_update(m_, c_, lu_, f_end, dt, p_, u_, v_, a_);
}

double NewmarkIntegrator::energy() const { return 0.5 * v_.dot(m_ * v_) + 0.5 * u_.dot(k_ * u_); }

double RayleighDamping::damping_ratio(double omega) const { return alpha / (2.0 * omega) + beta * omega / 2.0; }

std::vector<std::string> RayleighDamping::validate() const {
  std::vector<std::string> e;
  if (!(alpha >= 0.0 && std::isfinite(alpha))) e.push_back(fmt::format("alpha = {} [1/s] must be >= 0", alpha));
  if (!(beta >= 0.0 && std::isfinite(beta))) e.push_back(fmt::format("beta = {} [s] must be >= 0", beta));
  return e;
}

RayleighDamping rayleigh_from_ratios(double zeta1, double f1_hz, double zeta2, double f2_hz,
                                     RayleighConvention convention) {
  if (!(f1_hz > 0.0) || !(f2_hz > 0.0) || f1_hz == f2_hz)
    throw ConfigError(fmt::format("rayleigh_from_ratios: frequencies {} Hz and {} Hz must be > 0 and distinct",
                                  f1_hz, f2_hz));
  if (!(zeta1 >= 0.0) || !(zeta2 >= 0.0))
    throw ConfigError(fmt::format("rayleigh_from_ratios: damping ratios {} and {} must be >= 0", zeta1, zeta2));
  const double s = convention == RayleighConvention::AngularFrequency ? 2.0 * std::numbers::pi : 1.0;
  const double w1 = s * f1_hz, w2 = s * f2_hz;
  // zeta_i = alpha/(2 w_i) + beta w_i/2 for i = 1, 2 solved for (alpha, beta).
  RayleighDamping r;
  r.beta = 2.0 * (zeta2 * w2 - zeta1 * w1) / (w2 * w2 - w1 * w1);
  r.alpha = 2.0 * zeta1 * w1 - r.beta * w1 * w1;
  if (r.alpha < 0.0 || r.beta < 0.0)
    throw ConfigError(fmt::format(
        "rayleigh_from_ratios: ratios {} at {} Hz and {} at {} Hz need a negative coefficient (alpha {}, beta {})",
        zeta1, f1_hz, zeta2, f2_hz, r.alpha, r.beta));
  return r;
}

ModalResult modal_analysis(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& stiffness, int count) {
  const Eigen::Index n = mass.rows();
  if (n == 0) throw ConfigError("modal_analysis: empty mass matrix");
  check_square(mass, n, "modal_analysis mass");
  check_square(stiffness, n, "modal_analysis stiffness");
  const double scale_m = mass.cwiseAbs().maxCoeff(), scale_k = stiffness.cwiseAbs().maxCoeff();
  if ((mass - mass.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale_m ||
      (stiffness - stiffness.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(scale_k, 1e-300))
    throw NumericalError("modal_analysis: mass and stiffness matrices must be symmetric");
  const Eigen::MatrixXd ms = 0.5 * (mass + mass.transpose()), ks = 0.5 * (stiffness + stiffness.transpose());
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(ks, ms, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (es.info() != Eigen::Success)
    throw NumericalError("modal_analysis: eigen solution failed (mass matrix not positive definite?)");
  const Eigen::Index k = (count <= 0 || count > n) ? n : count;
  const Eigen::VectorXd lambda = es.eigenvalues();
  const double tol = 1e-10 * std::abs(lambda(n - 1));
  ModalResult r;
  r.omega.resize(k);
  r.frequency.resize(k);
  r.shapes = es.eigenvectors().leftCols(k);  // Eigen normalizes to x' B x = 1
  for (Eigen::Index i = 0; i < k; ++i) {
    if (lambda(i) < -tol)
      throw NumericalError(fmt::format("modal_analysis: negative eigenvalue {} (stiffness not semi-definite)",
                                       lambda(i)));
    r.omega(i) = std::sqrt(std::max(lambda(i), 0.0));
    r.frequency(i) = r.omega(i) / (2.0 * std::numbers::pi);
  }
  return r;
}

GuyanResult guyan_reduce(const Eigen::MatrixXd& mass, const Eigen::MatrixXd& stiffness,
                         const std::vector<int>& masters) {
  const Eigen::Index n = stiffness.rows();
  check_square(mass, n, "guyan_reduce mass");
  check_square(stiffness, n, "guyan_reduce stiffness");
  std::vector<char> is_master(static_cast<std::size_t>(n), 0);
  for (int d : masters) {
    if (d < 0 || d >= n)
      throw ConfigError(fmt::format("guyan_reduce: master DOF {} out of range [0, {}]", d, n - 1));
    if (is_master[static_cast<std::size_t>(d)])
      throw ConfigError(fmt::format("guyan_reduce: master DOF {} listed twice", d));
    is_master[static_cast<std::size_t>(d)] = 1;
  }
  if (masters.empty()) throw ConfigError("guyan_reduce: the master DOF list is empty");
  std::vector<int> slaves;
  for (int i = 0; i < n; ++i)
    if (!is_master[static_cast<std::size_t>(i)]) slaves.push_back(i);
  const auto nm = static_cast<Eigen::Index>(masters.size()), ns = static_cast<Eigen::Index>(slaves.size());
  GuyanResult r;
  r.masters = masters;
  r.transformation = Eigen::MatrixXd::Zero(n, nm);
  for (Eigen::Index j = 0; j < nm; ++j) r.transformation(masters[static_cast<std::size_t>(j)], j) = 1.0;
  if (ns > 0) {
    Eigen::MatrixXd kss(ns, ns), ksm(ns, nm);
    for (Eigen::Index i = 0; i < ns; ++i) {
      for (Eigen::Index j = 0; j < ns; ++j)
        kss(i, j) = stiffness(slaves[static_cast<std::size_t>(i)], slaves[static_cast<std::size_t>(j)]);
      for (Eigen::Index j = 0; j < nm; ++j)
        ksm(i, j) = stiffness(slaves[static_cast<std::size_t>(i)], masters[static_cast<std::size_t>(j)]);
    }
    // Symmetric diagonal scaling first: translations and rotations differ by many orders of magnitude.
    const Eigen::VectorXd d = kss.diagonal();
    if ((d.array() <= 0.0).any())
      throw NumericalError("guyan_reduce: a slave DOF has no stiffness (unrestrained slave DOF)");
    const Eigen::VectorXd s = d.cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd kss_s = s.asDiagonal() * kss * s.asDiagonal();
    Eigen::LDLT<Eigen::MatrixXd> ldlt(kss_s);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-13 * ldlt.vectorD().cwiseAbs().maxCoeff()))
      throw NumericalError("guyan_reduce: the slave stiffness block is singular (an unrestrained slave DOF)");
    const Eigen::MatrixXd tsm = -(s.asDiagonal() * ldlt.solve(s.asDiagonal() * ksm));
    for (Eigen::Index i = 0; i < ns; ++i) r.transformation.row(slaves[static_cast<std::size_t>(i)]) = tsm.row(i);
  }
  r.stiffness = r.transformation.transpose() * stiffness * r.transformation;
  r.mass = r.transformation.transpose() * mass * r.transformation;
  r.stiffness = 0.5 * (r.stiffness + r.stiffness.transpose()).eval();
  r.mass = 0.5 * (r.mass + r.mass.transpose()).eval();
  return r;
}

}  // namespace hdi::suspension
