#include "hdi/suspension/fe_suspension.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "hdi/core/error.hpp"

namespace hdi::suspension {

std::vector<std::string> FeSuspensionParams::validate() const {
  std::vector<std::string> e;
  const Eigen::Index n = mass.rows();
  if (n == 0) e.push_back("mass: empty matrix");
  if (mass.rows() != mass.cols()) e.push_back(fmt::format("mass: {}x{} is not square", mass.rows(), mass.cols()));
  if (stiffness.rows() != n || stiffness.cols() != n)
    e.push_back(fmt::format("stiffness: {}x{} must be {}x{} like the mass", stiffness.rows(), stiffness.cols(), n, n));
  if (!e.empty()) return e;
  if (!mass.allFinite() || !stiffness.allFinite()) e.push_back("mass, stiffness: non-finite entries");
  if ((mass - mass.transpose()).cwiseAbs().maxCoeff() > 1e-9 * mass.cwiseAbs().maxCoeff())
    e.push_back("mass: not symmetric");
  if ((stiffness - stiffness.transpose()).cwiseAbs().maxCoeff() > 1e-9 * stiffness.cwiseAbs().maxCoeff())
    e.push_back("stiffness: not symmetric");
  if (Eigen::LLT<Eigen::MatrixXd>(mass).info() != Eigen::Success) e.push_back("mass: not positive definite");
  if (!coords.empty() && static_cast<Eigen::Index>(coords.size()) != n)
    e.push_back(fmt::format("coords: {} rows, expected {} (one per DOF) or none", coords.size(), n));
  if (!dof_types.empty() && static_cast<Eigen::Index>(dof_types.size()) != n)
    e.push_back(fmt::format("dof_types: {} entries, expected {} or none", dof_types.size(), n));
  for (std::size_t i = 0; i < dof_types.size(); ++i)
    if (dof_types[i] < 1 || dof_types[i] > 6)
      e.push_back(fmt::format("dof_types[{}] = {} must be in [1, 6]", i, dof_types[i]));
  auto in_range = [n](int d) { return d >= 0 && d < n; };
  static const char* names[6] = {"dofux", "dofuy", "dofuz", "dofrotx", "dofroty", "dofrotz"};
  for (int k = 0; k < 6; ++k) {
    const int d = slider_dofs[static_cast<std::size_t>(k)];
    if (d != -1 && !in_range(d))
      e.push_back(fmt::format("slider_dofs[{}] ({}) = {} must be -1 or in [0, {}]", k, names[k], d, n - 1));
    else if (d != -1 && !dof_types.empty() && dof_types[static_cast<std::size_t>(d)] != k + 1)
      e.push_back(fmt::format("slider_dofs[{}] ({}) = {} has DOF type {}, expected {}", k, names[k], d,
                              dof_types[static_cast<std::size_t>(d)], k + 1));
  }
  if (slider_dofs[2] == -1) e.push_back("slider_dofs[2] (dofuz): the slider z DOF is required");
  if (tab_dof != -1 && !in_range(tab_dof)) e.push_back(fmt::format("tab_dof = {} must be -1 or in [0, {}]", tab_dof, n - 1));
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const auto& c = contacts[i];
    const std::string w = fmt::format("contacts[{}] ({})", i, c.name);
    if (!in_range(c.upper_dof) || !in_range(c.lower_dof) || c.upper_dof == c.lower_dof)
      e.push_back(fmt::format("{}: upper_dof {} and lower_dof {} must be distinct and in [0, {}]", w, c.upper_dof,
                              c.lower_dof, n - 1));
    if (!(c.gap >= 0)) e.push_back(fmt::format("{}: gap = {} must be >= 0 [m]", w, c.gap));
    if (!(c.preload >= 0)) e.push_back(fmt::format("{}: preload = {} must be >= 0 [N]", w, c.preload));
    if (!(c.stiffness > 0)) e.push_back(fmt::format("{}: stiffness = {} must be > 0 [N/m]", w, c.stiffness));
    if (c.preload > 0 && c.gap > 0)
      e.push_back(fmt::format("{}: a preload needs gap = 0 (found gap {} m, preload {} N)", w, c.gap, c.preload));
    const bool must_close = c.preload > 0, must_open = c.gap > 0;
    if ((must_close && !c.initially_closed) || (must_open && c.initially_closed))
      e.push_back(fmt::format("{}: initially_closed = {} contradicts gap {} m and preload {} N", w,
                              c.initially_closed ? 1 : 0, c.gap, c.preload));
  }
  for (const auto& s : damping.validate()) e.push_back("damping." + s);
  for (const auto& s : newmark.validate()) e.push_back("newmark." + s);
  if (step_reduction < 1) e.push_back(fmt::format("step_reduction = {} must be >= 1", step_reduction));
  if (max_contact_iterations < 1)
    e.push_back(fmt::format("max_contact_iterations = {} must be >= 1", max_contact_iterations));
  return e;
}

