#pragma once
/// \file Disk and slider surface features of dynamics.def: asperities, waviness, radial zones, flutter.
///
/// Shapes are defined in local feature coordinates (docs/disk.md "Shapes"): `along` runs in the disk rotation
/// direction (slider x for slider features), `across` runs radially outward (slider y). All lengths [m],
/// angles [rad]; a zero size or wavelength means "infinite in that direction" as in dynamics.def.
#include <string>
#include <vector>

namespace hdi::disk {

/// Cross-section types of dynamics.def (iatype / iwtype / isatype / iswtype codes 0-4).
enum class FeatureShape {
  Sinusoidal = 0,   ///< raised cosine bump (asperity) or cosine wave (waviness)
  Ellipsoidal = 1,  ///< half ellipsoid over an elliptical footprint
  Cylindrical = 2,  ///< flat-topped elliptic cylinder (vertical wall)
  Rectangular = 3,  ///< flat-topped box over a rectangular footprint
  Profile = 4       ///< axisymmetric cross-section read from a#.dat / w#.dat (disk only)
};

/// Name of a shape ("sinusoidal", ...).
const char* to_string(FeatureShape shape);
/// Shape of a dynamics.def type code 0-4; throws ConfigError naming `field` otherwise.
FeatureShape feature_shape_from_code(long code, const std::string& field);

/// Axisymmetric cross-section of a#.dat / w#.dat: height against distance from the feature centre.
struct RadialProfile {
  std::vector<double> radius;  ///< distance from the centre [m], >= 0, strictly increasing, at least 2 points
  std::vector<double> height;  ///< height at each radius [m] (positive toward the other surface)
  /// Lists every problem (empty when valid); `name` prefixes the messages.
  std::vector<std::string> validate(const std::string& name = "profile") const;
  bool empty() const noexcept { return radius.empty(); }
  /// Linear interpolation; the first height holds inside radius[0]; zero beyond the last radius.
  double operator()(double r) const;
};

/// Unit-height shape of an isolated feature at local rotated coordinates (xi, eta) from its centre.
/// size_x/size_y: footprint lengths [m] (0 = infinite). Profile shapes use `profile` (absolute height).
double feature_shape(FeatureShape shape, double size_x, double size_y, const RadialProfile* profile, double xi,
                     double eta);

/// One asperity (dynamics.def iatype aamp aang alocx alocy asizx asizy; on the slider isatype ...).
struct AsperityParams {
  FeatureShape shape = FeatureShape::Rectangular;  ///< cross-section type
  double height = 0.0;  ///< aamp: peak height [m] (ignored for Profile, whose heights come from the file)
  double angle = 0.0;   ///< aang: orientation of the feature's own x axis from the `along` axis toward `across` [rad]
  /// Disk: alocx, distance of the centre from the slider gravity centre at t = 0, measured along the track
  /// *against* the disk rotation (positive = ahead of the slider, arrives later) [m].
  /// Slider: salocx, x of the centre in the slider frame (from the leading edge) [m].
  double x = 0.0;
  /// Disk: alocy, radial offset of the centre from the gravity centre at t = 0 (positive toward the OD) [m].
  /// Slider: salocy, y of the centre in the slider frame (from the inner edge) [m].
  double y = 0.0;
  double size_x = 0.0;    ///< asizx: footprint length along the feature's x axis [m], >= 0, 0 = infinite
  double size_y = 0.0;    ///< asizy: footprint length along the feature's y axis [m], >= 0, 0 = infinite
  RadialProfile profile;  ///< cross-section for FeatureShape::Profile (a#.dat)
  /// Lists every problem; `name` (e.g. "disk asperity 3") prefixes the messages.
  std::vector<std::string> validate(const std::string& name) const;
  /// Height at local coordinates (along, across) from the centre [m], rotation applied.
  double local_height(double along, double across) const;
  /// Radius of a circle about the centre outside which the height is zero; negative if unbounded.
  double reach() const;
};

/// One waviness (dynamics.def iwtype wamp wang wthx wthy wpdx wpdy wrs wre; on the slider iswtype ...).
struct WavinessParams {
  FeatureShape shape = FeatureShape::Sinusoidal;  ///< wave type
  double amplitude = 0.0;     ///< wamp: amplitude (sinusoid) or pulse height [m] (ignored for Profile)
  double angle = 0.0;         ///< wang: orientation of the wave's x axis from `along` toward `across` [rad]
  double wavelength_x = 0.0;  ///< wthx: wavelength / repetition distance along the wave x axis [m], 0 = infinite
  double wavelength_y = 0.0;  ///< wthy: same along the wave y axis [m], 0 = infinite
  double pulse_x = 0.0;       ///< wpdx: pulse width along x [m] (not for Sinusoidal/Profile), 0 = infinite
  double pulse_y = 0.0;       ///< wpdy: pulse width along y [m], 0 = infinite
  double start_radius = 0.0;  ///< wrs: inner radius of the band holding the wave [m] (disk only)
  double end_radius = 0.0;    ///< wre: outer radius of the band [m] (disk only), > start_radius
  RadialProfile profile;      ///< cross-section of each pulse for FeatureShape::Profile (w#.dat)
  /// Lists every problem; `on_disk` enables the radius band and Profile checks.
  std::vector<std::string> validate(const std::string& name, bool on_disk) const;
  /// Height at wave-frame coordinates (along, across) measured from the wave origin [m] (band not applied).
  double local_height(double along, double across) const;
};

/// A radial zone profile: the parabola through three (radius, height) points, zero outside [r1, r3].
struct ZoneParams {
  double r1 = 0.0, h1 = 0.0;  ///< zr1, zh1: inner boundary point [m]
  double r2 = 0.0, h2 = 0.0;  ///< zr2, zh2: middle point [m]
  double r3 = 0.0, h3 = 0.0;  ///< zr3, zh3: outer boundary point [m]; r1 < r2 < r3
  std::vector<std::string> validate(const std::string& name) const;
  /// Height at radius r [m] (Lagrange parabola inside [r1, r3], zero outside).
  double height(double r) const;
};

/// Vertical sinusoidal disk flutter (dynamics.def iflut tsft teft fqft amft).
struct FlutterParams {
  bool enabled = false;    ///< iflut
  double start_time = 0;   ///< tsft [s]
  double end_time = 0;     ///< teft [s], >= start_time
  double frequency = 0;    ///< fqft [Hz], >= 0
  double amplitude = 0;    ///< amft [m]
  std::vector<std::string> validate() const;
  /// amplitude * sin(2 pi f (t - start)) inside [start, end], zero outside [m].
  double height(double t) const;
};

}  // namespace hdi::disk
