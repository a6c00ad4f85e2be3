// The NLGS solution of a random dense problem satisfies the contact laws at every contact,
// checked here independently of the solver: the relative velocities are recomputed from
// the grains' velocities after the step, the gaps and biases from the positions before it;
// and each grain's momentum changed by its weight and its contacts' impulses only.
//   Signorini (e = 0, gap-predicting): r_n >= 0, u_n + b >= 0, r_n (u_n + b) = 0
//   Coulomb: |r_t| <= mu r_n; sticking (|r_t| < mu r_n) => u_t = 0; sliding => r_t = -|r_t| u_t/|u_t|
#include <gtest/gtest.h>

#include <tuple>

#include "cd_scenes.hpp"
#include "granflow/core/error.hpp"

namespace granflow::test {
namespace {

World random_dense(std::uint64_t seed, int n) {
  World w = cd_world(0.4);
  w.sort_every = 0;  // keep indices: the check below maps contacts to grains by index
  const double L = 4.0;
  add_wall(w, "floor", {0, 0, 1}, 0.0, 0.3);
  add_wall(w, "x_low", {1, 0, 0}, 0.0, 0.3);
  add_wall(w, "x_high", {-1, 0, 0}, -L, 0.3);
  add_wall(w, "y_low", {0, 1, 0}, 0.0, 0.3);
  add_wall(w, "y_high", {0, -1, 0}, -L, 0.3);
  Rng rng(seed);
  std::vector<Vec3> pos;
  std::vector<double> rad;
  while (static_cast<int>(pos.size()) < n) {
    const double r = rng.uniform(0.4, 0.5);
    const Vec3 x{rng.uniform(r, L - r), rng.uniform(r, L - r), rng.uniform(r, 3.0)};
    bool ok = true;
    for (std::size_t k = 0; k < pos.size() && ok; ++k) ok = norm(x - pos[k]) > r + rad[k];
    if (!ok) continue;
    pos.push_back(x);
    rad.push_back(r);
    add_grain(w, r, x, {rng.normal(), rng.normal(), rng.normal()}, {rng.normal(), rng.normal(), rng.normal()});
  }
  return w;
}

// Every sweep order, plain (ω = 1) and over-relaxed (ω = 1.8: the projected SOR step has
// the same fixed points, and its back-off runs), without and with focus sweeps (a third of
// the contacts solved twice more after each sweep, focus_sweeps.hpp).
class CdContactLaws : public ::testing::TestWithParam<std::tuple<CdOrder, double, double>> {};

TEST_P(CdContactLaws, HoldAtEveryContactOfARandomDenseProblem) {
  World w = random_dense(7, 45);
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s;
  s.order = std::get<0>(GetParam());
  s.relaxation = std::get<1>(GetParam());
  s.focus_fraction = std::get<2>(GetParam());
  s.tolerance = 1e-12;
  s.max_iterations = 200000;
  s.alert_distance = 0.15;
  s.dt = 0.05;  // long enough for the random velocities to close and open many gaps
  const std::vector<Vec3> x0(w.particles.pos.begin(), w.particles.pos.begin() + 45);
  const std::vector<Vec3> v0(w.particles.vel.begin(), w.particles.vel.begin() + 45);
  const CdStepReport rep = cd_step(w, st, s);
  ASSERT_TRUE(rep.converged);
  const Particles& p = w.particles;
  std::size_t active = 0, sliding = 0, sticking = 0;
  for (const CdContact& c : st.contacts.hot) {
    const bool wall = c.j >= p.n_real;
    Vec3 n, vj, wj;
    double gap, arm_i, arm_j = 0.0;
    if (wall) {
      const PlaneWall& pw = w.walls[c.j - p.n_real];
      n = pw.normal;
      gap = pw.gap(x0[c.i]) - p.radius[c.i];
      arm_i = p.radius[c.i] + gap;
      vj = pw.velocity;
    } else {
      const Vec3 d = x0[c.i] - x0[c.j];
      n = d * (1.0 / norm(d));
      gap = norm(d) - p.radius[c.i] - p.radius[c.j];
      arm_i = p.radius[c.i] + 0.5 * gap;
      arm_j = p.radius[c.j] + 0.5 * gap;
      vj = p.vel[c.j];
      wj = p.omega[c.j];
    }
    ASSERT_NEAR(norm(n - c.n), 0.0, 1e-14);
    const double un0 = dot(v0[c.i] - (wall ? w.walls[c.j - p.n_real].velocity : v0[c.j]), n);
    const double bias = std::max(gap + (1.0 - s.theta) * s.dt * un0, 0.0) / (s.theta * s.dt);
    const Vec3 u = p.vel[c.i] - vj - cross(arm_i * p.omega[c.i] + arm_j * wj, n);
    const double un = dot(u, n);
    const Vec3 ut = u - un * n;
    const double rt = norm(c.rt);
    EXPECT_GE(c.rn, 0.0);
    EXPECT_GE(un + bias, -1e-7);
    EXPECT_LT(std::abs(c.rn * (un + bias)), 1e-9);
    EXPECT_LE(rt, c.mu * c.rn * (1.0 + 1e-12) + 1e-300);
    EXPECT_NEAR(dot(c.rt, n), 0.0, 1e-14);
    if (c.rn <= 0.0) continue;
    ++active;
    if (rt < c.mu * c.rn * (1.0 - 1e-6)) {
      ++sticking;
      EXPECT_LT(norm(ut), 1e-7);
    } else if (norm(ut) > 1e-7) {
      ++sliding;
      EXPECT_NEAR(dot(ut, c.rt) / (norm(ut) * rt), -1.0, 1e-6);
    }
  }
  EXPECT_GT(active, 15u);
  EXPECT_GT(sliding, 3u);
  EXPECT_GT(sticking, 3u);
  // Momentum: every grain's change of momentum over the step is its weight's impulse plus
  // the impulses its contacts report, so no impulse went into the velocities unreported.
  std::vector<Vec3> impulse(45);
  for (const CdContact& c : st.contacts.hot) {
    const Vec3 r = c.rn * c.n + c.rt;
    impulse[c.i] += r;
    if (c.j < p.n_real) impulse[c.j] -= r;
  }
  for (std::size_t i = 0; i < 45; ++i) {
    const Vec3 dp = p.mass[i] * (p.vel[i] - v0[i] - s.dt * w.gravity);
    EXPECT_NEAR(norm(dp - impulse[i]), 0.0, 1e-12 * (1.0 + norm(impulse[i]))) << "grain " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(EveryOrder, CdContactLaws,
                         ::testing::Combine(::testing::Values(CdOrder::RandomColours, CdOrder::Colours, CdOrder::Slabs),
                                            ::testing::Values(1.0, 1.8), ::testing::Values(0.0, 0.3)));

TEST(CdSettings, BadFieldsAreNamed) {
  const auto where = [](ContactDynamicsSettings s) {
    try {
      validate(s);
    } catch (const InputError& e) {
      return e.where();
    }
    return std::string("none");
  };
  ContactDynamicsSettings s;
  EXPECT_EQ(where(s), "none");
  s.theta = 0.0;
  EXPECT_EQ(where(s), "contact_dynamics.theta");
  s = {};
  s.relaxation = 2.0;
  EXPECT_EQ(where(s), "contact_dynamics.relaxation");
  s = {};
  s.check_every = 0;
  EXPECT_EQ(where(s), "contact_dynamics.check_every");
  s = {};
  s.tolerance = -1.0;
  EXPECT_EQ(where(s), "contact_dynamics.tolerance");
  s = {};
  s.focus_fraction = 1.5;
  EXPECT_EQ(where(s), "contact_dynamics.focus_fraction");
  s = {};
  s.focus_sweeps = 0;
  EXPECT_EQ(where(s), "contact_dynamics.focus_sweeps");
  s = {};
  s.focus_relaxation = 2.0;
  EXPECT_EQ(where(s), "contact_dynamics.focus_relaxation");
}

TEST(CdSettings, AlertDistanceMustBeBelowTheSkin) {
  World w = random_dense(3, 5);
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s;
  s.alert_distance = w.skin;
  EXPECT_THROW(cd_step(w, st, s), InputError);
}

}  // namespace
}  // namespace granflow::test