namespace {
FeSuspensionParams checked(FeSuspensionParams p) {
  if (auto e = p.validate(); !e.empty()) {
    std::string s;
    for (const auto& x : e) s += (s.empty() ? "" : "; ") + x;
    throw ConfigError("FeSuspensionParams: " + s);
  }
  return p;
}
}  // namespace

FeSuspension::FeSuspension(FeSuspensionParams params) : p_(checked(std::move(params))) {
  c_ = p_.damping.alpha * p_.mass + p_.damping.beta * p_.stiffness;
  const Eigen::Index n = p_.mass.rows();
  u_ = v_ = a_ = Eigen::VectorXd::Zero(n);
  closed_.resize(p_.contacts.size());
  for (std::size_t i = 0; i < closed_.size(); ++i) closed_[i] = p_.contacts[i].initially_closed;
  if (static_cast<Eigen::Index>(p_.dof_types.size()) == n) {
    // rigid translation along z: 1 on the z-translation DOFs, 0 on the others (rotations and x, y stay 0)
    Eigen::VectorXd ez = Eigen::VectorXd::Zero(n);
    for (Eigen::Index i = 0; i < n; ++i) ez(i) = p_.dof_types[static_cast<std::size_t>(i)] == 3 ? 1.0 : 0.0;
    base_inertia_ = p_.mass * ez;
  }
}

ContactElementState FeSuspension::element_state(std::size_t i, const Eigen::VectorXd& u) const {
  const auto& c = p_.contacts[i];
  ContactElementState s;
  s.spacing = c.gap + u(c.upper_dof) - u(c.lower_dof);
  const double f = c.preload - c.stiffness * s.spacing;
  s.closed = f > 0.0 || (f == 0.0 && c.initially_closed);
  s.force = s.closed ? f : 0.0;
  return s;
}

std::vector<ContactElementState> FeSuspension::contact_states() const {
  std::vector<ContactElementState> out;
  for (std::size_t i = 0; i < p_.contacts.size(); ++i) {
    auto s = element_state(i, u_);
    s.closed = closed_[i];
    out.push_back(s);
  }
  return out;
}

Eigen::MatrixXd FeSuspension::stiffness_with(const std::vector<bool>& closed) const {
  Eigen::MatrixXd k = p_.stiffness;
  for (std::size_t i = 0; i < p_.contacts.size() && i < closed.size(); ++i) {
    if (!closed[i]) continue;
    const auto& c = p_.contacts[i];
    k(c.upper_dof, c.upper_dof) += c.stiffness;
    k(c.lower_dof, c.lower_dof) += c.stiffness;
    k(c.upper_dof, c.lower_dof) -= c.stiffness;
    k(c.lower_dof, c.upper_dof) -= c.stiffness;
  }
  return k;
}

