// SFD detection on synthetic signals sampled every 0.05: a relaxation
// y = 2 + exp(-t / 5) + noise(0.05) is declared steady within tau / 2 = 2.5 of the
// time predicted from the noise-free curve, and a linear drift never is.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "granflow/core/rng.hpp"
#include "granflow/measure/steady_state.hpp"

namespace granflow {
namespace {

constexpr double dt = 0.05, tau = 5.0, noise = 0.05;
const SteadyStateSpec spec{10.0, 0.02, 3.0, 0.0};

double relaxing(double t) { return 2.0 + std::exp(-t / tau); }

// The first window end at which the noise-free curve passes the tolerance tests (3, 4):
// the detector cannot fire earlier, except by a noise fluctuation of the drift estimate.
double predicted_time() {
  for (double t = spec.window;; t += dt) {
    std::vector<double> ts, ys;
    for (double s = t - spec.window; s <= t + 1e-9; s += dt) {
      ts.push_back(s);
      ys.push_back(relaxing(s));
    }
    const DriftTest d = drift_test(ts, ys, SteadyStateSpec{spec.window, spec.tolerance, 1e300, 0.0});
    if (d.steady) return t;
  }
}

TEST(SteadyState, RelaxingSignalIsSteadyNearThePredictedTime) {
  const double expected = predicted_time();
  RecordProperty("predicted_sfd_time", std::to_string(expected));
  std::vector<double> found;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Rng rng(seed);
    SteadyStateDetector d({"signal", "second"}, spec);
    for (double t = 0.0; t < 200.0 && !d.steady(); t += dt) {
      const double values[2] = {relaxing(t) + noise * rng.normal(), 1.0 + noise * rng.normal()};
      d.add(t, values);
    }
    ASSERT_TRUE(d.steady());
    found.push_back(d.steady_time());
    EXPECT_NEAR(d.steady_time(), expected, 0.5 * tau) << "seed " << seed << ", predicted " << expected;
    RecordProperty("sfd_time_seed_" + std::to_string(seed), std::to_string(d.steady_time()));
  }
}

TEST(SteadyState, LinearDriftNeverFires) {
  Rng rng(3);
  // drift 0.01 per unit time: 0.1 over the window, 5 % of the level, significant at 8 sigma
  SteadyStateDetector d({"signal"}, SteadyStateSpec{10.0, 0.05, 3.0, 0.0});
  for (double t = 0.0; t < 500.0; t += dt) {
    const double v = 2.0 + 0.01 * t + noise * rng.normal();
    EXPECT_FALSE(d.add(t, std::span<const double>(&v, 1))) << "fired at t = " << t;
  }
  EXPECT_FALSE(d.steady());
}

TEST(SteadyState, HumpInsideTheWindowIsNotSteady) {
  std::vector<double> t, y;
  for (int j = 0; j <= 200; ++j) {
    t.push_back(j * dt);
    y.push_back(2.0 + std::sin(3.14159265358979 * j / 200.0));  // rises and falls: slope 0
  }
  const DriftTest d = drift_test(t, y, spec);
  EXPECT_NEAR(d.slope, 0.0, 1e-3);
  EXPECT_FALSE(d.steady);
}

TEST(SteadyState, SaveLoadContinuesIdentically) {
  Rng rng(8);
  SteadyStateDetector a({"s"}, spec), b({"s"}, spec);
  double t = 0.0;
  for (; t < 12.0; t += dt) {
    const double v = relaxing(t) + noise * rng.normal();
    a.add(t, std::span<const double>(&v, 1));
  }
  ByteSink out;
  a.save(out);
  ByteSource in(out.bytes(), "test");
  b.load(in);
  for (; !a.steady(); t += dt) {
    const double v = relaxing(t) + noise * rng.normal();
    EXPECT_EQ(a.add(t, std::span<const double>(&v, 1)), b.add(t, std::span<const double>(&v, 1)));
  }
  EXPECT_EQ(a.steady_time(), b.steady_time());
}

// The test runs at every sample, so under noisy signals it passes at the first window whose
// estimates happen to. A drift of 3x the tolerance per window (15 % per 10 time units)
// under AR(1) noise of 8 % (phi = 0.85 per sample, the level of a contact-dynamics shear
// cell's kinetic energy) passes at change_sigmas = 0 in every seed, well before 200 time
// units (at t = 14-68 in seeds 1-6, 1.4-6.8 windows); judged by the change's upper bound
// (change_sigmas = 2) it never does, to t = 400.
double first_pass(double change_sigmas, double drift_per_window, double window, std::uint64_t seed, double until) {
  Rng rng(seed);
  SteadyStateDetector d({"signal"}, SteadyStateSpec{window, 0.05, 3.0, change_sigmas});
  double e = 0.0;
  const double phi = 0.85, sd = 0.08 * std::sqrt(1.0 - phi * phi);
  for (double t = 0.0; t < until; t += dt) {
    e = phi * e + sd * rng.normal();
    const double v = 100.0 * std::exp(drift_per_window * t / window) * (1.0 + e);  // the same relative drift throughout
    if (d.add(t, std::span<const double>(&v, 1))) return t;
  }
  return NAN;
}

TEST(SteadyState, ADriftUnderCorrelatedNoisePassesAtFirstChanceUnlessItsBoundMustFit) {
  int passed = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const double t = first_pass(0.0, 0.15, 10.0, seed, 200.0);
    RecordProperty("first_chance_pass_seed_" + std::to_string(seed), std::to_string(t));
    passed += std::isfinite(t);
    EXPECT_TRUE(std::isnan(first_pass(2.0, 0.15, 10.0, seed, 400.0))) << "seed " << seed;
  }
  EXPECT_EQ(passed, 6);
  // A steady signal under the same noise still passes with the bound, given a window long
  // enough for 2 SE of the change to fit inside the tolerance.
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    EXPECT_TRUE(std::isfinite(first_pass(2.0, 0.0, 100.0, seed, 1000.0))) << "seed " << seed;
}

}  // namespace
}  // namespace granflow
