#pragma once
/// \file Statistical asperity contact of a rough disk with Gaussian summit heights: Greenwood-Williamson (GW,
/// Greenwood & Williamson 1966) and the Chang-Etsion-Bogy elastic-plastic model (CEB, Chang, Etsion & Bogy 1987),
/// over any number of radial roughness zones with glide-height gating, and Coulomb friction (CML dynamic simulator
/// 4.21 sec. 3.2.12, L/UL simulator 421.40 "Asperity Contact": icmod, ey, ydst, pratio, frcoe, ncz, sikm, ceta,
/// rasper, rcts, rcte, gldht).
///
/// With s = h / sigma (clearance over the summit-height deviation), eta the summit density, R the summit radius
/// and E the composite modulus, the nominal contact pressure and the real-area fraction are
///     GW:  p = (4/3) eta E sigma sqrt(R sigma) F_3/2(s),   Ar/An = pi eta R sigma F_1(s)
///     CEB: p = eta [(4/3) E sqrt(R) sigma^3/2 (F_3/2(s) - T_3/2(s, wc)) + pi K H R sigma (2 F_1(s+wc) + wc F_0(s+wc))]
///          Ar/An = pi eta R sigma [F_1(s) + F_1(s + wc)]
/// where wc = w_c / sigma and w_c = R (pi K H / (2E))^2 with K H = (1.282 + 1.158 nu) Y is the critical
/// interference: a summit with interference w <= w_c is Hertzian, P = (4/3) E sqrt(R) w^3/2, A = pi R w; above,
/// it is plastic with A = pi R (2w - w_c) and P = K H A (CEB eqs. 10-13). The single-summit force jumps by 3/2 at
/// w_c (as in CEB and the reference; this library keeps the jump, see ceb_summit_force); the nominal pressure, an
/// average over the Gaussian summit heights, stays smooth. For w_c >> sigma, CEB reduces to GW.
/// The clearance is taken as the separation of the slider from the mean summit plane.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "hdi/contact/asperity_integrals.hpp"
#include "hdi/contact/cells.hpp"

namespace hdi::contact {

/// Which summit model.
enum class AsperityModel {
  GreenwoodWilliamson,  ///< elastic (Hertzian) summits (icmod = 1)
  ChangEtsionBogy,      ///< elastic-plastic summits with volume conservation (icmod = 2)
};

/// How the glide height switches asperity contact on (CML dynamic and L/UL simulators).
enum class GlideGating {
  Slider,  ///< as the CML dynamic simulators: a zone contributes only while the smallest clearance of its cells is
           ///< below its glide height; then every cell of the zone contributes its full pressure
  Cell,    ///< per cell: a cell contributes only while its own clearance is below the glide height
  None,    ///< no gating: every cell contributes
};

/// Fast (tabulated) or accurate (quadrature per cell) evaluation of the summit integrals.
enum class IntegralAccuracy {
  Fast,      ///< cubic Hermite table of ln p(s) and ln(Ar/An)(s): relative error 2e-10 measured, < 1e-6 tested
  Accurate,  ///< adaptive quadrature per cell (relative error about 1e-13), about 200 times slower
};

/// Printable names.
const char* to_string(AsperityModel m);
const char* to_string(GlideGating g);

/// Material of the contacting pair (shared by all zones, as in CML).
struct ContactMaterial {
  double elastic_modulus = 100e9;     ///< composite modulus E [Pa], 1/E = (1-nu1^2)/E1 + (1-nu2^2)/E2; > 0 (ey)
  double poisson_ratio = 0.3;         ///< Poisson ratio nu of the softer material, in (-1, 0.5) (pratio)
  double yield_strength = 10e9;       ///< yield strength Y of the softer material [Pa], > 0 (ydst)
  double friction_coefficient = 0.3;  ///< Coulomb friction coefficient mu, >= 0 (frcoe)
  /// Lists every problem, field names prefixed by prefix (e.g. "material.").
  std::vector<std::string> validate(const std::string& prefix = "") const;
  /// Mean contact pressure of a fully plastic summit K H = (1.282 + 1.158 nu) Y [Pa] (CEB eq. 7).
  double plastic_pressure() const { return (1.282 + 1.158 * poisson_ratio) * yield_strength; }
};

/// Roughness of one radial zone of the disk.
struct RoughnessZone {
  double sigma = 2e-9;     ///< composite standard deviation of summit heights [m], > 0 (sikm)
  double density = 2e11;   ///< summit areal density eta [1/m^2], > 0 (ceta)
  double radius = 1e-6;    ///< summit radius of curvature R [m], > 0 (rasper)
  double start_radius = 0.0;                                     ///< zone start on the disk [m], >= 0 (rcts)
  double end_radius = std::numeric_limits<double>::infinity();   ///< zone end [m], > start_radius (rcte)
  double glide_height = std::numeric_limits<double>::infinity(); ///< glide height [m], > 0 (gldht); inf: no gating
  /// Lists every problem, field names prefixed by prefix (e.g. "zones[1].").
  std::vector<std::string> validate(const std::string& prefix = "") const;
};

/// Parameters of AsperityContact.
struct AsperityContactParams {
  AsperityModel model = AsperityModel::GreenwoodWilliamson;  ///< summit model
  ContactMaterial material;                                    ///< material of the pair
  std::vector<RoughnessZone> zones{RoughnessZone{}};           ///< 1 or more zones, radial ranges disjoint
  GlideGating gating = GlideGating::Slider;                    ///< glide-height gating rule
  IntegralAccuracy accuracy = IntegralAccuracy::Fast;          ///< table or quadrature
  /// Lists every problem (empty when valid).
  std::vector<std::string> validate() const;
};

/// Force [N] on one summit of radius R at interference w >= 0 by CEB (Hertz below w_c, plastic above; jumps by
/// a factor 3/2 at w_c as in CEB eq. 10-13).
double ceb_summit_force(double w, double radius, const ContactMaterial& m);
/// Contact area [m^2] of one summit by CEB (continuous at w_c).
double ceb_summit_area(double w, double radius, const ContactMaterial& m);
/// Critical interference w_c = R (pi K H / (2E))^2 [m] (CEB eq. 8).
double critical_interference(double radius, const ContactMaterial& m);

/// Statistical asperity contact over radial roughness zones.
class AsperityContact {
 public:
  /// Validates (ConfigError listing every problem) and builds the per-zone tables.
  explicit AsperityContact(AsperityContactParams params);
  /// Pressure map, force, moments, friction and real area on the cells. cells.radius is required when there is
  /// more than one zone (with one zone and no radius the zone applies everywhere); cells outside every zone carry
  /// no asperity pressure. Throws ConfigError for invalid cells.
  ContactResult evaluate(const ContactCells& cells, const MomentPoint& point = {}) const;
  /// Nominal contact pressure [Pa] at clearance h in zone z, no gating.
  double pressure(double h, std::size_t zone = 0) const;
  /// Real-to-nominal area ratio at clearance h in zone z, no gating.
  double area_ratio(double h, std::size_t zone = 0) const;
  /// The parameters in use.
  const AsperityContactParams& params() const noexcept { return params_; }

 private:
  double pressure_accurate(double h, const RoughnessZone& z) const;
  double area_accurate(double h, const RoughnessZone& z) const;
  AsperityContactParams params_;
  std::vector<LogHermiteTable> pressure_table_, area_table_;
};

}  // namespace hdi::contact
