#pragma once
/// \file The generalized compressible Reynolds equation (physics.md), finite volumes on a node-centred tensor grid:
///     div(Q P H^3 grad P) = div(Lambda P H) + sigma d(PH)/dT
/// in normalized form: P = p/pa, H = h/hm, X = x/L, Y = y/L, Lambda = 6 mu U L / (pa hm^2) (a vector field, the
/// disk velocity varies over the slider), sigma = 12 mu omega L^2 / (pa hm^2), T = omega t.
/// The Poiseuille term is the diffusion, the Couette term the convection of a convection-diffusion problem in P;
/// faces use Patankar's A(|Pe|) weighting (power law by default). The time term is backward Euler or BDF2 on PH.
/// Two solvers work on the same discrete equations: FAS multigrid with alternating Newton line relaxation, and
/// Newton with a sparse direct factorization (UMFPACK), the robust fallback and the cross-check.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hdi/airbearing/gas.hpp"
#include "hdi/airbearing/models.hpp"
#include "hdi/core/field.hpp"
#include "hdi/core/grid.hpp"

namespace hdi::airbearing {

/// Weighting of the Couette (convection) term at a face: A(|Pe|) of Patankar (1980), table 5.2.
enum class ConvectionScheme { PowerLaw, Upwind, Hybrid, Central, Exponential };
const char* to_string(ConvectionScheme s);
ConvectionScheme convection_scheme_from_string(const std::string& name);

/// Time discretization of sigma d(PH)/dT.
enum class TimeScheme { BackwardEuler, Bdf2 };

/// Condition on one side of the bearing: ambient pressure (P = 1) or symmetry (no flow through the side).
enum class BoundaryKind { Ambient, Symmetry };

/// Normalized film data on a node-centred grid. Control volume of node (i, j) spans the dual edges; the east face
/// of node (i, j) (i < nx-1) lies between nodes (i, j) and (i+1, j); the north face (j < ny-1) between (i, j) and
/// (i, j+1).
struct FilmField {
  std::vector<double> cell;     ///< control-volume mean of H, index i + nx j
  std::vector<double> east_h;   ///< face mean of H on east faces, index i + (nx-1) j (Couette flux)
  std::vector<double> east_h3;  ///< face conductance H^3 on east faces (Poiseuille flux)
  std::vector<double> north_h;  ///< face mean of H on north faces, index i + nx j
  std::vector<double> north_h3; ///< face conductance H^3 on north faces
};

/// Film data from a nodal H field supplied by the caller: cell values are the nodal ones, face H the mean of the
/// two nodes, face H^3 the harmonic mean of the nodal H^3 (flux continuity across a coefficient jump).
FilmField film_from_nodes(const core::Grid2D& grid, const core::Field2D& H);

/// One steady or transient Reynolds problem on one grid, all in normalized units.
struct ReynoldsProblem {
  core::Grid2D grid;                  ///< node coordinates X = x/L, Y = y/L
  FilmField film;                     ///< H = h/hm at the new time level
  std::vector<double> lambda_x;       ///< Lambda_x on east faces (index as FilmField::east_h)
  std::vector<double> lambda_y;       ///< Lambda_y on north faces (index as FilmField::north_h)
  FlowFactor flow;                    ///< Q(D)
  double D0 = 1.0;                    ///< inverse Knudsen number at P = H = 1: (sqrt(pi)/2) hm / lambda
  ConvectionScheme scheme = ConvectionScheme::PowerLaw;
  BoundaryKind west = BoundaryKind::Ambient, east = BoundaryKind::Ambient;    ///< X = X0 and X = X1 sides
  BoundaryKind south = BoundaryKind::Ambient, north = BoundaryKind::Ambient;  ///< Y = Y0 and Y = Y1 sides
  // Transient terms (sigma = 0: steady).
  double sigma = 0.0;                 ///< squeeze number
  double dt = 0.0;                    ///< time step in T
  TimeScheme time_scheme = TimeScheme::BackwardEuler;
  std::vector<double> mass_old;       ///< P H (control-volume mean) at the previous step, per node
  std::vector<double> mass_older;     ///< P H two steps back (BDF2 only)
  std::vector<double> source;         ///< optional mass source per control volume (integrated), e.g. manufactured

