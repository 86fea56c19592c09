#include "hdi/simulation/case_file.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include "hdi/core/error.hpp"
#include "hdi/core/text_reader.hpp"
#include "hdi/core/units.hpp"
#include "toml_detail.hpp"

namespace hdi::simulation {
namespace fs = std::filesystem;

using namespace detail;

namespace {
// The words of the enumerations; a word's index is its run.dat code.
const std::vector<std::string_view> kSolve = {"fixed_attitude", "fly_height", "geometry"};
const std::vector<std::string_view> kInitialGrid = {"geometric_series", "existing"};
const std::vector<std::string_view> kScheme = {"upwind", "hybrid", "power_law"};
const std::vector<std::string_view> kSlip = {"continuum", "first_order", "second_order", "fukui_kaneko"};
const std::vector<std::string_view> kContact = {"none", "greenwood_williamson", "elastic_plastic"};
const std::vector<std::string_view> kWidthScaling = {"fixed", "proportional"};
// [models] gravity: the reference's 9.81 m/s^2 or standard gravity 9.80665 m/s^2.
const std::vector<std::string_view> kGravity = {"reference", "standard"};
}  // namespace

// The first and the last line of a case that format_case_toml wrote.
constexpr std::string_view kCaseFirstLine = "# hdisim case: the content of a CML Air run.dat";
constexpr std::string_view kEndOfCase = "# end of case";

// -------------------- public API
bool is_toml_name(const std::string& path) {
  return lower(fs::path(path).extension().string()) == ".toml";
}
bool is_run_dat_name(const std::string& path) {
  const std::string name = fs::path(path).filename().string();
  return name == "run.dat" || lower(fs::path(path).extension().string()) == ".dat";
}

CaseFile parse_case_toml(const std::string& name, const std::string& text) {
  toml::table doc = parse_toml_document(name, text);
  CaseFile c;
  RunFile& f = c.run;
  Section root(name, &doc, "");

  {
    Section s = root.table("case");
    if (const toml::array* h = s.array("header")) {
      if (h->size() != 2 || !h->get(0)->is_string() || !h->get(1)->is_string())
        throw s.error(*h, "header", "expected the two header lines of run.dat as two strings");
      for (std::size_t i = 0; i < 2; ++i)
        if (h->get(i)->as_string()->get().find_first_of("\r\n") != std::string::npos)
          throw s.error(*h->get(i), fmt::format("header[{}]", i + 1),
                        "a header line cannot hold a line break");
      f.header1 = to_latin1(h->get(0)->as_string()->get());
      f.header2 = to_latin1(h->get(1)->as_string()->get());
    }
    s.text("comments", f.comments);
    f.comments = to_latin1(f.comments);
    s.finish();
  }
  {
    Section s = root.table("slider");
    s.text("rail", c.rail_file);
    if (const toml::node* n = s.get("rail"); n && c.rail_file.empty())
      throw s.error(*n, "rail", "empty file name");
    s.finish();
  }
  {
    Section s = root.table("solution");
    s.choice("solve", f.isolv, kSolve, true);
    s.flag("stiffness", f.istiff);
    s.choice("initial_grid", f.ioldg, kInitialGrid, false);
    s.flag("adaptive_grid", f.iadpt);
    s.flag("save_pressure", f.isave);
    if (const toml::node* n = s.get("accuracy")) {
      f.accuracy = s.number_of(*n, "accuracy");
      if (!(f.accuracy >= 0 && f.accuracy < 1))
        throw s.error(*n, "accuracy", "expected a relative accuracy in [0, 1) (0.005 for 0.5 %; 0: the grid as given)");
    }
    s.finish();
  }
  {
    Section s = root.table("initial_attitude");
    s.quantity("hm", "m", f.hm);
    s.quantity("pitch", "rad", f.pitch);
    s.quantity("roll", "rad", f.roll);
    s.finish();
  }
  {
    Section s = root.table("runs");
    const toml::array* pos = s.array("positions");
    if (!pos || pos->empty())
      throw pos ? s.error(*pos, "positions", "at least one radius/skew pair is needed")
                : s.missing("positions",
                            "the radius/skew pairs, e.g. positions = [{ radius = \"27 mm\", skew = "
                            "\"5.5 deg\" }]");
    for_each_table(s, pos, "positions", name, [&](Section& p, const toml::node& n) {
      const toml::node* r = p.get("radius");
      const toml::node* k = p.get("skew");
      if (!r) throw p.error(n, "radius", "each position needs a radius and a skew");
      if (!k) throw p.error(n, "skew", "each position needs a radius and a skew");
      f.radii.push_back(p.quantity_of(*r, "radius", "m"));
      f.skews_deg.push_back(p.quantity_of(*k, "skew", "deg"));
    });
    f.rpms = s.quantities("rpms", "rpm", true, "the disk speeds, e.g. rpms = [\"10000 rpm\"]");
    if (f.rpms.empty()) throw s.error(*s.get("rpms"), "rpms", "at least one rpm is needed");
    f.altitudes = s.quantities("altitudes", "m", false, "");
    s.integer("sort", f.sort);
    s.finish();
  }
  {
    Section s = root.table("air");
    s.quantity("pressure", "Pa", f.p0);
    s.quantity("mean_free_path", "m", f.mean_free_path);
    s.quantity("viscosity", "Pa*s", f.viscosity);
    s.finish();
  }
  {
    Section s = root.table("load");
    s.quantity("load", "kg", f.f0);
    s.quantity("x_offset", "m", f.xf0);
    s.quantity("y_offset", "m", f.yf0);
    s.quantity("pitch_static_attitude", "rad", f.psa);
    s.quantity("roll_static_attitude", "rad", f.rsa);
    s.flag("use_stiffness", f.usestiff);
    s.quantity("pitch_torque", "uN*m", f.xfs);
    s.quantity("roll_torque", "uN*m", f.yfs);
    s.number("load_error", f.emax);
    s.quantity("pitch_stiffness", "N*m/rad", f.skp);
    s.quantity("roll_stiffness", "N*m/rad", f.skr);
    if (const toml::node* n = s.get("pivot_height")) {
      f.pivot_height = s.quantity_of(*n, "pivot_height", "m");
      if (f.pivot_height < 0)
        throw s.error(*n, "pivot_height", "expected a length >= 0 (the load point's height above the ABS)");
    }
    s.finish();
  }
  {
    Section g = root.table("grid");
    g.flag("symmetric_in_width", f.isymm);
    for (int dir = 0; dir < 2; ++dir) {
      Section s = g.table(dir == 0 ? "x" : "y");
      int& n = dir == 0 ? f.nx : f.ny;
      if (!s.get("nodes"))
        throw s.missing("nodes", "the number of grid nodes (nx, ny of run.dat), e.g. nodes = 193");
      s.integer("nodes", n, 3, 100000);
      auto& points = dir == 0 ? f.xnt : f.ynt;
      auto& indices = dir == 0 ? f.nxt : f.nyt;
      auto& ratios = dir == 0 ? f.dxr : f.dyr;
      ratios = s.get("ratios") ? s.numbers("ratios") : std::vector<double>{1.0};
      points = s.quantities("control_points", "m", false, "");
      indices = s.integers("control_indices");
      if (ratios.empty() || ratios.size() > 10000)
        throw s.error(*s.get("ratios"), "ratios",
                      "expected 1 to 10000 ratios (one per geometric series section)");
      for (auto key : {"control_points", "control_indices"}) {
        const std::size_t size = std::string_view(key) == "control_points" ? points.size() : indices.size();
        if (size != ratios.size() - 1)
          throw InputError(
              name, s.get(key) ? line_of(s.get(key)->source()) : s.line(), s.key_path(key),
              fmt::format("expected {} value{} (one fewer than the {} ratios), found {}", ratios.size() - 1,
                          ratios.size() == 2 ? "" : "s", ratios.size(), size));
      }
      (dir == 0 ? f.nsx : f.nsy) = static_cast<int>(ratios.size());
      s.finish();
    }
    g.finish();
  }
  {
    Section a = root.table("adaptive_grid");
    for (int dir = 0; dir < 2; ++dir) {
      Section s = a.table(dir == 0 ? "x" : "y");
      s.number("max_min", dir == 0 ? f.difmax_x : f.difmax_y);
      s.number("decay", dir == 0 ? f.decay_x : f.decay_y);
      s.integer("gradient", dir == 0 ? f.ipmax_x : f.ipmax_y);
      if (dir == 0) s.integer("mode", f.iadaptmode_x);
      auto& regs = dir == 0 ? f.x_regions : f.y_regions;
      for_each_table(s, s.array("refinement"), "refinement", name, [&](Section& r, const toml::node& n) {
        RefinementRegion g;
        const toml::node* lo = r.get("lower");
        const toml::node* hi = r.get("upper");
        if (!lo) throw r.error(n, "lower", "each refinement region needs lower and upper bounds");
        if (!hi) throw r.error(n, "upper", "each refinement region needs lower and upper bounds");
        g.lower = r.quantity_of(*lo, "lower", "m");
        g.upper = r.quantity_of(*hi, "upper", "m");
        r.number("amount", g.amount);
        regs.push_back(g);
      });
      s.finish();
    }
    a.finish();
  }
  {
    Section s = root.table("reynolds");
    s.choice("scheme", f.ischeme, kScheme, true);
    s.choice("slip", f.imodel, kSlip, true);
    s.number("residual", f.akmax);
    s.number("beta", f.beta);
    s.number("gamma", f.gamma);
    s.number("accommodation", f.accommodation);
    s.integer("multigrid_levels", f.mgnest);
    s.finish();
  }
  {
    Section s = root.table("contact");
    s.choice("model", f.icmodel, kContact, false);
    s.quantity("asperity_height_std", "m", f.stdasp);
    s.quantity("asperity_density", "m^-2", f.dnsasp);
    s.quantity("hamaker_a", "J", f.const_a);
    s.quantity("hamaker_b", "J*m^6", f.const_b);
    s.quantity("asperity_radius", "m", f.rdsasp);
    s.quantity("youngs_modulus", "Pa", f.eyoung);
    s.quantity("yield_strength", "Pa", f.yldstr);
    s.quantity("electric_potential", "V", f.elecpot);
    s.number("friction", f.frcoe);
    s.number("poisson_ratio", f.pratio);
    s.finish();
  }
  {
    Section s = root.table("sensitivities");
    s.quantity("crown", "m", f.crowninc);
    s.quantity("camber", "m", f.camberinc);
    s.quantity("twist", "m", f.twistinc);
    s.quantity("taper_length", "m", f.tlnginc);
    s.quantity("taper_angle", "rad", f.tanginc);
    s.quantity("load", "kg", f.loadinc);
    s.quantity("pitch_torque", "uN*m", f.ptrqinc);
    s.quantity("roll_torque", "uN*m", f.rtrqinc);
    s.quantity("base_recess", "m", f.recessinc);
    s.choice("width_scaling", f.iwscale, kWidthScaling, false);
    s.finish();
  }
  {
    // Modelling choices (docs/formats.md "[models]"): a TOML case defaults to the consistent drag and standard gravity;
    // its walls keep rail.dat's meaning (the reference's rules). hdi convert writes the table, so a converted run.dat
    // keeps the reference's choices.
    Section s = root.table("models");
    f.models = ModelChoices::consistent();
    auto pick = [&](std::string_view key, auto parse, auto& out, const char* list) {
      const toml::node* n = s.get(key);
      if (!n) return;
      if (!n->is_string()) throw s.error(*n, key, fmt::format("expected one of {}, found {}", list, type_name(*n)));
      const auto v = parse(n->as_string()->get());
      if (!v) throw s.error(*n, key, fmt::format("unknown value \"{}\"; expected one of {}", n->as_string()->get(), list));
      out = *v;
    };
    pick("drag", airbearing::parse_drag_model, f.models.drag, "\"reference\", \"consistent\"");
    pick("wall_corners", airbearing::parse_wall_corners, f.models.wall_corners, "\"reference\", \"strip\", \"round\"");
    pick("wall_visibility", airbearing::parse_wall_visibility, f.models.wall_visibility, "\"reference\", \"rail-order\"");
    int gravity = f.models.gravity == ModelChoices::reference_gravity ? 0 : 1;
    s.choice("gravity", gravity, kGravity, true);
    f.models.gravity = gravity == 0 ? ModelChoices::reference_gravity : ModelChoices::standard_gravity;
    s.finish();
  }
  {
    Section s = root.table("options");
    f.has_additional = s.present();
    s.flag("output_shear", f.output_shear);
    s.flag("intermolecular_forces", f.use_imf);
    f.has_use_standard_air = s.get("standard_air") != nullptr;
    s.flag("standard_air", f.use_standard_air);
    Section h = s.table("humidity");
    f.has_humidity = h.present();
    h.flag("enabled", f.do_humidity);
    h.quantity("temperature", "degC", f.temperature);
    h.quantity("relative_humidity", "%", f.humidity);
    h.finish();
    s.finish();
  }
  root.finish();
  // A case this program wrote ends with kEndOfCase; without it the file was cut short (a copy or a transfer that
  // stopped), and every key after the cut took its default.
  // (A line anywhere will do: a user may add tables after it.)
  if (text.rfind(kCaseFirstLine, 0) == 0) {
    bool closed = false;
    std::istringstream in(text);
    for (std::string l; !closed && std::getline(in, l);) {
      while (!l.empty() && std::isspace(static_cast<unsigned char>(l.back()))) l.pop_back();
      closed = l == kEndOfCase;
    }
    if (!closed)
      f.warnings.push_back(fmt::format("{}: written by hdi convert, but its closing line '{}' is missing: if the file "
                                       "was cut short, the keys after the cut took their defaults",
                                       name, kEndOfCase));
  }
  // A table that carries physics and is missing altogether (a case cut short, or one written by hand without it)
  // flies on the defaults: each is named, with the values taken, among the case's warnings.
  // (Not for a geometry-only case, which uses none of them.)
  auto absent = [&](const char* t) { return f.isolv != 2 && doc.get(t) == nullptr; };
  if (absent("solution"))
    f.warnings.push_back(fmt::format("{}: no [solution] table: the defaults are used (a {} solve; stiffness, adaptive "
                                     "grid and pressure files off)",
                                     name, f.isolv == 1 ? "fly-height" : f.isolv == 0 ? "fixed-attitude" : "geometry"));
  if (absent("initial_attitude"))
    f.warnings.push_back(fmt::format("{}: no [initial_attitude] table: the defaults are used (hm {:g} nm, pitch {:g} "
                                     "urad, roll {:g} urad)",
                                     name, f.hm * 1e9, f.pitch * 1e6, f.roll * 1e6));
  if (absent("air") && !(f.has_use_standard_air && f.use_standard_air))
    f.warnings.push_back(fmt::format("{}: no [air] table and no [options] standard_air: the defaults are used "
                                     "(pressure {:g} Pa, mean free path {:g} nm, viscosity {:g} Pa*s)",
                                     name, f.p0, f.mean_free_path * 1e9, f.viscosity));
  if (absent("load"))
    f.warnings.push_back(fmt::format("{}: no [load] table: the defaults are used (load {:g} g, no offsets, torques or "
                                     "static attitude; load error {:g})",
                                     name, f.f0 * 1e3, f.emax));
  if (absent("reynolds"))
    f.warnings.push_back(fmt::format("{}: no [reynolds] table: the defaults are used ({} scheme, {} flow, residual "
                                     "{:g})",
                                     name, f.ischeme == 2 ? "power-law" : f.ischeme == 1 ? "hybrid" : "upwind",
                                     f.imodel == 3 ? "Fukui-Kaneko" : f.imodel == 2 ? "second-order slip"
                                                    : f.imodel == 1 ? "first-order slip" : "continuum",
                                     f.akmax));
  // Where the fly job's own checks of a field should point (RunFile::sources): the TOML key and its line.
  {
    static const std::pair<const char*, const char*> located[] = {
        {"f0", "load.load"},         {"xf0", "load.x_offset"}, {"yf0", "load.y_offset"},
        {"nx ny", "grid.x.nodes"},   {"ny", "grid.y.nodes"},   {"xnt/nxt/dxr", "grid.x"},
        {"ynt/nyt/dyr", "grid.y"}};  // (the adaptive-grid and sensitivity checks concern several keys: no line)
    for (const auto& [field, key] : located)
      if (const auto n = doc.at_path(key)) f.sources[field] = {key, line_of(n.node()->source())};
  }
  // The checks every case gets (run_file.hpp), reported at the TOML key that holds the value.
  static const std::map<std::string, std::string> keys = {
      {"hm", "initial_attitude.hm"},       {"pitch", "initial_attitude.pitch"},
      {"roll", "initial_attitude.roll"},   {"radii", "runs.positions"},
      {"skews", "runs.positions"},         {"rpms", "runs.rpms"},
      {"p0", "air.pressure"},              {"al", "air.mean_free_path"},
      {"vis", "air.viscosity"},            {"f0", "load.load"},
      {"xf0", "load.x_offset"},            {"yf0", "load.y_offset"},
      {"psa", "load.pitch_static_attitude"}, {"rsa", "load.roll_static_attitude"},
      {"xfs", "load.pitch_torque"},        {"yfs", "load.roll_torque"},
      {"emax", "load.load_error"},         {"skp", "load.pitch_stiffness"},
      {"skr", "load.roll_stiffness"},      {"accommodation", "reynolds.accommodation"},
      {"temperature", "options.humidity.temperature"}, {"sort", "runs.sort"}};
  try {
    check_run_values(f, name);
  } catch (const InputError& e) {
    const auto k = keys.find(e.field());
    const std::string key = e.field().rfind("altitude ", 0) == 0 ? "runs.altitudes"
                            : k == keys.end()                    ? e.field()
                                                                 : k->second;
    const toml::node* n = doc.at_path(key).node();
    throw InputError(name, n ? line_of(n->source()) : 0, key, e.problem());
  }
  c.rail_path = resolve_beside(name, c.rail_file);
  return c;
}

CaseFile read_case_toml(const std::string& path) {
  return parse_case_toml(path, slurp(path, "case file"));
}

std::string format_case_toml(const CaseFile& c) {
  const RunFile& f = c.run;
  Writer w;
  auto Q = [](double v, std::string_view fu, std::string_view du, std::string_view key) {
    return Writer::quantity(v, fu, du, key);
  };
  w.comment(std::string(kCaseFirstLine.substr(2)) + ", every dimensional value with its unit.");
  w.comment("Keys, units, defaults and run.dat names: docs/formats.md, \"TOML case files\".");
  w.comment("Convert: hdi convert case.toml run.dat  (and back: hdi convert run.dat case.toml)");
  w.table("case");
  w.line("header", "[" + toml_string(f.header1) + ", " + toml_string(f.header2) + "]");
  w.line("comments", toml_text(f.comments));
  w.table("slider");
  w.line("rail", toml_string(c.rail_file), "geometry file, relative to this file's folder");
  w.table("solution");
  w.line("solve", Writer::word(f.isolv, kSolve), "isolv: fixed_attitude | fly_height | geometry");
  w.line("stiffness", Writer::flag(f.istiff), "istiff: compute the stiffness matrix");
  w.line("initial_grid", Writer::word(f.ioldg, kInitialGrid),
         "ioldg: geometric_series | existing (x.dat, y.dat)");
  w.line("adaptive_grid", Writer::flag(f.iadpt), "iadpt");
  w.line("save_pressure", Writer::flag(f.isave), "isave");
  if (f.accuracy > 0)
    w.line("accuracy", fmt::format("{}", f.accuracy), "hdisim: refine until the error estimate is below this");
  w.table("initial_attitude");
  w.line("hm", Q(f.hm, "m", "nm", "hm"), "hm: spacing at the trailing edge centre");
  w.line("pitch", Q(f.pitch, "rad", "urad", "pitch"), "pitch");
  w.line("roll", Q(f.roll, "rad", "urad", "roll"), "roll");
  w.table("runs");
  {
    if (f.skews_deg.size() != f.radii.size())
      throw ConfigError(fmt::format("case file: {} radii but {} skews (one skew per radius)", f.radii.size(),
                                    f.skews_deg.size()));
    std::string pos = "[\n";
    for (std::size_t i = 0; i < f.radii.size(); ++i)
      pos += fmt::format("  {{ radius = {}, skew = {} }},\n", Q(f.radii[i], "m", "mm", "radii"),
                         Q(f.skews_deg[i], "deg", "deg", "skews"));
    w.comment("positions: radii(m) and skews(deg) of run.dat, one radius/skew pair each");
    w.line("positions", pos + "]");
  }
  w.line("rpms", Writer::quantities(f.rpms, "rpm", "rpm", "rpms"), "RPMs");
  w.line("altitudes", Writer::quantities(f.altitudes, "m", "m", "altitudes"), "altitudes");
  w.line("sort", std::to_string(f.sort), "sort: run order code (CML Air \"Sort Runs\")");
  w.table("air");
  w.line("pressure", Q(f.p0, "Pa", "Pa", "p0"), "p0");
  w.line("mean_free_path", Q(f.mean_free_path, "m", "nm", "al"), "al");
  w.line("viscosity", Q(f.viscosity, "Pa*s", "Pa*s", "vis"), "vis");
  w.table("load");
  w.line("load", Q(f.f0, "kg", "g", "f0"), "f0 (gram-force)");
  w.line("x_offset", Q(f.xf0, "m", "um", "xf0"), "xf0: load point from the slider centre");
  w.line("y_offset", Q(f.yf0, "m", "um", "yf0"), "yf0");
  w.line("pitch_static_attitude", Q(f.psa, "rad", "urad", "psa"), "psa");
  w.line("roll_static_attitude", Q(f.rsa, "rad", "urad", "rsa"), "rsa");
  w.line("use_stiffness", Writer::flag(f.usestiff), "usestiff");
  w.line("pitch_torque", Q(f.xfs, "uN*m", "uN*m", "xfs"), "xfs");
  w.line("roll_torque", Q(f.yfs, "uN*m", "uN*m", "yfs"), "yfs");
  w.line("load_error", Writer::number(f.emax, "emax"), "emax");
  w.line("pitch_stiffness", Q(f.skp, "N*m/rad", "uN*m/rad", "skp"), "skp");
  w.line("roll_stiffness", Q(f.skr, "N*m/rad", "uN*m/rad", "skr"), "skr");
  if (f.pivot_height >= 0)
    w.line("pivot_height", Q(f.pivot_height, "m", "um", "pivot_height"), "hdisim: drag moment arm (default: thickness)");
  w.table("grid");
  w.line("symmetric_in_width", Writer::flag(f.isymm), "isymm");
  for (int dir = 0; dir < 2; ++dir) {
    const char* a = dir == 0 ? "x" : "y";
    w.table(fmt::format("grid.{}", a));
    w.line("nodes", std::to_string(dir == 0 ? f.nx : f.ny), fmt::format("n{}", a));
    w.line("ratios", Writer::numbers(dir == 0 ? f.dxr : f.dyr, "ratios"),
           fmt::format("d{}r(i), i = 1..ns{}", a, a));
    w.line("control_points", Writer::quantities(dir == 0 ? f.xnt : f.ynt, "m", "mm", "control_points"),
           fmt::format("{}nt(i), i = 2..ns{}", a, a));
    w.line("control_indices", Writer::integers(dir == 0 ? f.nxt : f.nyt),
           fmt::format("n{}t(i), i = 2..ns{}", a, a));
  }
  for (int dir = 0; dir < 2; ++dir) {
    const char* a = dir == 0 ? "x" : "y";
    w.table(fmt::format("adaptive_grid.{}", a));
    w.line("max_min", Writer::number(dir == 0 ? f.difmax_x : f.difmax_y, "difmax"),
           fmt::format("difmax_{}", a));
    w.line("decay", Writer::number(dir == 0 ? f.decay_x : f.decay_y, "decay"), fmt::format("decay_{}", a));
    w.line("gradient", std::to_string(dir == 0 ? f.ipmax_x : f.ipmax_y), fmt::format("ipmax_{}", a));
    if (dir == 0) w.line("mode", std::to_string(f.iadaptmode_x), "iadaptmode_x");
    std::string regs;
    for (const auto& g : dir == 0 ? f.x_regions : f.y_regions)
      regs += fmt::format("  {{ lower = {}, upper = {}, amount = {} }},\n", Q(g.lower, "m", "mm", "lower"),
                          Q(g.upper, "m", "mm", "upper"), Writer::number(g.amount, "amount"));
    w.comment(
        fmt::format("refinement: Mesh Refinement in {}, a list of {{ lower = \"..mm\", upper = \"..mm\", "
                    "amount = .. }}",
                    dir == 0 ? "X" : "Y"));
    w.line("refinement", regs.empty() ? "[]" : "[\n" + regs + "]");
  }
  w.table("reynolds");
  w.line("scheme", Writer::word(f.ischeme, kScheme), "ischeme: upwind | hybrid | power_law");
  w.line("slip", Writer::word(f.imodel, kSlip),
         "imodel: continuum | first_order | second_order | fukui_kaneko");
  w.line("residual", Writer::number(f.akmax, "akmax"), "akmax");
  w.line("beta", Writer::number(f.beta, "beta"), "beta");
  w.line("gamma", Writer::number(f.gamma, "gamma"), "gamma");
  w.line("accommodation", Writer::number(f.accommodation, "accommodation"), "accommodation");
  w.line("multigrid_levels", std::to_string(f.mgnest), "mgnest");
  w.table("contact");
  w.line("model", Writer::word(f.icmodel, kContact),
         "icmodel: none | greenwood_williamson | elastic_plastic");
  w.line("asperity_height_std", Q(f.stdasp, "m", "nm", "stdasp"), "stdasp");
  w.line("asperity_density", Q(f.dnsasp, "m^-2", "m^-2", "dnsasp"), "dnsasp");
  w.line("hamaker_a", Q(f.const_a, "J", "J", "ConstantA"), "ConstantA");
  w.line("hamaker_b", Q(f.const_b, "J*m^6", "J*m^6", "ConstantB"), "ConstantB");
  w.line("asperity_radius", Q(f.rdsasp, "m", "nm", "rdsasp"), "rdsasp");
  w.line("youngs_modulus", Q(f.eyoung, "Pa", "GPa", "eyoung"), "eyoung");
  w.line("yield_strength", Q(f.yldstr, "Pa", "GPa", "yldstr"), "yldstr");
  w.line("electric_potential", Q(f.elecpot, "V", "V", "elecpot"), "elecpot");
  w.line("friction", Writer::number(f.frcoe, "frcoe"), "frcoe");
  w.line("poisson_ratio", Writer::number(f.pratio, "pratio"), "pratio");
  w.table("sensitivities");
  w.line("crown", Q(f.crowninc, "m", "nm", "crowninc"), "crowninc");
  w.line("camber", Q(f.camberinc, "m", "nm", "camberinc"), "camberinc");
  w.line("twist", Q(f.twistinc, "m", "nm", "twistinc"), "twistinc");
  w.line("taper_length", Q(f.tlnginc, "m", "um", "tlnginc"), "tlnginc");
  w.line("taper_angle", Q(f.tanginc, "rad", "urad", "tanginc"), "tanginc");
  w.line("load", Q(f.loadinc, "kg", "g", "loadinc"), "loadinc");
  w.line("pitch_torque", Q(f.ptrqinc, "uN*m", "uN*m", "ptrqinc"), "ptrqinc");
  w.line("roll_torque", Q(f.rtrqinc, "uN*m", "uN*m", "rtrqinc"), "rtrqinc");
  w.line("base_recess", Q(f.recessinc, "m", "nm", "recessinc"), "recessinc");
  w.line("width_scaling", Writer::word(f.iwscale, kWidthScaling), "iwscale: fixed | proportional");
  w.table("models");
  w.line("drag", fmt::format("\"{}\"", to_string(f.models.drag)), "reference | consistent (run.dat: reference)");
  w.line("wall_corners", fmt::format("\"{}\"", to_string(f.models.wall_corners)), "reference | strip | round");
  w.line("wall_visibility", fmt::format("\"{}\"", to_string(f.models.wall_visibility)), "reference | rail-order");
  w.line("gravity", f.models.gravity == ModelChoices::reference_gravity ? "\"reference\"" : "\"standard\"",
         "reference (9.81 m/s^2) | standard (9.80665 m/s^2): kg and g loads to N");
  if (f.has_additional) {
    w.table("options");
    w.line("output_shear", Writer::flag(f.output_shear), "output_shear");
    w.line("intermolecular_forces", Writer::flag(f.use_imf), "use_imf");
    if (f.has_use_standard_air) w.line("standard_air", Writer::flag(f.use_standard_air), "use_standard_air");
    if (f.has_humidity) {
      w.table("options.humidity");
      w.line("enabled", Writer::flag(f.do_humidity), "do_humidity");
      w.line("temperature", Q(f.temperature, "degC", "degC", "temperature"), "temperature");
      w.line("relative_humidity", Q(f.humidity, "%", "%", "humidity"), "humidity");
    }
  }
  // The closing line: a file that begins with this writer's first line and lacks it was cut short (the reader warns).
  w.out += fmt::format("\n{}\n", kEndOfCase);
  return w.out;
}

std::string format_case_toml(const RunFile& run) {
  CaseFile c;
  c.run = run;
  return format_case_toml(c);
}

void write_case_toml(const std::string& path, const CaseFile& c) {
  const std::string text = format_case_toml(c);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path, 0, "", "cannot open the file for writing");
  out << text;
  if (!out) throw InputError(path, 0, "", "write failed");
}

void write_case_toml(const std::string& path, const RunFile& run) {
  CaseFile c;
  c.run = run;
  write_case_toml(path, c);
}

CaseFile read_case(const std::string& path) {
  const std::string text = slurp(path, "case file");
  bool toml = is_toml_name(path);
  if (!toml) {
    // Our TOML cases hold tables only, so their first significant line is a table header; run.dat has ***
    // lines.
    std::istringstream in(text);
    bool sections = false;
    std::string first;
    for (std::string l; std::getline(in, l);) {
      const auto a = l.find_first_not_of(" \t\r");
      if (a == std::string::npos) continue;
      if (l.compare(a, 3, "***") == 0) sections = true;
      if (first.empty() && l[a] != '#') first = l.substr(a);
    }
    toml = !sections && !first.empty() && first[0] == '[';
  }
  if (toml) return parse_case_toml(path, text);
  CaseFile c;
  c.run = parse_run_file(path, text);
  c.rail_file = "rail.dat";
  c.rail_path = resolve_beside(path, c.rail_file);
  return c;
}

std::string text_as_utf8(std::string_view text) { return to_utf8(text); }

}  // namespace hdi::simulation
