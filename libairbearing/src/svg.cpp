#include "hdi/airbearing/svg.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/core/build_info.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/png.hpp"

namespace hdi::airbearing {

namespace {
std::string hex(const core::Rgb& c) { return fmt::format("#{:02x}{:02x}{:02x}", c.r, c.g, c.b); }

// Piecewise-linear colour ramp through equally spaced stops, t in [0, 1].
template <std::size_t N>
core::Rgb ramp(const std::array<std::array<int, 3>, N>& stops, double t) {
  t = std::clamp(t, 0.0, 1.0) * static_cast<double>(N - 1);
  const std::size_t k = std::min(N - 2, static_cast<std::size_t>(t));
  const double u = t - static_cast<double>(k);
  std::array<std::uint8_t, 3> c{};
  for (std::size_t i = 0; i < 3; ++i)
    c[i] = static_cast<std::uint8_t>(std::lround(stops[k][i] + u * (stops[k + 1][i] - stops[k][i])));
  return {c[0], c[1], c[2]};
}

// viridis (matplotlib), 11 stops at 0, 0.1, ..., 1
constexpr std::array<std::array<int, 3>, 11> viridis{{{68, 1, 84}, {72, 36, 117}, {65, 68, 135}, {53, 95, 141},
                                                      {42, 120, 142}, {33, 145, 140}, {34, 168, 132}, {68, 191, 112},
                                                      {122, 209, 81}, {189, 223, 38}, {253, 231, 37}}};
// below ambient: from viridis' first colour at zero (so that the map is continuous there and noise around ambient
// does not flicker) through magenta and red to peach at the most negative value: a diverging arm with a dark centre
constexpr std::array<std::array<int, 3>, 4> suction{{{68, 1, 84}, {150, 30, 90}, {215, 75, 60}, {250, 170, 120}}};

// The rail picture's colours by depth: t in [0, 1], 0 shallow (yellow) .. 1 deep (dark blue)
std::string depth_colour(double t) {
  constexpr std::array<std::array<int, 3>, 5> stops{{{253, 231, 37}, {94, 201, 98}, {33, 145, 140}, {59, 82, 139},
                                                     {68, 1, 84}}};
  return hex(ramp(stops, t));
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

// What wrote the picture (a picture copied into a report keeps it): the program, its version and commit. The job's
// full record (inputs and their SHA-256, command line) is provenance.json beside it.
std::string provenance_metadata() {
  return fmt::format("<metadata id=\"provenance\">written by {} (commit {})</metadata>\n",
                     xml_escape(core::program_name()), xml_escape(core::program_commit()));
}

// Round tick step (1, 2 or 5 times a power of ten) giving about `n` intervals over `span`.
double nice_step(double span, int n) {
  if (!(span > 0)) return 1.0;
  const double raw = span / n, p = std::pow(10.0, std::floor(std::log10(raw))), f = raw / p;
  return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * p;
}

std::string tick_label(double v, double step) {
  const int digits = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  if (std::abs(v) < 0.5 * step) v = 0.0;  // no "-0"
  return fmt::format("{:.{}f}", v, digits);
}
}  // namespace

std::string rail_outlines_svg(const SliderGeometry& g, const SvgFrame& f,
                              const std::function<std::string(std::size_t)>& fill, const std::string& stroke,
                              double stroke_width) {
  std::string s;
  for (std::size_t k = 0; k < g.rails.size(); ++k) {
    const auto& r = g.rails[k];
    std::string pts;
    for (const auto& p : r.vertices) pts += fmt::format("{:.2f},{:.2f} ", f.X(p.x), f.Y(p.y));
    s += fmt::format("<polygon class=\"rail-outline\" points=\"{}\" fill=\"{}\" stroke=\"{}\" stroke-width=\"{}\">"
                     "<title>rail {}: {} recess {:.4g} nm</title></polygon>\n",
                     pts, fill ? fill(k) : std::string("none"), stroke, stroke_width, k + 1,
                     r.kind == RailKind::Step ? "step" : "ramp", r.recess[0] / 1e-9);
  }
  return s;
}

std::string rails_svg(const SurfaceModel& surface, double ppm) {
  const auto& g = surface.geometry();
  if (!(ppm > 0)) ppm = 900.0 / g.length;
  const double margin = 40, legend = 230;
  const double W = g.length * ppm + 2 * margin + legend, H = g.width * ppm + 2 * margin + 20;
  const SvgFrame frame{margin, margin, ppm, g.width};
  auto X = [&](double x) { return frame.X(x); };
  auto Y = [&](double y) { return frame.Y(y); };
  double zmin = g.base_recess, zmax = g.base_recess;
  for (const auto& r : g.rails)
    for (int k = 0; k < (r.kind == RailKind::Ramp ? 3 : 1); ++k)
      zmin = std::min(zmin, r.recess[static_cast<std::size_t>(k)]), zmax = std::max(zmax, r.recess[static_cast<std::size_t>(k)]);
  // colour by log depth so that nm-deep steps and um-deep cavities both read
  auto t_of = [&](double z) {
    double span = std::log10(1.0 + (zmax - zmin) / 1e-9);
    return span > 0 ? std::log10(1.0 + (z - zmin) / 1e-9) / span : 0.0;
  };
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0f}\" height=\"{:.0f}\" viewBox=\"0 0 {:.0f} {:.0f}\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      W, H, W, H);
  s += provenance_metadata();
  s += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"{}\" stroke=\"black\"/>\n",
                   X(0), Y(g.width), g.length * ppm, g.width * ppm, depth_colour(t_of(g.base_recess)));
  s += rail_outlines_svg(
      g, frame, [&](std::size_t k) { return depth_colour(t_of(g.rails[k].recess[0])); }, "#333", 0.6);
  for (const auto& r : g.rails)  // walls: dashed red edges
    for (std::size_t i = 0; i < r.vertices.size(); ++i)
      if (r.wall[i] > 0) {
        const auto &a = r.vertices[i], &b = r.vertices[(i + 1) % r.vertices.size()];
        s += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"#c00\" "
                         "stroke-width=\"1.2\" stroke-dasharray=\"3,2\"/>\n",
                         X(a.x), Y(a.y), X(b.x), Y(b.y));
      }
  for (std::size_t i = 0; i < g.points_of_interest.size(); ++i) {
    const auto& p = g.points_of_interest[i];
    s += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"4\" fill=\"none\" stroke=\"red\" stroke-width=\"1.5\"/>"
                     "<text x=\"{:.2f}\" y=\"{:.2f}\" fill=\"red\">{}</text>\n",
                     X(p.x), Y(p.y), X(p.x) + 5, Y(p.y) - 5, i + 1);
  }
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\">leading edge</text>\n", X(0), H - 8);
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"end\">trailing edge</text>\n", X(g.length), H - 8);
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\">outer edge (y = W) on top, inner (y = 0) at the bottom; {:.3f} x "
                   "{:.3f} mm</text>\n",
                   X(0), margin - 12, g.length * 1e3, g.width * 1e3);
  const double lx = X(g.length) + 20;
  double ly = margin + 10;
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\">levels (visible area)</text>\n", lx, ly);
  for (const auto& lvl : surface.level_areas()) {
    ly += 20;
    s += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"14\" height=\"14\" fill=\"{}\" stroke=\"#333\"/>"
                     "<text x=\"{:.2f}\" y=\"{:.2f}\">{:.1f} nm: {:.4f} mm2</text>\n",
                     lx, ly - 11, depth_colour(t_of(lvl.recess)), lx + 20, ly, lvl.recess / 1e-9, lvl.area * 1e6);
  }
  ly += 24;
  s += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"#c00\" stroke-width=\"1.2\" "
                   "stroke-dasharray=\"3,2\"/><text x=\"{:.2f}\" y=\"{:.2f}\">edge with wall profile</text>\n",
                   lx, ly - 4, lx + 14, ly - 4, lx + 20, ly);
  s += "</svg>\n";
  return s;
}

