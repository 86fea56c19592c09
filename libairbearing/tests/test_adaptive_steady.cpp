// Steady flying on adaptive grids: tfc3 (../shared/cases/tfc3 conditions) on a coarse grid, one adaptation.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "hdi/airbearing/adaptive_steady.hpp"
#include "hdi/airbearing/rail_file.hpp"
#include "hdi/core/error.hpp"

using namespace hdi::airbearing;

namespace {
struct Tfc3 {
  SliderGeometry g = read_rail_file(std::string(HDI_SOURCE_DIR) + "/examples/tfc3/rail.dat").geometry;
  SurfaceModel surface{g};
  DiskMotion motion{10000 * 2 * std::numbers::pi / 60, 27e-3, 5.5 * std::numbers::pi / 180, g.length / 2,
                    g.width / 2};
  SuspensionLoad load;
  Tfc3() {
    load.force = 0.8 * 9.80665e-3;
    load.x = g.length / 2 + 63e-6, load.y = g.width / 2;
    load.pitch_torque = 0.32e-6;
  }
  hdi::core::Grid2D uniform(std::size_t n) const {
    return {hdi::core::make_uniform_grid(0, g.length, n), hdi::core::make_uniform_grid(0, g.width, n)};
  }
  AdaptiveSteadyResult fly(std::size_t n, int passes) const {
    AdaptiveSteadyOptions ao;
    ao.passes = passes;
    return solve_steady_adaptive(surface, g, uniform(n), motion, standard_air_25c(), FlowFactor(FlowModel::FukuiKaneko),
                                 ConvectionScheme::PowerLaw, {5e-9, 100e-6, 0.0}, load, SteadyOptions{}, ao);
  }
};
}  // namespace

TEST_CASE("an adapted coarse grid flies closer to the fine-grid attitude than the uniform one",
          "[airbearing][steady][adaptive]") {
  Tfc3 t;
  const auto coarse = t.fly(129, 0);
  const auto adapted = t.fly(129, 1);
  const auto fine = t.fly(385, 0);
  REQUIRE(coarse.report.converged());
  REQUIRE(adapted.report.converged());
  REQUIRE(fine.report.converged());
  REQUIRE(adapted.passes.size() == 2);
  const double hf = fine.report.attitude.hm;
  WARN("hm: uniform 129^2 " << coarse.report.attitude.hm * 1e9 << " nm, adapted 129^2 " << adapted.report.attitude.hm * 1e9
                            << " nm, uniform 385^2 " << hf * 1e9 << " nm");
  CHECK(std::abs(adapted.report.attitude.hm - hf) < 0.5 * std::abs(coarse.report.attitude.hm - hf));
  // the adapted grid keeps the node counts, spans the slider and is not uniform
  const auto& grid = adapted.grid();
  CHECK(grid.nx() == 129);
  CHECK(grid.ny() == 129);
  CHECK(grid.x.front() == 0.0);
  CHECK(grid.x.back() == Catch::Detail::Approx(t.g.length));
  double smallest = 1, largest = 0;
  for (std::size_t i = 0; i + 1 < grid.nx(); ++i)
    smallest = std::min(smallest, grid.x.spacing(i)), largest = std::max(largest, grid.x.spacing(i));
  CHECK(largest > 5 * smallest);
  // the solver returned is the last grid's: its pressure field has that grid's size
  CHECK(adapted.solver->last_pressure().size() == grid.nx() * grid.ny());
}

TEST_CASE("invalid adaptive grid options are refused before solving", "[airbearing][steady][adaptive]") {
  Tfc3 t;
  AdaptiveSteadyOptions ao;
  ao.passes = 1;
  ao.grid.difmax_x = 0.5;  // Max/Min below 1
  CHECK_THROWS_AS(solve_steady_adaptive(t.surface, t.g, t.uniform(33), t.motion, standard_air_25c(),
                                        FlowFactor(FlowModel::FukuiKaneko), ConvectionScheme::PowerLaw,
                                        {5e-9, 100e-6, 0.0}, t.load, SteadyOptions{}, ao),
                  hdi::ConfigError);
}

TEST_CASE("the first pass runs on the initial grid halved down to first_pass_nodes", "[airbearing][steady][adaptive]") {
  Tfc3 t;
  auto fly = [&](std::size_t n, int first) {
    AdaptiveSteadyOptions ao;
    ao.passes = 1;
    ao.first_pass_nodes = first;
    return solve_steady_adaptive(t.surface, t.g, t.uniform(n), t.motion, standard_air_25c(),
                                 FlowFactor(FlowModel::FukuiKaneko), ConvectionScheme::PowerLaw, {5e-9, 100e-6, 0.0},
                                 t.load, SteadyOptions{}, ao);
  };
  using Sizes = std::vector<std::pair<std::size_t, std::size_t>>;
  // 129 -> 65 (first pass; 33 is below 49), then the adapted 129^2
  const auto a = fly(129, 49);
  REQUIRE(a.report.converged());
  CHECK(a.grids == Sizes{{65, 65}, {129, 129}});
  // 129 -> 65 -> 33: two halvings when 33 is allowed
  const auto b = fly(129, 33);
  REQUIRE(b.report.converged());
  CHECK(b.grids == Sizes{{33, 33}, {129, 129}});
  // the adapted grids of both are good ones: within 1.5 % of each other in hm
  CHECK(b.report.attitude.hm == Approx(a.report.attitude.hm).epsilon(0.015));
  AdaptiveSteadyOptions bad;
  bad.passes = 1;
  bad.first_pass_nodes = 5;
  CHECK_THROWS_AS(solve_steady_adaptive(t.surface, t.g, t.uniform(65), t.motion, standard_air_25c(),
                                        FlowFactor(FlowModel::FukuiKaneko), ConvectionScheme::PowerLaw,
                                        {5e-9, 100e-6, 0.0}, t.load, SteadyOptions{}, bad),
                  hdi::ConfigError);
}

