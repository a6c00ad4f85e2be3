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

void expect_same_check(const CheckSums& a, const CheckSums& b) {
  EXPECT_EQ(a.sum_dvdv, b.sum_dvdv);
  EXPECT_EQ(a.max_dvdv, b.max_dvdv);
  EXPECT_EQ(a.sum_dvdvrr, b.sum_dvdvrr);
  EXPECT_EQ(a.max_dvdvrr, b.max_dvdvrr);
  EXPECT_EQ(a.sum_dvor, b.sum_dvor);
  EXPECT_EQ(a.sum_wrr, b.sum_wrr);
  EXPECT_EQ(a.sum_wrwr, b.sum_wrwr);
  EXPECT_EQ(a.active, b.active);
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

// The same contact solved once plainly and once at ω = 1.8, with the check sums of each.
struct BothWays {
  OneContact plain, relaxed;
  CheckSums s1, s18;
};

BothWays solved_both_ways(double vz, double vx) {
  BothWays b{approaching(vz, vx), approaching(vz, vx), {}, {}};
  solve_contact<true>(b.plain.c, b.plain.s, 1.0, b.s1);
  solve_contact<true>(b.relaxed.c, b.relaxed.s, 1.8, b.s18);
  return b;
}

TEST(LocalSolve, RelaxedStepIsChecked) {
  const BothWays b = solved_both_ways(-1.0, 0.3);
  const OneContact& relaxed = b.relaxed;
  // The impulse takes the longer step: r_n = 0.1 + 1.8 × 1.
  EXPECT_DOUBLE_EQ(relaxed.c.rn, 0.1 + 1.8);
  // The grain's velocity took the relaxed step too: v_z = -1 + 1.8 (1/m = 1).
  EXPECT_NEAR(relaxed.s.g[0].v.z, 0.8, 1e-15);
  // The check sees the Gauss–Seidel update in both cases.
  expect_same_check(b.s18, b.s1);
  EXPECT_GT(b.s18.sum_dvdv, 0.0);
}

TEST(LocalSolve, SlidingAndSeparatingContactsAreCheckedUnrelaxed) {
  // Sliding: a fast slip exceeds the Coulomb bound, r_t = -μ r_n along the slip.
  const BothWays slide = solved_both_ways(-1.0, 5.0);
  EXPECT_DOUBLE_EQ(slide.plain.c.rt.x, -0.5 * 1.1);
  EXPECT_DOUBLE_EQ(slide.relaxed.c.rt.x, -0.5 * 1.9);
  expect_same_check(slide.s18, slide.s1);
  // Separating: the contact opens, both steps give r = 0; the warm-start impulse was nonzero,
  // so the check still counts the contact.
  const BothWays open = solved_both_ways(2.0, 0.0);
  EXPECT_EQ(open.plain.c.rn, 0.0);
  EXPECT_EQ(open.relaxed.c.rn, 0.0);
  expect_same_check(open.s18, open.s1);
  EXPECT_EQ(open.s18.active, 1u);
}

}  // namespace
}  // namespace granflow