  /// Uniform Lambda (e.g. a slider aligned with the flow): fills lambda_x, lambda_y.
  void set_uniform_bearing_number(double lx, double ly);
  /// Lists every problem (sizes, signs, non-finite data).
  std::vector<std::string> validate() const;
};

/// Outcome of a solve; non-convergence is a status, never an exception.
struct SolveReport {
  enum class Status { Converged, MaxIterations, Diverged, Invalid };
  Status status = Status::Invalid;
  int iterations = 0;               ///< V-cycles (multigrid) or Newton steps (direct)
  double residual = 0.0;            ///< final relative residual ||R(P)|| / ||R(1)||
  std::vector<double> history;      ///< relative residual after each iteration
  double seconds = 0.0;             ///< wall time
  std::string message;
  bool converged() const { return status == Status::Converged; }
};
const char* to_string(SolveReport::Status s);

/// Solver selection and controls.
struct SolverOptions {
  enum class Method { Multigrid, Direct };
  Method method = Method::Multigrid;
  double tolerance = 1e-8;      ///< relative residual to reach
  int max_iterations = 60;      ///< V-cycles or Newton steps
  /// Multigrid: at least this many whole V-cycles even if the start already meets the tolerance (the FMG pass of a
  /// cold start counts as one); the pressure each of them returns is measured and may end the solve. The chord
  /// iteration of the steady solver asks for 1 after each attitude update, so that the pressure, and the loads taken
  /// from it, follow the new film. A warm start is then not measured before its first cycle (SolveReport::history
  /// holds, for such a cycle, its measure point after pre-smoothing and then the residual of its result).
  int min_iterations = 0;
  int pre_smooth = 1;           ///< alternating line sweeps before the coarse correction
  int post_smooth = 1;          ///< ... and after
  int max_levels = 12;          ///< multigrid levels at most (including the finest)
  int cycle_index = 1;          ///< 1: V-cycles, 2: W-cycles (each coarse level visited twice)
  int coarsest_nodes = 9;       ///< stop coarsening when a direction has no more nodes than this
  bool full_multigrid = true;   ///< start from the coarsest level when the initial guess is cold (P = 1)
  /// If multigrid stalls or diverges, solve again with Newton + the direct solver (the report says so).
  bool fallback_to_direct = true;
  /// Local relaxation: after each pre-smoothing on every level but the coarsest, the nodes holding more than this
  /// share of the level's squared residual (the largest of them, largest first: one per 1024 nodes of the level,
  /// at least 4 and at most local_centres) each get the 5 x 5 patch around them solved by local_steps Newton steps
  /// with a dense factorization (the pressures around the patch held). Residuals that concentrated are local (on
  /// tfc3, at an oblique corner of the deep recess and along steps lying just off a face), and line sweeps and
  /// coarse corrections remove them slowly. local_share 0, local_centres 0 or local_steps 0 turns it off.
  double local_share = 0.003;
  int local_centres = 64;
  int local_steps = 1;
  /// Threads for the line sweeps and residuals (0: OpenMP's default, all cores unless OMP_NUM_THREADS says less).
  int threads = 0;
  /// On levels with at least `block_min_nodes` nodes, each line sweep is cut into `sweep_blocks` blocks of
  /// consecutive lines that are relaxed concurrently, each block's first line seeing the pressures of the block
  /// before as they were when the sweep began. The cut depends on these two settings only, never on the number of
  /// threads, so the answer is the same with any thread count. 1 sweeps every level as one block.
  int sweep_blocks = 2;
  int block_min_nodes = 4096;
  /// What is wrong with the settings (empty if nothing): solve_reynolds refuses such options as Invalid.
  std::vector<std::string> validate() const;
};

/// Discrete operator of a problem: residuals, Jacobian, forces. Shared by both solvers.
class ReynoldsOperator {
 public:
  explicit ReynoldsOperator(const ReynoldsProblem& problem);  ///< throws ConfigError on an invalid problem
  explicit ReynoldsOperator(ReynoldsProblem&& problem);       ///< the same, taking the problem over
  /// The same, referring to the caller's problem instead of a copy; it must outlive the operator.
  struct Borrow {};
  ReynoldsOperator(const ReynoldsProblem& problem, Borrow);
  const ReynoldsProblem& problem() const { return p_; }
  std::size_t nx() const { return nx_; }
  std::size_t ny() const { return ny_; }
  /// True for nodes whose pressure is fixed (ambient sides).
  bool fixed(std::size_t i, std::size_t j) const { return fixed_[i + nx_ * j] != 0; }
  /// Control-volume area of node n (normalized).
  double area(std::size_t n) const { return area_[n]; }
  /// Residual of every node (fixed nodes: P - 1); `source` (may be empty) is subtracted (FAS). `threads` > 1 splits
  /// the rows over that many OpenMP threads (the result is the same).
  void residual(const std::vector<double>& P, std::vector<double>& R, const std::vector<double>& source = {},
                int threads = 1) const;
  /// Euclidean norm of the residual over the unknown nodes.
  double residual_norm(const std::vector<double>& P, const std::vector<double>& source = {}, int threads = 1) const;
  /// One Gauss-Seidel sweep of Newton line relaxation along x lines (dir 0) or y lines (dir 1). With blocks > 1 the
  /// lines are cut into that many blocks of consecutive lines (at least 4 lines each) relaxed independently, on up
  /// to `threads` OpenMP threads: each block's first line sees the pressures of the line before it as they were when
  /// the sweep began. The result depends on `blocks`, not on `threads`.
  void relax_lines(std::vector<double>& P, int dir, const std::vector<double>& source, int blocks = 1,
                   int threads = 1) const;
  /// Throws ConfigError unless P has nx * ny values and `source` is empty or has as many: the functions above and
  /// below that take whole fields (residual, relax_lines, jacobian, boundary_outflow, pressure_forces, flow_fields,
  /// slider_drag) check this on entry.
  void check_field(const std::vector<double>& P, const std::vector<double>& source, const char* who) const;
  /// Residual of one unknown node (as `residual` gives it) and its derivatives with respect to that node's P
  /// (d[0]) and to its west, east, south and north neighbours' (d[1..4], 0 where there is none). For inner loops:
  /// i < nx, j < ny and the sizes of P and source are the caller's to keep (not checked; nor in east_flux and
  /// north_flux, whose face (i, j) needs i + 1 < nx, respectively j + 1 < ny).
  double node_residual(const std::vector<double>& P, std::size_t i, std::size_t j, const std::vector<double>& source,
                       double d[5]) const;
  /// Jacobian in triplet form (row, col, value), fixed rows are identity.
  void jacobian(const std::vector<double>& P, std::vector<int>& rows, std::vector<int>& cols,
                std::vector<double>& vals) const;
  /// Net outflow of P H-mass through the bearing sides (normalized), for conservation checks.
  double boundary_outflow(const std::vector<double>& P) const;

