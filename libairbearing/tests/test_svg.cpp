#include <catch2/catch.hpp>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "hdi/airbearing/geometry_grid.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/airbearing/svg.hpp"
#include "hdi/core/build_info.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/png.hpp"
#include "test_util.hpp"

using namespace hdi::airbearing;
namespace core = hdi::core;

namespace {
// A minimal XML well-formedness check: every tag closed in order, attributes quoted and unique, no stray '<' or
// '&' in text or attribute values, one root element. Collects the elements with their attributes.
struct Element {
  std::string name;
  std::map<std::string, std::string> attr;
};
bool well_formed(const std::string& s, std::vector<Element>& elements, std::string& why) {
  std::vector<std::string> stack;
  int roots = 0;
  auto entity_ok = [&](std::size_t p) {
    const auto semi = s.find(';', p);
    if (semi == std::string::npos || semi - p > 8) return false;
    const auto name = s.substr(p + 1, semi - p - 1);
    return name == "amp" || name == "lt" || name == "gt" || name == "quot" || name == "apos" || (!name.empty() && name[0] == '#');
  };
  std::size_t p = 0;
  while (p < s.size()) {
    if (s[p] != '<') {
      if (s[p] == '&' && !entity_ok(p)) return why = "bare & in text", false;
      if (s[p] == '>') return why = "stray > in text", false;
      if (stack.empty() && !std::isspace(static_cast<unsigned char>(s[p]))) return why = "text outside the root", false;
      ++p;
      continue;
    }
    if (s.compare(p, 4, "<!--") == 0) {
      p = s.find("-->", p);
      if (p == std::string::npos) return why = "open comment", false;
      p += 3;
      continue;
    }
    if (s.compare(p, 2, "<?") == 0) {
      p = s.find("?>", p);
      if (p == std::string::npos) return why = "open declaration", false;
      p += 2;
      continue;
    }
    const bool closing = s[p + 1] == '/';
    std::size_t q = p + (closing ? 2 : 1);
    std::size_t n0 = q;
    while (q < s.size() && (std::isalnum(static_cast<unsigned char>(s[q])) || s[q] == ':' || s[q] == '-' || s[q] == '_')) ++q;
    const std::string name = s.substr(n0, q - n0);
    if (name.empty()) return why = "empty tag name", false;
    if (closing) {
      while (q < s.size() && std::isspace(static_cast<unsigned char>(s[q]))) ++q;
      if (q >= s.size() || s[q] != '>') return why = "bad closing tag " + name, false;
      if (stack.empty() || stack.back() != name) return why = "mismatched </" + name + ">", false;
      stack.pop_back();
      p = q + 1;
      continue;
    }
    Element e{name, {}};
    bool self_closing = false;
    for (;;) {
      while (q < s.size() && std::isspace(static_cast<unsigned char>(s[q]))) ++q;
      if (q >= s.size()) return why = "open tag " + name, false;
      if (s[q] == '>') break;
      if (s.compare(q, 2, "/>") == 0) {
        self_closing = true, ++q;
        break;
      }
      std::size_t a0 = q;
      while (q < s.size() && s[q] != '=' && !std::isspace(static_cast<unsigned char>(s[q]))) ++q;
      const std::string an = s.substr(a0, q - a0);
      if (an.empty() || q >= s.size() || s[q] != '=' || s[q + 1] != '"') return why = "bad attribute in " + name, false;
      const auto end = s.find('"', q + 2);
      if (end == std::string::npos) return why = "open attribute value", false;
      const std::string value = s.substr(q + 2, end - q - 2);
      if (value.find('<') != std::string::npos) return why = "< in an attribute value", false;
      for (std::size_t k = 0; k < value.size(); ++k)
        if (value[k] == '&' && !entity_ok(q + 2 + k)) return why = "bare & in an attribute value", false;
      if (!e.attr.emplace(an, value).second) return why = "repeated attribute " + an, false;
      q = end + 1;
    }
    if (stack.empty() && ++roots > 1) return why = "more than one root", false;
    elements.push_back(e);
    if (!self_closing) stack.push_back(name);
    p = q + 1;
  }
  if (!stack.empty()) return why = "unclosed <" + stack.back() + ">", false;
  return roots == 1 || (why = "no root", false);
}

std::vector<std::uint8_t> unbase64(const std::string& s) {
  auto val = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : c == '/' ? 63 : -1;
  };
  std::vector<std::uint8_t> out;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char c : s) {
    const int v = val(c);
    if (v < 0) continue;  // padding
    acc = (acc << 6) | static_cast<std::uint32_t>(v), bits += 6;
    if (bits >= 8) bits -= 8, out.push_back(static_cast<std::uint8_t>(acc >> bits));
  }
  return out;
}