std::string pressure_svg(const SliderGeometry& g, const core::Grid2D& grid, std::span<const double> P,
                         const PressureSvgOptions& opt) {
  const std::size_t nx = grid.nx(), ny = grid.ny();
  if (P.size() != nx * ny)
    throw ConfigError(fmt::format("pressure_svg: {} pressure values for a {} x {} grid", P.size(), nx, ny));
  if (opt.max_raster < 2) throw ConfigError(fmt::format("pressure_svg: max_raster = {}: must be >= 2", opt.max_raster));
  if (nx < 2 || ny < 2) throw ConfigError(fmt::format("pressure_svg: a {} x {} grid: need at least 2 x 2 nodes", nx, ny));
  const double L = g.length, Wd = g.width;
  if (!(L > 0 && Wd > 0 && std::isfinite(L) && std::isfinite(Wd)))
    throw ConfigError(fmt::format("pressure_svg: slider {:g} x {:g} m: length and width must be finite and > 0", L, Wd));
  if (!std::isfinite(opt.pixels_per_metre) || opt.pixels_per_metre < 0)
    throw ConfigError(fmt::format("pressure_svg: pixels_per_metre = {:g}: must be finite and >= 0 (0: the default)",
                                  opt.pixels_per_metre));
  const double ppm = opt.pixels_per_metre > 0 ? opt.pixels_per_metre : 900.0 / L;
  if (!(L * ppm <= 1e5 && Wd * ppm <= 1e5))
    throw ConfigError(fmt::format("pressure_svg: {:g} x {:g} pixels: more than 100000 a side", L * ppm, Wd * ppm));

  // Colour scale: v = P - 1; [0, vmax] viridis on the upper palette, [vmin, 0) reds on the lower one.
  constexpr std::size_t nneg = pressure_negative_levels, npos = 256 - nneg;
  double vmin = 0;
  for (std::size_t k = 0; k < P.size(); ++k) {
    if (!std::isfinite(P[k])) throw ConfigError(fmt::format("pressure_svg: P[{}] = {:g} is not finite", k, P[k]));
    vmin = std::min(vmin, P[k] - 1.0);
  }
  const auto peak = static_cast<std::size_t>(std::max_element(P.begin(), P.end()) - P.begin());  // first largest
  const double vmax = std::max(0.0, P[peak] - 1.0);
  const double top = vmax > 0 ? vmax : 1.0;
  std::vector<core::Rgb> palette(256);
  for (std::size_t i = 0; i < nneg; ++i)  // 0 = most negative
    palette[i] = ramp(suction, 1.0 - static_cast<double>(i) / static_cast<double>(nneg));
  for (std::size_t i = 0; i < npos; ++i)
    palette[nneg + i] = ramp(viridis, static_cast<double>(i) / static_cast<double>(npos - 1));
  // positive values on a logarithmic scale t = ln(1 + v) / ln(1 + vmax) (sharp peaks and the ~1 atm structure of
  // the pads both read); negative values linear in v / vmin
  const double log_top = std::log1p(top);
  auto t_of = [&](double v) { return std::log1p(v) / log_top; };
  auto index_of = [&](double v) -> std::uint8_t {
    if (v >= 0) {
      const auto k = std::min(npos - 1, static_cast<std::size_t>(t_of(v) * static_cast<double>(npos)));
      return static_cast<std::uint8_t>(nneg + k);
    }
    const auto k = std::min(nneg - 1, static_cast<std::size_t>(v / vmin * static_cast<double>(nneg)));
    return static_cast<std::uint8_t>(nneg - 1 - k);
  };

  // Raster: 2 pixels per smallest node spacing, capped; each pixel takes its node-centred control volume's value.
  auto raster_size = [&](const core::Grid1D& axis, double len) {
    double dmin = len;
    for (std::size_t i = 0; i + 1 < axis.size(); ++i) dmin = std::min(dmin, axis[i + 1] - axis[i]);
    const double n = 2.0 * len / dmin;
    const auto r = static_cast<std::size_t>(std::ceil(n - 1e-6 * n));
    return std::clamp<std::size_t>(r, 2, opt.max_raster);
  };
  const std::size_t wpx = raster_size(grid.x, L), hpx = raster_size(grid.y, Wd);
  const auto ex = grid.x.dual_edges(), ey = grid.y.dual_edges();
  auto cell_of = [](const std::vector<double>& edges, double v, std::size_t n) {
    auto it = std::upper_bound(edges.begin(), edges.end(), v);
    const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, (it - edges.begin()) - 1));
    return std::min(i, n - 1);
  };
  std::vector<std::size_t> col(wpx), row(hpx);
  for (std::size_t c = 0; c < wpx; ++c)
    col[c] = cell_of(ex, (static_cast<double>(c) + 0.5) * L / static_cast<double>(wpx), nx);
  for (std::size_t r = 0; r < hpx; ++r)  // row 0 at the top (y = W)
    row[r] = cell_of(ey, Wd - (static_cast<double>(r) + 0.5) * Wd / static_cast<double>(hpx), ny);
  std::vector<std::uint8_t> node_index(P.size());
  for (std::size_t k = 0; k < P.size(); ++k) node_index[k] = index_of(P[k] - 1.0);
  std::vector<std::uint8_t> pix(wpx * hpx);
  for (std::size_t r = 0; r < hpx; ++r)
    for (std::size_t c = 0; c < wpx; ++c) pix[c + wpx * r] = node_index[col[c] + nx * row[r]];
  const auto png = core::encode_png_indexed(wpx, hpx, pix, palette);

  // Layout
  const double left = 70, top_margin = opt.title.empty() ? 30 : 50, bar_gap = 40, bar_w = 22, right = 150;
  const SvgFrame f{left, top_margin, ppm, Wd};
  const double pw = L * ppm, ph = Wd * ppm;
  const double bar_h = std::max(ph, 300.0);
  const double Wsvg = left + pw + bar_gap + bar_w + right, Hsvg = top_margin + std::max(ph, bar_h) + 80;
  std::string s = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"{:.0f}\" "
      "height=\"{:.0f}\" viewBox=\"0 0 {:.0f} {:.0f}\" font-family=\"sans-serif\" font-size=\"12\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      Wsvg, Hsvg, Wsvg, Hsvg);
  s += provenance_metadata();
  if (!opt.title.empty())
    s += fmt::format("<text x=\"{:.2f}\" y=\"20\" font-size=\"14\">{}</text>\n", left, xml_escape(opt.title));
  s += fmt::format("<image id=\"pressure-field\" x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" "
                   "preserveAspectRatio=\"none\" style=\"image-rendering:pixelated\" image-rendering=\"optimizeSpeed\" "
                   "xlink:href=\"data:image/png;base64,{}\"/>\n",
                   f.X(0), f.Y(Wd), pw, ph, core::base64(png));
  s += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"none\" stroke=\"black\"/>\n",
                   f.X(0), f.Y(Wd), pw, ph);
  s += rail_outlines_svg(g, f, {}, "white", 0.8);
  // peak marker
  const double xp = grid.x[peak % nx], yp = grid.y[peak / nx];
  s += fmt::format("<circle id=\"peak\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"6\" fill=\"none\" stroke=\"#e0007a\" "
                   "stroke-width=\"2\"><title>peak</title></circle>\n",
                   f.X(xp), f.Y(yp));
  // axes in mm
  const double xstep = nice_step(L * 1e3, 8), ystep = nice_step(Wd * 1e3, 6);
  for (double t = 0; t <= L * 1e3 * (1 + 1e-9); t += xstep) {
    const double px = f.X(t * 1e-3);
    s += fmt::format("<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{0:.2f}\" y2=\"{2:.2f}\" stroke=\"black\"/>"
                     "<text x=\"{0:.2f}\" y=\"{3:.2f}\" text-anchor=\"middle\">{4}</text>\n",
                     px, f.Y(0), f.Y(0) + 5, f.Y(0) + 18, tick_label(t, xstep));
  }
  for (double t = 0; t <= Wd * 1e3 * (1 + 1e-9); t += ystep) {
    const double py = f.Y(t * 1e-3);
    s += fmt::format("<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{2:.2f}\" y2=\"{1:.2f}\" stroke=\"black\"/>"
                     "<text x=\"{3:.2f}\" y=\"{4:.2f}\" text-anchor=\"end\">{5}</text>\n",
                     f.X(0) - 5, py, f.X(0), f.X(0) - 8, py + 4, tick_label(t, ystep));
  }
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" text-anchor=\"middle\">x (mm): leading edge left, trailing edge "
                   "right</text>\n",
                   f.X(L / 2), f.Y(0) + 36);
  s += fmt::format("<text transform=\"translate({:.2f},{:.2f}) rotate(-90)\" text-anchor=\"middle\">y (mm): inner edge "
                   "bottom</text>\n",
                   f.X(0) - 45, f.Y(Wd / 2));
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\">peak (p - pa)/pa = {:.4g} at x {:.4f} mm, y {:.4f} mm (circle); "
                   "minimum {:.4g}; grid {} x {}</text>\n",
                   f.X(0), f.Y(0) + 56, P[peak] - 1.0, xp * 1e3, yp * 1e3, vmin, nx, ny);

  // colour bar: the upper part (3/4 if there is suction) for [0, vmax], the lower for [vmin, 0)
  const double bx = f.X(L) + bar_gap, by = top_margin;
  const bool has_neg = vmin < 0;
  const double pos_h = has_neg ? 0.75 * bar_h : bar_h, neg_h = bar_h - pos_h;
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\">(p - pa)/pa</text>\n", bx - 10, by - 14);
  s += "<g shape-rendering=\"crispEdges\">\n";
  for (std::size_t i = 0; i < npos; ++i) {
    const double y1 = by + pos_h * (1.0 - static_cast<double>(i + 1) / static_cast<double>(npos));
    s += fmt::format("<rect{} x=\"{:.2f}\" y=\"{:.3f}\" width=\"{:.0f}\" height=\"{:.3f}\" fill=\"{}\"/>\n",
                     i + 1 == npos ? " id=\"bar-top\"" : "", bx, y1, bar_w, pos_h / static_cast<double>(npos) + 0.3,
                     hex(palette[nneg + i]));
  }
  if (has_neg)
    for (std::size_t i = 0; i < nneg; ++i) {  // index nneg - 1 (just below 0) at the top of this part
      const double y1 = by + pos_h + neg_h * static_cast<double>(nneg - 1 - i) / static_cast<double>(nneg);
      s += fmt::format("<rect x=\"{:.2f}\" y=\"{:.3f}\" width=\"{:.0f}\" height=\"{:.3f}\" fill=\"{}\"/>\n", bx, y1,
                       bar_w, neg_h / static_cast<double>(nneg) + 0.3, hex(palette[i]));
    }
  s += "</g>\n";
  s += fmt::format("<rect x=\"{:.2f}\" y=\"{:.2f}\" width=\"{:.0f}\" height=\"{:.2f}\" fill=\"none\" stroke=\"black\"/>\n",
                   bx, by, bar_w, bar_h);
  auto bar_tick = [&](double y, const std::string& label, bool bold) {
    s += fmt::format("<line x1=\"{0:.2f}\" y1=\"{1:.2f}\" x2=\"{2:.2f}\" y2=\"{1:.2f}\" stroke=\"black\"/>"
                     "<text x=\"{3:.2f}\" y=\"{4:.2f}\"{5}>{6}</text>\n",
                     bx + bar_w, y, bx + bar_w + 5, bx + bar_w + 8, y + 4, bold ? " font-weight=\"bold\"" : "", label);
  };
  // ticks at 0 and 1, 2, 5 x 10^k, at least 16 px apart and clear of the peak label
  double last_y = by + pos_h;  // the 0 tick
  for (int e = -6; e <= 6; ++e)
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * std::pow(10.0, e);
      if (v > top) continue;
      const double y = by + pos_h * (1 - t_of(v));
      if (last_y - y < 16 || y - by < 16) continue;
      bar_tick(y, fmt::format("{:g}", v), false);
      last_y = y;
    }
  bar_tick(by + pos_h, "0", false);
  bar_tick(by, fmt::format("{:.4g} (peak)", vmax), true);
  if (has_neg) {
    const double nstep = nice_step(-vmin, 3);
    for (double t = -nstep; t > vmin * (1 - 0.15); t -= nstep)
      bar_tick(by + pos_h + neg_h * (t / vmin), tick_label(t, nstep), false);
    bar_tick(by + bar_h, fmt::format("{:.3g} (min)", vmin), true);
  }
  s += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"10\">above 0: log scale ln(1 + v);</text>"
                   "<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"10\">below 0 (suction): linear</text>\n", bx - 10,
                   by + bar_h + 18, bx - 10, by + bar_h + 31);
  s += "</svg>\n";
  return s;
}

}  // namespace hdi::airbearing
