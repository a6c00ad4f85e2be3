// The chute scene (SPEC.md §1): the bumpy base made the paper's way, and a smoke run
// in which no grain is lost, crosses a sidewall or the base, and glued grains never move.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "granflow/core/error.hpp"
#include "granflow/core/rng.hpp"
#include "granflow/scene/bumpy_base.hpp"
#include "granflow/scene/chute.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow {
namespace {

SimulationSpec small_chute() {
  SimulationSpec s;
  s.chute.n_grains = 200;
  s.chute.lx = 8.0;
  s.chute.width = 5.0;
  s.chute.theta_deg = 30.0;
  s.chute.base.pour_layers = 1.5;
  s.chute.base.pour_time = 10.0;
  s.contact.kn = 1.0e4;
  s.chute.initial_speed = 3.0;
  return s;
}

// The key a bad pour is reported under (where() of the InputError), "" if it builds.
std::string pour_error(const ChuteSpec& chute, const ContactSpec& contact) {
  Rng rng(7);
  try {
    make_bumpy_base(chute, contact, 50, rng, "chute.base");
  } catch (const InputError& e) {
    return e.where();
  }
  return "";
}

// A pour of more steps than a counter holds used to run none (the step count overflowed)
// and leave the chute without a base; one that blows up was reported as the run's blow-up.
TEST(BumpyBase, BadPoursAreInputErrorsNamingTheirKeys) {
  SimulationSpec s = small_chute();
  s.chute.base.pour_time = 1e300;
  EXPECT_EQ(pour_error(s.chute, s.contact), "chute.base.pour_time");
  s = small_chute();
  s.chute.base.pour_kn = 1e300;  // dt ~ 1e-152: pour_time / dt overflows too
  EXPECT_EQ(pour_error(s.chute, s.contact), "chute.base.pour_time");
  s = small_chute();
  s.chute.base.pour_kn = 1e-2;  // grains sink into each other: the guard's overlap limit
  EXPECT_EQ(pour_error(s.chute, s.contact), "chute.base");
}

TEST(BumpyBase, GluedGrainsTouchThePlaneAndCoverIt) {
  const SimulationSpec s = small_chute();
  Rng rng(7);
  const Particles base = make_bumpy_base(s.chute, s.contact, s.run.dt_divisor, rng, "chute.base");
  ASSERT_GT(base.n_real, 0u);
  double covered = 0.0;  // projected area of the glued grains, <d>^2
  for (std::size_t i = 0; i < base.n_real; ++i) {
    EXPECT_EQ(base.glued[i], 1);
    EXPECT_LT(base.pos[i].z - base.radius[i], s.chute.base.glue_gap);
    EXPECT_GT(base.pos[i].z - base.radius[i], -0.01);  // overlap with the plane stays small
    EXPECT_LE(std::abs(base.pos[i].y), 0.5 * s.chute.width);
    EXPECT_EQ(base.inv_mass[i], 0.0);
    covered += M_PI * base.radius[i] * base.radius[i];
  }
  // A random monolayer of discs covers 50–85 % of the plane (random close packing of
  // discs ~ 0.82); much less would let grains reach the flat base.
  const double fraction = covered / (s.chute.lx * s.chute.width);
  EXPECT_GT(fraction, 0.5);
  EXPECT_LT(fraction, 0.9);
}

TEST(Chute, SmokeRunKeepsEveryGrainInside) {
  const SimulationSpec s = small_chute();
  World w = build_chute(s);
  prepare(w);
  const std::size_t n = w.particles.n_real;
  std::vector<std::pair<std::uint32_t, Vec3>> glued_at;
  for (std::size_t i = 0; i < n; ++i)
    if (w.particles.glued[i]) glued_at.emplace_back(w.particles.id[i], w.particles.pos[i]);
  ASSERT_GT(glued_at.size(), 10u);
  double max_z = 0.0;
  double max_overlap = 0.0;
  const auto steps = static_cast<int>(2.0 / w.dt);
  for (int k = 0; k < steps; ++k) {
    step(w, SafetyLimits{});
    max_overlap = std::max(max_overlap, w.stats.max_overlap);
    const Particles& p = w.particles;
    for (std::size_t i = 0; i < p.n_real; ++i) {
      ASSERT_LT(std::abs(p.pos[i].y) + p.radius[i], 0.5 * s.chute.width + 0.05) << "grain " << p.id[i];
      ASSERT_GT(p.pos[i].z - p.radius[i], -0.05) << "grain " << p.id[i];
      max_z = std::max(max_z, p.pos[i].z);
    }
  }
  const Particles& p = w.particles;
  ASSERT_EQ(p.n_real, n);
  std::set<std::uint32_t> ids(p.id.begin(), p.id.begin() + static_cast<std::ptrdiff_t>(n));
  EXPECT_EQ(ids.size(), n);
  EXPECT_EQ(*ids.rbegin(), n - 1);
  for (const auto& [id, at] : glued_at) {
    const auto it = std::find(p.id.begin(), p.id.begin() + static_cast<std::ptrdiff_t>(n), id);
    ASSERT_NE(it, p.id.end());
    const auto i = static_cast<std::size_t>(it - p.id.begin());
    EXPECT_EQ(p.pos[i].y, at.y);
    EXPECT_EQ(p.pos[i].z, at.z);
    EXPECT_EQ(p.vel[i], Vec3{});
  }
  for (std::size_t i = 0; i < n; ++i) EXPECT_GE(p.pos[i].x, -w.skin) << "wrapped into [0, lx) at rebuilds";
  EXPECT_GT(max_z, 1.0);
  EXPECT_LT(max_overlap, 0.1);
}

TEST(Chute, GravityIsTiltedByTheta) {
  const Vec3 g = chute_gravity(30.0);
  EXPECT_NEAR(g.x, 0.5, 1e-15);
  EXPECT_EQ(g.y, 0.0);
  EXPECT_NEAR(g.z, -std::sqrt(3.0) / 2.0, 1e-15);
}

}  // namespace
}  // namespace granflow