// tfc3 on 65^2 with the attitude from run.dat's start, for the tests of other starts to compare with.
struct Tfc3Starts {
  Tfc3 t;
  GridGeometry gg = build_grid_geometry(t.surface, t.uniform(65));
  SteadySolver solver{gg, t.g, t.motion, standard_air_25c(), FlowFactor(FlowModel::FukuiKaneko)};
  SteadyOptions opt = [] {
    SteadyOptions o;
    o.load_tolerance = 1e-5;
    return o;
  }();
  SteadyReport near = solver.solve({5e-9, 100e-6, 0.0}, t.load, opt);  // run.dat's start
  SteadyReport from(const Attitude& a) const { return solver.solve(a, t.load, opt); }
  void check_same_attitude(const SteadyReport& r) const {
    CHECK(r.attitude.hm == Approx(near.attitude.hm).epsilon(1e-3));
    CHECK(r.attitude.pitch == Approx(near.attitude.pitch).epsilon(1e-3));
    CHECK(r.attitude.roll == Approx(near.attitude.roll).margin(0.02e-6).epsilon(0));
  }
};

TEST_CASE("tfc3 started far above the disk, where its suction pads outweigh the lift, finds the same attitude",
          "[airbearing][steady][start]") {
  const Tfc3Starts f;
  REQUIRE(f.near.converged());
  for (const Attitude far : {Attitude{500e-9, 0.0, 0.0}, Attitude{2000e-9, 0.0, 0.0}, Attitude{500e-9, 300e-6, 0.0},
                             Attitude{50e-9, 500e-6, 0.0}}) {
    const auto r = f.from(far);
    INFO("from " << to_string(far) << ": " << r.message);
    REQUIRE(r.converged());
    f.check_same_attitude(r);
  }
}

TEST_CASE("a start with steep angles that stalls is solved again from the flat slider", "[airbearing][steady][start]") {
  const Tfc3Starts f;
  REQUIRE(f.near.converged());
  CHECK_FALSE(f.near.flat_restart);
  // hm 10 nm flat would touch the disk (the crown is 15 nm): the flat start stands 100 nm beyond crown and camber
  for (const Attitude steep : {Attitude{500e-9, 500e-6, 0.0}, Attitude{100e-9, 1000e-6, 0.0},
                               Attitude{10e-9, 500e-6, 100e-6}}) {
    const auto r = f.from(steep);
    INFO("from " << to_string(steep) << ": " << r.message);
    REQUIRE(r.converged());
    CHECK(r.flat_restart);  // the steep start itself does not converge (on 193^2 it ran to 4000 urad)
    f.check_same_attitude(r);
  }
}

TEST_CASE("the error estimate of an adapted grid points at a much finer grid's attitude",
          "[airbearing][steady][adaptive][error]") {
  // Independent expectation: the attitude on an adapted grid three times finer (385^2, itself about 0.4 % from
  // converged in hm, docs/validation.md) stands in for the converged one. The 129^2 answer is 2-3 % off in hm; its
  // Richardson estimate (from 65^2 adapted) must carry it at least half way there and be of the right size (within
  // a factor 3 of the true distance: a two-grid estimate with an assumed order is not better than that).
  Tfc3 t;
  AdaptiveSteadyOptions ao;
  ao.passes = 1;
  ao.estimate_error = true;
  const auto coarse = solve_steady_adaptive(t.surface, t.g, t.uniform(129), t.motion, standard_air_25c(),
                                            FlowFactor(FlowModel::FukuiKaneko), ConvectionScheme::PowerLaw,
                                            {5e-9, 100e-6, 0.0}, t.load, SteadyOptions{}, ao);
  const auto fine = t.fly(385, 1);
  REQUIRE(coarse.report.converged());
  REQUIRE(fine.report.converged());
  const auto& e = coarse.error;
  REQUIRE(e.valid);
  CHECK(e.coarse_nx == 65);
  CHECK(e.ratio == Approx(2.0));
  CHECK(e.order == 2.0);
  const double true_hm = fine.report.attitude.hm - coarse.report.attitude.hm;
  WARN("129^2 adapted hm " << coarse.report.attitude.hm * 1e9 << " nm, estimate " << e.hm * 1e9 << " nm, 385^2 "
                            << fine.report.attitude.hm * 1e9 << " nm");
  CHECK(std::abs(true_hm - e.hm) < 0.5 * std::abs(true_hm));
  CHECK(std::abs(e.hm) > std::abs(true_hm) / 3);
  CHECK(std::abs(e.hm) < 3 * std::abs(true_hm));
  CHECK(e.relative(coarse.report.attitude) >= std::abs(e.hm) / coarse.report.attitude.hm);
  // Asked for on a grid too small to halve, the estimate says why instead.
  const auto tiny = solve_steady_adaptive(t.surface, t.g, t.uniform(15), t.motion, standard_air_25c(),
                                          FlowFactor(FlowModel::FukuiKaneko), ConvectionScheme::PowerLaw,
                                          {5e-9, 100e-6, 0.0}, t.load, SteadyOptions{}, [] {
                                            AdaptiveSteadyOptions o;
                                            o.passes = 0;
                                            o.estimate_error = true;
                                            return o;
                                          }());
  if (tiny.report.converged()) {
    CHECK_FALSE(tiny.error.valid);
    CHECK(tiny.error.note.find("too small") != std::string::npos);
  }
}
