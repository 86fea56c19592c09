#include "hdi/airbearing/steady.hpp"

#include <fmt/format.h>

#include <memory>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <limits>

#include "hdi/core/error.hpp"

namespace hdi::airbearing {

SteadySolver::SteadySolver(const GridGeometry& grid, const SliderGeometry& slider, const DiskMotion& motion,
                           const GasParams& gas, FlowFactor flow, ConvectionScheme scheme)
    : grid_(grid), slider_(slider), motion_(motion), gas_(gas), flow_(std::move(flow)), scheme_(scheme) {
  auto problems = gas_.validate();
  if (!problems.empty()) throw ConfigError("steady solver: " + problems.front());
}

void SteadySolver::set_extra_loads(ExtraLoadModel model, ExtraLoadSettings settings) {
  if (!(settings.film_floor > 0) || !std::isfinite(settings.film_floor))
    throw ConfigError(fmt::format("ExtraLoadSettings.film_floor = {:g} m: must be finite and > 0 [m]", settings.film_floor));
  extra_ = std::move(model);
  extra_settings_ = settings;
}

double SteadySolver::min_spacing(const Attitude& att) const {
  require_finite(att, "minimum spacing");
  double m = 1e300;
  for (const auto& c : grid_.cells) m = std::min(m, c.mean_h(1, att, slider_.length, slider_.width));
  return m;
}

BearingLoads SteadySolver::loads_at(const Attitude& att, const SuspensionLoad& load, std::vector<double>& P,
                                    const SolverOptions& options) const {
  return loads_scaled(att, load, P, options, 1.0);
}

BearingLoads SteadySolver::loads_scaled(const Attitude& att, const SuspensionLoad& load, std::vector<double>& P,
                                        const SolverOptions& options, double extra_scale) const {
  BearingLoads out;
  if (!att.finite()) {
    out.message = "the attitude is not finite (" + to_string(att) + ")";
    return out;
  }
  ReynoldsProblem problem;
  try {
    problem = make_bearing_problem(grid_, slider_, att, motion_, gas_, FlowModel::Continuum, h_ref_);
  } catch (const ConfigError& e) {
    out.message = e.what();
    return out;
  }
  if (extra_ && extra_settings_.allows_contact) {
    // The extra loads carry the slider where it touches the disk; the Reynolds film stays positive.
    out.film_clamped = clamp_film(problem.film, extra_settings_.film_floor / h_ref_);
  } else {
    // Film data must be positive: without a contact model the slider may not touch the disk.
    for (double h : problem.film.cell)
      if (!(h > 0)) {
        out.message = "the slider touches the disk at this attitude";
        return out;
      }
  }
  problem.flow = flow_;
  problem.scheme = scheme_;
  std::unique_ptr<ReynoldsOperator> opp;
  try {
    opp = std::make_unique<ReynoldsOperator>(std::move(problem));  // one operator: the solve's finest level, then forces
  } catch (const ConfigError& e) {
    out.message = e.what();
    return out;
  }
  const ReynoldsOperator& op = *opp;
  out.reynolds = solve_reynolds(op, P, options);
  if (!out.reynolds.converged()) {
    out.message = fmt::format("Reynolds solve {}: {}", to_string(out.reynolds.status), out.reynolds.message);
    P.clear();
    return out;
  }
  set_air_bearing_loads(op, P, slider_, gas_, h_ref_, load, out, drag_);
  if (extra_) {
    const ExtraLoads e = extra_(att, load);
    const double k = extra_scale;
    out.contact_force = k * e.contact_force, out.contact_moment_x = k * e.contact_moment_x;
    out.contact_moment_y = k * e.contact_moment_y;
    out.imf_force = k * e.imf_force, out.imf_moment_x = k * e.imf_moment_x, out.imf_moment_y = k * e.imf_moment_y;
  }
  return out;
}

void set_air_bearing_loads(const ReynoldsOperator& op, const std::vector<double>& P, const SliderGeometry& slider,
                           const GasParams& gas, double h_ref, const SuspensionLoad& load, BearingLoads& out,
                           const DragSettings& drag_settings) {
  const auto f = pressure_forces(op, P);
  const double L = slider.length, s = gas.pressure * L * L;  // normalized area integrals to newtons
  out.ok = true;
  out.force = f.total * s, out.force_pos = f.positive * s, out.force_neg = f.negative * s;
  out.moment_x = f.moment_about(load.x / L, load.y / L, 0) * s * L;
  out.moment_y = f.moment_about(load.x / L, load.y / L, 1) * s * L;
  out.xc = f.x_center * L, out.yc = f.y_center * L;
  out.p_max = f.p_max * gas.pressure;
  const auto drag = slider_drag(op, P, drag_settings);
  const double z0 = load.pivot_height < 0 ? slider.thickness : load.pivot_height;
  out.drag_x = drag.x * gas.pressure * h_ref * L, out.drag_y = drag.y * gas.pressure * h_ref * L;
  out.shear_moment_x = z0 * out.drag_x, out.shear_moment_y = z0 * out.drag_y;
}

namespace {
Eigen::Vector3d imbalance(const BearingLoads& b, const SuspensionLoad& load, const Attitude& att, double L) {
  double tp = load.pitch_torque, tr = load.roll_torque;
  if (load.use_stiffness)
    tp = load.pitch_stiffness * (load.pitch_static - att.pitch), tr = load.roll_stiffness * (load.roll_static - att.roll);
  const double F = load.force;
  return {(b.total_force() - F) / F, (b.total_moment_x() - tp) / (F * L), (b.total_moment_y() - tr) / (F * L)};
}
}  // namespace

SteadyReport SteadySolver::solve(const Attitude& initial, const SuspensionLoad& load, const SteadyOptions& opt) const {
  SteadyReport rep = solve_stage(initial, load, opt, 1.0);
  // A start with steep angles can lead the iteration onto a steep-wedge branch where it stalls (tfc3 from 500 nm and
  // 500 urad, or 100 nm and 1000 urad: the pitch ran to 4000 urad and the updates ran out): one more attempt from
  // the flat slider, the start that a far start's halving handles (tfc3 from 500-5000 nm at 0 urad converges), at
  // the given spacing or at least 100 nm beyond the crown, camber and twist, so that the flat slider stands clear of
  // the disk. Only for that stall (the updates ran out), not for the other failures (no reduction possible, a
  // solver failure, invalid input), which a second start would only repeat.
  const double flat_hm = std::max(initial.hm, 100e-9 + std::abs(slider_.crown) + std::abs(slider_.camber) +
                                                  std::abs(slider_.twist));
  const bool angled = initial.pitch != 0 || initial.roll != 0;
  if (rep.status == SteadyReport::Status::MaxIterations && angled && load.force > 0) {
    SteadyReport flat = solve_stage(Attitude{flat_hm, 0.0, 0.0}, load, opt, 1.0);
    const int first_updates = rep.iterations;
    rep.history.insert(rep.history.end(), flat.history.begin(), flat.history.end());
    rep.reynolds_solves += flat.reynolds_solves, rep.cycles += flat.cycles, rep.seconds += flat.seconds;
    rep.iterations = static_cast<int>(rep.history.size()) - 1;
    if (flat.converged()) {
      flat.flat_restart = true;
      flat.history = rep.history, flat.iterations = rep.iterations;
      flat.reynolds_solves = rep.reynolds_solves, flat.cycles = rep.cycles, flat.seconds = rep.seconds;
      flat.message = fmt::format("converged from a flat start (pitch and roll 0 at hm {:.3f} nm) after the given start "
                                 "stalled ({})",
                                 flat_hm * 1e9, rep.message);
      return flat;
    }
    if (flat.imbalance < rep.imbalance) {  // the better of the two attempts is the one reported
      rep.attitude = flat.attitude, rep.loads = flat.loads, rep.imbalance = flat.imbalance;
      rep.jacobian = flat.jacobian;
    }
    rep.message += fmt::format(" from the given start ({} updates); from a flat start at hm {:.3f} nm: {}",
                               first_updates, flat_hm * 1e9, flat.message);
  }
  if (rep.converged() || !extra_ || !(load.force > 0)) return rep;
  // Continuation in the extra loads: strong intermolecular attraction (or contact) at a poor initial attitude can
  // keep the iteration from the equilibrium. Solve with the air bearing alone, then raise the extra loads from 0 to
  // 1 in steps that halve when a stage fails (at most 1/32) and grow again when it converges.
  const auto t0 = std::chrono::steady_clock::now();
  SteadyReport total = rep;
  auto add = [&](const SteadyReport& r) {
    total.iterations += r.iterations, total.reynolds_solves += r.reynolds_solves, total.cycles += r.cycles;
    total.history.insert(total.history.end(), r.history.begin(), r.history.end());
  };
  SteadyReport stage = solve_stage(initial, load, opt, 0.0);
  add(stage);
  if (stage.status == SteadyReport::Status::MaxIterations && angled) {  // the same stall, the same second start
    stage = solve_stage(Attitude{flat_hm, 0.0, 0.0}, load, opt, 0.0);
    add(stage);
  }
  bool done = false;
  double s = 0;
  if (stage.converged()) {
    double ds = 0.5;
    while (ds >= 1.0 / 32) {
      const double next = std::min(1.0, s + ds);
      SteadyReport r = solve_stage(stage.attitude, load, opt, next);
      add(r);
      if (r.converged()) {
        stage = r, s = next;
        if (s >= 1.0) {
          done = true;
          break;
        }
        ds = std::min(2 * ds, 1.0 - s);
      } else {
        ds *= 0.5;
      }
    }
  }
  const double seconds = rep.seconds + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!done) {  // report the direct attempt (the continuation did not help)
    rep.iterations = total.iterations, rep.reynolds_solves = total.reynolds_solves, rep.cycles = total.cycles;
    rep.seconds = seconds;
    if (!stage.converged())
      rep.message += "; the air bearing alone cannot carry the load from this attitude either (continuation failed)";
    else
      rep.message += fmt::format(
          "; continuation reached {:.3g} of the contact and intermolecular loads (at hm {:.3f} nm, pitch {:.2f} urad, "
          "roll {:.2f} urad) and no equilibrium was found beyond: an attraction the air bearing cannot resist?",
          s, stage.attitude.hm * 1e9, stage.attitude.pitch * 1e6, stage.attitude.roll * 1e6);
    return rep;
  }
  stage.iterations = total.iterations, stage.reynolds_solves = total.reynolds_solves, stage.cycles = total.cycles;
  stage.history = total.history;
  stage.seconds = seconds;
  stage.message = "converged by continuation in the contact and intermolecular loads";
  return stage;
}

