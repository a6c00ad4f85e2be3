// Binary collisions against the closed-form solution of the linear spring–dashpot
// (contact/spring_dashpot.hpp): a head-on collision is the damped oscillator
//
//   m_eff delta'' + gamma_n delta' + k_n delta = 0,   m_eff = m_1 m_2 / (m_1 + m_2),
//
// which (the force is not clipped at zero) lasts exactly t_c = pi / sqrt(omega_0^2 - beta^2)
// and leaves with relative normal velocity -e_n times the incoming one. A flat wall is the
// same oscillator with m_eff = m. Contact forces are pairwise opposite and, for a closed pair,
// torque-free, so linear and angular momentum are invariants of the collision.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>

#include "../support/world_builder.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow {
namespace {

constexpr double kKn = 1.0e5;
// dt = t_c / kStepsPerContact. The dashpot force jumps from 0 to -gamma_n v_n when the
// contact opens between two steps (and it sees half-step velocities), so the measured e_n
// is first order in dt / t_c: at e_n = 0.3 it is off by 6e-3 at 100 steps per contact,
// 2e-3 at 300 and 6e-4 at 1000 (measured), hence 1000 for the 1e-3 tolerance.
constexpr int kStepsPerContact = 1000;
constexpr double kApproachSpeed = 1.0;  // relative normal speed before impact, sqrt(g<d>)

struct HeadOn {
  double restitution = 0;     // -(u_after / u_before), u = relative normal velocity
  double duration = 0;        // steps with overlap x dt
  double collision_time = 0;  // SpringDashpot::collision_time(m_eff)
  double dt = 0;
  double momentum_error = 0;  // |P_after - P_before| / sum m |v|
};

// Two grains on the x axis approaching at kApproachSpeed, well inside a long period.
HeadOn head_on(double en, double r1, double r2, int steps_per_contact = kStepsPerContact) {
  World w = test::make_world(kKn, en, 0.5);
  w.gravity = {};
  w.domain.lx = 1000.0;
  const double xc = 500.0;
  const double gap = 0.01;
  const double u0 = kApproachSpeed;
  const std::uint32_t a = test::add_grain(w, r1, {xc - r1 - 0.5 * gap, 0, 0}, {0.5 * u0, 0, 0});
  const std::uint32_t b = test::add_grain(w, r2, {xc + r2 + 0.5 * gap, 0, 0}, {-0.5 * u0, 0, 0});
  const Particles& p = w.particles;
  const double m1 = p.mass[a];
  const double m2 = p.mass[b];
  HeadOn out;
  out.collision_time = w.contact.normal.collision_time(m1 * m2 / (m1 + m2));
  out.dt = out.collision_time / steps_per_contact;
  w.dt = out.dt;
  prepare(w);

  auto rel_velocity = [&] { return p.vel[test::index_of(p, b)].x - p.vel[test::index_of(p, a)].x; };
  auto momentum = [&] { return m1 * p.vel[test::index_of(p, a)].x + m2 * p.vel[test::index_of(p, b)].x; };
  const double u_before = rel_velocity();
  const double p_before = momentum();
  const double p_scale = (m1 + m2) * 0.5 * u0;  // sum m |v|

  bool touched = false;
  int steps_in_contact = 0;
  const int max_steps = static_cast<int>(gap / u0 / out.dt) + 3 * steps_per_contact;
  for (int s = 0; s < max_steps; ++s) {
    step(w, SafetyLimits{});
    const double dist = p.pos[test::index_of(p, b)].x - p.pos[test::index_of(p, a)].x;
    const bool overlapping = dist < r1 + r2;
    if (overlapping) {
      touched = true;
      ++steps_in_contact;
    } else if (touched) {
      break;
    }
  }
  EXPECT_TRUE(touched);
  out.restitution = -rel_velocity() / u_before;
  out.duration = steps_in_contact * out.dt;
  out.momentum_error = std::abs(momentum() - p_before) / p_scale;
  return out;
}

struct Case {
  double en;
  double r1;
  double r2;
};

void PrintTo(const Case& c, std::ostream* os) { *os << "e_n " << c.en << ", r " << c.r1 << " and " << c.r2; }

class HeadOnCollision : public ::testing::TestWithParam<Case> {};

TEST_P(HeadOnCollision, RestitutionDurationAndMomentumMatchTheDampedOscillator) {
  const Case c = GetParam();
  const HeadOn h = head_on(c.en, c.r1, c.r2);
  std::cout << std::setprecision(8) << "e_n " << c.en << " r " << c.r1 << "/" << c.r2 << ": e measured "
            << h.restitution << ", contact " << h.duration << " vs t_c " << h.collision_time << " (dt " << h.dt
            << "), |dP|/sum m|v| " << h.momentum_error << "\n";
  // e = exp(-beta t_c) by construction of gamma_n from e_n.
  EXPECT_NEAR(h.restitution, c.en, 1e-3);
  // delta(t) = (u / omega_d) e^{-beta t} sin(omega_d t) is positive for 0 < t < t_c.
  EXPECT_NEAR(h.duration, h.collision_time, 2.0 * h.dt);
  // Pair forces are equal and opposite: the total momentum changes only by round-off.
  EXPECT_LT(h.momentum_error, 1e-13);
}

INSTANTIATE_TEST_SUITE_P(EqualAndUnequalSizes, HeadOnCollision,
                         ::testing::Values(Case{0.3, 0.5, 0.5}, Case{0.5, 0.5, 0.5}, Case{0.88, 0.5, 0.5},
                                           Case{1.0, 0.5, 0.5}, Case{0.3, 0.4, 0.6}, Case{0.5, 0.4, 0.6},
                                           Case{0.88, 0.4, 0.6}, Case{1.0, 0.4, 0.6}));

// The run's own time steps: dt = t_c / 50 (run.dt_divisor's default), t_c / 25 (the quick
// reproduce chutes, examples/paper/quick_chute.toml) and t_c / 20 (the quick shear cells,
// quick_shear_cell.toml). The first-order error in dt / t_c of the comment above shifts e_n
// by (measured, equal grains) at 50, 25 and 20 steps per contact:
//   e_n = 0.88: -5.6e-4, -9.2e-4 and -1.4e-3;   e_n = 0.1: -4.2e-3, -2.6e-2 and -3.2e-2.
// So the quick chutes keep e_n = 0.88 to 0.1 %, and the shear cell's "small" e_n = 0.1
// becomes 0.074 at t_c / 25 and 0.068 at t_c / 20 (all stand in for the paper's e = 0).
// The bounds hold those numbers with a margin of 1.5 or more, so a change of the integrator
// that makes coarse steps worse fails here.
TEST(HeadOnCollision, CoarseRunTimeStepsKeepTheRestitutionNearItsValue) {
  struct Bound {
    int steps;
    double elastic;  // bound on |e - e_n| at e_n = 0.88
    double damped;   // the same at e_n = 0.1
  };
  for (const Bound b : {Bound{50, 1.5e-3, 6.5e-3}, Bound{25, 1.5e-3, 4.0e-2}, Bound{20, 2.1e-3, 4.8e-2}}) {
    for (const double en : {0.88, 0.1}) {
      const HeadOn h = head_on(en, 0.5, 0.5, b.steps);
      std::cout << std::setprecision(6) << "e_n " << en << " at t_c/" << b.steps << ": e measured " << h.restitution
                << " (" << h.restitution - en << ")\n";
      EXPECT_NEAR(h.restitution, en, en > 0.5 ? b.elastic : b.damped) << "t_c/" << b.steps;
      EXPECT_LT(h.restitution, en) << "the discrete dashpot dissipates more than the continuous one";
    }
  }
}

// Near critical damping (e_n -> 0) t_c grows like |ln e_n| and so does dt = t_c / N: the
// config allows e_n down to exp(-N/2), where the dashpot takes the whole approach speed in
// one step. There the collision is still resolved (nearly no rebound), as a review measured
// at N = 50 and e_n = 1e-10; beyond it (1e-20 at N = 50: the floor is 1.4e-11) the grains
// rebounded at 1.5 times their approach speed. The bound's tests: tests/io/test_config.cpp.
TEST(HeadOnCollision, NearCriticalDampingAtTheConfigsFloorIsResolved) {
  for (const int n : {50, 20}) {
    const double floor = std::exp(-0.5 * n);
    const HeadOn h = head_on(1.01 * floor, 0.5, 0.5, n);
    std::cout << "e_n " << 1.01 * floor << " at t_c/" << n << ": e measured " << h.restitution << "\n";
    EXPECT_LT(std::abs(h.restitution), 0.01) << "t_c/" << n;
  }
  EXPECT_GT(std::abs(head_on(1e-20, 0.5, 0.5, 50).restitution), 0.5) << "below the floor the step fails";
}

// A grain moving at kApproachSpeed (no gravity) onto an immobile flat wall: the oscillator
// has m_eff = m, so the same e_n and t_c = collision_time(m).
TEST(WallCollision, RestitutionAndDurationUseTheGrainMass) {
  for (const double en : {0.3, 0.5, 0.88, 1.0}) {
    World w = test::make_world(kKn, en, 0.5);
    w.gravity = {};
    w.domain.lx = 50.0;
    const double r = 0.6;
    const double gap = 0.01;
    test::add_grain(w, r, {25.0, 0, r + gap}, {0, 0, -kApproachSpeed});
    test::add_wall(w, "base", {0, 0, 1}, 0.0, 0.5);
    const Particles& p = w.particles;
    const double t_c = w.contact.normal.collision_time(p.mass[0]);
    w.dt = t_c / kStepsPerContact;
    prepare(w);
    bool touched = false;
    int steps_in_contact = 0;
    const int max_steps = static_cast<int>(gap / kApproachSpeed / w.dt) + 3 * kStepsPerContact;
    for (int s = 0; s < max_steps; ++s) {
      step(w, SafetyLimits{});
      if (p.pos[0].z < r) {
        touched = true;
        ++steps_in_contact;
      } else if (touched) {
        break;
      }
    }
    ASSERT_TRUE(touched);
    const double e = p.vel[0].z / kApproachSpeed;
    std::cout << std::setprecision(8) << "wall e_n " << en << ": e measured " << e << ", contact "
              << steps_in_contact * w.dt << " vs t_c " << t_c << " (dt " << w.dt << ")\n";
    EXPECT_NEAR(e, en, 1e-3) << "e_n = " << en;
    EXPECT_NEAR(steps_in_contact * w.dt, t_c, 2.0 * w.dt) << "e_n = " << en;
    // A head-on wall impact has no tangential velocity: it must stay exactly normal.
    EXPECT_EQ(p.vel[0].x, 0.0);
    EXPECT_EQ(p.vel[0].y, 0.0);
  }
}

// Angular momentum of the pair about its centre of mass,
//   L = sum_i m_i (x_i - X) x (v_i - V) + I_i omega_i.
Vec3 angular_momentum(const Particles& p) {
  double m = 0;
  Vec3 mx;
  Vec3 mv;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    m += p.mass[i];
    mx += p.mass[i] * p.pos[i];
    mv += p.mass[i] * p.vel[i];
  }
  const Vec3 com = mx * (1.0 / m);
  const Vec3 vcom = mv * (1.0 / m);
  Vec3 l;
  for (std::size_t i = 0; i < p.n_real; ++i)
    l += p.mass[i] * cross(p.pos[i] - com, p.vel[i] - vcom) + test::moment_of_inertia(p, i) * p.omega[i];
  return l;
}

