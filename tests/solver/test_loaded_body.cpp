// A loaded body (state/loaded_body.hpp) under the soft-sphere step: velocity Verlet along
// its axis with F = F_applied + F_contact (solver/soft_sphere/loaded_body_motion.hpp).
//
//  - Free fall: with only its weight, velocity Verlet integrates a constant force exactly,
//    V(t) = -g t and Z(t) = -g t^2 / 2 (up to round-off), members moving with it.
//  - Resting on a grain on the floor: static equilibrium gives F_contact = M g on the body
//    and (M + m) g on the floor; the overlaps are M g / k_n and (M + m) g / k_n.
//  - A body hitting a free grain head-on without gravity, e_n = 1: momentum is conserved
//    exactly (the pair force acts on the member and the grain with opposite signs), and the
//    elastic outcome is V' = (M - m)/(M + m) V0, v' = 2 M/(M + m) V0.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/world_builder.hpp"
#include "granflow/solver/soft_sphere/loaded_body_motion.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow {
namespace {

constexpr double kR = 0.5;  // grains of diameter <d>, mass m = 1

LoadedBody make_body(double mass, double gravity_z) {
  LoadedBody b;
  b.name = "top";
  b.mass = mass;
  b.applied_force = mass * gravity_z;
  return b;
}

std::uint32_t add_member(World& w, const Vec3& pos, std::size_t body) {
  const std::uint32_t id = test::add_grain(w, kR, pos, {}, {}, true);
  w.particles.glued.back() = body_flag(body);
  return id;
}

void run_for(World& w, double duration) {
  const auto steps = static_cast<long>(std::llround(duration / w.dt));
  for (long s = 0; s < steps; ++s) step(w, SafetyLimits{});
}

TEST(LoadedBody, FallsFreelyAtG) {
  World w = test::make_world(1e5, 0.3, 0.5);
  w.domain.lx = 10.0;
  w.bodies.push_back(make_body(7.0, -1.0));
  const std::uint32_t a = add_member(w, {2.0, 0.0, 5.0}, 0);
  const std::uint32_t b = add_member(w, {3.5, 0.0, 5.3}, 0);
  w.dt = 1e-3;
  prepare(w);
  const long steps = 1500;
  for (long s = 0; s < steps; ++s) step(w, SafetyLimits{});
  const double t = static_cast<double>(steps) * w.dt;
  const LoadedBody& body = w.bodies[0];
  EXPECT_NEAR(body.velocity, -t, 1e-12);
  EXPECT_NEAR(body.displacement, -0.5 * t * t, 1e-11);
  EXPECT_DOUBLE_EQ(body.contact_force, 0.0);
  const Particles& p = w.particles;
  EXPECT_NEAR(p.pos[test::index_of(p, a)].z, 5.0 - 0.5 * t * t, 1e-11);
  EXPECT_NEAR(p.pos[test::index_of(p, b)].z, 5.3 - 0.5 * t * t, 1e-11);
  EXPECT_DOUBLE_EQ(p.pos[test::index_of(p, b)].x, 3.5);
  EXPECT_DOUBLE_EQ(p.vel[test::index_of(p, a)].z, body.velocity);
}

// The body rests on one free grain on the floor z = 0, either through a member grain or
// through a flat wall named after the body (the plane behind the shear cell's bumpy top).
void expect_rests_on_grain(bool through_plane) {
  const double kn = 1e5, mass = 4.0;
  World w = test::make_world(kn, 0.3, 0.5);
  w.domain.lx = 10.0;
  test::add_wall(w, "base", {0, 0, 1}, 0.0, 0.5);
  const std::uint32_t g = test::add_grain(w, kR, {5.0, 0.0, kR});
  w.bodies.push_back(make_body(mass, -1.0));
  // Start 0.01 <d> above contact: the body lands and the dashpots settle it.
  const double gap = 0.01;
  if (through_plane) {
    test::add_wall(w, "top", {0, 0, -1}, -(2 * kR + gap), 0.0);
  } else {
    add_member(w, {5.0, 0.0, 3 * kR + gap}, 0);
  }
  w.dt = w.contact.normal.collision_time(1.0) / 50.0;
  prepare(w);
  run_for(w, 3.0);
  const double m = w.particles.mass[test::index_of(w.particles, g)];
  const LoadedBody& body = w.bodies[0];
  EXPECT_NEAR(body.contact_force, mass, 1e-6 * mass);
  EXPECT_NEAR(body.velocity, 0.0, 1e-7);
  EXPECT_NEAR(w.wall_force[0].z, -(mass + m), 1e-6 * (mass + m));
  // Z = -(gap + floor overlap + top overlap), the static overlaps F / k_n.
  EXPECT_NEAR(body.displacement, -(gap + (mass + m) / kn + mass / kn), 1e-9);
  if (through_plane) {
    EXPECT_NEAR(w.walls[1].offset, -(2 * kR + gap + body.displacement), 1e-12);
  }
}

TEST(LoadedBody, RestingOnAGrainCarriesItsWeightThroughAMember) { expect_rests_on_grain(false); }
TEST(LoadedBody, RestingOnAGrainCarriesItsWeightThroughItsPlane) { expect_rests_on_grain(true); }

TEST(LoadedBody, ElasticHeadOnCollisionConservesMomentumAndEnergy) {
  World w = test::make_world(1e5, 1.0, 0.5);
  w.gravity = {};
  w.domain.lx = 10.0;
  const double mass = 3.0, v0 = -1.0;
  w.bodies.push_back(make_body(mass, 0.0));
  w.bodies[0].velocity = v0;
  add_member(w, {5.0, 0.0, 2.0}, 0);
  const std::uint32_t g = test::add_grain(w, kR, {5.0, 0.0, 0.5});
  w.dt = w.contact.normal.collision_time(1.0) / 1000.0;
  prepare(w);
  const Particles& p = w.particles;
  const double m = p.mass[test::index_of(p, g)];
  ASSERT_DOUBLE_EQ(m, 1.0);
  const double momentum0 = mass * v0;
  double max_momentum_error = 0.0;
  bool touched = false;
  for (int s = 0; s < 400000 && !(touched && w.stats.contacts == 0); ++s) {
    step(w, SafetyLimits{});
    touched = touched || w.stats.contacts > 0;
    const double momentum = mass * w.bodies[0].velocity + m * p.vel[test::index_of(p, g)].z;
    max_momentum_error = std::max(max_momentum_error, std::abs(momentum - momentum0));
  }
  ASSERT_TRUE(touched);
  EXPECT_LT(max_momentum_error, 1e-13);
  const double v_body = w.bodies[0].velocity, v_grain = p.vel[test::index_of(p, g)].z;
  // Measured at dt = t_c/1000: V' and v' within 1e-7, the energy within 5e-8.
  EXPECT_NEAR(v_body, (mass - m) / (mass + m) * v0, 1e-5);
  EXPECT_NEAR(v_grain, 2.0 * mass / (mass + m) * v0, 1e-5);
  const double energy0 = 0.5 * mass * v0 * v0;
  const double energy = 0.5 * mass * v_body * v_body + 0.5 * m * v_grain * v_grain;
  EXPECT_NEAR(energy, energy0, 1e-5 * energy0);
}

}  // namespace
}  // namespace granflow
