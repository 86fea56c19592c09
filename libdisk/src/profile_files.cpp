#include "hdi/disk/profile_files.hpp"

#include <fmt/format.h>

#include <cmath>

#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"

namespace hdi::disk {
using core::TextReader;

namespace {
constexpr long kMaxPoints = 100'000'000;  // counts beyond this cannot be real data

void refuse_trailing_data(TextReader& r, const std::string& what) {
  if (r.at_end()) return;
  r.read_tokens("trailing data");
  throw r.error("end of file", fmt::format("unexpected data after the {}", what));
}
}  // namespace

RadialProfile read_radial_profile(const std::string& path) {
  auto r = TextReader::from_file(path);
  const long n = r.read_int("number of points");
  if (n < 2 || n > kMaxPoints)
    throw r.error("number of points", fmt::format("expected a count of at least 2 profile points, found {}", n));
  RadialProfile p;
  for (long i = 1; i <= n; ++i) {
    auto v = r.read_reals({fmt::format("point {} radius", i), fmt::format("point {} height", i)});
    if (!(v[0] >= 0))
      throw r.error(fmt::format("point {} radius", i), fmt::format("expected a radius >= 0 m, found {:g}", v[0]));
    if (!p.radius.empty() && !(v[0] > p.radius.back()))
      throw r.error(fmt::format("point {} radius", i),
                    fmt::format("radii must increase strictly, found {:g} m after {:g} m", v[0], p.radius.back()));
    p.radius.push_back(v[0]);
    p.height.push_back(v[1]);
  }
  refuse_trailing_data(r, fmt::format("{} profile points", n));
  return p;
}

int profile_number(double encoded, const std::string& field) {
  if (!(encoded >= 1) || encoded != std::floor(encoded) || encoded > 1e6)
    throw ConfigError(fmt::format("{} = {:g}: expected the profile file number (1 for a1.dat / w1.dat, 2, ...)",
                                  field, encoded));
  return static_cast<int>(encoded);
}

std::string profile_file_path(const std::string& folder, char prefix, int number) {
  return fmt::format("{}{}{}{}.dat", folder, folder.empty() || folder.back() == '/' ? "" : "/", prefix, number);
}

TrackProfile read_track_profile(const std::string& path, int nfx) {
  auto r = TextReader::from_file(path);
  if (nfx < 0 || nfx == 1)
    throw InputError(path, 0, "nfx", fmt::format("expected 0 (read every record) or at least 2 points, found {}", nfx));
  std::vector<double> x, h;
  for (long i = 1; nfx > 0 ? i <= nfx : !r.at_end(); ++i) {
    auto v = r.read_reals({fmt::format("point {} position", i), fmt::format("point {} height", i)});
    if (!x.empty() && !(v[0] > x.back()))
      throw r.error(fmt::format("point {} position", i),
                    fmt::format("positions must increase strictly, found {:g} m after {:g} m", v[0], x.back()));
    x.push_back(v[0]);
    h.push_back(v[1]);
  }
  if (x.size() < 2)
    throw InputError(path, r.line_number(), "track profile",
                     fmt::format("{} point(s), expected at least 2 (position, height) records", x.size()));
  return TrackProfile::along_track(std::move(x), std::move(h));
}

TrackProfile read_track_profile_2d(const std::string& path, int nfx, int nfy, double height_unit) {
  auto r = TextReader::from_file(path);
  if (nfx < 2 || nfy < 2)
    throw InputError(path, 0, "nfx / nfy", fmt::format("expected at least 2 x 2 points, found {} x {}", nfx, nfy));
  if (!(height_unit > 0)) throw ConfigError(fmt::format("read_track_profile_2d: height_unit = {:g}", height_unit));
  const auto nx = static_cast<std::size_t>(nfx), ny = static_cast<std::size_t>(nfy);
  const int total = nfx * (nfy + 1) + nfy;
  auto v = r.read_reals(total, [&](int k) {
    const int row = k / (nfy + 1), col = k % (nfy + 1);
    if (row >= nfx) return fmt::format("y({})", k - nfx * (nfy + 1) + 1);
    return col == 0 ? fmt::format("x({})", row + 1) : fmt::format("h({},{})", row + 1, col);
  });
  std::vector<double> x(nx), y(ny);
  core::Field2D h(nx, ny);
  for (std::size_t i = 0; i < nx; ++i) {
    x[i] = v[i * (ny + 1)];
    for (std::size_t j = 0; j < ny; ++j) h(i, j) = v[i * (ny + 1) + 1 + j] * height_unit;
  }
  for (std::size_t j = 0; j < ny; ++j) y[j] = v[nx * (ny + 1) + j];
  for (std::size_t i = 1; i < nx; ++i)
    if (!(x[i] > x[i - 1]))
      throw InputError(path, r.line_number(), fmt::format("x({})", i + 1),
                       fmt::format("track positions must increase strictly, found {:g} m after {:g} m", x[i], x[i - 1]));
  for (std::size_t j = 1; j < ny; ++j)
    if (!(y[j] > y[j - 1]))
      throw InputError(path, r.line_number(), fmt::format("y({})", j + 1),
                       fmt::format("radii must increase strictly, found {:g} m after {:g} m", y[j], y[j - 1]));
  refuse_trailing_data(r, fmt::format("{} x {} track profile", nfx, nfy));
  return TrackProfile::two_dimensional(core::Grid1D(std::move(x)), core::Grid1D(std::move(y)), std::move(h));
}

}  // namespace hdi::disk