std::vector<std::string> SteadyOptions::validate() const {
  std::vector<std::string> p;
  if (!(load_tolerance > 0) || !std::isfinite(load_tolerance))
    p.push_back(fmt::format("load_tolerance = {:g}: must be finite and > 0", load_tolerance));
  if (max_iterations < 0 || max_iterations > 100000)
    p.push_back(fmt::format("max_iterations = {}: must be in [0, 100000]", max_iterations));
  if (!(step_hm > 0) || !std::isfinite(step_hm))
    p.push_back(fmt::format("step_hm = {:g} m: the finite-difference step must be finite and > 0", step_hm));
  if (!(step_angle > 0) || !std::isfinite(step_angle))
    p.push_back(fmt::format("step_angle = {:g} rad: the finite-difference step must be finite and > 0", step_angle));
  if (coupled_updates < 0) p.push_back(fmt::format("coupled_updates = {}: must be >= 0", coupled_updates));
  if (!initial_jacobian.empty() && initial_jacobian.size() != 9)
    p.push_back(fmt::format("initial_jacobian has {} values: give 9 (3 x 3, row by row) or none", initial_jacobian.size()));
  for (auto& r : reynolds.validate()) p.push_back("reynolds." + r);
  return p;
}

SteadyReport SteadySolver::solve_stage(const Attitude& initial, const SuspensionLoad& load, const SteadyOptions& opt,
                                       double extra_scale) const {
  const auto t0 = std::chrono::steady_clock::now();
  SteadyReport rep;
  if (auto problems = opt.validate(); !problems.empty()) {
    rep.message = "steady options: " + problems.front();
    return rep;
  }
  if (!initial.finite()) {
    rep.message = "the initial attitude is not finite (" + to_string(initial) + ")";
    return rep;
  }
  if (!(load.force > 0)) {
    rep.message = fmt::format("the suspension load must be > 0 N, got {:g}", load.force);
    return rep;
  }
  for (auto [v, name] : {std::pair{load.x, "load point x"}, {load.y, "load point y"}, {load.pitch_torque, "pitch torque"},
                         {load.roll_torque, "roll torque"}, {load.pitch_stiffness, "pitch stiffness"},
                         {load.roll_stiffness, "roll stiffness"}, {load.pitch_static, "static pitch"},
                         {load.roll_static, "static roll"}})
    if (!std::isfinite(v)) {
      rep.message = fmt::format("the suspension's {} is {:g}: must be finite", name, v);
      return rep;
    }
  if (!std::isfinite(load.pivot_height)) {
    rep.message = fmt::format("the pivot height must be finite, got {:g}", load.pivot_height);
    return rep;
  }
  const double L = slider_.length;
  // Unknowns scaled to O(1): hm in nm, angles in urad.
  const Eigen::Vector3d scale(1e-9, 1e-6, 1e-6);
  auto to_att = [&](const Eigen::Vector3d& q) { return Attitude{q[0] * scale[0], q[1] * scale[1], q[2] * scale[2]}; };
  Eigen::Vector3d q(initial.hm / scale[0], initial.pitch / scale[1], initial.roll / scale[2]);
  std::vector<double> P;
  // Inexact Newton: while the load imbalance is large the Reynolds solves need not be tight; the tolerance follows
  // the imbalance (1e-3 of it, at most 1e-5) and is the requested one for the final check.
  SolverOptions reynolds = opt.reynolds;
  const double tight = opt.reynolds.tolerance;
  // The first solve, before any imbalance is known, is a loose one too (tfc3 513^2 adaptive: 130 -> 109 V-cycles).
  reynolds.tolerance = std::max(tight, 1e-5);
  auto eval = [&](const Eigen::Vector3d& x, std::vector<double>& Pw, BearingLoads& b) {
    b = loads_scaled(to_att(x), load, Pw, reynolds, extra_scale);
    ++rep.reynolds_solves;
    rep.cycles += b.reynolds.iterations;
    return b.ok;
  };
  Eigen::Matrix3d J;
  bool have_J = false;
  if (opt.initial_jacobian.size() == 9) {
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) J(i, k) = opt.initial_jacobian[static_cast<std::size_t>(3 * i + k)];
    have_J = J.allFinite() && std::abs(J.determinant()) > 0;
  }
  // Damping of an update dq from the attitude x: at most half the spacing and 100 urad in the angles.
  auto step_limit = [](const Eigen::Vector3d& x, const Eigen::Vector3d& dq) {
    double limit = 1.0;
    limit = std::min(limit, 0.5 * std::max(std::abs(x[0]), 1.0) / std::max(std::abs(dq[0]), 1e-300));
    limit = std::min(limit, 100.0 / std::max(std::max(std::abs(dq[1]), std::abs(dq[2])), 1e-300));
    return limit;
  };
  BearingLoads base;
  // Chord iteration from (q, P) with the Jacobian J: a Reynolds solve at the current attitude, warm from the last
  // pressure (cold if P is empty), only as tight as the imbalance needs (a twentieth of it: on tfc3 the load error
  // is about ten times the relative residual), then an attitude update with J (Broyden-updated after each step that
  // lowered the imbalance; no finite differences, no line search), until the imbalance is within tolerance after a
  // solve at the requested tolerance. The first solve is the loosest (1e-2: about the full-multigrid pass alone).
  // True with (q, P, base) the converged state. Otherwise (q, P) become the best state seen, for the Newton
  // iteration, when the imbalance grows to four times its best or four updates bring no new best, a solve fails,
  // the slider would touch the disk, or coupled_updates solves are done.
  auto chord_iteration = [&](Eigen::Vector3d& qs, std::vector<double>& Ps, BearingLoads& bs) {
    SolverOptions full = opt.reynolds;
    full.fallback_to_direct = false;
    full.tolerance = std::max(tight, 1e-2);
    // After an attitude update the pressure must follow the new film: one whole V-cycle (the FMG pass when cold)
    // whatever the start's residual, more only if the step's tolerance is not met by then (on tfc3 one is enough at
    // nearly every step).
    full.min_iterations = 1;
    Eigen::Vector3d qc = qs, q_best = qs, r_prev = Eigen::Vector3d::Zero(), s_prev = Eigen::Vector3d::Zero();
    std::vector<double> Pc = Ps, P_best;
    double best = std::numeric_limits<double>::infinity(), prev_imb = best;
    int stale = 0, backtracks = 0;
    bool have_step = false;
    for (int step = 0; step < opt.coupled_updates; ++step) {
      const BearingLoads b = loads_scaled(to_att(qc), load, Pc, full, extra_scale);
      rep.cycles += b.reynolds.iterations;
      ++rep.reynolds_solves;
      if (!b.ok) break;
      const Eigen::Vector3d rc = imbalance(b, load, to_att(qc), L);
      const double imb = rc.cwiseAbs().maxCoeff();
      rep.history.push_back(imb);
      if (imb <= opt.load_tolerance && full.tolerance <= tight) {
        qs = qc, Ps.swap(Pc), bs = b;
        return true;
      }
      if (imb < best) best = imb, q_best = qc, P_best = Pc, stale = 0;
      else if (++stale >= 4 || imb > 4 * best) break;
      // A step that raised the imbalance by half or more is taken back halfway and measured again (at most twice
      // in a row; smaller rises, and those near the tolerance, are the loose solves' noise).
      if (have_step && imb > 1.5 * prev_imb && imb > 100 * opt.load_tolerance && backtracks < 2) {
        s_prev *= 0.5;
        qc -= s_prev;
        ++backtracks;
        continue;
      }
      backtracks = 0;
      if (have_step && imb < prev_imb) J += (rc - r_prev - J * s_prev) * s_prev.transpose() / s_prev.squaredNorm();
      r_prev = rc, prev_imb = imb, have_step = false;
      if (imb > 0.5 * opt.load_tolerance) {  // otherwise the attitude stays and the next solve is the tight one
        const Eigen::Vector3d dq = J.fullPivLu().solve(-rc);
        s_prev = std::min(1.0, step_limit(qc, dq)) * dq;
        qc += s_prev;
        have_step = true;
      }
      full.tolerance = imb > 0.5 * opt.load_tolerance ? std::max(tight, std::min(1e-2, 0.05 * imb)) : tight;
    }
    if (std::isfinite(best)) qs = q_best, Ps.swap(P_best);
    return false;
  };
  // Only with a handed-over Jacobian: started from a poor attitude (tfc3's first pass, 3.0 of imbalance) the chord
  // steps, damped and never refreshed, crawl (13 steps to 1e-2), where the Newton iteration's line search does not.
  const bool chord_done = have_J && opt.coupled_updates > 0 && chord_iteration(q, P, base);
  if (!chord_done && !eval(q, P, base)) {
    rep.message = "at the initial attitude: " + base.message;
    rep.attitude = to_att(q);
    return rep;
  }
  Eigen::Vector3d r = imbalance(base, load, to_att(q), L);
  // A start far above the disk, in the suction regime: the bearing carries less than half the load, and less still
  // at half the spacing. The Newton iteration alone runs away from there: on tfc3 the net force at 500 nm is -1.9
  // times the load (the suction pads) and rises as the slider climbs, and the steps went up and into -1900 urad of
  // roll. So hm is halved at the angles given (the suspension would push the slider down) until the bearing carries
  // at least half the load, the slider would touch the disk, or ten halvings are done. Where the first halving
  // raises the load (the ordinary regime, e.g. tfc3 from 50 nm and 500 urad), the start is kept for Newton.
  // Only where the air bearing alone decides: with contact or intermolecular loads of more than 1 % of the load at
  // the start (attraction near the disk), the continuation below is the tool, and halving would dive toward it.
  const bool air_alone = std::abs(base.total_force() - base.force) <= 0.01 * load.force;
  if (!chord_done && r[0] < -0.5 && air_alone) {
    for (int k = 0; k < 10 && r[0] < -0.5; ++k) {
      Eigen::Vector3d qn = q;
      qn[0] *= 0.5;
      std::vector<double> Pn = P;
      BearingLoads bn;
      if (!eval(qn, Pn, bn)) break;
      const Eigen::Vector3d rn = imbalance(bn, load, to_att(qn), L);
      if (k == 0 && rn[0] >= r[0]) break;
      q = qn, P.swap(Pn), base = bn, r = rn;
      rep.history.push_back(r.cwiseAbs().maxCoeff());
      have_J = false;  // whatever Jacobian was handed over belongs to another attitude
    }
  }
  bool borrowed = have_J;  // a handed-over Jacobian gets one full step to prove itself, then finite differences
  bool fresh = false;      // J is a finite-difference Jacobian at q (no Broyden update since)
  const Eigen::Vector3d steps(opt.step_hm / scale[0], opt.step_angle / scale[1], opt.step_angle / scale[2]);
  int refreshes = 0;
  if (chord_done) rep.status = SteadyReport::Status::Converged;
  for (int it = 0; !chord_done; ++it) {
    rep.imbalance = r.cwiseAbs().maxCoeff();
    rep.history.push_back(rep.imbalance);
    rep.iterations = it;
    // With loose Reynolds solves, go on to half the tolerance before the tight confirmation, so that the solve error
    // cannot push a just-converged imbalance back over it (one more update at the tight tolerance).
    if (rep.imbalance <= (reynolds.tolerance > tight ? 0.5 : 1.0) * opt.load_tolerance) {
      if (reynolds.tolerance > tight) {  // confirm with a tight solve
        reynolds.tolerance = tight;
        if (!eval(q, P, base)) {
          rep.message = "at the final attitude: " + base.message;
          break;
        }
        r = imbalance(base, load, to_att(q), L);
        continue;
      }
      rep.status = SteadyReport::Status::Converged;
      break;
    }
    reynolds.tolerance = std::max(tight, std::min(1e-5, 1e-3 * rep.imbalance));
    if (it >= opt.max_iterations) {
      rep.status = SteadyReport::Status::MaxIterations;
      rep.message = fmt::format("the load balance reached {:.2e} after {} updates (tolerance {:.1e})", rep.imbalance, it,
                                opt.load_tolerance);
      break;
    }
    if (!have_J) {  // forward differences, each warm-started from the base pressure
      for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d qk = q;
        qk[k] += steps[k];
        std::vector<double> Pk = P;
        BearingLoads bk;
        if (!eval(qk, Pk, bk)) {  // step toward the disk failed: difference backwards
          qk[k] = q[k] - steps[k];
          Pk = P;
          if (!eval(qk, Pk, bk)) {
            rep.message = "cannot evaluate the Jacobian: " + bk.message;
            rep.attitude = to_att(q);
            rep.loads = base;
            rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            return rep;
          }
        }
        J.col(k) = (imbalance(bk, load, to_att(qk), L) - r) / (qk[k] - q[k]);
      }
      have_J = fresh = true;
    }
    Eigen::Vector3d dq = J.fullPivLu().solve(-r);
    // Damping: at most half the spacing per update and 100 urad in the angles; backtrack until the imbalance falls.
    const double limit = step_limit(q, dq);
    double lambda = limit;
    bool accepted = false;
    // A Broyden-updated Jacobian that needs more than two halvings is refreshed rather than followed further.
    for (int ls = 0; ls < 12; ++ls, lambda *= 0.5) {
      if (borrowed && ls > 0) break;
      if (!fresh && ls > 2) break;
      Eigen::Vector3d qn = q + lambda * dq;
      std::vector<double> Pn = P;
      BearingLoads bn;
      if (!eval(qn, Pn, bn)) continue;
      Eigen::Vector3d rn = imbalance(bn, load, to_att(qn), L);
      if (rn.norm() < (1 - 1e-4 * lambda) * r.norm()) {
        // Broyden update of the Jacobian with the step taken
        const Eigen::Vector3d s = qn - q, y = rn - r;
        J += (y - J * s) * s.transpose() / s.squaredNorm();
        // A full step that did not halve the imbalance says the Jacobian is off: finite differences next time
        // (measured on tfc3: 193^2 adaptive 34 -> 25 Reynolds solves, 385^2 adaptive 38 -> 31).
        const bool poor = lambda == limit && rn.norm() > 0.5 * r.norm();
        q = qn, r = rn, P.swap(Pn), base = bn;
        accepted = true, fresh = false;
        if (poor) have_J = false;
        break;
      }
    }
    if (!accepted && borrowed) {  // the handed-over Jacobian did not serve: finite differences, no refresh counted
      borrowed = have_J = false;
      continue;
    }
    borrowed = false;
    if (!accepted && !fresh) {  // an updated Jacobian did not serve: finite differences, no refresh counted
      have_J = false;
      continue;
    }
    if (!accepted) {  // a fresh finite-difference Jacobian, at most three times, before giving up
      have_J = fresh = false;
      if (++refreshes > 3) {
        rep.status = SteadyReport::Status::Failed;
        rep.message = "the attitude iteration cannot reduce the load imbalance (a load the bearing cannot carry, or a start "
                      "too far from the flying attitude?)";
        break;
      }
    }
  }
  rep.attitude = to_att(q);
  rep.loads = base;
  if (!rep.history.empty()) rep.imbalance = rep.history.back(), rep.iterations = static_cast<int>(rep.history.size()) - 1;
  if (have_J) {
    rep.jacobian.resize(9);
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) rep.jacobian[static_cast<std::size_t>(3 * i + k)] = J(i, k);
  }
  last_P_ = P;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

