// A sphere on an inclined frictional plane (gravity tilted by the angle alpha): it rolls
// without slipping at a = (5/7) g sin(alpha) while tan(alpha) < 7 mu / 2, and slides at
// a = g (sin(alpha) - mu cos(alpha)) above (Coulomb; textbook rigid-body mechanics).
#include <gtest/gtest.h>

#include <numbers>

#include "cd_scenes.hpp"

namespace granflow::test {
namespace {

struct Motion {
  double vx, spin_speed;  // centre velocity and r * omega_y after time T
};

Motion run_incline(double alpha_deg, double mu, double T) {
  const double a = alpha_deg * std::numbers::pi / 180.0;
  World w = cd_world(mu);
  w.gravity = {std::sin(a), 0.0, -std::cos(a)};
  add_wall(w, "plane", {0, 0, 1}, 0.0, mu);
  add_grain(w, 0.5, {1.0, 1.0, 0.5});
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s;
  s.tolerance = 1e-10;
  const int steps = static_cast<int>(std::lround(T / s.dt));
  for (int k = 0; k < steps; ++k) EXPECT_TRUE(cd_step(w, st, s).converged);
  return {w.particles.vel[0].x, 0.5 * w.particles.omega[0].y};
}

TEST(CdIncline, RollsAtFiveSevenths) {
  const double alpha = 20.0, mu = 0.5, T = 1.0;  // tan 20° = 0.36 < 7 mu / 2 = 1.75
  const Motion m = run_incline(alpha, mu, T);
  const double expected = 5.0 / 7.0 * std::sin(alpha * std::numbers::pi / 180.0) * T;
  EXPECT_NEAR(m.vx, expected, 1e-9 * expected + 1e-12);
  EXPECT_NEAR(m.spin_speed, m.vx, 1e-9);  // no slip: v = r omega
}

TEST(CdIncline, SlidesAboveTheRollingLimit) {
  const double alpha = 30.0, mu = 0.1, T = 1.0;  // tan 30° = 0.58 > 7 mu / 2 = 0.35
  const Motion m = run_incline(alpha, mu, T);
  const double ar = alpha * std::numbers::pi / 180.0;
  const double expected = (std::sin(ar) - mu * std::cos(ar)) * T;
  EXPECT_NEAR(m.vx, expected, 1e-9);
  // The friction torque spins it up at (5/2) mu g cos(alpha) / r * r: slower than v.
  EXPECT_NEAR(m.spin_speed, 2.5 * mu * std::cos(ar) * T, 1e-9);
}

}  // namespace
}  // namespace granflow::test
