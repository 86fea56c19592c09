// Invalid parameters and inputs are refused with a ConfigError naming the field and the allowed range.
#include <catch2/catch.hpp>
#include <limits>
#include <string>

#include "hdi/contact/asperity.hpp"
#include "hdi/contact/elastic_contact.hpp"
#include "hdi/contact/impact.hpp"
#include "hdi/contact/surface_forces.hpp"
#include "hdi/contact/contact.hpp"
#include "hdi/core/error.hpp"
#include "test_util.hpp"

using namespace hdi::contact;
using Catch::Matchers::Contains;

TEST_CASE("negative roughness is refused with the field and its range", "[contact][validation]") {
  AsperityContactParams p;
  p.zones[0].sigma = -1e-9;
  REQUIRE_THROWS_AS(AsperityContact(p), hdi::ConfigError);
  REQUIRE_THROWS_WITH(AsperityContact(p), Contains("zones[0].sigma") && Contains("> 0"));
}

TEST_CASE("zero modulus and a Poisson ratio outside its range are both listed", "[contact][validation]") {
  AsperityContactParams p;
  p.material.elastic_modulus = 0;
  p.material.poisson_ratio = 0.5;
  auto problems = p.validate();
  CHECK(problems.size() == 2);
  REQUIRE_THROWS_WITH(AsperityContact(p), Contains("material.elastic_modulus") && Contains("> 0") &&
                                              Contains("material.poisson_ratio") && Contains("(-1, 0.5)"));
  p.material.elastic_modulus = 1e11;
  p.material.poisson_ratio = -1.0;
  CHECK_THROWS_WITH(AsperityContact(p), Contains("poisson_ratio = -1"));
}

TEST_CASE("overlapping roughness zones are refused", "[contact][validation]") {
  AsperityContactParams p;
  p.zones = {RoughnessZone{}, RoughnessZone{}};
  p.zones[0].start_radius = 10e-3;
  p.zones[0].end_radius = 20e-3;
  p.zones[1].start_radius = 15e-3;
  p.zones[1].end_radius = 30e-3;
  CHECK_THROWS_WITH(AsperityContact(p), Contains("zones[0] and zones[1]") && Contains("overlap"));
  p.zones[1].start_radius = 20e-3;
  CHECK_NOTHROW(AsperityContact(p));
  p.zones[1].end_radius = 20e-3;
  CHECK_THROWS_WITH(AsperityContact(p), Contains("zones[1].end_radius"));
  p.zones.clear();
  CHECK_THROWS_WITH(AsperityContact(p), Contains("zones") && Contains(">= 1"));
}

TEST_CASE("several zones without cell radii are refused at evaluation", "[contact][validation]") {
  AsperityContactParams p;
  p.zones = {RoughnessZone{2e-9, 2e11, 1e-6, 0, 1e-2}, RoughnessZone{2e-9, 2e11, 1e-6, 1e-2, 2e-2}};
  AsperityContact c(p);
  hdi::test::UniformCells u(2, 0, 0, 1e-6, [](double, double) { return 1e-9; });
  CHECK_THROWS_WITH(c.evaluate(u.cells()), Contains("cells.radius"));
}

TEST_CASE("contact cells with mismatched lengths or bad areas are refused", "[contact][validation]") {
  AsperityContact c(AsperityContactParams{});
  hdi::test::UniformCells u(2, 0, 0, 1e-6, [](double, double) { return 1e-9; });
  auto cells = u.cells();
  cells.area = std::span<const double>(u.area).first(3);
  CHECK_THROWS_WITH(c.evaluate(cells), Contains("cells.area") && Contains("expected 4"));
  u.area[1] = 0;
  CHECK_THROWS_WITH(c.evaluate(u.cells()), Contains("cells.area[1]") && Contains("> 0"));
}

TEST_CASE("impact elastic and surface force parameters are validated", "[contact][validation]") {
  ImpactParams ip;
  ip.impact_radius = 0;
  ip.yield_strength = -1;
  CHECK_THROWS_WITH(ImpactModel(ip), Contains("impact_radius") && Contains("yield_strength") && Contains("> 0"));
  ElasticContactParams ep;
  ep.elastic_modulus = 0;
  CHECK_THROWS_WITH(ElasticContact(ep), Contains("elastic_modulus") && Contains("> 0"));
  SurfaceForceParams sp;
  sp.min_clearance = 0;
  sp.hamaker_a = -1;
  CHECK_THROWS_WITH(SurfaceForces(sp), Contains("min_clearance") && Contains("hamaker_a"));
  CHECK_THAT(std::string(library_version()), Contains("hdi::contact"));
}

TEST_CASE("elastic contact refuses a clearance that does not fit the cell edges", "[contact][validation]") {
  ElasticContact model(ElasticContactParams{});
  hdi::core::Grid2D edges{hdi::core::make_uniform_grid(0, 1e-5, 5), hdi::core::make_uniform_grid(0, 1e-5, 5)};
  hdi::core::Field2D h(5, 4, -1e-9);
  CHECK_THROWS_WITH(model.evaluate(edges, h), Contains("one more node than cells"));
}

TEST_CASE("infinite clearance means no contact and minus infinity is refused", "[contact][validation]") {
  AsperityContact c(AsperityContactParams{});
  hdi::test::UniformCells u(2, 0, 0, 1e-6, [](double, double) { return std::numeric_limits<double>::infinity(); });
  auto r = c.evaluate(u.cells());
  CHECK(r.force == 0.0);
  u.h[2] = -std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(c.evaluate(u.cells()), Contains("cells.clearance[2]"));
}
