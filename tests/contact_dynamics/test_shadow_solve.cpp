// The shadow solve (solver/contact_dynamics/cd_settings.hpp, ShadowSolve; cd_step.hpp):
// - it leaves the run as it is: a run with a shadow moves every grain bit for bit as the
//   same run without one;
// - it solves the step's own problem: at every step its sweeps and norm are those of the
//   same step (world and solver state copied just before) taken with the shadow's settings
//   as the step's own;
// - with the run's own settings it takes the run's sweeps.
// Each on a heap whose top layer is a LoadedBody (its contacts are the serial group, whose
// impulses live in the contact set, not in the lanes), with the default random colour
// order (the group sequence is drawn from the step's seed), and the first on 2 threads.
#include <gtest/gtest.h>

#include <algorithm>

#include "../support/same_motion.hpp"
#include "cd_scenes.hpp"

namespace granflow::test {
namespace {

ContactDynamicsSettings heap_settings() {
  ContactDynamicsSettings s;
  s.order = CdOrder::RandomColours;
  s.relaxation = 1.8;
  s.max_iterations = 2000;
  return s;
}

// periodic_heap (14 columns, `layers` layers) with its top layer of 56 grains glued into one
// LoadedBody of mass 10, free along z under its weight, falling on the rest.
World loaded_heap(std::uint64_t seed, int layers = 6) {
  constexpr int kColumns = 14;
  World w = periodic_heap(seed, kColumns, layers);
  LoadedBody b;
  b.mass = 10.0;
  b.axis = {0, 0, 1};
  b.applied_force = -b.mass;  // weight, g = 1
  w.bodies.push_back(b);
  for (std::uint32_t id = 4 * kColumns * static_cast<std::uint32_t>(layers - 1);
       id < 4 * kColumns * static_cast<std::uint32_t>(layers); ++id)
    make_member(w, id, 0);
  return w;
}

constexpr int kSteps = 25;

TEST(CdShadowSolve, LeavesTheRunAsItIs) {
  World plain = loaded_heap(13, 10);  // enough contacts (>= 1 024) for the sweeps to take 2 threads
  World shadowed = plain;
  ContactDynamicsState st_plain, st_shadowed;
  cd_prepare(plain, st_plain);
  cd_prepare(shadowed, st_shadowed);
  ContactDynamicsSettings s = heap_settings();
  s.threads = 2;
  ContactDynamicsSettings with_shadow = s;
  with_shadow.shadow = shadow_like(s);
  with_shadow.shadow.enabled = true;
  with_shadow.shadow.relaxation = 1.0;
  with_shadow.shadow.focus_fraction = 0.1;
  std::uint64_t differ = 0;
  std::size_t serial = 0;
  for (int k = 0; k < 15; ++k) {  // 15 steps: the bigger heap
    const CdStepReport a = cd_step(plain, st_plain, s);
    const CdStepReport b = cd_step(shadowed, st_shadowed, with_shadow);
    ASSERT_EQ(a.iterations, b.iterations) << "step " << k;
    ASSERT_GE(a.contacts, 1024u) << "below it the sweeps run on one thread (nlgs.cpp)";
    serial = std::max(serial, a.serial);
    EXPECT_EQ(a.shadow_iterations, 0) << "no shadow, no shadow sweeps";
    differ += b.shadow_iterations != b.iterations ? 1 : 0;
  }
  expect_same_motion(plain, shadowed);
  EXPECT_EQ(plain.bodies[0].velocity, shadowed.bodies[0].velocity);
  EXPECT_EQ(st_plain.counters.total_iterations, st_shadowed.counters.total_iterations);
  EXPECT_GT(serial, 0u) << "the body's contacts were solved (the serial group)";
  EXPECT_GT(differ, 0u) << "other settings took other sweep counts somewhere";
}

TEST(CdShadowSolve, SolvesTheStepsOwnProblem) {
  World w = loaded_heap(17);
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s = heap_settings();
  s.shadow = shadow_like(s);
  s.shadow.enabled = true;
  s.shadow.relaxation = 1.3;
  s.shadow.check_every = 3;
  ContactDynamicsSettings as_own = heap_settings();  // the shadow's settings written out
  as_own.relaxation = 1.3;
  as_own.check_every = 3;
  for (int k = 0; k < kSteps; ++k) {
    World w_copy = w;
    ContactDynamicsState st_copy = st;
    const CdStepReport r = cd_step(w, st, s);
    const CdStepReport own = cd_step(w_copy, st_copy, as_own);
    ASSERT_GT(r.contacts, 0u);
    EXPECT_EQ(r.shadow_iterations, own.iterations) << "step " << k;
    EXPECT_EQ(r.shadow_error, own.error) << "step " << k;
    EXPECT_EQ(r.shadow_converged, own.converged) << "step " << k;
  }
}

TEST(CdShadowSolve, WithTheRunsSettingsTakesTheRunsSweeps) {
  World w = loaded_heap(19);
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s = heap_settings();
  s.focus_fraction = 0.08;
  s.shadow = shadow_like(s);
  s.shadow.enabled = true;
  for (int k = 0; k < kSteps; ++k) {
    const CdStepReport r = cd_step(w, st, s);
    EXPECT_EQ(r.shadow_iterations, r.iterations) << "step " << k;
    EXPECT_EQ(r.shadow_error, r.error) << "step " << k;
  }
}

}  // namespace
}  // namespace granflow::test