Eigen::VectorXd FeSuspension::contact_constant_force(const std::vector<bool>& closed) const {
  // Closed: (preload - k gap) e from the element and -preload e from the pre-stress; open: pre-stress only.
  Eigen::VectorXd f = Eigen::VectorXd::Zero(p_.mass.rows());
  for (std::size_t i = 0; i < p_.contacts.size(); ++i) {
    const auto& c = p_.contacts[i];
    const double g = closed[i] ? -c.stiffness * c.gap : -c.preload;
    f(c.upper_dof) += g;
    f(c.lower_dof) -= g;
  }
  return f;
}

Eigen::VectorXd FeSuspension::force_vector(const SliderLoads& loads) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(p_.mass.rows());
  for (std::size_t k = 0; k < 6; ++k)
    if (p_.slider_dofs[k] >= 0) f(p_.slider_dofs[k]) += loads.slider[k];
  if (p_.tab_dof >= 0) f(p_.tab_dof) += loads.tab_force;
  if (loads.base_acceleration != 0.0) {
    if (base_inertia_.size() == 0)
      throw ConfigError("FeSuspension: a base acceleration needs the DOF types (coords file) to form the rigid "
                        "translation along z");
    f -= loads.base_acceleration * base_inertia_;
  }
  return f;
}

void FeSuspension::set_state(const Eigen::VectorXd& u, const Eigen::VectorXd& v, const Eigen::VectorXd& force) {
  if (u.size() != u_.size() || v.size() != u_.size() || force.size() != u_.size())
    throw ConfigError(fmt::format("FeSuspension::set_state: vectors must have size {}", u_.size()));
  u_ = u;
  v_ = v;
  for (std::size_t i = 0; i < closed_.size(); ++i) closed_[i] = element_state(i, u).closed;
  const Eigen::MatrixXd k = stiffness_with(closed_);
  a_ = p_.mass.ldlt().solve(force + contact_constant_force(closed_) - c_ * v - k * u);
}

FeSuspension::Attempt FeSuspension::attempt(const Eigen::VectorXd& force, double dt, const std::vector<bool>& start) {
  Attempt at;
  at.closed = start;
  for (at.iterations = 1; at.iterations <= p_.max_contact_iterations; ++at.iterations) {
    const auto key = std::make_pair(dt, at.closed);
    auto it = lu_cache_.find(key);
    if (it == lu_cache_.end()) {
      if (lu_cache_.size() > 64) lu_cache_.clear();
      it = lu_cache_.emplace(key, Eigen::PartialPivLU<Eigen::MatrixXd>(newmark_effective_matrix(
                                      p_.mass, c_, stiffness_with(at.closed), dt, p_.newmark)))
               .first;
    }
    at.u = u_, at.v = v_;
    // The acceleration of the last state is consistent with its own status set (it entered M a = f - ...).
    at.a = a_;
    newmark_update(p_.mass, c_, it->second, force + contact_constant_force(at.closed), dt, p_.newmark, at.u, at.v,
                   at.a);
    bool same = true;
    std::vector<bool> now(at.closed.size());
    for (std::size_t i = 0; i < now.size(); ++i) {
      const auto& c = p_.contacts[i];
      const double f = c.preload - c.stiffness * (c.gap + at.u(c.upper_dof) - at.u(c.lower_dof));
      now[i] = at.closed[i] ? f >= 0.0 : f > 0.0;
      same = same && now[i] == at.closed[i];
    }
    if (same) return at;
    at.closed = now;
  }
  at.converged = false;
  at.iterations = p_.max_contact_iterations;
  return at;
}

StepReport FeSuspension::step(const SliderLoads& loads, double dt) { return step_full(force_vector(loads), dt); }

