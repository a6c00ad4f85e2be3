// The blow-up guard (solver/soft_sphere/blowup_guard.hpp) fed by the second half-kick's
// inspection of every grain: a NaN or infinite position, velocity or spin is reported
// with the grain's id, else the fastest grain is the one named when it is too fast.
#include <gtest/gtest.h>

#include <limits>

#include "../support/world_builder.hpp"
#include "granflow/solver/soft_sphere/blowup_guard.hpp"

namespace granflow {
namespace {

World five_grains() {
  World w = test::make_world(1.0e5, 0.9, 0.5);
  w.dt = 1.0e-4;
  for (int k = 0; k < 5; ++k) test::add_grain(w, 0.5, {2.0 * k, 0.0, 0.0}, {1.0 * k, 0.0, 0.0});
  w.particles.force.assign(5, Vec3{});
  w.particles.torque.assign(5, Vec3{});
  return w;
}

TEST(BlowupGuard, NamesTheFastestGrain) {
  World w = five_grains();
  w.particles.vel[2] = {0.0, -30.0, 40.0};  // speed 50, the fastest
  const KinematicsCheck kin = half_kick(w);
  EXPECT_TRUE(kin.finite);
  EXPECT_DOUBLE_EQ(kin.max_speed2, 2500.0);
  EXPECT_EQ(kin.fastest_grain, 2u);
  EXPECT_DOUBLE_EQ(kin.min_radius, 0.5);
  EXPECT_FALSE(find_blowup(w, kin, SafetyLimits{}).has_value());
  const auto message = find_blowup(w, kin, SafetyLimits{0.1, 49.0});
  ASSERT_TRUE(message.has_value());
  EXPECT_NE(message->find("grain 2 has speed 50"), std::string::npos) << *message;
}

TEST(BlowupGuard, CatchesEveryKindOfNonFiniteState) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int kind = 0; kind < 6; ++kind) {
    World w = five_grains();
    w.particles.vel[4] = {0.0, 0.0, 90.0};  // faster, but finite: the NaN grain is named
    const double bad = kind % 2 == 0 ? nan : inf;
    if (kind < 2) w.particles.vel[3].y = bad;
    else if (kind < 4) w.particles.omega[3].z = bad;
    else w.particles.pos[3].x = kind == 5 ? -inf : nan;
    const KinematicsCheck kin = half_kick(w);
    EXPECT_FALSE(kin.finite) << "kind " << kind;
    EXPECT_EQ(kin.fastest_grain, 3u) << "kind " << kind;
    const auto message = find_blowup(w, kin, SafetyLimits{});
    ASSERT_TRUE(message.has_value());
    EXPECT_NE(message->find("grain 3 has a non-finite"), std::string::npos) << *message;
  }
}

}  // namespace
}  // namespace granflow