struct Picture {
  std::size_t width = 0, height = 0;
  std::vector<core::Rgb> palette;
  std::vector<std::uint8_t> index;  // row 0 at the top
};
// Decodes the indexed PNG that pressure_svg embeds (8-bit palette, no interlace): the chunks read here, the zlib
// stream inflated by zlib, each row's filter (PNG spec 2nd ed. 9.2-9.4: None, Sub, Up, Average, Paeth) undone here.
Picture decode_png(const std::vector<std::uint8_t>& png) {
  auto be32 = [&](std::size_t at) {
    return (std::uint32_t{png[at]} << 24) | (std::uint32_t{png[at + 1]} << 16) | (std::uint32_t{png[at + 2]} << 8) | png[at + 3];
  };
  Picture pic;
  std::vector<std::uint8_t> z;
  for (std::size_t p = 8; p + 12 <= png.size();) {
    const std::uint32_t len = be32(p);
    const std::string type(png.begin() + static_cast<std::ptrdiff_t>(p + 4), png.begin() + static_cast<std::ptrdiff_t>(p + 8));
    const std::size_t d = p + 8;
    if (type == "IHDR") {
      pic.width = be32(d), pic.height = be32(d + 4);
      REQUIRE(png[d + 8] == 8);
      REQUIRE(png[d + 9] == 3);
      REQUIRE(png[d + 12] == 0);
    } else if (type == "PLTE") {
      for (std::size_t k = 0; k < len; k += 3) pic.palette.push_back({png[d + k], png[d + k + 1], png[d + k + 2]});
    } else if (type == "IDAT") {
      z.insert(z.end(), png.begin() + static_cast<std::ptrdiff_t>(d), png.begin() + static_cast<std::ptrdiff_t>(d + len));
    }
    p += 12 + len;
  }
  const std::size_t row = pic.width + 1;
  std::vector<std::uint8_t> raw(row * pic.height);
  uLongf n = static_cast<uLongf>(raw.size());
  REQUIRE(uncompress(raw.data(), &n, z.data(), static_cast<uLong>(z.size())) == Z_OK);
  REQUIRE(n == raw.size());
  std::vector<std::uint8_t> prev(pic.width, 0), cur(pic.width);
  for (std::size_t r = 0; r < pic.height; ++r) {
    const std::uint8_t filter = raw[r * row];
    const std::uint8_t* f = raw.data() + r * row + 1;
    for (std::size_t c = 0; c < pic.width; ++c) {
      const int a = c ? cur[c - 1] : 0, b = prev[c], ab = c ? prev[c - 1] : 0;
      int pred = 0;
      if (filter == 1) pred = a;
      else if (filter == 2) pred = b;
      else if (filter == 3) pred = (a + b) / 2;
      else if (filter == 4) {
        const int p0 = a + b - ab, pa = std::abs(p0 - a), pb = std::abs(p0 - b), pc = std::abs(p0 - ab);
        pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : ab;
      } else REQUIRE(filter == 0);
      cur[c] = static_cast<std::uint8_t>(f[c] + pred);
    }
    pic.index.insert(pic.index.end(), cur.begin(), cur.end());
    prev = cur;
  }
  return pic;
}

std::string hex(const core::Rgb& c) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", c.r, c.g, c.b);
  return b;
}

