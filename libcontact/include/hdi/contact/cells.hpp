#pragma once
/// \file The cells a contact model is evaluated on (any grid), the point moments are taken about, and the
/// result every contact model returns.
///
/// Frame: x, y in the caller's in-plane frame (the facade uses the slider frame), z normal to the disk and
/// pointing from the disk towards the slider. A positive pressure pushes the slider away from the disk. The force
/// on cell i is F_i = (mu p_i A_i u_ix, mu p_i A_i u_iy, p_i A_i), with u_i the unit direction of the disk
/// velocity relative to the slider at the cell (Coulomb friction drags the slider along with the disk; only the
/// contact models add friction). Moments are M = sum_i r_i x F_i with the arm r_i = (x_i - x0, y_i - y0, -z0):
///     M_x = sum (y_i - y0) p_i A_i + z0 F_fy,   M_y = -sum (x_i - x0) p_i A_i - z0 F_fx,
///     M_z = sum (x_i - x0) F_fy,i - (y_i - y0) F_fx,i,
/// so friction, acting in the contact plane, adds a moment z0 x F_f through the height z0 of the moment point above
/// the contact plane (e.g. the slider's mass centre or the dimple above the air bearing surface).
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "hdi/core/grid.hpp"

namespace hdi::contact {

/// Per-cell input of a contact model: clearance, area, centroid, and optionally radius and disk velocity.
struct ContactCells {
  std::span<const double> clearance;   ///< local clearance h [m] per cell (negative: interference)
  std::span<const double> area;        ///< cell area [m^2], > 0
  std::span<const double> x;           ///< centroid x [m]
  std::span<const double> y;           ///< centroid y [m]
  std::span<const double> radius;      ///< radial position of the cell on the disk [m]; empty: one zone everywhere
  std::span<const double> velocity_x;  ///< disk velocity relative to the slider, x [any unit]; empty: uniform
  std::span<const double> velocity_y;  ///< disk velocity relative to the slider, y [any unit]; empty: uniform
  std::array<double, 2> uniform_velocity{1.0, 0.0};  ///< direction used when velocity_x/y are empty (normalized)
  /// Number of cells (the length of clearance).
  std::size_t size() const noexcept { return clearance.size(); }
  /// Lists every problem: lengths that differ from clearance, non-positive or non-finite areas, NaN or -inf
  /// clearance (+inf is allowed and means out of reach).
  std::vector<std::string> validate() const;
  /// Unit direction of the disk velocity at cell i ({0, 0} where the velocity is zero).
  std::array<double, 2> direction(std::size_t i) const;
};

/// The point moments are taken about.
struct MomentPoint {
  double x = 0.0;       ///< [m]
  double y = 0.0;       ///< [m]
  double height = 0.0;  ///< height z0 of the point above the contact plane [m]: the moment arm of friction
};

/// Outcome of a contact evaluation.
enum class ContactStatus {
  NoContact,     ///< no cell carries pressure
  Contact,       ///< pressure on at least one cell
  Gated,         ///< asperity contact switched off because the clearance is above the glide height
  NotConverged,  ///< the elastic contact iteration hit its limit; the result is the last iterate
};

/// Printable name of a status.
const char* to_string(ContactStatus s);

/// What a contact model returns: pressure map and its resultants.
struct ContactResult {
  ContactStatus status = ContactStatus::NoContact;  ///< see ContactStatus
  std::vector<double> pressure;                     ///< [Pa] per cell, positive pushes the slider off the disk
  double force = 0.0;                               ///< normal force sum p A [N]
  std::array<double, 2> friction{};                 ///< friction force on the slider, x and y [N]
  std::array<double, 3> moment{};                   ///< moment about the MomentPoint, x y z components [N m]
  double real_area = 0.0;                           ///< real contact area [m^2] (0 for non-contact forces)
  double max_pressure = 0.0;                        ///< largest contact pressure [Pa] (model-specific, see model)
  std::size_t active_cells = 0;                     ///< cells with non-zero pressure
  int iterations = 0;                               ///< solver iterations (elastic contact model), else 0
  std::string message;                              ///< human-readable note (gating, convergence)
};

/// Integrates result.pressure over the cells into force, friction (coefficient mu along the local disk velocity),
/// moments and active cell count, as the file comment defines them. Leaves real_area and max_pressure alone.
void integrate_pressure(const ContactCells& cells, const MomentPoint& point, double friction_coefficient,
                        ContactResult& result);

/// Owning storage of cell areas and centroids, e.g. of the node-centred control volumes of a tensor grid.
struct CellLayout {
  std::vector<double> area;  ///< [m^2]
  std::vector<double> x;     ///< [m]
  std::vector<double> y;     ///< [m]
  /// The node-centred dual cells of a grid (node (i, j) at storage index i + nx j, as core::Field2D).
  static CellLayout node_centred(const core::Grid2D& grid);
  /// Cells of this layout with the given clearance (same length and order).
  ContactCells cells(std::span<const double> clearance) const;
};

}  // namespace hdi::contact
