// The shear cell scene (SPEC.md §2): a small cell's built world, checked against the
// spec (grain count and sizes, walls, bottom velocity, top body and its mass M~ sum m_i,
// layout without overlap), then a short run in which the bottom drifts at V and wraps
// in x, the top moves only along z, and no grain is lost or escapes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "../support/small_shear_cell.hpp"
#include "granflow/scene/shear_cell.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow {
namespace {

SimulationSpec small_cell() { return test::small_shear_cell(); }

struct Counts {
  std::size_t free = 0, bottom = 0, top = 0;
};

Counts count(const Particles& p) {
  Counts c;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    if (p.glued[i] == kFreeGrain) ++c.free;
    else if (p.glued[i] == kGluedGrain) ++c.bottom;
    else if (p.glued[i] == body_flag(0)) ++c.top;
  }
  return c;
}

class ShearCellScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { world_ = new World(build_shear_cell(small_cell())); }
  static void TearDownTestSuite() {
    delete world_;
    world_ = nullptr;
  }
  static World* world_;
};
World* ShearCellScene::world_ = nullptr;

TEST_F(ShearCellScene, GrainsAndSizes) {
  const SimulationSpec s = small_cell();
  const Particles& p = world_->particles;
  const Counts c = count(p);
  EXPECT_EQ(c.free, s.shear_cell.n_grains);
  EXPECT_GT(c.bottom, 10u);
  EXPECT_GT(c.top, 10u);
  EXPECT_EQ(c.free + c.bottom + c.top, p.n_real);
  for (std::size_t i = 0; i < p.n_real; ++i) {
    EXPECT_GE(2 * p.radius[i], s.shear_cell.d_min);
    EXPECT_LE(2 * p.radius[i], s.shear_cell.d_max);
    EXPECT_LT(std::abs(p.pos[i].y) + p.radius[i], 0.5 * s.shear_cell.width + 0.01) << "grain " << p.id[i];
    if (p.glued[i] != kFreeGrain) {
      EXPECT_EQ(p.inv_mass[i], 0.0);
      EXPECT_EQ(p.inv_inertia[i], 0.0);
    }
  }
}

TEST_F(ShearCellScene, BottomMovesAtVAndTopIsTheLoadedBody) {
  const SimulationSpec s = small_cell();
  const World& w = *world_;
  const Particles& p = w.particles;
  double flowing_mass = 0.0, top_low = 1e300, free_high = -1e300, free_low = 1e300;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    if (p.glued[i] == kGluedGrain) {
      EXPECT_EQ(p.vel[i], (Vec3{1.5, 0.0, 0.0}));
      EXPECT_LT(p.pos[i].z - p.radius[i], s.shear_cell.walls.glue_gap);
    } else if (p.glued[i] == body_flag(0)) {
      EXPECT_EQ(p.vel[i], Vec3{});
      top_low = std::min(top_low, p.pos[i].z - p.radius[i]);
    } else {
      flowing_mass += p.mass[i];
      free_high = std::max(free_high, p.pos[i].z + p.radius[i]);
      free_low = std::min(free_low, p.pos[i].z - p.radius[i]);
    }
  }
  EXPECT_GT(free_low, 0.0);
  EXPECT_GT(top_low, free_high + 0.9 * s.shear_cell.top_gap) << "the top starts above the grains";
  ASSERT_EQ(w.bodies.size(), 1u);
  const LoadedBody& top = w.bodies[0];
  EXPECT_EQ(top.name, "top");
  EXPECT_EQ(top.axis, (Vec3{0.0, 0.0, 1.0}));
  EXPECT_NEAR(top.mass, 0.5 * flowing_mass, 1e-12 * flowing_mass);
  EXPECT_DOUBLE_EQ(top.applied_force, -top.mass);
  EXPECT_EQ(top.velocity, 0.0);
  EXPECT_EQ(w.gravity, (Vec3{0.0, 0.0, -1.0}));
}

