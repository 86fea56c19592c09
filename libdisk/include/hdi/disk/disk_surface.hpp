#pragma once
/// \file The disk surface under the slider: zones, waviness, asperities, point-by-point track profile and
/// flutter of dynamics.def, evaluated at any slider point and time; the slider's own surface features; disk
/// topography snapshots (disktop#.dat). Coordinates and readings of the manual: docs/disk.md.
#include <string>
#include <vector>

#include "hdi/core/field.hpp"
#include "hdi/core/grid.hpp"
#include "hdi/core/interpolation.hpp"
#include "hdi/disk/actuator.hpp"
#include "hdi/disk/topography.hpp"

namespace hdi::disk {

/// Point-by-point track profile of wave.def (ims = 1): 1-D along the track or 2-D (track position x radius).
class TrackProfile {
 public:
  TrackProfile() = default;
  /// 1-D profile: heights [m] at increasing track positions [m]; throws ConfigError for < 2 points or
  /// positions that do not increase strictly.
  static TrackProfile along_track(std::vector<double> position, std::vector<double> height);
  /// 2-D profile: height(i, j) [m] at track position x[i] [m] and disk radius y[j] [m].
  static TrackProfile two_dimensional(core::Grid1D position, core::Grid1D radius, core::Field2D height);
  bool empty() const noexcept { return kind_ == Kind::None; }
  bool is_two_dimensional() const noexcept { return kind_ == Kind::TwoD; }
  /// First track position [m] (x(1) of wave.def).
  double first_position() const;
  /// Height [m] at a track position and disk radius; linear (bilinear) interpolation, end values held.
  double height(double position, double radius) const;

 private:
  enum class Kind { None, OneD, TwoD } kind_ = Kind::None;
  core::LinearTable line_;
  core::Grid2D grid_;
  core::Field2D field_;
};

/// Every disk surface feature of a case (dynamics.def "Numerical Generation of Disk Surface Topography",
/// "Point by Point Disk Track Profile", "Sinusoidal Disk Flutter"). No count limits.
struct DiskSurfaceParams {
  /// Radius of the slider gravity centre at t = 0 [m], > 0: origin of the track coordinates (docs/disk.md).
  double reference_radius = 0.0;
  std::vector<WavinessParams> waves;       ///< nwave lines (iwtype wamp wang wthx wthy wpdx wpdy wrs wre)
  std::vector<ZoneParams> zones;           ///< nzone lines (zr1 zh1 zr2 zh2 zr3 zh3)
  std::vector<AsperityParams> asperities;  ///< nasper lines (iatype aamp aang alocx alocy asizx asizy)
  TrackProfile track_profile;              ///< wave.def when ims = 1 (empty otherwise)
  /// dinit * xl: track position of the gravity centre at t = 0, measured from the first profile point [m].
  double track_profile_offset = 0.0;
  FlutterParams flutter;               ///< iflut tsft teft fqft amft
  std::vector<double> snapshot_times;  ///< times of the disk topography output (disktop1..3.dat) [s], >= 0
  /// Lists every problem (empty when valid).
  std::vector<std::string> validate() const;
};

/// Disk-fixed coordinates of a point: radius and angle (rotation direction positive, zero at the gravity
/// centre's position at t = 0; not wrapped).
struct DiskPoint {
  double radius = 0.0;  ///< [m]
  double angle = 0.0;   ///< [rad]
};

/// The disk surface height, positive toward the slider (it reduces the spacing) [m].
class DiskSurface {
 public:
  DiskSurface() = default;
  /// Throws ConfigError listing every problem of invalid params.
  explicit DiskSurface(DiskSurfaceParams params);
  const DiskSurfaceParams& params() const noexcept { return p_; }
  /// Disk-fixed coordinates of the disk point under slider point (x, y) for a pose.
  static DiskPoint locate(const SliderPose& pose, double x, double y);
  /// Height of the disk at a disk-fixed point at time t [m].
  double height_at(const DiskPoint& q, double t) const;
  /// Height of the disk under slider point (x, y) [m].
  double height(const SliderPose& pose, double x, double y) const;
  /// Height under every node of `grid` into `out` (resized to grid.nx() x grid.ny()).
  void evaluate(const SliderPose& pose, const core::Grid2D& grid, core::Field2D& out) const;
  /// Height under every node of `grid` (a disktop#.dat snapshot).
  core::Field2D snapshot(const SliderPose& pose, const core::Grid2D& grid) const;
  /// Indices of snapshot_times in (t0, t1]: the snapshots a step from t0 to t1 must write.
  std::vector<std::size_t> snapshots_due(double t0, double t1) const;

 private:
  struct AsperityCache {
    double radius, angle, reach;  // disk-fixed centre and bounding radius (< 0: unbounded)
  };
  double asperity_height(std::size_t k, const DiskPoint& q) const;
  DiskSurfaceParams p_;
  std::vector<AsperityCache> asp_;
};

/// Waviness and asperities on the slider surface (dynamics.def "Numerical Generation of Slider Surface
/// Topography"), in the slider frame; no Profile shapes, no radius band.
struct SliderTopographyParams {
  std::vector<WavinessParams> waves;       ///< nswave lines; wave origin at the slider origin, along = x
  std::vector<AsperityParams> asperities;  ///< nsasper lines; x, y = centre in the slider frame
  std::vector<std::string> validate() const;
};

/// Protrusion of the slider surface toward the disk (it reduces the spacing) [m].
class SliderTopography {
 public:
  SliderTopography() = default;
  /// Throws ConfigError listing every problem of invalid params.
  explicit SliderTopography(SliderTopographyParams params);
  double height(double x, double y) const;
  void evaluate(const core::Grid2D& grid, core::Field2D& out) const;
  bool empty() const noexcept { return p_.waves.empty() && p_.asperities.empty(); }

 private:
  SliderTopographyParams p_;
};

/// Writes a snapshot as hdisim's disktop#.dat layout: one line per node "x y h" [m], x fastest.
void write_disk_topography(const std::string& path, const core::Grid2D& grid, const core::Field2D& height);

}  // namespace hdi::disk
