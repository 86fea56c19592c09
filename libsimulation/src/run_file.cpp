#include "hdi/simulation/run_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <map>
#include <numbers>
#include <sstream>

#include "hdi/airbearing/gas.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"
#include "legacy_sections.hpp"

namespace hdi::simulation {
using core::TextReader;

using detail::RunReader;
using detail::check_count;
using detail::code_of;

RunFile parse_run_file(const std::string& name, const std::string& text) {
  RunFile f;
  RunReader rr(name, text);
  auto& r = rr.r();
  if (r.at_end()) throw InputError(name, 0, "", "the file is empty (expected a run.dat)");
  f.header1 = std::string(r.read_line("header line 1"));
  f.header2 = std::string(r.read_line("header line 2"));
  auto& w = f.warnings;
  std::map<std::string, int> at;  // the line of each value check_run_values looks at

  rr.section("Solution Control", w);
  rr.labels("solution control", true, {"istiff", "isolv", "ioldg", "iadpt", "isave"});
  auto sc = r.read_ints({"istiff", "isolv", "ioldg", "iadpt", "isave"});
  f.istiff = rr.int_of(sc[0]), f.isolv = rr.int_of(sc[1]), f.ioldg = rr.int_of(sc[2]), f.iadpt = rr.int_of(sc[3]),
  f.isave = rr.int_of(sc[4]);
  check_count(r, f.isolv, 0, 2, "isolv");
  const char* const flags[] = {"istiff", "isolv", "ioldg", "iadpt", "isave"};
  for (std::size_t k : {0u, 2u, 3u, 4u}) check_count(r, sc[k], 0, 1, flags[k]);

  rr.section("Attitude", w);
  rr.labels("initial attitude", true, {"hm", "pitch", "roll"});
  auto att = r.read_reals({"hm", "pitch", "roll"});
  f.hm = att[0], f.pitch = att[1], f.roll = att[2];
  for (const char* n : {"hm", "pitch", "roll"}) at[n] = r.line_number();

  rr.section("Runs", w);
  rr.labels("runs", true, {"irad", "irpm", "ialt", "sort"});
  auto runs = r.read_ints({"irad", "irpm", "ialt", "sort"});
  check_count(r, runs[0], 1, 100000, "irad");
  check_count(r, runs[1], 1, 100000, "irpm");
  check_count(r, runs[2], 0, 100000, "ialt");
  f.sort = rr.int_of(runs[3]);
  at["sort"] = r.line_number();
  rr.labels("radii", true, {"radii", "radius"});
  f.radii = rr.reals(runs[0], "radius");
  at["radii"] = r.line_number();
  rr.labels("skews", true, {"skews", "skew"});
  f.skews_deg = rr.reals(runs[0], "skew");
  at["skews"] = r.line_number();
  rr.labels("RPMs", true, {"rpms", "rpm"});
  f.rpms = rr.reals(runs[1], "rpm");
  at["rpms"] = r.line_number();
  rr.labels("altitudes", runs[2] > 0, {"altitudes", "altitude"});
  f.altitudes = rr.reals(runs[2], "altitude");
  for (std::size_t k = 0; k < f.altitudes.size(); ++k) at[fmt::format("altitude {}", k + 1)] = r.line_number();

  rr.section("Air Parameters", w);
  rr.labels("air parameters", true, {"p0", "al", "vis"});
  auto air = r.read_reals({"p0", "al", "vis"});
  f.p0 = air[0], f.mean_free_path = air[1], f.viscosity = air[2];
  for (const char* n : {"p0", "al", "vis"}) at[n] = r.line_number();

  rr.section("Load Parameters", w);
  rr.labels("load parameters", true, {"f0", "xf0", "yf0", "psa", "rsa", "usestiff"});
  auto ld = r.read_reals({"f0", "xf0", "yf0", "psa", "rsa", "usestiff"});
  f.f0 = ld[0], f.xf0 = ld[1], f.yf0 = ld[2], f.psa = ld[3], f.rsa = ld[4];
  f.usestiff = code_of(r, ld[5], 0, 1, "usestiff");
  for (const char* n : {"f0", "xf0", "yf0", "psa", "rsa"}) at[n] = r.line_number();
  rr.labels("torques", true, {"xfs", "yfs", "emax", "skp", "skr"});
  auto tq = r.read_reals({"xfs", "yfs", "emax", "skp", "skr"});
  f.xfs = tq[0], f.yfs = tq[1], f.emax = tq[2], f.skp = tq[3], f.skr = tq[4];
  for (const char* n : {"xfs", "yfs", "emax", "skp", "skr"}) at[n] = r.line_number();

  rr.section("Grid Control", w);
  rr.labels("grid size", true, {"nx", "ny"});
  auto nn = r.read_ints({"nx", "ny"});
  at["nx ny"] = at["ny"] = r.line_number();
  check_count(r, nn[0], 3, 100000, "nx");
  check_count(r, nn[1], 3, 100000, "ny");
  f.nx = rr.int_of(nn[0]), f.ny = rr.int_of(nn[1]);
  rr.labels("grid sections", true, {"nsx", "nsy", "isymm"});
  auto ns = r.read_ints({"nsx", "nsy", "isymm"});
  check_count(r, ns[0], 1, 10000, "nsx");
  check_count(r, ns[1], 1, 10000, "nsy");
  check_count(r, ns[2], 0, 1, "isymm");
  f.nsx = rr.int_of(ns[0]), f.nsy = rr.int_of(ns[1]), f.isymm = rr.int_of(ns[2]);
  rr.labels("xnt", f.nsx - 1 > 0, {"xnt"});
  f.xnt = rr.reals(f.nsx - 1, "xnt");
  rr.labels("nxt", f.nsx - 1 > 0, {"nxt"});
  f.nxt = rr.ints(f.nsx - 1, "nxt");
  rr.labels("dxr", true, {"dxr"});
  f.dxr = rr.reals(f.nsx, "dxr");
  at["xnt/nxt/dxr"] = r.line_number();
  rr.labels("ynt", f.nsy - 1 > 0, {"ynt"});
  f.ynt = rr.reals(f.nsy - 1, "ynt");
  rr.labels("nyt", f.nsy - 1 > 0, {"nyt"});
  f.nyt = rr.ints(f.nsy - 1, "nyt");
  rr.labels("dyr", true, {"dyr"});
  f.dyr = rr.reals(f.nsy, "dyr");
  at["ynt/nyt/dyr"] = r.line_number();

  rr.section("Adaptive Grid", w);
  rr.labels("adaptive grid x", true, {"difmax_x", "decay_x", "ipmax_x", "iadaptmode_x"});
  {
    auto t = r.read_tokens("adaptive grid x");
    std::vector<double> v;
    for (std::size_t i = 0; i < t.size(); ++i) {
      double d;
      if (!TextReader::parse_real(t[i], d))
        throw r.error(fmt::format("adaptive grid x value {}", i + 1), fmt::format("expected a number, found '{}'", t[i]));
      v.push_back(d);
    }
    if (v.size() < 3)
      throw r.error("difmax_x decay_x ipmax_x", fmt::format("expected 3 or 4 values, found {}", v.size()));
    f.difmax_x = v[0], f.decay_x = v[1], f.ipmax_x = code_of(r, v[2], 0, 1, "ipmax_x");
    at["difmax_x"] = at["decay_x"] = r.line_number();
    f.has_iadaptmode = v.size() >= 4;
    if (f.has_iadaptmode) f.iadaptmode_x = code_of(r, v[3], 0, 1, "iadaptmode_x");
  }
  rr.labels("adaptive grid y", true, {"difmax_y", "decay_y", "ipmax_y"});
  auto ay = r.read_reals({"difmax_y", "decay_y", "ipmax_y"});
  f.difmax_y = ay[0], f.decay_y = ay[1], f.ipmax_y = code_of(r, ay[2], 0, 1, "ipmax_y");
  at["difmax_y"] = at["decay_y"] = r.line_number();
  for (int dir = 0; dir < 2; ++dir) {
    rr.section(dir == 0 ? "Refinement in X" : "Refinement in Y", w);
    rr.labels("number of regions", true, {"numxregions", "numyregions"});
    const long nreg = r.read_int(dir == 0 ? "numXRegions" : "numYRegions");
    check_count(r, nreg, 0, 100000, dir == 0 ? "numXRegions" : "numYRegions");
    rr.labels("region bounds", nreg > 0, {"lower", "upper", "amount"});
    auto& regs = dir == 0 ? f.x_regions : f.y_regions;
    for (long k = 0; k < nreg; ++k) {
      auto v = r.read_reals({fmt::format("region {} lower", k + 1), fmt::format("region {} upper", k + 1),
                             fmt::format("region {} amount", k + 1)});
      regs.push_back({v[0], v[1], v[2]});
    }
  }

  rr.section("Reynolds Equation", w);
  rr.labels("Reynolds equation", true, {"ischeme", "imdoel", "imodel", "akmax", "beta", "gamma", "accommodation", "mgnest"});
  auto re = r.read_reals({"ischeme", "imodel", "akmax", "beta", "gamma", "accommodation", "mgnest"});
  f.ischeme = code_of(r, re[0], 0, 4, "ischeme");  // 3, 4: hdisim extensions
  f.imodel = code_of(r, re[1], 0, 3, "imodel");
  f.akmax = re[2], f.beta = re[3], f.gamma = re[4], f.accommodation = re[5];
  f.mgnest = code_of(r, re[6], 0, 100, "mgnest");
  at["accommodation"] = r.line_number();

  rr.section("Partial Contact", w);
  rr.labels("partial contact", true, {"icmodel", "stdasp", "dnsasp", "constanta", "constantb"});
  auto pc = r.read_reals({"icmodel", "stdasp", "dnsasp", "ConstantA", "ConstantB"});
  f.icmodel = code_of(r, pc[0], 0, 2, "icmodel"), f.stdasp = pc[1], f.dnsasp = pc[2], f.const_a = pc[3], f.const_b = pc[4];
  rr.labels("asperity parameters", true, {"rdsasp", "eyoung", "yldstr", "elecpot"});
  auto pa = r.read_reals({"rdsasp", "eyoung", "yldstr", "elecpot"});
  f.rdsasp = pa[0], f.eyoung = pa[1], f.yldstr = pa[2], f.elecpot = pa[3];
  rr.labels("friction", true, {"frcoe", "pratio"});
  auto fr = r.read_reals({"frcoe", "pratio"});
  f.frcoe = fr[0], f.pratio = fr[1];

  rr.section("Sensitivities", w);  // skips (with a warning) an unknown block such as SBL_params before it
  rr.labels("sensitivities 1", true, {"crowninc", "camberinc", "twistinc"});
  auto s1 = r.read_reals({"crowninc", "camberinc", "twistinc"});
  rr.labels("sensitivities 2", true, {"tlnginc", "tanginc", "loadinc"});
  auto s2 = r.read_reals({"tlnginc", "tanginc", "loadinc"});
  rr.labels("sensitivities 3", true, {"ptrqinc", "rtrqinc", "rtrquinc", "recessinc"});
  auto s3 = r.read_reals({"ptrqinc", "rtrqinc", "recessinc"});
  f.crowninc = s1[0], f.camberinc = s1[1], f.twistinc = s1[2], f.tlnginc = s2[0], f.tanginc = s2[1],
  f.loadinc = s2[2], f.ptrqinc = s3[0], f.rtrqinc = s3[1], f.recessinc = s3[2];
  // iwscale closes the block in the manual's layout; a file that ends the block without it keeps the default
  // (Proportional), which only matters to a base recess sensitivity.
  if (rr.next_is_section() || rr.peek() >= rr.lines().size()) {
    if (f.recessinc != 0)
      w.push_back(fmt::format("{}: no iwscale line after the sensitivities; the base recess sensitivity scales the "
                              "wall profiles proportionally (iwscale = 1)",
                              name));
  } else {
    rr.labels("iwscale", true, {"iwscale"});
    const long iw = r.read_int("iwscale");
    check_count(r, iw, 0, 1, "iwscale");
    f.iwscale = static_cast<int>(iw);
  }

  rr.skip_unknown(w);
  if (rr.at_section("Additional Parameters")) {
    rr.section("Additional Parameters", w);
    f.has_additional = true;
    rr.labels("additional parameters", true, {"output_shear", "use_imf", "use_standard_air"});
    auto t = r.read_tokens("additional parameters");
    std::vector<long> v;
    for (std::size_t i = 0; i < t.size(); ++i) {
      long x;
      if (!TextReader::parse_int(t[i], x))
        throw r.error(fmt::format("additional parameter {}", i + 1), fmt::format("expected an integer, found '{}'", t[i]));
      v.push_back(x);
    }
    if (v.size() < 2) throw r.error("output_shear use_imf", "expected at least 2 values");
    const char* const switches[] = {"output_shear", "use_imf", "use_standard_air"};
    for (std::size_t i = 0; i < v.size() && i < 3; ++i) check_count(r, v[i], 0, 1, switches[i]);
    f.output_shear = static_cast<int>(v[0]), f.use_imf = static_cast<int>(v[1]);
    f.has_use_standard_air = v.size() >= 3;
    if (f.has_use_standard_air) f.use_standard_air = static_cast<int>(v[2]);
    if (!rr.next_is_section() && rr.peek() < rr.lines().size()) {
      rr.labels("humidity", true, {"do_humidity", "temperature", "humidity"});
      auto h = r.read_reals({"do_humidity", "temperature", "humidity"});
      f.has_humidity = true, f.do_humidity = code_of(r, h[0], 0, 1, "do_humidity"), f.temperature = h[1],
      f.humidity = h[2];
      at["temperature"] = r.line_number();
    }
  }
  rr.skip_unknown(w);
  if (rr.at_section("Comments")) {
    rr.section("Comments", w);
    std::string c;
    while (static_cast<std::size_t>(r.line_number()) < rr.lines().size()) {
      if (!c.empty()) c += "\n";
      c += std::string(r.read_line("comments"));
    }
    f.comments = c;
  }
  if (rr.peek() < rr.lines().size()) {  // a section of run.dat out of its place: said, not dropped
    const auto k = rr.peek();
    throw InputError(name, static_cast<int>(k) + 1, "Additional Parameters / Comments",
                     fmt::format("expected the Additional Parameters or the Comments section (or the end of the "
                                 "file) after the sensitivities, found '{}'",
                                 rr.lines()[k]));
  }
  check_run_values(f, name, [&](const std::string& field) {
    const auto k = at.find(field);
    return k == at.end() ? 0 : k->second;
  });
  for (const auto& [field, line] : at) f.sources[field] = {field, line};
  w.insert(w.end(), r.warnings().begin(), r.warnings().end());  // values left over on record lines
  return f;
}

void check_run_values(const RunFile& f, const std::string& path, const std::function<int(const std::string&)>& line_of) {
  auto require = [&](bool ok, const std::string& field, const std::string& expected, double found) {
    if (!ok)
      throw InputError(path, line_of ? line_of(field) : 0, field,
                       fmt::format("expected {}, found {:g}", expected, found));
  };
  auto finite = [](double v) { return std::isfinite(v); };
  require(finite(f.hm) && std::abs(f.hm) < 1e-3, "hm", "an initial spacing below 1 mm in size", f.hm);
  require(finite(f.pitch) && std::abs(f.pitch) < 0.1, "pitch", "an initial pitch below 0.1 rad in size", f.pitch);
  require(finite(f.roll) && std::abs(f.roll) < 0.1, "roll", "an initial roll below 0.1 rad in size", f.roll);
  require(!f.radii.empty(), "irad", "at least one radius", 0);
  require(f.skews_deg.size() == f.radii.size(), "skews", fmt::format("one skew per radius ({})", f.radii.size()),
          static_cast<double>(f.skews_deg.size()));
  // Bounds far beyond any drive (a unit slip or a misplaced value, not a design), so that nothing absurd reaches the
  // solver to come back as NaN loads.
  // (radii up to 1000 km: a huge radius is how a case asks for a disk speed that does not vary across the slider)
  for (double v : f.radii) require(finite(v) && v >= 1e-4 && v <= 1e6, "radii", "radii in [0.1 mm, 1000 km]", v);
  for (double v : f.skews_deg) require(finite(v) && std::abs(v) < 90.0, "skews", "skews in (-90, 90) deg", v);
  for (double v : f.rpms) require(finite(v) && v > 0 && v <= 1e6, "rpms", "disk speeds in (0, 1e6] rpm", v);
  for (double rpm : f.rpms)  // the disk's surface speed under the slider: from 1 um/s to 10 km/s
    for (double r : f.radii) {
      const double u = rpm * (2 * std::numbers::pi / 60) * r;
      require(u >= 1e-6 && u <= 1e4, "rpms", fmt::format("a disk surface speed in [1 um/s, 10 km/s] at radius {:g} m",
                                                         r), rpm);
    }
  require(finite(f.p0) && f.p0 > 0 && f.p0 <= 1e8, "p0", "an ambient pressure in (0, 1e8] Pa", f.p0);
  require(finite(f.mean_free_path) && f.mean_free_path > 0 && f.mean_free_path <= 1e-3, "al",
          "a mean free path in (0, 1 mm]", f.mean_free_path);
  require(finite(f.viscosity) && f.viscosity > 0 && f.viscosity <= 1, "vis", "a viscosity in (0, 1] Pa s",
          f.viscosity);
  require(finite(f.f0) && f.f0 >= 0 && f.f0 <= 1, "f0", "a load in [0, 1] kg", f.f0);
  for (auto [v, n] : {std::pair{f.xf0, "xf0"}, {f.yf0, "yf0"}})
    require(finite(v) && std::abs(v) <= 0.1, n, "a load point offset within 0.1 m", v);
  for (auto [v, n] : {std::pair{f.psa, "psa"}, {f.rsa, "rsa"}})  // (bounded only where usestiff = 1 uses them)
    require(finite(v) && (f.usestiff == 0 || std::abs(v) < 0.1), n, "a static angle below 0.1 rad in size", v);
  for (auto [v, n] : {std::pair{f.xfs, "xfs"}, {f.yfs, "yfs"}})
    require(finite(v) && std::abs(v) <= 1e6, n, "a torque within 1e6 uN m", v);
  require(finite(f.emax) && f.emax > 0 && f.emax <= 0.1, "emax", "a load error in (0, 0.1]", f.emax);
  if (f.iadpt != 0) {  // used only when the grid is adapted
    for (auto [v, n] : {std::pair{f.difmax_x, "difmax_x"}, {f.difmax_y, "difmax_y"}})
      require(finite(v) && v >= 1 && v <= 1e6, n, "a Max/Min density ratio in [1, 1e6]", v);
    for (auto [v, n] : {std::pair{f.decay_x, "decay_x"}, {f.decay_y, "decay_y"}})
      require(finite(v) && v >= 0 && v <= 1e6, n, "a decay in [0, 1e6]", v);
  }
  require(finite(f.skp) && f.skp >= 0, "skp", "a pitch stiffness >= 0 N m / rad", f.skp);
  require(finite(f.skr) && f.skr >= 0, "skr", "a roll stiffness >= 0 N m / rad", f.skr);
  require(finite(f.accommodation) && f.accommodation > 0 && f.accommodation <= 1, "accommodation",
          "an accommodation coefficient in (0, 1]", f.accommodation);
  require(f.sort >= 0 && f.sort <= 2, "sort",
          "0 (the file's order), 1 (smaller absolute skews first) or 2 (outer radii first)", f.sort);
  for (std::size_t k = 0; k < f.altitudes.size(); ++k)
    require(f.altitudes[k] >= -500.0 && f.altitudes[k] <= 11000.0, fmt::format("altitude {}", k + 1),
            "an altitude in [-500, 11000] m (the troposphere of the standard atmosphere)", f.altitudes[k]);
  require(finite(f.temperature) && f.temperature > -273.15 && f.temperature <= 1000, "temperature",
          "a temperature in (-273.15, 1000] degC", f.temperature);
  // The drive temperature is used at a non-zero altitude: the air model says whether it can take it.
  for (double alt : f.altitudes) {
    if (alt == 0.0) continue;
    try {
      (void)airbearing::drive_air(alt, f.temperature);
    } catch (const ConfigError& e) {
      throw InputError(path, line_of ? line_of("temperature") : 0, "temperature", e.what());
    }
  }
}

RunFile read_run_file(const std::string& path) {
  return parse_run_file(path, core::read_text_file(path, "run file"));
}

std::string format_run_file(const RunFile& f) {
  if (f.radii.empty() || f.skews_deg.size() != f.radii.size())
    throw ConfigError(fmt::format("run.dat: {} radii and {} skews: give at least one radius and one skew per radius",
                                  f.radii.size(), f.skews_deg.size()));
  auto R = airbearing::format_cml_real;
  auto row = [&](const std::vector<double>& v) {
    std::string s;
    for (double x : v) s += fmt::format(" {:<15}", R(x));
    return s + "\n";
  };
  std::string s = f.header1 + "\n" + f.header2 + "\n";
  s += "***************Solution Control***************\nistiff isolv   ioldg   iadpt   isave\n";
  s += fmt::format(" {:<7}{:<8}{:<8}{:<8}{}\n", f.istiff, f.isolv, f.ioldg, f.iadpt, f.isave);
  s += "***************Intial Attitude***************\nhm(m)          pitch(rad)     roll(rad)\n";
  s += row({f.hm, f.pitch, f.roll});
  s += "***************Runs***************\nirad           irpm           ialt         sort\n";
  s += fmt::format(" {:<15}{:<15}{:<15}{}\n", f.radii.size(), f.rpms.size(), f.altitudes.size(), f.sort);
  s += "radii(m)\n" + row(f.radii) + "skews(deg)\n" + row(f.skews_deg) + "RPMs\n" + row(f.rpms) + "altitudes(m)\n" +
       row(f.altitudes);
  s += "***************Air Parameters***************\np0(pa)         al(m)          vis(nsm^-2)\n";
  s += row({f.p0, f.mean_free_path, f.viscosity});
  s += "***************Load Parameters***************\nf0(kg)         xf0(m)         yf0(m)         psa            "
       "rsa            usestiff\n";
  s += row({f.f0, f.xf0, f.yf0, f.psa, f.rsa}).substr(0, row({f.f0, f.xf0, f.yf0, f.psa, f.rsa}).size() - 1) +
       fmt::format(" {}\n", f.usestiff);
  s += "xfs(uNM)       yfs(uNM)       emax           skp            skr\n";
  s += row({f.xfs, f.yfs, f.emax, f.skp, f.skr});
  s += "***************Grid Control***************\nnx      ny\n";
  s += fmt::format(" {:<8}{}\n", f.nx, f.ny);
  s += "nsx      nsy     isymm\n" + fmt::format(" {:<8}{:<8}{}\n", f.nsx, f.nsy, f.isymm);
  auto irow = [](const std::vector<long>& v) {
    std::string t;
    for (long x : v) t += fmt::format(" {}", x);
    return t + "\n";
  };
  s += "xnt(i), i = 2, nsx\n" + row(f.xnt) + "nxt(i), i = 2, nsx\n" + irow(f.nxt) + "dxr(i), i = 1, nsx\n" + row(f.dxr);
  s += "ynt(i), i = 2, nsy\n" + row(f.ynt) + "nyt(i), i = 2, nsy\n" + irow(f.nyt) + "dyr(i), i = 1, nsy\n" + row(f.dyr);
  s += "**************Adaptive Grid****************\n";
  if (f.has_iadaptmode)
    s += "difmax_x        decay_x        ipmax_x      iadaptmode_x\n" +
         fmt::format(" {:<15}{:<15}{:<13}{}\n", f.difmax_x, f.decay_x, f.ipmax_x, f.iadaptmode_x);
  else
    s += "difmax_x        decay_x        ipmax_x\n" + fmt::format(" {:<15}{:<15}{}\n", f.difmax_x, f.decay_x, f.ipmax_x);
  s += "difmax_y        decay_y        ipmax_y\n" + fmt::format(" {:<15}{:<15}{}\n", f.difmax_y, f.decay_y, f.ipmax_y);
  for (int dir = 0; dir < 2; ++dir) {
    const auto& regs = dir == 0 ? f.x_regions : f.y_regions;
    s += dir == 0 ? "********Mesh Refinement in X Direction*******\nnumXRegions\n"
                  : "*******Mesh Refinement in Y Direction********\nnumYRegions\n";
    s += fmt::format("{}\nLower         Upper          Amount\n", regs.size());
    for (const auto& g : regs) s += row({g.lower, g.upper, g.amount});
  }
  s += "***************Reynolds Equation***************\nischeme        imdoel         akmax         beta           "
       "gamma         accommodation   mgnest\n";
  s += fmt::format(" {:<15}{:<15}", f.ischeme, f.imodel) + row({f.akmax, f.beta, f.gamma, f.accommodation}).substr(0, row({f.akmax, f.beta, f.gamma, f.accommodation}).size() - 1) +
       fmt::format(" {}\n", f.mgnest);
  s += "***************Partial Contact***************\nicmodel        stdasp(m)      dnsasp(m^-2)   ConstantA      "
       "ConstantB\n";
  s += fmt::format(" {:<15}", f.icmodel) + row({f.stdasp, f.dnsasp, f.const_a, f.const_b});
  s += "rdsasp(m)      eyoung(pa)     yldstr(pa)     elecpot(v)\n" + row({f.rdsasp, f.eyoung, f.yldstr, f.elecpot});
  s += "frcoe          pratio\n" + row({f.frcoe, f.pratio});
  s += "***************Sensitivities***************\ncrowninc(m)    camberinc(m)   twistinc(m)\n" +
       row({f.crowninc, f.camberinc, f.twistinc});
  s += "tlnginc(m)     tanginc(rad)   loadinc(kg)\n" + row({f.tlnginc, f.tanginc, f.loadinc});
  s += "ptrqinc(uNM)   rtrquinc(uNM)  recessinc(m)\n" + row({f.ptrqinc, f.rtrqinc, f.recessinc});
  s += fmt::format("iwscale\n {}\n", f.iwscale);
  if (f.has_additional) {
    s += "***********************Additional Parameters*******************\n";
    if (f.has_use_standard_air)
      s += fmt::format("  output_shear   use_imf        use_standard_air\n  {:<15}{:<15}{}\n", f.output_shear, f.use_imf,
                       f.use_standard_air);
    else
      s += fmt::format("  output_shear   use_imf\n  {:<15}{}\n", f.output_shear, f.use_imf);
    if (f.has_humidity)
      s += fmt::format("  do_humidity    temperature    humidity\n  {:<15}{:<15.6f}{:.6f}\n", f.do_humidity,
                       f.temperature, f.humidity);
  }
  s += "***************Comments***************\n" + f.comments;
  return s;
}

void write_run_file(const std::string& path, const RunFile& run) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, 0, "", "cannot open the file for writing");
  out << format_run_file(run);
  if (!out) throw InputError(path, 0, "", "write failed");
}

}  // namespace hdi::simulation