StepReport FeSuspension::step_full(const Eigen::VectorXd& force, double dt) {
  if (!(dt > 0.0)) throw ConfigError(fmt::format("FeSuspension::step: dt = {} must be > 0", dt));
  if (force.size() != u_.size())
    throw ConfigError(fmt::format("FeSuspension::step: force vector must have size {}", u_.size()));
  StepReport rep;
  Attempt at = attempt(force, dt, closed_);
  rep.iterations = at.iterations;
  if (at.closed != closed_ && p_.step_reduction > 1) {
    // 5.1 dtfac: a contact changes status within the step: redo it in step_reduction sub-steps.
    rep.substeps = p_.step_reduction;
    const double h = dt / p_.step_reduction;
    for (int k = 0; k < p_.step_reduction; ++k) {
      Attempt s = attempt(force, h, closed_);
      rep.iterations += s.iterations;
      if (!s.converged) at.converged = false;
      u_ = s.u, v_ = s.v, a_ = s.a, closed_ = s.closed;
    }
  } else {
    u_ = at.u, v_ = at.v, a_ = at.a, closed_ = at.closed;
  }
  if (!at.converged) {
    rep.status = StepStatus::NotConverged;
    rep.message = "contact status did not settle (active-set iterations exhausted)";
  }
  t_ += dt;
  return rep;
}

StaticSolution FeSuspension::static_solve(const Eigen::VectorXd& force) const {
  if (force.size() != u_.size())
    throw ConfigError(fmt::format("FeSuspension::static_solve: force vector must have size {}", u_.size()));
  StaticSolution s;
  std::vector<bool> closed(p_.contacts.size());
  for (std::size_t i = 0; i < closed.size(); ++i) closed[i] = p_.contacts[i].initially_closed;
  for (s.iterations = 1; s.iterations <= p_.max_contact_iterations; ++s.iterations) {
    Eigen::FullPivLU<Eigen::MatrixXd> lu(stiffness_with(closed));
    if (!lu.isInvertible()) throw NumericalError("FeSuspension::static_solve: singular stiffness (free body)");
    s.u = lu.solve(force + contact_constant_force(closed));
    bool same = true;
    for (std::size_t i = 0; i < closed.size(); ++i) {
      const auto& c = p_.contacts[i];
      const double f = c.preload - c.stiffness * (c.gap + s.u(c.upper_dof) - s.u(c.lower_dof));
      const bool now = closed[i] ? f >= 0.0 : f > 0.0;
      same = same && now == closed[i];
      closed[i] = now;
    }
    if (same) break;
  }
  if (s.iterations > p_.max_contact_iterations) s.status = StepStatus::NotConverged;
  for (std::size_t i = 0; i < closed.size(); ++i) {
    auto e = element_state(i, s.u);
    e.closed = closed[i];
    if (!e.closed) e.force = 0.0;
    s.contacts.push_back(e);
  }
  return s;
}

double FeSuspension::energy() const {
  double e = 0.5 * v_.dot(p_.mass * v_) + 0.5 * u_.dot(p_.stiffness * u_);
  for (const auto& c : p_.contacts) {
    const double du = u_(c.upper_dof) - u_(c.lower_dof);
    const double s = c.gap + du, s0 = c.preload / c.stiffness;
    if (s < s0) e += 0.5 * c.stiffness * (s - s0) * (s - s0);
    e += c.preload * du;
  }
  return e;
}

SliderMotion FeSuspension::motion() const {
  SliderMotion m;
  for (std::size_t k = 0; k < 6; ++k) {
    const int d = p_.slider_dofs[k];
    if (d < 0) continue;
    m.displacement[k] = u_(d);
    m.velocity[k] = v_(d);
    m.acceleration[k] = a_(d);
  }
  m.displacement[idx(SliderDof::Pitch)] += p_.static_pitch;
  m.displacement[idx(SliderDof::Roll)] += p_.static_roll;
  if (p_.tab_dof >= 0) m.tab_z = u_(p_.tab_dof), m.tab_vz = v_(p_.tab_dof);
  return m;
}

}  // namespace hdi::suspension
