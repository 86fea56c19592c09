#pragma once
/// \file Quasi-static elastic slider-disk contact of the CML L/UL/shock simulator 5.1 (manual sec. 1 item 4;
/// Bhargava & Bogy, "A new boundary element method based quasi-static elastic contact model for head disk
/// contact", CML report 2006-010): the contact pressure on a reduced grid of the interfering region such that the
/// deformed gap vanishes where there is pressure, with tensile points removed iteratively.
///
/// Both bodies are elastic half-spaces with composite modulus E* (1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2). A uniform
/// pressure p on the rectangle [x1, x2] x [y1, y2] moves the surfaces apart at (x, y) by (Love 1929; Johnson,
/// Contact Mechanics, eq. 3.25)
///     w = p / (pi E*) [G(X2, Y2) - G(X1, Y2) - G(X2, Y1) + G(X1, Y1)],  X = x' - x, Y = y' - y,
///     G(X, Y) = X asinh(Y / |X|) + Y asinh(X / |Y|)   (a term is 0 where its denominator is 0).
/// Collocation at the cell centroids gives C p = -h on the contact set (deformed gap h + C p = 0). Contact can only
/// occur where h < 0 (C >= 0 and p >= 0 only open the gap), so the unknowns are the interfering cells, merged into
/// k x k blocks (area-averaged clearance) until there are at most max_unknowns ("reduced grid"). The active set
/// starts as all interfering blocks; each iteration solves the dense system (Eigen LU), removes every block with
/// tensile pressure, and re-adds removed blocks whose deformed gap has become negative, until neither happens.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "hdi/contact/cells.hpp"
#include "hdi/core/field.hpp"
#include "hdi/core/grid.hpp"

namespace hdi::contact {

/// Parameters of the elastic contact model.
struct ElasticContactParams {
  double elastic_modulus = 100e9;     ///< composite modulus E* [Pa], > 0
  double friction_coefficient = 0.0;  ///< Coulomb friction coefficient, >= 0
  std::size_t max_unknowns = 2500;    ///< largest reduced grid (dense LU: ~n^3/1.5 flops), >= 1
  int max_iterations = 200;           ///< active-set iteration limit, >= 1
  /// Lists every problem (empty when valid).
  std::vector<std::string> validate() const;
};

/// Influence coefficient: surface separation [m] at (x, y) per unit pressure [Pa] on the rectangle
/// [x1, x2] x [y1, y2], for composite modulus e_star [Pa].
double rectangle_influence(double x, double y, double x1, double x2, double y1, double y2, double e_star);

/// Result of the elastic contact model: the contact result plus the reduced grid used.
struct ElasticContactResult {
  ContactResult contact;       ///< pressure map (storage i + nx j) and resultants
  std::size_t block_size = 1;  ///< block size k of the reduced grid (1: full resolution)
  std::size_t unknowns = 0;    ///< interfering blocks (unknowns of the reduced grid)
};

/// The 5.1 quasi-static elastic contact model on a tensor grid of rectangular cells.
class ElasticContact {
 public:
  /// Validates (ConfigError listing every problem).
  explicit ElasticContact(ElasticContactParams params);
  /// Contact pressure on the cells of a tensor grid: edges.x / edges.y are the cell edges, clearance(i, j) the
  /// (cell-averaged) clearance [m] of cell [x_i, x_i+1] x [y_j, y_j+1]. velocity is the direction of the disk
  /// velocity relative to the slider (friction). The pressure map has storage i + nx j like the clearance.
  /// max_pressure is the largest block pressure; iterations the active-set iterations; status NotConverged if the
  /// limit was reached.
  ElasticContactResult evaluate(const core::Grid2D& edges, const core::Field2D& clearance, const MomentPoint& point = {},
                         std::array<double, 2> velocity = {1.0, 0.0}) const;
  /// The parameters in use.
  const ElasticContactParams& params() const noexcept { return params_; }

 private:
  ElasticContactParams params_;
};

}  // namespace hdi::contact