  struct Flux {
    double J, dJa, dJb;
  };
  Flux east_flux(const std::vector<double>& P, std::size_t i, std::size_t j) const;
  Flux north_flux(const std::vector<double>& P, std::size_t i, std::size_t j) const;

 private:
  Flux face(double Pa, double Pb, double F, double Dh, double c, double ds) const;
  void init();
  double time_coefficient() const;
  void add_node_terms(const double* P, std::size_t n, const std::vector<double>& source, double c, double& r,
                      double& d) const;
  std::unique_ptr<const ReynoldsProblem> own_;  // the problem, unless borrowed
  const ReynoldsProblem& p_;
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<unsigned char> fixed_;  // 1 for nodes on ambient sides
  std::vector<double> area_, dx_, dy_, sx_, sy_;  // CV areas, node spacings, CV side lengths
  std::vector<double> idx_, idy_;  // reciprocal node spacings
  Flux east_face(const double* P, std::size_t i, std::size_t j) const;
  Flux north_face(const double* P, std::size_t i, std::size_t j) const;
  // Relaxes lines [l0, l1) of direction dir in P (which must hold the old pressures of line l0 - 1 and l1).
  void relax_block(double* P, int dir, const std::vector<double>& source, std::size_t l0, std::size_t l1) const;
};

/// Solves a problem; P holds the initial guess (size nx*ny, or empty for P = 1) and receives the solution.
SolveReport solve_reynolds(const ReynoldsProblem& problem, std::vector<double>& P, const SolverOptions& options = {});
/// The same with an operator the caller already has (it becomes the finest multigrid level and can then give the
/// forces without being built again: at 513^2 an operator costs about half a V-cycle).
SolveReport solve_reynolds(const ReynoldsOperator& op, std::vector<double>& P, const SolverOptions& options = {});

/// Pressure forces of a solution, normalized: integral of (P - 1) over the bearing and its centre.
struct PressureForces {
  double total = 0, positive = 0, negative = 0;  ///< integrals of (P-1), max(P-1, 0), min(P-1, 0) [L^2 pa units]
  double x_center = 0, y_center = 0;             ///< centre of the total force (normalized coordinates)
  double x_center_pos = 0, y_center_pos = 0, x_center_neg = 0, y_center_neg = 0;
  double first_x = 0, first_y = 0;               ///< integrals of (P-1) X and (P-1) Y
  /// Integral of (P-1)(X - x0) (axis 0, the pitch moment arm) or (P-1)(Y - y0) (axis 1, roll).
  double moment_about(double x0, double y0, int axis) const {
    return axis == 0 ? first_x - total * x0 : first_y - total * y0;
  }
  double p_max = 1;                              ///< largest P
};
PressureForces pressure_forces(const ReynoldsOperator& op, const std::vector<double>& P);

/// Which drag, and the reference's slip coefficient.
struct DragSettings {
  DragModel model = DragModel::Consistent;
  /// sigma = (2 - alpha) / alpha of DragModel::Reference's Couette slip (alpha: the accommodation coefficient);
  /// DragModel::Consistent takes its slip from the first-order form with the local Knudsen number.
  double slip_sigma = 1.0;
};
/// Mass flow and shear of a solution, normalized. Shear on the slider surface in units of pa hm / L:
/// Couette -Lambda / (6 H (1 + 2 Kn)) (first-order slip form, used for every flow model: it joins the continuum
/// mu U / h and the free-molecular limit p U / sqrt(2 pi R T), and stays finite on a clamped contact film) and Poiseuille
/// (H / 2) dP/dX, at the face centres between nodes (the reference's CShear / PShear placement).
struct FlowFields {
  std::vector<double> east_flow, north_flow;            ///< P H mass flow through each face (flux J)
  std::vector<double> couette_x, poiseuille_x;          ///< on east faces
  std::vector<double> couette_y, poiseuille_y;          ///< on north faces
  double shear_force_x = 0, shear_force_y = 0;          ///< integrals of the total shear over the bearing
};
/// With DragModel::Reference in `drag` the Couette shear takes the reference's ambient slip
/// -Lambda / (6 H (1 + 2 sigma Kn_a)) (slider_drag), so that the fields add up to that drag.
FlowFields flow_fields(const ReynoldsOperator& op, const std::vector<double>& P, const DragSettings& drag = {});

/// Air drag on the slider, normalized (units pa hm L): the whole in-plane force of the film on the slider, positive
/// along +X / +Y (the disk drags the slider along with it). It is the film's shear on the slider surface,
/// Lambda / (6 H (1 + 2 Kn)) - (H / 2) grad P, plus the in-plane push of the pressure on the slider's inclined and
/// stepped parts, -integral (P - 1) grad H = integral H grad P (by parts, P = 1 on the sides), so per component
/// Lambda / (6 H (1 + 2 Kn)) + (H / 2) grad P: the film's traction on the disk, reversed (the film carries no net
/// force). Face values as in FlowFields, without building the fields.
///
/// DragModel::Reference (the reference static solver's, measured by running it, issue 19): the viscous stress on the
/// slider surface only, Couette part Lambda / (6 H (1 + 2 sigma Kn_a)) with the AMBIENT Knudsen number
/// Kn_a = lambda_a / h (not scaled by the local pressure) and sigma = (2 - alpha) / alpha, Poiseuille part
/// -(H / 2) grad P; the pressure's push on steps and inclines is left out.
struct SliderDrag {
  double x = 0, y = 0;
};
SliderDrag slider_drag(const ReynoldsOperator& op, const std::vector<double>& P, const DragSettings& settings = {});

}  // namespace hdi::airbearing
