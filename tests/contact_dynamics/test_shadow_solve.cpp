// The shadow solve (solver/contact_dynamics/cd_settings.hpp, ShadowSolve; cd_step.hpp):
// - it leaves the run as it is: a run with a shadow moves every grain bit for bit as the
//   same run without one;
// - it solves the step's own problem: at every step its sweeps and norm are those of the
//   same step (world and solver state copied just before) taken with the shadow's settings
//   as the step's own;
// - with the run's own settings it takes the run's sweeps.
#include <gtest/gtest.h>

#include "../support/same_motion.hpp"
#include "cd_scenes.hpp"

namespace granflow::test {
namespace {

ContactDynamicsSettings heap_settings() {
  ContactDynamicsSettings s;
  s.order = CdOrder::Slabs;
  s.relaxation = 1.8;
  s.max_iterations = 2000;
  return s;
}

constexpr int kSteps = 25;

TEST(CdShadowSolve, LeavesTheRunAsItIs) {
  World plain = periodic_heap(13, 10, 6);
  World shadowed = plain;
  ContactDynamicsState st_plain, st_shadowed;
  cd_prepare(plain, st_plain);
  cd_prepare(shadowed, st_shadowed);
  const ContactDynamicsSettings s = heap_settings();
  ContactDynamicsSettings with_shadow = s;
  with_shadow.shadow = shadow_like(s);
  with_shadow.shadow.enabled = true;
  with_shadow.shadow.relaxation = 1.0;
  with_shadow.shadow.focus_fraction = 0.1;
  std::uint64_t differ = 0;
  for (int k = 0; k < kSteps; ++k) {
    const CdStepReport a = cd_step(plain, st_plain, s);
    const CdStepReport b = cd_step(shadowed, st_shadowed, with_shadow);
    ASSERT_EQ(a.iterations, b.iterations) << "step " << k;
    EXPECT_EQ(a.shadow_iterations, 0) << "no shadow, no shadow sweeps";
    differ += b.shadow_iterations != b.iterations ? 1 : 0;
  }
  expect_same_motion(plain, shadowed);
  EXPECT_EQ(st_plain.counters.total_iterations, st_shadowed.counters.total_iterations);
  EXPECT_GT(differ, 0u) << "other settings took other sweep counts somewhere";
}

TEST(CdShadowSolve, SolvesTheStepsOwnProblem) {
  World w = periodic_heap(17, 10, 6);
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s = heap_settings();
  s.shadow = shadow_like(s);
  s.shadow.enabled = true;
  s.shadow.relaxation = 1.3;
  const ContactDynamicsSettings as_own = shadow_settings(s);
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
  World w = periodic_heap(19, 10, 6);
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
