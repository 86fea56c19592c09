#include "fly_run.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "hdi/airbearing/bearing.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/units.hpp"
#include "hdi/simulation/result_writers.hpp"

namespace hdi::simulation::detail {
using namespace airbearing;

namespace {
// The film scale of a fixed-attitude problem: hm, or the smallest spacing when hm is ~0, or 10 nm.
double film_scale(const Attitude& a, double min_fh) {
  return std::abs(a.hm) > 1e-10 ? std::abs(a.hm) : min_fh > 1e-10 ? min_fh : 10e-9;
}
// The Reynolds problem of a run at an attitude on a grid, as the fixed-attitude path solves it: films below the
// contact floor raised to it when contact is allowed (the count of raised values in `clamped`).
ReynoldsProblem run_problem(const GridGeometry& geo, const SliderGeometry& g, const Attitude& a,
                            const DiskMotion& motion, const GasParams& gas, const FlowFactor& flow,
                            ConvectionScheme scheme, double href, bool allows_contact, std::size_t* clamped = nullptr) {
  ReynoldsProblem problem = make_bearing_problem(geo, g, a, motion, gas, FlowModel::Continuum, href);
  const std::size_t n = allows_contact ? clamp_film(problem.film, ExtraLoadSettings{}.film_floor / href) : 0;
  if (clamped) *clamped = n;
  problem.flow = flow;
  problem.scheme = scheme;
  return problem;
}

// A run's air bearing columns from the loads (fly-height and fixed-attitude runs alike).
void take_air_loads(FlyCaseResult& c, const BearingLoads& b) {
  c.force = b.force, c.force_pos = b.force_pos, c.force_neg = b.force_neg, c.xc = b.xc, c.yc = b.yc;
  c.pitch_torque = b.moment_x, c.roll_torque = b.moment_y, c.p_max = b.p_max;
  c.drag_x = b.drag_x, c.drag_y = b.drag_y;
  c.shear_pitch_torque = b.shear_moment_x, c.shear_roll_torque = b.shear_moment_y;
}

bool fail(FlyCaseResult& c, const std::string& why) {
  c.ok = false;
  c.status = one_line(why);
  return false;
}

void film_warning(const FlyCaseResult& c, std::size_t clamped, std::vector<std::string>& warnings) {
  if (clamped > 0)
    warnings.push_back(fmt::format("run {}: the slider touches the disk; {} film values were raised to the {:g} nm "
                                   "floor for the Reynolds solve",
                                   c.index, clamped, ExtraLoadSettings{}.film_floor * 1e9));
}
}  // namespace

SliderRuns::SliderRuns(const FlyCase& fc, const SensitivityCase& variant)
    : fc_(fc), slider_(variant.slider),
      surface_(std::make_unique<SurfaceModel>(variant.slider, surface_params_for(fc.models))),
      load_(load_for(fc, variant)), base_(variant.sign == 0) {
  if (fc_.contact.active()) base_contact_.emplace(*surface_, fc_.initial, fc_.contact);
}

// Built on first use: an adaptive fly-height run solves on grids of its own and never needs it.
const GridGeometry& SliderRuns::base_geometry() {
  if (!base_geometry_) base_geometry_.emplace(build_grid_geometry(*surface_, fc_.initial));
  return *base_geometry_;
}

const GridGeometry& SliderRuns::geometry_for(const core::Grid2D& grid) {
  run_geometries_.push_back(build_grid_geometry(*surface_, grid));
  return run_geometries_.back();
}

ContactLoads* SliderRuns::contact_for(const core::Grid2D& grid, const DiskMotion& motion) {
  if (!fc_.contact.active()) return nullptr;
  ContactLoads* cl = &*base_contact_;
  if (grid.x.nodes() != fc_.initial.x.nodes() || grid.y.nodes() != fc_.initial.y.nodes())
    cl = &run_contacts_.emplace_back(*surface_, grid, fc_.contact);
  cl->set_disk_motion(motion);
  return cl;
}

// Spacing at the points of interest and the exact minimum spacing over the slider, at an attitude.
void SliderRuns::spacing_min(FlyCaseResult& c, const Attitude& a) const {
  const auto m = surface_->min_spacing(a);
  c.min_fh = m.h, c.min_x = m.x, c.min_y = m.y;
  c.poi_fh.clear();
  for (const auto& p : slider_.points_of_interest) c.poi_fh.push_back(surface_->spacing(a, p.x, p.y));
}

// The contact and surface-force loads of a finished run at its attitude (with their maps under isave or when the
// job hands out its fields).
void SliderRuns::contact_results(FlyCaseResult& c, const ContactLoads* contact, const Attitude& a,
                                 RunOutput& output) const {
  if (!contact) return;
  const double xl = slider_.length / 2 + fc_.run.xf0, yl = slider_.width / 2 + fc_.run.yf0;
  const auto& e = output.contact.emplace(contact->evaluate(a, xl, yl, fc_.run.isave != 0 || fc_.keep_fields));
  c.has_contact = fc_.contact.asperity, c.has_imf = fc_.contact.surface_forces;
  c.contact_force = e.loads.contact_force, c.contact_pitch_torque = e.loads.contact_moment_x;
  c.contact_roll_torque = e.loads.contact_moment_y;
  c.imf_force = e.loads.imf_force, c.imf_pitch_torque = e.loads.imf_moment_x, c.imf_roll_torque = e.loads.imf_moment_y;
  c.friction_force = std::hypot(e.friction_x, e.friction_y);
  c.real_contact_area = e.real_area, c.contact_p_max = e.contact_p_max;
}

// What the writers print beside the loads: the centres of the positive and suction forces, and the film's shear
// (by the run's drag model) with its moment about z.
void SliderRuns::film_results(FlyCaseResult& c, const ReynoldsProblem& problem, double href, const GasParams& gas,
                              const core::Grid2D& grid, RunOutput& output) const {
  const auto& P = output.pressure;
  const std::size_t nx = grid.nx(), ny = grid.ny();
  const auto ex = grid.x.dual_edges(), ey = grid.y.dual_edges();
  double fp = 0, xp = 0, yp = 0, fn = 0, xn = 0, yn = 0;
  for (std::size_t j = 0; j < ny; ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const double f = (P[i + nx * j] - 1.0) * (ex[i + 1] - ex[i]) * (ey[j + 1] - ey[j]);
      if (f > 0) fp += f, xp += f * grid.x[i], yp += f * grid.y[j];
      if (f < 0) fn += f, xn += f * grid.x[i], yn += f * grid.y[j];
    }
  if (fp > 0) c.xc_pos = xp / fp, c.yc_pos = yp / fp;
  if (fn < 0) c.xc_neg = xn / fn, c.yc_neg = yn / fn;
  const auto& s = output.shear.emplace(film_shear(problem, P, gas.pressure, href, slider_.length, gas.viscosity,
                                                  air_temperature(fc_.run, c.altitude), drag_for(fc_.run)));
  c.yaw_torque = yaw_torque(s, grid, load_.x, load_.y);
  c.shear_force_x = s.force_x, c.shear_force_y = s.force_y;
}

bool SliderRuns::solve(FlyCaseResult& c, std::vector<std::string>& warnings, RunOutput& output) {
  // the previous run's adapted grids and solvers are done with
  output = RunOutput{};
  own_solver_.reset();
  adaptive_ = AdaptiveSteadyResult{};
  run_geometries_.clear(), run_contacts_.clear();
  const auto& run = fc_.run;
  const SliderGeometry& g = slider_;
  c.models = fc_.models;
  Attitude start = fc_.attitude;
  spacing_min(c, start);
  if (fc_.fly_height && !(c.min_fh > 0) && !fc_.allows_contact) {
    // The initial attitude is only where the search starts: lift it clear of the disk (2 nm at the lowest point,
    // pitch and roll kept) and say so.
    start.hm += 2e-9 - c.min_fh;
    warnings.push_back(fmt::format("run {}: the initial attitude touches the disk (spacing {:.3f} nm at x {:.4f} mm, "
                                   "y {:.4f} mm); the search starts from hm {:.3f} nm instead",
                                   c.index, c.min_fh * 1e9, c.min_x * 1e3, c.min_y * 1e3, start.hm * 1e9));
    spacing_min(c, start);
  }
  c.attitude = start;
  const auto gas = gas_for(run, c.altitude);
  output.gas = gas;
  if (!(c.min_fh > 0) && !fc_.allows_contact)
    return fail(c, fmt::format("failed: the slider touches the disk at this attitude (spacing {:.3f} nm at x {:.4f} "
                               "mm, y {:.4f} mm) and no contact model is active",
                               c.min_fh * 1e9, c.min_x * 1e3, c.min_y * 1e3));
  const DiskMotion motion{c.rpm * units::rpm, c.radius, c.skew_deg * units::deg, g.length / 2, g.width / 2};
  const FlowFactor flow = flow_for(run);
  const ConvectionScheme scheme = scheme_for(run.ischeme);
  if (fc_.fly_height) {
    SteadyOptions so;
    so.load_tolerance = run.emax;  // in (0, 0.1], checked when read
    so.reynolds = fc_.solver;
    const SteadySolver* solver = nullptr;
    const ContactLoads* contact = nullptr;
    SteadyReport sr;
    const core::Grid2D* grid = &fc_.initial;
    AdaptiveSteadyOptions ao;
    ao.passes = fc_.adapt_passes;
    ao.grid = fc_.adapt_options;
    // Every solver of the run gets the case's drag and contact loads; `contact` follows the answer's grid, so the
    // error estimate's coarse solver (configure_coarse) leaves it alone.
    auto configure_coarse = [&](SteadySolver& s) -> ContactLoads* {
      s.set_drag(drag_for(run));
      ContactLoads* cl = contact_for(s.grid().grid, motion);
      if (cl) s.set_extra_loads(cl->model(), cl->settings());
      return cl;
    };
    auto configure = [&](SteadySolver& s) {
      if (auto* cl = configure_coarse(s)) contact = cl;
    };
    AttitudeError error;
    airbearing::WallResolution walls;
    // With an accuracy asked for, the grid is refined (a node between every two) until the estimate meets it.
    std::optional<core::Grid2D> refined;
    for (Attitude from = start;;) {
      const core::Grid2D& initial = refined ? *refined : fc_.initial;
      if (fc_.adaptive) {
        ao.estimate_error = false;  // estimated below, with the coarse solver's own loads
        adaptive_ = solve_steady_adaptive(*surface_, g, initial, motion, gas, flow, scheme, from, load_, so, ao,
                                          configure);
        sr = adaptive_.report;
        solver = adaptive_.solver.get();
        grid = &adaptive_.grid();
        c.adapted = adaptive_.passes.size() > 1;
        if (sr.converged()) {
          SteadyReport cost;
          error = estimate_attitude_error(*surface_, g, *grid, solver->last_pressure(), sr, ao.passes > 0, motion, gas,
                                          flow, scheme, load_, so, ao, configure_coarse, &cost);
          sr.reynolds_solves += cost.reynolds_solves, sr.cycles += cost.cycles, sr.seconds += cost.seconds;
        }
      } else {
        own_solver_ = std::make_unique<SteadySolver>(refined ? geometry_for(initial) : base_geometry(), g, motion, gas,
                                                     flow, scheme);
        configure(*own_solver_);
        sr = own_solver_->solve(from, load_, so);
        solver = own_solver_.get();
        grid = &solver->grid().grid;
        if (sr.converged()) {
          SteadyReport cost;
          error = estimate_attitude_error(*surface_, g, initial, solver->last_pressure(), sr, false, motion, gas, flow,
                                          scheme, load_, so, ao, configure_coarse, &cost);
          sr.reynolds_solves += cost.reynolds_solves, sr.cycles += cost.cycles, sr.seconds += cost.seconds;
        }
      }
      walls = airbearing::check_wall_resolution(*grid, g, ao.grid.wall_film_fraction, &sr.attitude);
      if (!sr.converged() || !(fc_.accuracy > 0)) break;
      // Under-resolved walls: the estimate cannot see their error, so the accuracy is not known to be met.
      const double rel = walls.unresolved ? std::numeric_limits<double>::infinity() : error.relative(sr.attitude);
      if (rel <= fc_.accuracy) break;
      const std::size_t nx = 2 * initial.nx() - 1, ny = 2 * initial.ny() - 1;
      if (std::max(nx, ny) > fc_.accuracy_max_nodes) {
        warnings.push_back(fmt::format("run {}: accuracy {:g} not reached on the {} x {} grid (estimate {:.2g}{}); the "
                                       "next grid, {} x {}, is beyond the {} nodes a side allowed",
                                       c.index, fc_.accuracy, initial.nx(), initial.ny(), rel,
                                       error.valid ? (walls.unresolved ? ", " + walls.note() : "") : ", " + error.note,
                                       nx, ny, fc_.accuracy_max_nodes));
        break;
      }
      auto midpoints = [](const core::Grid1D& a) {
        std::vector<double> v;
        for (std::size_t i = 0; i < a.size(); ++i) {
          v.push_back(a[i]);
          if (i + 1 < a.size()) v.push_back(0.5 * (a[i] + a[i + 1]));
        }
        return core::Grid1D(v);
      };
      refined = core::Grid2D{midpoints(initial.x), midpoints(initial.y)};
      from = sr.attitude;
      c.refinements++;
    }
    if (error.valid) c.err_hm = error.hm, c.err_pitch = error.pitch, c.err_roll = error.roll;
    else if (sr.converged()) c.error_note = error.note;
    if (walls.unresolved) c.error_note += (c.error_note.empty() ? "" : "; ") + walls.note();
    c.grid_nx = grid->nx(), c.grid_ny = grid->ny();
    c.solved_attitude = true;
    c.attitude = sr.attitude;
    c.imbalance = sr.imbalance, c.attitude_iterations = sr.iterations, c.reynolds_solves = sr.reynolds_solves;
    c.iterations = sr.cycles, c.seconds = sr.seconds, c.residual = sr.loads.reynolds.residual;
    const Attitude solved = sr.attitude;
    spacing_min(c, solved);
    if (!sr.converged())
      return fail(c, fmt::format("failed: attitude not found ({}; imbalance {:.2e})", sr.message, sr.imbalance));
    c.ok = true;
    c.status = "converged";
    const auto& b = sr.loads;
    take_air_loads(c, b);
    contact_results(c, contact, solved, output);
    film_warning(c, b.film_clamped, warnings);
    output.pressure = solver->last_pressure();
    if (run.istiff && base_) {
      try {
        c.stiffness = solver->stiffness(solved, load_, output.pressure, so);
        c.has_stiffness = true;
      } catch (const Error& e) {
        warnings.push_back(fmt::format("run {}: stiffness not computed: {}", c.index, one_line(e.what())));
      }
    }
    if (!fc_.adaptive) warm_ = output.pressure;
    output.grid = grid;
    // the solver keeps no problem of its own at the solved attitude: one is made for the film's shear and flow
    const double href = film_scale(solved, c.min_fh);
    film_results(c, run_problem(solver->grid(), g, solved, motion, gas, flow, scheme, href, fc_.allows_contact), href,
                 gas, *grid, output);
    return true;
  }
  // Fixed attitude: solve on the initial grid; with iadpt, adapt to that solution and solve again.
  const Attitude& att = fc_.attitude;
  const double href = film_scale(att, c.min_fh);
  const GridGeometry* geo = &base_geometry();
  std::vector<double> Pf = fc_.adaptive ? std::vector<double>{} : warm_;
  ReynoldsProblem problem;
  SolveReport rep;
  std::size_t clamped = 0;
  for (int pass = 0; pass <= (fc_.adaptive ? fc_.adapt_passes : 0); ++pass) {
    if (pass > 0) {
      geo = &geometry_for(adapt_grid(geo->grid, Pf, fc_.initial.nx(), fc_.initial.ny(), g, fc_.adapt_options, &att));
      Pf.clear();
      c.adapted = true;
    }
    try {
      problem = run_problem(*geo, g, att, motion, gas, flow, scheme, href, fc_.allows_contact, &clamped);
    } catch (const ConfigError& e) {
      warm_.clear();
      return fail(c, fmt::format("failed: {}", e.what()));
    }
    rep = solve_reynolds(problem, Pf, fc_.solver);
    c.iterations += rep.iterations, c.seconds += rep.seconds;
    c.residual = rep.residual;
    if (!rep.converged()) {
      warm_.clear();
      return fail(c, fmt::format("failed: the Reynolds solver {} (residual {:.2e}) {}", to_string(rep.status),
                                 rep.residual, rep.message));
    }
  }
  c.ok = true;
  c.status = "converged";
  BearingLoads b;
  set_air_bearing_loads(ReynoldsOperator(problem), Pf, g, gas, href, load_, b, drag_for(run));
  take_air_loads(c, b);
  ContactLoads* fixed_contact = contact_for(geo->grid, motion);
  contact_results(c, fixed_contact, att, output);
  film_warning(c, clamped, warnings);
  if (run.istiff && base_) {
    // The stiffness at the given attitude, as a fly-height run gives it at the solved one.
    try {
      SteadySolver stiff(*geo, g, motion, gas, flow, scheme);
      stiff.set_drag(drag_for(run));
      if (fixed_contact) stiff.set_extra_loads(fixed_contact->model(), fixed_contact->settings());
      SteadyOptions so;
      so.reynolds = fc_.solver;
      c.stiffness = stiff.stiffness(att, load_, Pf, so);
      c.has_stiffness = true;
    } catch (const Error& e) {
      warnings.push_back(fmt::format("run {}: stiffness not computed: {}", c.index, one_line(e.what())));
    }
  }
  if (!fc_.adaptive) warm_ = Pf;
  output.grid = &geo->grid;
  c.grid_nx = geo->grid.nx(), c.grid_ny = geo->grid.ny();
  output.pressure = std::move(Pf);
  film_results(c, problem, href, gas, geo->grid, output);
  return true;
}

}  // namespace hdi::simulation::detail
