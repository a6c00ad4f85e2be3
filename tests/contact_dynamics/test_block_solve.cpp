// The block solve of one grain's contacts with immobile partners
// (solver/contact_dynamics/block_solve.hpp), checked independently of the solver:
// - the result satisfies Signorini (with the gap bias) and Coulomb at every contact, at the
//   grain's new velocity computed here from u = v - a ω × n - P;
// - the grain's momentum and angular momentum change by the impulses' change;
// - with every contact sticking the grain ends in its partners' rigid motion;
// - a pocket whose laws cannot all hold with every contact closed and sticking (a gap bias
//   on one) is solved, from a restart where Newton from the warm start stalls;
// - a grain coming in too fast for friction slides;
// - two grains pressed onto each other, each in a half pocket, are solved together;
// - a solution is left as it is (not taken, the same bits), and the self-stress (the
//   impulses that change no velocity) is not changed by the solve.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "granflow/core/rng.hpp"
#include "granflow/solver/contact_dynamics/block_solve.hpp"

namespace granflow::test {
namespace {

constexpr double kMass = 1.0, kRadius = 0.5;
constexpr double kInertia = 0.4 * kMass * kRadius * kRadius;  // solid sphere
constexpr double kTol = 1e-9;

Vec3 unit(const Vec3& a) { return a * (1.0 / norm(a)); }

BlockGrain grain(const Vec3& v, const Vec3& w) { return {v, w, 1.0 / kMass, 1.0 / kInertia}; }

// A contact with a glued partner moving at `partner` (not spinning), normal n from the
// partner to the grain, impulse zero.
BlockContact contact(const Vec3& n, const Vec3& partner, double mu, double bias = 0.0) {
  BlockContact c;
  c.n = unit(n);
  c.arm = kRadius;
  c.inv_wnn = kMass;                                              // W_nn = 1/m
  c.inv_wtt = 1.0 / (1.0 / kMass + kRadius * kRadius / kInertia);  // W_tt = 1/m + a²/I
  c.mu = mu;
  c.bias = bias;
  c.partner = partner;
  return c;
}

Vec3 impulse(const BlockContact& c) { return c.rn * c.n + c.rt; }

// The contact laws of local_solve.hpp at velocity (v, ω), written out.
void expect_laws(const BlockGrain& g, const std::vector<BlockContact>& cs) {
  for (std::size_t q = 0; q < cs.size(); ++q) {
    const BlockContact& c = cs[q];
    SCOPED_TRACE("contact " + std::to_string(q));
    const Vec3 u = g.v - c.arm * cross(g.w, c.n) - c.partner;
    const double un = dot(u, c.n);
    const Vec3 ut = u - un * c.n;
    EXPECT_NEAR(dot(c.rt, c.n), 0.0, kTol);
    EXPECT_GE(c.rn, 0.0);
    EXPECT_LE(norm(c.rt), c.mu * c.rn + kTol);
    if (c.rn > kTol) {
      EXPECT_NEAR(un + c.bias, 0.0, kTol);  // closed: the gap closes exactly
    } else {
      EXPECT_GE(un + c.bias, -kTol);        // open: not approaching faster than the gap allows
    }
    if (norm(c.rt) < c.mu * c.rn - kTol) {
      EXPECT_LT(norm(ut), kTol);            // stick
    } else if (c.rn > kTol) {
      // slide: u_t = -λ r_t, λ >= 0
      EXPECT_LT(norm(cross(ut, c.rt)), kTol * (1.0 + norm(ut)));
      EXPECT_LE(dot(ut, c.rt), kTol);
    }
  }
}

// Δ(m v) = Σ ΔR and Δ(I ω) = -Σ a n × ΔR.
void expect_momentum(const BlockGrain& before, const std::vector<BlockContact>& cs_before, const BlockGrain& after,
                     const std::vector<BlockContact>& cs_after) {
  Vec3 force, torque;
  for (std::size_t q = 0; q < cs_after.size(); ++q) {
    const Vec3 dr = impulse(cs_after[q]) - impulse(cs_before[q]);
    force += dr;
    torque -= cs_after[q].arm * cross(cs_after[q].n, dr);
  }
  const Vec3 dp = kMass * (after.v - before.v) - force;
  const Vec3 dl = kInertia * (after.w - before.w) - torque;
  EXPECT_LT(norm(dp), 1e-12);
  EXPECT_LT(norm(dl), 1e-12);
}

// Solves the block; expects it taken, the laws and the momentum balance.
BlockResult solve_and_check(BlockGrain& g, std::vector<BlockContact>& cs) {
  const BlockGrain g0 = g;
  const std::vector<BlockContact> cs0 = cs;
  const BlockResult r = solve_block(g, cs);
  EXPECT_TRUE(r.taken);
  if (!r.taken) return r;
  expect_laws(g, cs);
  expect_momentum(g0, cs0, g, cs);
  return r;
}

// Three glued grains below a grain, as in a pocket of the bumpy bottom moving at V.
std::vector<BlockContact> pocket(const Vec3& bottom, double mu) {
  return {contact({0.8, 0.1, 0.6}, bottom, mu), contact({-0.5, 0.7, 0.5}, bottom, mu),
          contact({-0.4, -0.8, 0.45}, bottom, mu)};
}

TEST(CdBlockSolve, StickingPocketTakesTheGrainToTheBottomsMotion) {
  const Vec3 bottom{1.0, 0.0, 0.0};
  // falling into the pocket with the bottom's x velocity: every contact closes, and with
  // μ = 0.9 each holds its share without sliding
  BlockGrain g = grain(bottom + Vec3{0.0, 0.0, -0.05}, {});
  std::vector<BlockContact> cs = pocket(bottom, 0.9);
  const BlockGrain g0 = g;
  const std::vector<BlockContact> cs0 = cs;
  const BlockResult r = solve_block(g, cs);
  ASSERT_TRUE(r.taken);
  EXPECT_GT(r.residual_before, 1e-3);
  EXPECT_LT(r.residual_after, 1e-12);
  expect_laws(g, cs);
  expect_momentum(g0, cs0, g, cs);
  EXPECT_LT(norm(g.v - bottom), 1e-12);
  EXPECT_LT(norm(g.w), 1e-12);
  for (const BlockContact& c : cs) EXPECT_GT(c.rn, 0.0);
}

TEST(CdBlockSolve, ABiasedContactInASqueezedPocket) {
  // the pocket with a gap on the first contact: with all three sticking the grain could
  // not approach it (grain 70 of a slow step, docs/performance.md)
  const Vec3 bottom{1.0, 0.0, 0.0};
  BlockGrain g = grain(bottom + Vec3{0.0, 0.0, -0.002}, {});
  std::vector<BlockContact> cs = pocket(bottom, 0.5);
  cs[0].bias = 0.01;
  // a warm start carrying a squeeze on all three
  cs[0].rn = 3.0;
  cs[1].rn = 3.5;
  cs[2].rn = 3.7;
  const BlockResult r = solve_and_check(g, cs);
  ASSERT_TRUE(r.taken);
  // Newton from the warm start stalls at the least-squares point of "all three stick"
  // (the three closed, sticking contacts cannot all be met with the gap closing): the
  // solution comes from a restart with contacts opened
  EXPECT_NE(r.start, 0);
  int closed = 0;
  for (const BlockContact& c : cs) closed += c.rn > 0.0;
  EXPECT_GE(closed, 2);
}

TEST(CdBlockSolve, SlidesWhenFrictionCannotStopTheGrain) {
  // two contacts of a shallow pocket, the grain coming in fast along x: the friction
  // bound μ r_n, with r_n set by the approach speed, cannot stop it
  BlockGrain g = grain({3.0, 0.5, -1.0}, {0.0, 1.0, 0.0});
  std::vector<BlockContact> cs = {contact({0.3, 0.0, 1.0}, {}, 0.3), contact({-0.3, 0.1, 1.0}, {}, 0.3)};
  const BlockResult r = solve_and_check(g, cs);
  ASSERT_TRUE(r.taken);
  int sliding = 0;
  for (const BlockContact& c : cs) sliding += c.rn > kTol && norm(c.rt) > c.mu * c.rn - kTol;
  EXPECT_GE(sliding, 1);
}

TEST(CdBlockSolve, RandomPocketsSatisfyTheLaws) {
  Rng rng(2024);
  const auto uniform = [&rng](double lo, double hi) { return rng.uniform(lo, hi); };
  int taken = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int k = 2 + trial % 3;
    const Vec3 bottom{uniform(0.0, 1.0), 0.0, 0.0};
    std::vector<BlockContact> cs;
    for (int q = 0; q < k; ++q) {
      const double phi = 2.0 * std::numbers::pi * (q + uniform(-0.2, 0.2)) / k;
      cs.push_back(contact({std::cos(phi), std::sin(phi), uniform(0.3, 1.2)}, bottom, uniform(0.1, 0.8),
                           trial % 4 == 0 ? uniform(0.0, 0.02) : 0.0));
      cs.back().rn = uniform(0.0, 5.0);
    }
    BlockGrain g = grain(bottom + Vec3{uniform(-0.3, 0.3), uniform(-0.3, 0.3), uniform(-0.3, 0.1)},
                         {uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)});
    const BlockGrain g0 = g;
    const std::vector<BlockContact> cs0 = cs;
    SCOPED_TRACE("trial " + std::to_string(trial));
    const BlockResult r = solve_block(g, cs);
    if (!r.taken) {
      // left to the sweep: then nothing changed
      EXPECT_EQ(g.v, g0.v);
      EXPECT_EQ(g.w, g0.w);
      for (std::size_t q = 0; q < cs.size(); ++q) {
        EXPECT_EQ(cs[q].rn, cs0[q].rn);
        EXPECT_EQ(cs[q].rt, cs0[q].rt);
      }
      continue;
    }
    ++taken;
    expect_laws(g, cs);
    expect_momentum(g0, cs0, g, cs);
  }
  EXPECT_GE(taken, 190);  // Newton with its restarts solves nearly all of them
}