// An oblique, frictional, spinning collision of unequal grains. Friction exchanges orbital
// and spin angular momentum, but an isolated pair has no external torque, so L about the
// centre of mass must be invariant. The velocity-Verlet kicks change L by dt times the net
// torque of each force evaluation, T = (x_a - x_b) x F_a + tau_a + tau_b (F_b = -F_a), so a
// residual beyond round-off is a torque the contact law itself creates: e.g. lever arms
// that do not add up to |x_a - x_b| (the full radii r_a + r_b = |x_a - x_b| + delta give the
// couple -delta n x F_t). The sum of dt T is accumulated and printed to show that.
TEST(ObliqueCollision, AngularMomentumAboutCentreOfMassIsConserved) {
  World w = test::make_world(kKn, 0.88, 0.5);
  w.gravity = {};
  w.domain.lx = 1000.0;
  const double r1 = 0.4;
  const double r2 = 0.6;
  // Relative velocity along x, centres offset by 0.5 across it: an impact at ~30 degrees.
  const std::uint32_t a = test::add_grain(w, r1, {499.0, 0.0, 0.0}, {0.7, 0.1, -0.05}, {0.5, -1.0, 2.0});
  const std::uint32_t b = test::add_grain(w, r2, {500.0, 0.4, 0.3}, {-0.3, 0.1, -0.05}, {1.0, 0.3, -0.7});
  const Particles& p = w.particles;
  const double m1 = p.mass[a];
  const double m2 = p.mass[b];
  // dt = t_c / 200: angular momentum is an exact invariant of the kicks, any dt would do.
  w.dt = w.contact.normal.collision_time(m1 * m2 / (m1 + m2)) / 200.0;
  prepare(w);

  const Vec3 l0 = angular_momentum(p);
  Vec3 couple;  // sum over force evaluations of dt T
  bool touched = false;
  bool slid = false;
  for (int s = 0; s < 20000; ++s) {
    step(w, SafetyLimits{});
    const std::size_t ia = test::index_of(p, a);
    const std::size_t ib = test::index_of(p, b);
    const double dist = norm(p.pos[ia] - p.pos[ib]);
    const double delta = r1 + r2 - dist;
    if (delta > 0.0) {
      touched = true;
      couple += w.dt * (cross(p.pos[ia] - p.pos[ib], p.force[ia]) + p.torque[ia] + p.torque[ib]);
      const Vec3 n = (p.pos[ia] - p.pos[ib]) * (1.0 / dist);
      const double fn = dot(p.force[ia], n);
      if (norm(p.force[ia] - fn * n) > 0.999 * w.contact.mu_pp * std::abs(fn)) slid = true;
    } else if (touched) {
      break;
    }
  }
  ASSERT_TRUE(touched);
  EXPECT_TRUE(slid) << "the collision should reach the Coulomb limit to exercise friction";
  const Vec3 l1 = angular_momentum(p);
  const double rel = norm(l1 - l0) / norm(l0);
  const Vec3 dl = l1 - l0;
  std::cout << std::setprecision(4) << "oblique: |L1 - L0| / |L0| = " << rel
            << ", |sum dt T| / |L0| = " << norm(couple) / norm(l0) << "\n";
  EXPECT_LT(rel, 1e-10) << "|L0| = " << norm(l0) << ", L1 - L0 = (" << dl.x << ", " << dl.y << ", " << dl.z
                        << "); sum of dt x net contact torque: (" << couple.x << ", " << couple.y << ", "
                        << couple.z << ")";
  // The spins really changed: friction acted, so the check above is not trivial.
  EXPECT_GT(norm(p.omega[test::index_of(p, a)] - Vec3{0.5, -1.0, 2.0}), 1e-2);
}

}  // namespace
}  // namespace granflow
