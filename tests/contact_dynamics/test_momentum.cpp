// Without walls and gravity, a dense cluster colliding across the periodic x boundary keeps
// its total linear momentum: every contact impulse acts equally and oppositely (Newton's
// third law), through ghost images too.
#include <gtest/gtest.h>

#include "cd_scenes.hpp"

namespace granflow::test {
namespace {

TEST(CdMomentum, PeriodicClusterConservesLinearMomentum) {
  World w = cd_world(0.5);
  w.domain.lx = 8.0;
  w.gravity = {};
  Rng rng(11);
  int placed = 0;
  std::vector<Vec3> pos;
  while (placed < 30) {
    const Vec3 c{rng.uniform(-1.6, 1.6), rng.uniform(0.0, 3.2), rng.uniform(0.0, 3.2)};
    const double r = rng.uniform(0.45, 0.55);
    bool ok = true;
    for (const Vec3& q : pos) ok = ok && norm(c - q) > 1.1;
    if (!ok) continue;
    pos.push_back(c);
    const Vec3 centre{0.0, 1.6, 1.6};
    const Vec3 v = -1.0 * (c - centre) + Vec3{0.3 * rng.normal(), 0.3 * rng.normal(), 0.3 * rng.normal()};
    add_grain(w, r, {w.domain.wrap_x(c.x), c.y, c.z}, v, {rng.normal(), rng.normal(), rng.normal()});
    ++placed;
  }
  const Vec3 p0 = total_momentum(w.particles);
  double scale = 0.0, ke0 = 0.0;
  for (std::size_t i = 0; i < w.particles.n_real; ++i) {
    scale += w.particles.mass[i] * norm(w.particles.vel[i]);
    ke0 += 0.5 * w.particles.mass[i] * norm2(w.particles.vel[i]);
  }
  ContactDynamicsState st;
  cd_prepare(w, st);
  ASSERT_GT(w.particles.size(), w.particles.n_real);  // ghosts exist: the cluster straddles x = 0
  ContactDynamicsSettings s;
  std::size_t max_active = 0;
  for (int k = 0; k < 600; ++k) max_active = std::max(max_active, cd_step(w, st, s).active);
  const Vec3 p1 = total_momentum(w.particles);
  EXPECT_NEAR(p1.x, p0.x, 1e-12 * scale);
  EXPECT_NEAR(p1.y, p0.y, 1e-12 * scale);
  EXPECT_NEAR(p1.z, p0.z, 1e-12 * scale);
  double ke1 = 0.0;
  for (std::size_t i = 0; i < w.particles.n_real; ++i) ke1 += 0.5 * w.particles.mass[i] * norm2(w.particles.vel[i]);
  EXPECT_GT(max_active, 8u);  // the cluster did collide
  EXPECT_LT(ke1, 0.5 * ke0);   // perfectly inelastic collisions dissipated energy
}

}  // namespace
}  // namespace granflow::test
