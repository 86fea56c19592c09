#pragma once
/// \file From slider geometry and operating conditions to a normalized Reynolds problem: film data at an attitude
/// and the bearing numbers of the disk velocity field.
#include "hdi/airbearing/gas.hpp"
#include "hdi/airbearing/geometry.hpp"
#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/reynolds.hpp"

namespace hdi::airbearing {

/// Rigid rotation of the disk under the slider, in the slider frame of docs/geometry.md.
/// At the reference point (x_ref, y_ref) the disk is at `radius` from the spindle and moves with speed
/// omega * radius at the skew angle: U = omega radius (cos s, -sin s), so positive skew carries air from the outer
/// leading edge toward the inner trailing edge (the CML Air static convention). Elsewhere U = omega x (p - C) with
/// the spindle centre C = ref - radius (sin s, cos s).
struct DiskMotion {
  double omega = 0.0;   ///< disk angular speed [rad/s], > 0
  double radius = 0.0;  ///< radius of the reference point [m], > 0
  double skew = 0.0;    ///< skew angle [rad], CML Air static sign convention
  double x_ref = 0.0;   ///< reference point x [m] (the slider centre by default in the facade)
  double y_ref = 0.0;   ///< reference point y [m]
  /// Disk surface velocity at (x, y) [m/s].
  Point2 velocity(double x, double y) const;
  /// The spindle centre C in the slider frame [m].
  Point2 spindle_centre() const;
};

/// Normalized film data of a grid at an attitude: H = h / hm from the exact cell and face moments.
FilmField film_from_geometry(const GridGeometry& geometry, const Attitude& attitude, double length, double width,
                             double hm);

/// Raises every control-volume and face film value below `floor` (normalized like the film, > 0) to it: H to
/// floor, H^3 to floor^3. The rule for a slider touching the disk: the Reynolds film is the larger of the mean
/// spacing and the floor, per control volume and per face (not pointwise inside them). Returns how many values
/// were raised.
std::size_t clamp_film(FilmField& film, double floor);

/// Fills lambda_x / lambda_y of a problem on the grid (physical coordinates) from the disk motion:
/// Lambda = 6 mu U L / (pa hm^2) at every face centre.
void set_bearing_numbers(ReynoldsProblem& problem, const core::Grid2D& grid, const DiskMotion& motion,
                         const GasParams& gas, double hm, double length);

/// Builds the normalized problem of a slider at an attitude: grid scaled by the length, film from the moments,
/// bearing numbers from the motion, D0 from the gas (the flow model as given).
ReynoldsProblem make_bearing_problem(const GridGeometry& geometry, const SliderGeometry& slider,
                                     const Attitude& attitude, const DiskMotion& motion, const GasParams& gas,
                                     FlowModel flow, double hm_scale);

}  // namespace hdi::airbearing
