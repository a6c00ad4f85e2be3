// Tiling a periodic world along x (scene/tile_along_x.hpp): after a flowing chute has
// built up tangential springs, three copies side by side feel, grain for grain, the same
// forces as the original (springs across the period included), have three times its
// contacts, and stay together over many steps; bad requests are refused by name.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../support/world_builder.hpp"
#include "granflow/core/error.hpp"
#include "granflow/scene/chute.hpp"
#include "granflow/scene/tile_along_x.hpp"
#include "granflow/state/memory_footprint.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow {
namespace {

World flowing_chute(int steps) {
  SimulationSpec s;
  s.chute.n_grains = 300;
  s.chute.lx = 6.0;
  s.chute.width = 5.0;
  s.chute.theta_deg = 30.0;
  s.chute.base.pour_layers = 1.5;
  s.chute.base.pour_time = 10.0;
  s.contact.kn = 1.0e4;
  s.chute.initial_speed = 1.0;
  s.run.dt_divisor = 20;
  World w = build_chute(s);
  prepare(w);
  for (int k = 0; k < steps; ++k) step(w, SafetyLimits{});
  return w;
}

TEST(TileAlongX, CopiesFeelTheOriginalsForcesStepAfterStep) {
  World w = flowing_chute(20000);
  World t = tile_along_x(w, 3);
  ASSERT_EQ(t.particles.n_real, 3 * w.particles.n_real);
  EXPECT_DOUBLE_EQ(t.domain.lx, 3 * w.domain.lx);
  std::uint32_t span = 0;
  for (std::size_t i = 0; i < w.particles.n_real; ++i) span = std::max(span, w.particles.id[i] + 1);

  std::size_t crossing_springs = 0;  // springs of the original that cross the period
  for (const HistoryRecord& r : collect_history(w.list, w.particles)) {
    const std::size_t a = test::index_of(w.particles, static_cast<std::uint32_t>(r.key >> 32));
    const std::size_t b = test::index_of(w.particles, static_cast<std::uint32_t>(r.key & 0xffffffffu));
    if (std::abs(w.ref_pos[a].x - w.ref_pos[b].x) > 0.5 * w.domain.lx) ++crossing_springs;
  }
  ASSERT_GT(crossing_springs, 5u) << "of " << collect_history(w.list, w.particles).size();

  for (int k = 0; k < 200; ++k) {
    step(w, SafetyLimits{});
    step(t, SafetyLimits{});
  }
  EXPECT_EQ(t.stats.contacts, 3 * w.stats.contacts);
  double f_scale = 0.0, worst_force = 0.0, worst_pos = 0.0;
  for (std::size_t i = 0; i < w.particles.n_real; ++i) f_scale = std::max(f_scale, norm(w.particles.force[i]));
  for (std::size_t i = 0; i < w.particles.n_real; ++i)
    for (std::uint32_t c = 0; c < 3; ++c) {
      const std::size_t k = test::index_of(t.particles, w.particles.id[i] + c * span);
      worst_force = std::max(worst_force, norm(t.particles.force[k] - w.particles.force[i]));
      const double dx = t.domain.wrap_x(t.particles.pos[k].x - c * w.domain.lx) - w.domain.wrap_x(w.particles.pos[i].x);
      worst_pos = std::max(worst_pos, std::abs(std::remainder(dx, w.domain.lx)) +
                                          std::abs(t.particles.pos[k].z - w.particles.pos[i].z));
    }
  EXPECT_LT(worst_force, 1e-9 * f_scale);  // round-off only: the sums run in another order
  EXPECT_LT(worst_pos, 1e-9);

  // Memory per grain does not grow with the system: the grid, the list and the per-grain
  // arrays scale with the grains (the tile has fewer ghosts per grain, so a bit less).
  const auto per_grain = [](const World& x) {
    return static_cast<double>(memory_footprint(x).total()) / static_cast<double>(x.particles.n_real);
  };
  EXPECT_GT(per_grain(w), 200.0);  // at least the hot state and the list: ~150 + ~100 bytes
  EXPECT_LT(per_grain(t), 1.1 * per_grain(w));
}

TEST(TileAlongX, BadRequestsAreRefused) {
  World w = flowing_chute(0);
  try {
    (void)tile_along_x(w, 0);
    FAIL() << "0 copies accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "tile");
  }
  const auto refusal = [](const World& x) {
    try {
      (void)tile_along_x(x, 2);
    } catch (const InputError& e) {
      return std::string(e.where()) + ": " + e.what();
    }
    return std::string("accepted");
  };
  World with_body = w;
  with_body.bodies.push_back(LoadedBody{});
  EXPECT_NE(refusal(with_body).find("loaded bodies"), std::string::npos) << refusal(with_body);
  World inclined = w;
  inclined.walls.push_back(PlaneWall{"end", {0.6, 0.0, 0.8}, 0.0, 0.5, {}});
  EXPECT_NE(refusal(inclined).find("wall 'end' is not parallel to x"), std::string::npos) << refusal(inclined);
  World unprepared = w;
  unprepared.ref_pos.clear();
  EXPECT_NE(refusal(unprepared).find("no neighbour list"), std::string::npos) << refusal(unprepared);
  World big_ids = w;
  big_ids.particles.id[0] = 0xF0000000u;
  EXPECT_NE(refusal(big_ids).find("overflow 32-bit"), std::string::npos) << refusal(big_ids);
}

}  // namespace
}  // namespace granflow