TEST_F(ShearCellScene, Walls) {
  const World& w = *world_;
  ASSERT_EQ(w.walls.size(), 4u);
  EXPECT_EQ(w.walls[0].name, "base");
  EXPECT_EQ(w.walls[0].velocity, (Vec3{1.5, 0.0, 0.0}));
  EXPECT_EQ(w.walls[0].offset, 0.0);
  EXPECT_EQ(w.walls[1].name, "sidewall_low");
  EXPECT_EQ(w.walls[2].name, "sidewall_high");
  for (std::size_t q : {1u, 2u}) {
    EXPECT_DOUBLE_EQ(w.walls[q].mu, 0.3);
    EXPECT_DOUBLE_EQ(w.walls[q].offset, -2.0);
  }
  EXPECT_EQ(w.walls[1].normal, (Vec3{0.0, 1.0, 0.0}));
  EXPECT_EQ(w.walls[2].normal, (Vec3{0.0, -1.0, 0.0}));
  EXPECT_EQ(w.walls[3].name, "top");
  EXPECT_EQ(w.walls[3].normal, (Vec3{0.0, 0.0, -1.0}));
  // The top plane touches the top grains from above.
  double top_high = -1e300;
  for (std::size_t i = 0; i < w.particles.n_real; ++i)
    if (w.particles.glued[i] == body_flag(0)) top_high = std::max(top_high, w.particles.pos[i].z + w.particles.radius[i]);
  EXPECT_NEAR(-w.walls[3].offset, top_high, 0.1);
  EXPECT_GE(-w.walls[3].offset, top_high - 0.01);
}

// Pairs closer than their radii: the flowing grains start apart from every grain. Glued
// grains of one wall never interact (the list skips glued pairs); they overlap by the
// pour's static overlaps m g / k_pour ~ 1e-4, or more where a grain was moved against a
// sidewall (scene/shear_cell.cpp), but no two wall grains nearly coincide.
TEST_F(ShearCellScene, NothingOverlapsMuch) {
  const Particles& p = world_->particles;
  const double lx = world_->domain.lx;
  double worst = 0.0;
  for (std::size_t i = 0; i < p.n_real; ++i)
    for (std::size_t j = i + 1; j < p.n_real; ++j) {
      Vec3 d = p.pos[i] - p.pos[j];
      d.x -= lx * std::round(d.x / lx);
      const double overlap = p.radius[i] + p.radius[j] - std::sqrt(norm2(d));
      if (p.glued[i] == kFreeGrain || p.glued[j] == kFreeGrain) {
        EXPECT_LT(overlap, 0.0) << p.id[i] << " " << p.id[j];
      }
      worst = std::max(worst, overlap);
    }
  EXPECT_LT(worst, 0.5);
}

TEST(ShearCellRun, BottomDriftsAndWrapsTopMovesAlongZOnly) {
  const SimulationSpec s = small_cell();
  World w = build_shear_cell(s);
  std::map<std::uint32_t, Vec3> start;
  for (std::size_t i = 0; i < w.particles.n_real; ++i) start[w.particles.id[i]] = w.particles.pos[i];
  prepare(w);
  const double duration = 5.0;  // the bottom travels 7.5 > L_x = 6: it wraps
  while (w.time < duration) step(w, s.safety);
  const Particles& p = w.particles;
  ASSERT_EQ(p.n_real, start.size());
  const double shift = 1.5 * w.time, lx = w.domain.lx;
  const double dz = w.bodies[0].displacement;
  double z_top_low = 1e300, free_high = -1e300;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const Vec3& x0 = start.at(p.id[i]);
    const Vec3& x = p.pos[i];
    EXPECT_LT(x.x, lx + 0.2) << "wrapped at the last rebuild (within skin/2 since)";
    if (p.glued[i] == kGluedGrain) {
      const double moved = std::fmod(x.x - x0.x - shift + 10 * lx, lx);
      EXPECT_LT(std::min(moved, lx - moved), 1e-9) << "grain " << p.id[i];
      EXPECT_EQ(x.y, x0.y);
      EXPECT_EQ(x.z, x0.z);
    } else if (p.glued[i] == body_flag(0)) {
      EXPECT_EQ(x.x, x0.x);
      EXPECT_EQ(x.y, x0.y);
      EXPECT_NEAR(x.z, x0.z + dz, 1e-9);
      z_top_low = std::min(z_top_low, x.z - p.radius[i]);
    } else {
      EXPECT_GT(x.z, 0.0);
      EXPECT_LT(std::abs(x.y), 0.5 * s.shear_cell.width);
      free_high = std::max(free_high, x.z);
    }
  }
  EXPECT_LT(free_high, -w.walls[3].offset) << "a grain escaped through the top";
  EXPECT_LT(dz, 0.0) << "the top falls onto the grains";
  EXPECT_GT(w.bodies[0].contact_force, 0.0) << "and rests on them";
}

}  // namespace
}  // namespace granflow
