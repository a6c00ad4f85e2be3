// The Verlet skin of a fast flow (World::skin_max, neighbor_update.cpp): each new list takes
// the skin the fastest grain needs to go rebuild_steps steps, within [skin_base, skin_max].
// The skin changes the cell size and so the order of the sums, but not the physics: the
// motion agrees with a fixed-skin run to round-off, the list is rebuilt less often, and a
// restart (the skin from the checkpoint, its bounds from the config) follows the same skins
// bit for bit.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <vector>

#include "../support/dense_world.hpp"
#include "../support/same_motion.hpp"
#include "granflow/io/checkpoint.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow {
namespace {

constexpr double kBase = 0.02;  // <d>: a skin this small rebuilds the lists of dense_world often
constexpr double kMax = 0.3;

World adaptive_world() {
  World w = test::dense_world();
  w.skin = w.skin_base = kBase;
  w.skin_max = kMax;
  w.rebuild_steps = 20;
  return w;
}

struct SkinTrace {
  double smallest = 1e300, largest = 0;
};

SkinTrace run(World& w, int n) {
  SkinTrace t;
  for (int s = 0; s < n; ++s) {
    step(w, SafetyLimits{});
    t.smallest = std::min(t.smallest, w.skin);
    t.largest = std::max(t.largest, w.skin);
  }
  return t;
}

TEST(AdaptiveSkin, GrowsWithinItsBoundsRebuildsLessAndKeepsThePhysics) {
  World fixed = test::dense_world();
  fixed.skin = fixed.skin_base = kBase;
  prepare(fixed);
  World adaptive = adaptive_world();
  prepare(adaptive);
  EXPECT_EQ(adaptive.skin, kBase);  // the first list: no speed known yet
  const std::uint64_t r_fixed = fixed.rebuilds, r_adaptive = adaptive.rebuilds;
  const SkinTrace f = run(fixed, 300);
  const SkinTrace a = run(adaptive, 300);
  EXPECT_EQ(f.smallest, kBase);
  EXPECT_EQ(f.largest, kBase);
  EXPECT_GT(a.largest, 2.0 * kBase);
  EXPECT_LE(a.largest, kMax);
  EXPECT_GE(a.smallest, kBase);
  // a list lasts about rebuild_steps steps (the fixed skin's ~12)
  const std::uint64_t rebuilds = adaptive.rebuilds - r_adaptive;
  EXPECT_LT(rebuilds, fixed.rebuilds - r_fixed);
  EXPECT_GE(300 / rebuilds, 15u);
  // the same contacts, summed in another order (and the grains sorted by another grid)
  std::vector<std::size_t> at(adaptive.particles.n_real);
  for (std::size_t i = 0; i < adaptive.particles.n_real; ++i) at[adaptive.particles.id[i]] = i;
  double max_dv = 0, max_v = 0;
  for (std::size_t i = 0; i < fixed.particles.n_real; ++i) {
    const std::size_t k = at[fixed.particles.id[i]];
    max_dv = std::max(max_dv, norm(fixed.particles.vel[i] - adaptive.particles.vel[k]));
    max_v = std::max(max_v, norm(fixed.particles.vel[i]));
  }
  EXPECT_LT(max_dv, 1e-9 * max_v);
}

TEST(AdaptiveSkin, ARestartFollowsTheSameSkins) {
  World a = adaptive_world();
  prepare(a);
  run(a, 300);
  World b = adaptive_world();
  prepare(b);
  run(b, 150);
  const auto file = std::filesystem::temp_directory_path() / "granflow_adaptive_skin_restart.gfc";
  write_checkpoint(file, b, "snapshots 0\nthermo\n");
  World c = read_checkpoint(file).world;
  std::filesystem::remove(file);
  EXPECT_EQ(c.skin, b.skin);
  // the bounds come from the config on a restart (run/simulation.cpp)
  c.skin_base = kBase;
  c.skin_max = kMax;
  c.rebuild_steps = 20;
  run(c, 150);
  EXPECT_EQ(c.skin, a.skin);
  EXPECT_EQ(c.rebuilds, a.rebuilds);
  test::expect_same_motion(a, c);
}

}  // namespace
}  // namespace granflow