TEST(CdBlockSolve, ASolutionIsLeftAsItIs) {
  const Vec3 bottom{1.0, 0.0, 0.0};
  BlockGrain g = grain({0.9, 0.1, -0.2}, {0.5, 0.0, -0.3});
  std::vector<BlockContact> cs = pocket(bottom, 0.5);
  ASSERT_TRUE(solve_block(g, cs).taken);
  const BlockGrain g1 = g;
  const std::vector<BlockContact> cs1 = cs;
  const BlockResult again = solve_block(g, cs);
  EXPECT_FALSE(again.taken) << "already solved: left as it is";
  EXPECT_EQ(again.iterations, 0);
  EXPECT_EQ(g.v, g1.v);
  EXPECT_EQ(g.w, g1.w);
  for (std::size_t q = 0; q < cs.size(); ++q) {
    EXPECT_EQ(cs[q].rn, cs1[q].rn);
    EXPECT_EQ(cs[q].rt, cs1[q].rt);
  }
}

TEST(CdBlockSolve, KeepsTheSelfStress) {
  // two sticking contacts squeeze the grain along the chord between the contact points:
  // r_1 = s d, r_2 = -s d (d the chord's direction) changes no velocity, so it is the
  // block's free self-stress; the least-norm solve must leave it as it is
  const Vec3 bottom{1.0, 0.0, 0.0};
  std::vector<BlockContact> cs = {contact({0.85, 0.3, 0.35}, bottom, 0.5), contact({-0.7, -0.6, 0.33}, bottom, 0.5)};
  const Vec3 p1 = -kRadius * cs[0].n, p2 = -kRadius * cs[1].n;
  const Vec3 d = unit(p1 - p2);
  // inside both cones: the chord makes an angle below atan(μ) with each normal
  ASSERT_GT(std::abs(dot(d, cs[0].n)), 1.0 / std::sqrt(1.0 + 0.25));
  const double squeeze = 4.0;
  const auto set_impulse = [](BlockContact& c, const Vec3& r) {
    c.rn = dot(r, c.n);
    c.rt = r - c.rn * c.n;
  };
  set_impulse(cs[0], -squeeze * d);  // pushes the grain away from contact point 1
  set_impulse(cs[1], squeeze * d);
  ASSERT_GT(cs[0].rn, 0.0);
  ASSERT_GT(cs[1].rn, 0.0);
  // a velocity error; what the contacts cannot remove (a spin about the chord) stays
  BlockGrain g = grain(bottom + Vec3{0.0, 0.0, -0.01}, {});
  const auto squeeze_of = [&d](const std::vector<BlockContact>& c) {
    return 0.5 * dot(impulse(c[1]) - impulse(c[0]), d);
  };
  ASSERT_NEAR(squeeze_of(cs), squeeze, 1e-12);
  const BlockResult r = solve_block(g, cs);
  ASSERT_TRUE(r.taken);
  expect_laws(g, cs);
  EXPECT_NEAR(squeeze_of(cs), squeeze, 1e-9);
}

