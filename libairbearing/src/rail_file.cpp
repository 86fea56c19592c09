#include "hdi/airbearing/rail_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>

#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"
#include "geometry_detail.hpp"

namespace hdi::airbearing {
using core::TextReader;

const char* to_string(RailLayout layout) {
  switch (layout) {
    case RailLayout::Quick300: return "quick300";
    case RailLayout::Quick400: return "quick400";
    case RailLayout::Cml7: return "cml7";
  }
  return "?";
}

RailLayout rail_layout_from_string(const std::string& name) {
  if (name == "quick300") return RailLayout::Quick300;
  if (name == "quick400") return RailLayout::Quick400;
  if (name == "cml7" || name == "4.26") return RailLayout::Cml7;
  throw ConfigError(fmt::format("unknown rail.dat layout '{}' (expected quick300, quick400 or cml7)", name));
}

namespace {

constexpr long kMaxCount = 10'000'000;  // counts beyond this cannot be real data

long checked_count(TextReader& r, long v, const std::string& field, long min) {
  if (v < min || v > kMaxCount)
    throw r.error(field, fmt::format("expected a count in [{}, {}], found {}", min, kMaxCount, v));
  return v;
}

int as_index(TextReader& r, double v, const std::string& field) {
  if (v != std::floor(v) || std::abs(v) > 1e6)
    throw r.error(field, fmt::format("expected an integer wall profile index, found {:g}", v));
  return static_cast<int>(v);
}

void tidy_polygon(Rail& rail, std::size_t index, std::vector<std::string>& warnings) {
  // Tolerate an explicit closing vertex equal to the first one (the reference closes polygons implicitly).
  auto& v = rail.vertices;
  if (v.size() > 3 && v.front() == v.back()) {
    v.pop_back();
    rail.wall.pop_back();
    warnings.push_back(fmt::format("rail {}: the last vertex repeats the first; dropped it", index + 1));
  }
}


// Checks one rail right after it is read, so that errors point at its lines.
// A slider's size: head sliders are a fraction of a millimetre to a few millimetres; anything outside 10 um to
// 10 cm is a mistyped value (and would make the grid and its quadrature meaningless), not a slider.
void check_slider_size(TextReader& r, const SliderGeometry& g) {
  for (auto [v, name] : {std::pair{g.length, "slider length"}, std::pair{g.width, "slider width"}})
    if (!(v >= 1e-5 && v <= 0.1))
      throw r.error(name, fmt::format("expected a size in [1e-5, 0.1] m (10 um to 10 cm), found {:g} m", v));
  if (!(g.thickness >= 0 && g.thickness <= 0.1))
    throw r.error("slider thickness", fmt::format("expected a thickness in [0, 0.1] m, found {:g} m", g.thickness));
}

// Rail points a little outside the slider (model1 of flying-td has two at y = 701 um on a 700 um slider; the
// reference flies it unchanged) are moved onto the outline with a warning; a ramp keeps its plane (its anchors'
// recesses are recomputed from the plane through the points as given). Points farther out than this share of the
// slider's size in that direction are refused: a mistyped coordinate, not a rounding of the outline.
constexpr double kOutsideShare = 0.01;

void check_rail(TextReader& r, Rail& rail, std::size_t index, int header_line, double length, double width,
                const std::vector<int>& point_lines, std::vector<std::string>& warnings) {
  const std::string name = fmt::format("rail {}", index + 1);
  if (length > 0 && width > 0) {
    const double tol = 1e-9 * std::max(length, width);
    std::array<double, 3> plane{};
    bool plane_known = false;
    bool moved = false;
    for (std::size_t i = 0; i < rail.vertices.size(); ++i) {
      auto& p = rail.vertices[i];
      if (!(p.x < -tol || p.x > length + tol || p.y < -tol || p.y > width + tol)) continue;
      const int line = point_lines[std::min(i, point_lines.size() - 1)];
      const double dx = std::max({0.0, -p.x, p.x - length}), dy = std::max({0.0, -p.y, p.y - width});
      if (!(dx <= kOutsideShare * length && dy <= kOutsideShare * width))
        throw r.error_at(line, fmt::format("{} point {}", name, i + 1),
                         fmt::format("({:g}, {:g}) m lies outside the slider [0, {:g}] x [0, {:g}] m by more than {:g} "
                                     "% of its size (points up to {:g} m outside in x and {:g} m in y are moved onto "
                                     "the outline; beyond that a coordinate is taken as mistyped)",
                                     p.x, p.y, length, width, 100 * kOutsideShare, kOutsideShare * length,
                                     kOutsideShare * width));
      if (rail.kind == RailKind::Ramp && !plane_known) {
        try {
          plane = rail.plane(), plane_known = true;
        } catch (const ConfigError& e) {
          throw r.error_at(header_line, name, e.what());
        }
      }
      const Point2 was = p;
      p.x = std::clamp(p.x, 0.0, length), p.y = std::clamp(p.y, 0.0, width);
      moved = true;
      warnings.push_back(fmt::format("{}:{}: {} point {} ({:g}, {:g}) m lies {:g} um outside the slider [0, {:g}] x [0, "
                                     "{:g}] m: moved onto its outline, to ({:g}, {:g}) m{}",
                                     r.name(), line, name, i + 1, was.x, was.y, 1e6 * std::hypot(dx, dy), length, width,
                                     p.x, p.y, rail.kind == RailKind::Ramp ? " (the ramp keeps its plane)" : ""));
    }
    if (moved && rail.kind == RailKind::Ramp)
      for (std::size_t i = 0; i < 3 && i < rail.vertices.size(); ++i)
        rail.recess[i] = plane[0] + plane[1] * rail.vertices[i].x + plane[2] * rail.vertices[i].y;
  }
  auto problems = detail::polygon_problems(rail.vertices);
  if (!problems.empty())
    throw r.error_at(header_line, name, fmt::format("the polygon {} (expected a simple polygon)", problems.front()));
  if (rail.kind == RailKind::Ramp) {
    try {
      (void)rail.plane();
    } catch (const ConfigError& e) {
      throw r.error_at(header_line, name, e.what());
    }
  }
}

// Points of interest: the x line, then the y line.
void read_points_of_interest(TextReader& r, SliderGeometry& g, double scale, std::vector<std::string>& warnings) {
  if (r.at_end()) {
    warnings.push_back("no points of interest at the end of the file");
    return;
  }
  auto xs = r.read_real_line("points of interest x");
  int x_line = r.line_number();
  if (r.at_end()) throw r.error("points of interest y", "unexpected end of file (expected the line of y coordinates)");
  auto ys = r.read_real_line("points of interest y");
  if (xs.size() != ys.size())
    throw r.error("points of interest y", fmt::format("expected {} y coordinates to match the {} x coordinates on "
                                                      "line {}, found {}",
                                                      xs.size(), xs.size(), x_line, ys.size()));
  if (!r.at_end()) {
    r.read_tokens("trailing data");
    throw r.error("end of file", "unexpected extra data after the points of interest");
  }
  for (std::size_t i = 0; i < xs.size(); ++i) g.points_of_interest.push_back({xs[i] * scale, ys[i] * scale});
}

void check_geometry(const TextReader& r, const SliderGeometry& g) {
  auto problems = g.validate();
  if (problems.empty()) return;
  std::string msg = problems.front();
  for (std::size_t i = 1; i < problems.size() && i < 6; ++i) msg += "; " + problems[i];
  if (problems.size() > 6) msg += fmt::format("; and {} more", problems.size() - 6);
  throw InputError(r.name(), 0, "geometry", msg);
}

RailFile parse_quick400(TextReader& r, RailFile out) {
  auto& g = out.geometry;
  out.header1 = std::string(r.read_line("header line 1"));
  out.header2 = std::string(r.read_line("header line 2"));
  auto dims = r.read_reals({"slider length", "slider width", "slider thickness"});
  g.length = dims[0], g.width = dims[1], g.thickness = dims[2];
  check_slider_size(r, g);
  auto counts = r.read_ints({"number of rails", "number of wall profiles"});
  const long nrails = checked_count(r, counts[0], "number of rails", 0);
  const long nprofiles = checked_count(r, counts[1], "number of wall profiles", 0);
  for (long k = 0; k < nrails; ++k) {
    const std::string rail_name = fmt::format("rail {}", k + 1);
    auto head = r.read_ints({rail_name + " number of points", rail_name + " style"});
    const int header_line = r.line_number();
    std::vector<int> point_lines;
    const long npts = checked_count(r, head[0], rail_name + " number of points", 3);
    if (head[1] != 0 && head[1] != 1)
      throw r.error(rail_name + " style", fmt::format("expected 1 (step) or 0 (ramp), found {}", head[1]));
    Rail rail;
    rail.kind = head[1] == 1 ? RailKind::Step : RailKind::Ramp;
    for (long i = 0; i < npts; ++i) {
      auto p = r.read_reals({fmt::format("{} point {} x", rail_name, i + 1), fmt::format("{} point {} y", rail_name, i + 1),
                             fmt::format("{} point {} wall profile index", rail_name, i + 1)});
      rail.vertices.push_back({p[0], p[1]});
      point_lines.push_back(r.line_number());
      int w = as_index(r, p[2], fmt::format("{} point {} wall profile index", rail_name, i + 1));
      if (w < 0 || w > nprofiles)
        throw r.error(fmt::format("{} point {} wall profile index", rail_name, i + 1),
                      fmt::format("expected 0 (vertical wall) to {} (number of wall profiles), found {}", nprofiles, w));
      rail.wall.push_back(w);
    }
    if (rail.kind == RailKind::Step) {
      rail.recess[0] = r.read_real(rail_name + " recess");
    } else {
      auto z = r.read_reals({rail_name + " recess 1", rail_name + " recess 2", rail_name + " recess 3"});
      rail.recess = {z[0], z[1], z[2]};
    }
    tidy_polygon(rail, static_cast<std::size_t>(k), out.warnings);
    check_rail(r, rail, static_cast<std::size_t>(k), header_line, g.length, g.width, point_lines, out.warnings);
    g.rails.push_back(std::move(rail));
  }
  std::vector<long> npoints;
  if (nprofiles > 0) {
    std::vector<std::string> names;
    for (long k = 0; k < nprofiles; ++k) names.push_back(fmt::format("wall profile {} number of points", k + 1));
    npoints = r.read_ints(names);
    for (long k = 0; k < nprofiles; ++k) checked_count(r, npoints[static_cast<std::size_t>(k)], names[static_cast<std::size_t>(k)], 1);
  }
  for (long k = 0; k < nprofiles; ++k) {
    const int n = static_cast<int>(npoints[static_cast<std::size_t>(k)]);
    WallProfile w;
    w.distance = r.read_reals(n, [&](int i) { return fmt::format("wall profile {} distance {}", k + 1, i + 1); });
    int dline = r.line_number();
    w.recess = r.read_reals(n, [&](int i) { return fmt::format("wall profile {} recess {}", k + 1, i + 1); });
    for (int i = 1; i < n; ++i)
      if (!(w.distance[static_cast<std::size_t>(i)] > w.distance[static_cast<std::size_t>(i) - 1]))
        throw r.error_at(dline, fmt::format("wall profile {} distance {}", k + 1, i + 1),
                         fmt::format("distances must increase strictly, found {:g} after {:g}",
                                     w.distance[static_cast<std::size_t>(i)], w.distance[static_cast<std::size_t>(i) - 1]));
    g.wall_profiles.push_back(std::move(w));
  }
  auto taper = r.read_reals({"taper length", "taper angle", "base recess"});
  g.taper_length = taper[0], g.taper_angle = taper[1], g.base_recess = taper[2];
  auto ccc = r.read_reals({"crown", "camber", "twist"});
  g.crown = ccc[0], g.camber = ccc[1], g.twist = ccc[2];
  read_points_of_interest(r, g, 1.0, out.warnings);
  check_geometry(r, g);
  out.warnings.insert(out.warnings.end(), r.warnings().begin(), r.warnings().end());  // values left over on lines
  return out;
}

RailFile parse_quick300(TextReader& r, RailFile out, const RailReadOptions& opt) {
  auto& g = out.geometry;
  if (!(opt.length > 0) || !(opt.width > 0))
    throw InputError(r.name(), 1, "slider length/width",
                     "this is a quick300 rail.dat, whose coordinates are normalized by the slider length and which "
                     "stores no slider size: give the slider length and width (e.g. --length and --width, or xl and "
                     "yl of dynamics.def)");
  const double L = opt.length;
  g.length = opt.length, g.width = opt.width, g.thickness = opt.thickness;
  if (!(g.length >= 1e-5 && g.length <= 0.1 && g.width >= 1e-5 && g.width <= 0.1))
    throw InputError(r.name(), 1, "slider length/width",
                     fmt::format("the slider size given for this quick300 file must lie in [1e-5, 0.1] m (10 um to "
                                 "10 cm), got {:g} x {:g} m",
                                 g.length, g.width));
  auto counts = r.read_ints({"number of rails", "number of recess levels"});
  const long nrails = checked_count(r, counts[0], "number of rails", 0);
  const long nlevels = checked_count(r, counts[1], "number of recess levels", 0);
  std::vector<long> level_of_rail;
  for (long k = 0; k < nrails; ++k) {
    const std::string rail_name = fmt::format("rail {}", k + 1);
    auto head = r.read_ints({rail_name + " number of points", rail_name + " recess index",
                             rail_name + " number of wall profile points"});
    const long npts = checked_count(r, head[0], rail_name + " number of points", 3);
    if (head[1] < 0 || head[1] > nlevels)
      throw r.error(rail_name + " recess index",
                    fmt::format("expected 0 (ramp) to {} (number of recess levels), found {}", nlevels, head[1]));
    const long nwall = checked_count(r, head[2], rail_name + " number of wall profile points", 0);
    level_of_rail.push_back(head[1]);
    const int header_line = r.line_number();
    Rail rail;
    rail.kind = head[1] == 0 ? RailKind::Ramp : RailKind::Step;
    auto xy = r.read_reals(static_cast<int>(2 * npts), [&](int i) {
      return fmt::format("{} point {} {}", rail_name, i / 2 + 1, i % 2 ? "y" : "x");
    });
    const int points_line = r.line_number();
    for (long i = 0; i < npts; ++i)
      rail.vertices.push_back({xy[static_cast<std::size_t>(2 * i)] * L, xy[static_cast<std::size_t>(2 * i + 1)] * L});
    if (rail.kind == RailKind::Ramp) {
      auto z = r.read_reals({rail_name + " recess 1", rail_name + " recess 2", rail_name + " recess 3"});
      rail.recess = {z[0], z[1], z[2]};
    }
    int profile = 0;
    if (nwall >= 2) {
      if (rail.kind == RailKind::Ramp)
        throw r.error(rail_name + " number of wall profile points",
                      "a ramp rail (recess index 0) takes fewer than two wall profile points in quick300");
      WallProfile w;
      w.distance = r.read_reals(static_cast<int>(nwall), [&](int i) { return fmt::format("{} wall distance {}", rail_name, i + 1); });
      int dline = r.line_number();
      for (auto& d : w.distance) d *= L;
      w.recess = r.read_reals(static_cast<int>(nwall), [&](int i) { return fmt::format("{} wall recess {}", rail_name, i + 1); });
      for (std::size_t i = 1; i < w.distance.size(); ++i)
        if (!(w.distance[i] > w.distance[i - 1]))
          throw r.error_at(dline, fmt::format("{} wall distance {}", rail_name, i + 1),
                           "wall profile distances must increase strictly");
      g.wall_profiles.push_back(std::move(w));
      profile = static_cast<int>(g.wall_profiles.size());
    }
    rail.wall.assign(rail.vertices.size(), profile);
    tidy_polygon(rail, static_cast<std::size_t>(k), out.warnings);
    check_rail(r, rail, static_cast<std::size_t>(k), header_line, g.length, g.width, {points_line}, out.warnings);
    g.rails.push_back(std::move(rail));
  }
  std::vector<std::string> names{"base recess"};
  for (long k = 0; k < nlevels; ++k) names.push_back(fmt::format("recess level {}", k + 1));
  auto levels = r.read_reals(names);
  g.base_recess = levels[0];
  for (std::size_t k = 0; k < g.rails.size(); ++k)
    if (g.rails[k].kind == RailKind::Step) g.rails[k].recess[0] = levels[static_cast<std::size_t>(level_of_rail[k])];
  auto taper = r.read_reals({"taper length", "taper depth"});
  g.taper_length = taper[0] * L;
  if (taper[1] != 0.0) {
    if (!(g.taper_length > 0))
      throw r.error("taper length", "a non-zero taper depth needs a positive taper length");
    g.taper_angle = std::atan(taper[1] / g.taper_length);
  }
  auto ctc = r.read_reals({"crown", "twist", "camber"});  // quick300 order: crown, twist, camber
  g.crown = ctc[0], g.twist = ctc[1], g.camber = ctc[2];
  read_points_of_interest(r, g, L, out.warnings);
  check_geometry(r, g);
  out.warnings.insert(out.warnings.end(), r.warnings().begin(), r.warnings().end());  // values left over on lines
  return out;
}

bool looks_like_quick300(const TextReader& probe_src, const std::string& text) {
  TextReader probe(probe_src.name(), text);
  if (probe.at_end()) return false;
  auto tokens = probe.read_tokens("first line");
  long v;
  return tokens.size() == 2 && TextReader::parse_int(tokens[0], v) && TextReader::parse_int(tokens[1], v);
}

RailLayout layout_from_header(const std::string& header) {
  auto pos = header.find("RAIL.DAT");
  if (pos == std::string::npos) return RailLayout::Quick400;
  double version = std::atof(header.c_str() + pos + 8);
  return version >= 4.2 ? RailLayout::Cml7 : RailLayout::Quick400;
}

}  // namespace

RailFile parse_rail_file(const std::string& name, std::string text, const RailReadOptions& options) {
  TextReader reader(name, text);
  if (reader.at_end()) throw InputError(name, 0, "", "the file is empty (expected a rail.dat)");
  RailFile out;
  if (looks_like_quick300(reader, text)) {
    out.layout = RailLayout::Quick300;
    return parse_quick300(reader, std::move(out), options);
  }
  TextReader head(name, text);
  out.layout = layout_from_header(std::string(head.read_line("header")));
  return parse_quick400(reader, std::move(out));
}

RailFile read_rail_file(const std::string& path, const RailReadOptions& options) {
  return parse_rail_file(path, core::read_text_file(path, "rail file"), options);
}

std::string format_cml_real(double value) {
  char buf[64];
  for (int digits = 4; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*E", digits, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  // Three-digit exponent, as the reference (Windows Fortran runtime) writes: E-06 -> E-006.
  std::string s(buf);
  auto e = s.find('E');
  if (e != std::string::npos && s.size() - e == 4) s.insert(e + 2, "0");
  return s;
}

namespace {
std::string pad(const std::string& s, std::size_t w = 17) { return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' '); }
}  // namespace

std::string format_rail_file(const SliderGeometry& g, RailLayout layout, const std::string& header1,
                             const std::string& header2) {
  std::string out;
  auto R = format_cml_real;
  if (layout != RailLayout::Quick300) {
    out += (header1.empty() ? (layout == RailLayout::Cml7 ? "CML Version 7.0  RAIL.DAT  4.26" : "CML Version 4.0  RAIL.DAT  4.00")
                            : header1) + "\n";
    out += (header2.empty() ? "REPORT BUGS TO INFO@CML.ME.BERKELEY.EDU" : header2) + "\n";
    out += pad(R(g.length)) + pad(R(g.width)) + pad(R(g.thickness)) + "\n";
    out += fmt::format(" {:<17}{:<17}\n", g.rails.size(), g.wall_profiles.size());
    for (const auto& rail : g.rails) {
      out += fmt::format(" {:<17}{:<17}\n", rail.vertices.size(), rail.kind == RailKind::Step ? 1 : 0);
      for (std::size_t i = 0; i < rail.vertices.size(); ++i)
        out += pad(R(rail.vertices[i].x)) + pad(R(rail.vertices[i].y)) + fmt::format("{}\n", rail.wall[i]);
      if (rail.kind == RailKind::Step) out += R(rail.recess[0]) + "\n";
      else out += pad(R(rail.recess[0])) + pad(R(rail.recess[1])) + R(rail.recess[2]) + "\n";
    }
    for (const auto& w : g.wall_profiles) out += fmt::format(" {}", w.distance.size());
    out += "\n";
    for (const auto& w : g.wall_profiles) {
      for (double d : w.distance) out += " " + R(d);
      out += "\n";
      for (double z : w.recess) out += " " + R(z);
      out += "\n";
    }
    out += pad(R(g.taper_length)) + pad(R(g.taper_angle)) + R(g.base_recess) + "\n";
    out += pad(R(g.crown)) + pad(R(g.camber)) + R(g.twist) + "\n";
    for (const auto& p : g.points_of_interest) out += " " + R(p.x);
    out += "\n";
    for (const auto& p : g.points_of_interest) out += " " + R(p.y);
    out += "\n";
    return out;
  }
  // quick300: coordinates normalized by the length; step recesses through an index table.
  const double L = g.length;
  std::vector<double> levels;
  std::vector<std::size_t> level_index(g.rails.size(), 0);
  for (std::size_t k = 0; k < g.rails.size(); ++k) {
    const auto& rail = g.rails[k];
    int profile = rail.wall.empty() ? 0 : rail.wall[0];
    for (int w : rail.wall)
      if (w != profile)
        throw ConfigError(fmt::format("rail {} uses different wall profiles on its edges; quick300 allows one per rail",
                                      k + 1));
    if (rail.kind == RailKind::Ramp && profile != 0)
      throw ConfigError(fmt::format("rail {} is a ramp with walls; quick300 ramps have vertical walls", k + 1));
    if (profile > 0 && g.wall_profiles[static_cast<std::size_t>(profile - 1)].distance.size() < 2)
      throw ConfigError(fmt::format("rail {}: quick300 wall profiles need at least two points", k + 1));
    if (rail.kind == RailKind::Step) {
      std::size_t i = 0;
      while (i < levels.size() && levels[i] != rail.recess[0]) ++i;
      if (i == levels.size()) levels.push_back(rail.recess[0]);
      level_index[k] = i + 1;
    }
  }
  out += fmt::format(" {} {}\n", g.rails.size(), levels.size());
  for (std::size_t k = 0; k < g.rails.size(); ++k) {
    const auto& rail = g.rails[k];
    int profile = rail.wall.empty() ? 0 : rail.wall[0];
    std::size_t nwall = profile > 0 ? g.wall_profiles[static_cast<std::size_t>(profile - 1)].distance.size() : 0;
    out += fmt::format(" {} {} {}\n", rail.vertices.size(), level_index[k], nwall);
    for (const auto& p : rail.vertices) out += " " + R(p.x / L) + " " + R(p.y / L) + "\n";
    if (rail.kind == RailKind::Ramp) out += " " + R(rail.recess[0]) + " " + R(rail.recess[1]) + " " + R(rail.recess[2]) + "\n";
    if (nwall >= 2) {
      const auto& w = g.wall_profiles[static_cast<std::size_t>(profile - 1)];
      for (double d : w.distance) out += " " + R(d / L);
      out += "\n";
      for (double z : w.recess) out += " " + R(z);
      out += "\n";
    }
  }
  out += " " + R(g.base_recess);
  for (double z : levels) out += " " + R(z);
  out += "\n";
  out += " " + R(g.taper_length / L) + " " + R(g.taper_length * std::tan(g.taper_angle)) + "\n";
  out += " " + R(g.crown) + " " + R(g.twist) + " " + R(g.camber) + "\n";
  for (const auto& p : g.points_of_interest) out += " " + R(p.x / L);
  out += "\n";
  for (const auto& p : g.points_of_interest) out += " " + R(p.y / L);
  out += "\n";
  return out;
}

void write_rail_file(const std::string& path, const SliderGeometry& geometry, RailLayout layout,
                     const std::string& header1, const std::string& header2) {
  std::string text = format_rail_file(geometry, layout, header1, header2);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, 0, "", "cannot open the file for writing");
  out << text;
  if (!out) throw InputError(path, 0, "", "write failed");
}

}  // namespace hdi::airbearing
