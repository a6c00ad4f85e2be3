// The local solve of one contact (solver/contact_dynamics/local_solve.hpp), checked
// against its closed form, and the convergence check it feeds: with relaxation ω ≠ 1 the
// check must measure the plain Gauss–Seidel update (LMGC90's quantity), not the relaxed
// step, while the impulse itself takes the relaxed step.
#include <gtest/gtest.h>

#include <cmath>

#include "granflow/solver/contact_dynamics/local_solve.hpp"

namespace granflow {
namespace {

// One grain (1/m = 1, 1/I = 2.5) approaching a wall (index 1, immobile) along -z with a
// sideways slip; normal +z, warm-started with a small impulse.
struct OneContact {
  CdContact c;
  SolverVelocities s;
};

OneContact approaching(double vz, double vx) {
  OneContact o;
  o.s.g.resize(2);
  o.s.g[0].v = {vx, 0.0, vz};
  o.s.g[0].im = 1.0;
  o.s.g[0].ii = 2.5;
  CdContact& c = o.c;
  c.n = {0, 0, 1};
  c.i = 0;
  c.j = 1;
  c.arm_i = 0.5;
  c.mu = 0.5;
  c.inv_wnn = 1.0;                           // W_nn = 1/m
  c.inv_wtt = 1.0 / (1.0 + 0.25 * 2.5);      // W_tt = 1/m + a²/I
  c.rn = 0.1;
  return o;
}

TEST(LocalSolve, GaussSeidelStepIsTheClosedForm) {
  OneContact o = approaching(-1.0, 0.3);
  CheckSums sums;
  solve_contact<true>(o.c, o.s, 1.0, sums);
  // u_n = -1 ⇒ r_n = 0.1 + 1/W_nn = 1.1; the slip 0.3 is stopped by r_t = -0.3/W_tt,
  // within μ r_n = 0.55, so the contact sticks and the grain's contact point stops.
  EXPECT_DOUBLE_EQ(o.c.rn, 1.1);
  EXPECT_NEAR(o.c.rt.x, -0.3 / 1.625, 1e-15);
  EXPECT_NEAR(o.s.g[0].v.z, 0.0, 1e-15);
  EXPECT_NEAR(o.s.g[0].v.x - 0.5 * o.s.g[0].w.y, 0.0, 1e-15);  // u_t = v - a ω × n
  EXPECT_EQ(sums.active, 1u);
}

TEST(LocalSolve, RelaxedStepIsChecked) {
  OneContact plain = approaching(-1.0, 0.3);
  OneContact relaxed = approaching(-1.0, 0.3);
  CheckSums s1, s18;
  solve_contact<true>(plain.c, plain.s, 1.0, s1);
  solve_contact<true>(relaxed.c, relaxed.s, 1.8, s18);
  // The impulse takes the longer step: r_n = 0.1 + 1.8 × 1.
  EXPECT_DOUBLE_EQ(relaxed.c.rn, 0.1 + 1.8);
  // The check sees the Gauss–Seidel update in both cases.
  EXPECT_EQ(s18.sum_dvdv, s1.sum_dvdv);
  EXPECT_EQ(s18.sum_wrr, s1.sum_wrr);
  EXPECT_EQ(s18.sum_dvor, s1.sum_dvor);
  EXPECT_GT(s18.sum_dvdv, 0.0);
}

}  // namespace
}  // namespace granflow