Stiffness SteadySolver::stiffness(const Attitude& att, const SuspensionLoad& load, std::vector<double> P,
                                  const SteadyOptions& opt) const {
  if (auto problems = opt.validate(); !problems.empty()) throw ConfigError("stiffness: steady options: " + problems.front());
  require_finite(att, "stiffness");
  Stiffness K{};
  const double steps[3] = {opt.step_hm, opt.step_angle, opt.step_angle};
  const double to_cols[3] = {1e-9, 1e-6, 1e-6};  // per nm, per urad
  for (int k = 0; k < 3; ++k) {
    BearingLoads b[2];
    for (int side = 0; side < 2; ++side) {
      Attitude a = att;
      const double d = side == 0 ? steps[k] : -steps[k];
      // Angles turn the slider about the load point (the pivot): hm moves so that the spacing there is kept.
      if (k == 0) a.hm += d;
      if (k == 1) a.pitch += d, a.hm -= d * (slider_.length - load.x);
      if (k == 2) a.roll += d, a.hm -= d * (0.5 * slider_.width - load.y);
      std::vector<double> Pk = P;
      b[side] = loads_at(a, load, Pk, opt.reynolds);
      if (!b[side].ok) throw NumericalError("stiffness: " + b[side].message);
    }
    // K(i, hm) = -dF_i/dhm (per nm toward the disk), K(i, angle) = dF_i/dangle, with F = (W, Mx, My): the
    // diagonal is positive for a stable bearing (CML Air manual 3.1.3.6).
    const double dW = (b[0].total_force() - b[1].total_force()) / (2 * steps[k]);
    const double dMx = (b[0].total_moment_x() - b[1].total_moment_x()) / (2 * steps[k]);
    const double dMy = (b[0].total_moment_y() - b[1].total_moment_y()) / (2 * steps[k]);
    const double sign = k == 0 ? -1.0 : 1.0;
    K[0][static_cast<std::size_t>(k)] = sign * dW * to_cols[k] / 9.80665e-3;
    K[1][static_cast<std::size_t>(k)] = sign * dMx * to_cols[k] / 1e-6;
    K[2][static_cast<std::size_t>(k)] = sign * dMy * to_cols[k] / 1e-6;
  }
  return K;
}

}  // namespace hdi::airbearing
