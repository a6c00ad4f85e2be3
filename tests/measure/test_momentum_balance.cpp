// Streamwise momentum balance of a short flowing chute (lx 8, width 5, 300 grains,
// k_n = 1e4, theta = 38 deg, grains released at rest; steady from t ~ 11, see the SFD
// validation run): after a transient of 12 time units, sampled every 0.005 over 4,
// the time-averaged x-forces of the base (glued grains + base plane) and of the sidewalls
// on the mobile grains balance N m g sin(theta) within 3 standard errors (blocking).
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "granflow/measure/force_balance.hpp"
#include "granflow/measure/trigger.hpp"
#include "granflow/run/run_spec.hpp"
#include "granflow/scene/chute.hpp"
#include "granflow/solver/contact_dynamics/cd_step.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow {
namespace {

SimulationSpec small_chute() {
  SimulationSpec spec;
  spec.contact.kn = 1e4;
  spec.chute.n_grains = 300;
  spec.chute.theta_deg = 38.0;
  spec.chute.lx = 8.0;
  spec.chute.width = 5.0;
  spec.chute.initial_speed = 0.0;
  return spec;
}

TEST(MomentumBalance, SidewallsPlusBaseBalanceGravityInAShortFlow) {
  const SimulationSpec spec = small_chute();
  World w = build_chute(spec);
  prepare(w);
  const double transient = 12.0, averaging = 4.0;
  while (w.time < transient) step(w, spec.safety);
  const PeriodicTrigger sample = PeriodicTrigger::from_interval(0.005, w.dt);
  ForceBalance balance;
  while (w.time < transient + averaging) {
    step(w, spec.safety);
    if (sample(w.step)) balance.add(sample_forces(w));
  }
  ASSERT_GT(balance.samples(), 700u);
  const double gravity = balance.mean(2);
  double mobile_mass = 0.0;
  for (std::size_t i = 0; i < w.particles.n_real; ++i) mobile_mass += w.particles.glued[i] ? 0.0 : w.particles.mass[i];
  EXPECT_NEAR(gravity, mobile_mass * std::sin(38.0 * 3.14159265358979323846 / 180.0), 1e-9 * gravity);
  EXPECT_LT(balance.mean(0), -0.2 * gravity);  // both really carry load
  EXPECT_LT(balance.mean(1), -0.2 * gravity);
  EXPECT_LT(std::abs(balance.net()), 3.0 * balance.net_error())
      << "base " << balance.mean(0) << " +- " << balance.error(0) << ", sidewalls " << balance.mean(1) << " +- "
      << balance.error(1) << ", gravity " << gravity;
  RecordProperty("base_x", std::to_string(balance.mean(0)));
  RecordProperty("sidewalls_x", std::to_string(balance.mean(1)));
  RecordProperty("gravity_x", std::to_string(gravity));
  RecordProperty("net", std::to_string(balance.net()));
  RecordProperty("net_err", std::to_string(balance.net_error()));
}

// Contact dynamics: a step changes the mobile grains' momentum by exactly dt times the
// forces sample_forces reports (gravity, the base through its plane and its glued grains,
// the sidewalls), since the impulses are those forces times dt. The glued grains' share
// was missing (their force was never written by the solver): the base's x force of a
// contact-dynamics shear cell came out at -172 against the sidewalls' -5 467.
TEST(MomentumBalance, ContactDynamicsStepMovesMomentumByTheReportedForces) {
  const SimulationSpec spec = small_chute();
  World w = build_chute(spec);
  ContactDynamicsState st;
  ContactDynamicsSettings s;
  cd_prepare(w, st);
  for (int k = 0; k < 3000; ++k) cd_step(w, st, s);  // the grains fall onto the base and flow
  const Particles& p = w.particles;
  const auto mobile_momentum_x = [&] {
    double m = 0.0;
    for (std::size_t i = 0; i < p.n_real; ++i) m += p.glued[i] ? 0.0 : p.mass[i] * p.vel[i].x;
    return m;
  };
  double base = 0.0, scale = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double before = mobile_momentum_x();
    cd_step(w, st, s);
    const ForceSample f = sample_forces(w);
    const double change = (mobile_momentum_x() - before) / s.dt;
    scale = std::max(scale, std::abs(f.gravity_x));
    EXPECT_NEAR(change, f.gravity_x + f.base_x + f.sidewalls_x + f.top_x, 1e-9 * std::abs(f.gravity_x)) << "step " << k;
    base += f.base_x;
  }
  EXPECT_LT(base / 50, -0.2 * scale);  // the base really holds the grains back
}

}  // namespace
}  // namespace granflow
