// A rigid sphere dropped on a plane (a wall, or a glued grain) stops dead: e = 0, no bounce.
// Penetration policy (docs/contact_dynamics.md): Signorini on u_n^{n+1} + max(g_pred, 0)/(θ dt)
// with g_pred = g^n + (1-θ) dt u_n^n. A gap that closes within the (1-θ) part of the step is
// not pushed back, so an impact at speed v leaves at most (1-θ) dt v of interpenetration,
// which then never grows; with θ = 1 there is none.
#include <gtest/gtest.h>

#include "cd_scenes.hpp"

namespace granflow::test {
namespace {

ContactDynamicsSettings drop_settings(double theta) {
  ContactDynamicsSettings s;
  s.dt = 1.0e-3;
  s.theta = theta;
  s.tolerance = 1.0e-8;
  return s;
}

struct DropResult {
  double vz_max_after;   // largest |v_z| after the impact step
  double z_drift;        // change of height between just after impact and the end
  double penetration;    // largest over the run
  double bound;          // (1-θ) dt v_impact
  double wall_force_z;   // grains' force on the floor at the end
};

DropResult drop_on_wall(double theta) {
  World w = cd_world(0.5);
  add_wall(w, "floor", {0, 0, 1}, 0.0, 0.5);
  const double h = 0.3;  // free fall height of the lowest point
  add_grain(w, 0.5, {1.0, 1.0, 0.5 + h}, {0.2, 0.0, 0.0});
  ContactDynamicsState st;
  cd_prepare(w, st);
  const ContactDynamicsSettings s = drop_settings(theta);
  const double t_impact = std::sqrt(2.0 * h);  // g = 1
  DropResult out{0.0, 0.0, 0.0, (1.0 - theta) * s.dt * (t_impact + s.dt), 0.0};
  double z_after = -1.0;
  for (int k = 0; k < 1500; ++k) {
    const CdStepReport r = cd_step(w, st, s);
    EXPECT_TRUE(r.converged);
    if (w.time > t_impact + 2 * s.dt) {
      out.vz_max_after = std::max(out.vz_max_after, std::abs(w.particles.vel[0].z));
      if (z_after < 0.0) z_after = w.particles.pos[0].z;
    }
  }
  out.z_drift = w.particles.pos[0].z - z_after;
  out.penetration = st.counters.max_penetration;
  out.wall_force_z = w.wall_force[0].z;
  EXPECT_EQ(st.counters.capped_steps, 0u);
  return out;
}

TEST(CdImpact, SphereOnWallDoesNotBounceAndPenetrationStaysBounded) {
  const DropResult r = drop_on_wall(0.5);
  EXPECT_LT(r.vz_max_after, 1e-12);          // no bounce, no residual normal velocity
  EXPECT_LT(std::abs(r.z_drift), 1e-12);     // the penetration never grows after impact
  EXPECT_LE(r.penetration, r.bound + 1e-12);
  EXPECT_GT(r.penetration, 0.0);             // the (1-θ) part is indeed not corrected
  EXPECT_NEAR(r.wall_force_z, -1.0, 1e-9);   // at rest the floor carries m g = 1
}

TEST(CdImpact, FullyImplicitThetaLeavesNoPenetration) {
  const DropResult r = drop_on_wall(1.0);
  EXPECT_LT(r.vz_max_after, 1e-12);
  EXPECT_LT(r.penetration, 1e-12);
}

TEST(CdImpact, SphereOnGluedGrainStopsDead) {
  World w = cd_world(0.5);
  add_grain(w, 0.5, {1.0, 1.0, 0.5}, {}, {}, true);
  const double h = 0.2;
  add_grain(w, 0.5, {1.0, 1.0, 1.5 + h});
  ContactDynamicsState st;
  cd_prepare(w, st);
  const ContactDynamicsSettings s = drop_settings(0.5);
  for (int k = 0; k < 1000; ++k) ASSERT_TRUE(cd_step(w, st, s).converged);
  const std::size_t top = index_of(w.particles, 1);
  const double bound = 0.5 * s.dt * std::sqrt(2.0 * h);
  EXPECT_LT(std::abs(w.particles.vel[top].z), 1e-12);
  EXPECT_GT(w.particles.pos[top].z, 1.5 - bound - 1e-9);
  EXPECT_LE(st.counters.max_penetration, bound + 1e-9);
}

}  // namespace
}  // namespace granflow::test