// tfc3 on a grid uniform in x and graded in y, with a synthetic field: a sharp peak near the trailing pad and
// suction in the middle.
struct Case {
  SliderGeometry g;
  core::Grid2D grid;
  std::vector<double> P;
  std::size_t peak = 0, low = 0;
  Case() {
    g = read_rail_file(hdi::test::tfc3_rail(), {}).geometry;
    std::vector<double> ys(61);
    for (std::size_t j = 0; j < ys.size(); ++j) {
      const double t = static_cast<double>(j) / 60.0;
      ys[j] = g.width * (t + 0.15 * std::sin(2 * 3.14159265358979 * t) / (2 * 3.14159265358979));
    }
    grid = {core::make_uniform_grid(0, g.length, 97), core::Grid1D(ys)};
    const std::size_t nx = grid.nx(), ny = grid.ny();
    P.resize(nx * ny);
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const double x = grid.x[i] / g.length, y = grid.y[j] / g.width;
        P[i + nx * j] = 1 + 30 * std::exp(-(std::pow(x - 0.93, 2) + std::pow(y - 0.46, 2)) / 0.002) -
                        0.8 * std::exp(-(std::pow(x - 0.45, 2) + std::pow(y - 0.5, 2)) / 0.05);
      }
    peak = static_cast<std::size_t>(std::max_element(P.begin(), P.end()) - P.begin());
    low = static_cast<std::size_t>(std::min_element(P.begin(), P.end()) - P.begin());
  }
  // palette index of the pixel at slider point (x, y)
  static std::uint8_t at(const Picture& pic, const SliderGeometry& g, double x, double y) {
    const auto c = std::min(pic.width - 1, static_cast<std::size_t>(x / g.length * static_cast<double>(pic.width)));
    const auto r = std::min(pic.height - 1, static_cast<std::size_t>((g.width - y) / g.width * static_cast<double>(pic.height)));
    return pic.index[c + pic.width * r];
  }
};
}  // namespace

TEST_CASE("the pressure picture is well-formed XML with one outline per rail", "[airbearing][svg]") {
  Case k;
  PressureSvgOptions opt;
  opt.title = "run 1 <tfc3> & a title that needs escaping";
  const auto svg = pressure_svg(k.g, k.grid, k.P, opt);
  std::vector<Element> elements;
  std::string why;
  const bool ok = well_formed(svg, elements, why);
  INFO(why);
  REQUIRE(ok);
  CHECK(elements.front().name == "svg");
  std::size_t outlines = 0, images = 0;
  for (const auto& e : elements) {
    if (e.name == "polygon" && e.attr.count("class") && e.attr.at("class") == "rail-outline") ++outlines;
    if (e.name == "image") ++images;
  }
  CHECK(outlines == k.g.rails.size());
  CHECK(k.g.rails.size() == 8);  // tfc3
  CHECK(images == 1);
}

TEST_CASE("both pictures name the program and the commit that wrote them in their metadata", "[airbearing][svg]") {
  Case k;
  const std::string expected = std::string("<metadata id=\"provenance\">written by hdisim ") +
                               hdi::core::program_version() + " (commit " + hdi::core::program_commit() + ")</metadata>";
  CHECK(pressure_svg(k.g, k.grid, k.P, {}).find(expected) != std::string::npos);
  CHECK(rails_svg(SurfaceModel(k.g)).find(expected) != std::string::npos);
}

TEST_CASE("the cell with the peak pressure has the top colour of the colour bar", "[airbearing][svg]") {
  Case k;
  const auto svg = pressure_svg(k.g, k.grid, k.P);
  std::vector<Element> elements;
  std::string why;
  REQUIRE(well_formed(svg, elements, why));
  std::string href, top;
  for (const auto& e : elements) {
    if (e.name == "image") href = e.attr.at("xlink:href");
    if (e.attr.count("id") && e.attr.at("id") == "bar-top") top = e.attr.at("fill");
  }
  const std::string prefix = "data:image/png;base64,";
  REQUIRE(href.compare(0, prefix.size(), prefix) == 0);
  const auto pic = decode_png(unbase64(href.substr(prefix.size())));
  REQUIRE(pic.palette.size() == 256);
  // 2 pixels per smallest node spacing: 2 x 96 columns; the graded y grid's smallest spacing sets the rows
  CHECK(pic.width == 192);
  const std::size_t nx = k.grid.nx();
  const auto ip = Case::at(pic, k.g, k.grid.x[k.peak % nx], k.grid.y[k.peak / nx]);
  CHECK(ip == 255);
  CHECK(hex(pic.palette[ip]) == top);
  // suction is drawn in the diverging arm, in a colour the positive scale does not use
  const auto il = Case::at(pic, k.g, k.grid.x[k.low % nx], k.grid.y[k.low / nx]);
  CHECK(il == 0);  // the most negative value takes the end of the arm
  for (std::size_t i = pressure_negative_levels; i < 256; ++i) CHECK_FALSE(pic.palette[i] == pic.palette[il]);
}

TEST_CASE("a pressure field that does not match the grid is refused", "[airbearing][svg][errors]") {
  Case k;
  k.P.pop_back();
  CHECK_THROWS_AS(pressure_svg(k.g, k.grid, k.P), hdi::ConfigError);
}