// Two grains, each in a half pocket of two glued grains, pressed onto each other: the
// contact between them is in the block, with both grains' velocities.
TEST(CdBlockSolve, TwoWedgedGrainsTouching) {
  const Vec3 bottom{1.0, 0.0, 0.0};
  BlockGrain g[2] = {grain(bottom + Vec3{0.05, 0.0, -0.05}, {0.0, 0.2, 0.0}),
                     grain(bottom + Vec3{-0.05, 0.01, -0.04}, {0.1, 0.0, 0.0})};
  std::vector<BlockContact> cs = {contact({-1.0, 0.0, 0.05}, {}, 0.5),  // a on b: filled in below
                                  contact({0.3, 0.8, 0.6}, bottom, 0.5), contact({0.3, -0.8, 0.6}, bottom, 0.5),
                                  contact({-0.3, 0.8, 0.6}, bottom, 0.5), contact({-0.3, -0.8, 0.6}, bottom, 0.5)};
  cs[0].a = 0;
  cs[0].b = 1;
  cs[0].arm_b = kRadius;
  cs[0].inv_wnn = 1.0 / (2.0 / kMass);                                     // W_nn = 1/m_a + 1/m_b
  cs[0].inv_wtt = 1.0 / (2.0 / kMass + 2.0 * kRadius * kRadius / kInertia);  // + a²/I of each
  cs[3].a = 1;
  cs[4].a = 1;
  cs[1].rn = 2.0;  // a warm start with a squeeze
  cs[2].rn = 2.0;
  const BlockGrain g0[2] = {g[0], g[1]};
  const std::vector<BlockContact> cs0 = cs;
  const BlockResult r = solve_block(std::span<BlockGrain>(g, 2), cs);
  ASSERT_TRUE(r.taken);
  Vec3 force[2], torque[2];
  for (std::size_t q = 0; q < cs.size(); ++q) {
    const BlockContact& c = cs[q];
    SCOPED_TRACE("contact " + std::to_string(q));
    const int a = c.a;
    const Vec3 vb = c.b >= 0 ? g[c.b].v : c.partner;
    const Vec3 wb = c.b >= 0 ? g[c.b].w : Vec3{};
    const Vec3 u = g[a].v - vb - cross(c.arm * g[a].w + c.arm_b * wb, c.n);
    const double un = dot(u, c.n);
    const Vec3 ut = u - un * c.n;
    EXPECT_GE(c.rn, 0.0);
    EXPECT_LE(norm(c.rt), c.mu * c.rn + kTol);
    if (c.rn > kTol) {
      EXPECT_NEAR(un + c.bias, 0.0, kTol);
    } else {
      EXPECT_GE(un + c.bias, -kTol);
    }
    if (norm(c.rt) < c.mu * c.rn - kTol) {
      EXPECT_LT(norm(ut), kTol);
    } else if (c.rn > kTol) {
      EXPECT_LE(dot(ut, c.rt), kTol);
    }
    const Vec3 dr = impulse(c) - impulse(cs0[q]);
    force[a] += dr;
    torque[a] -= c.arm * cross(c.n, dr);
    if (c.b >= 0) {
      force[c.b] -= dr;
      torque[c.b] -= c.arm_b * cross(c.n, dr);
    }
  }
  for (int q = 0; q < 2; ++q) {
    EXPECT_LT(norm(kMass * (g[q].v - g0[q].v) - force[q]), 1e-12);
    EXPECT_LT(norm(kInertia * (g[q].w - g0[q].w) - torque[q]), 1e-12);
  }
  EXPECT_GT(cs[0].rn, 0.0) << "the two grains press on each other";
}

TEST(CdBlockSolve, RejectsBlocksItDoesNotTake) {
  BlockGrain g = grain({0.0, 0.0, -1.0}, {});
  std::vector<BlockContact> one = {contact({0, 0, 1}, {}, 0.5)};
  EXPECT_FALSE(solve_block(g, one).taken);  // a single contact is the sweep's local solve
  std::vector<BlockContact> many(kMaxBlockContacts + 1, contact({0, 0, 1}, {}, 0.5));
  EXPECT_FALSE(solve_block(g, many).taken);
  EXPECT_EQ(g.v, (Vec3{0.0, 0.0, -1.0}));
}

}  // namespace
}  // namespace granflow::test
