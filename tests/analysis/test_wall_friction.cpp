// mu_dagger and Psi on a synthetic S-shaped friction curve
//   mu_tau,x(s) = mu_d + (mu_pw - mu_d) s^2 / (1 + s^2),  s = v_x,w / sqrt(T_xx,w).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "granflow/analysis/psi_rise.hpp"
#include "granflow/analysis/wall_friction.hpp"
#include "../support/psi_test_curve.hpp"
#include "synthetic.hpp"

namespace granflow {
namespace {

constexpr double kMuD = 0.17, kMuPw = 0.5;

using test::psi_test_curve;

struct Curve {
  std::vector<double> slip;
  test::Noisy mu;
};

Curve curve(unsigned seed) {
  Curve c;
  c.slip = test::psi_test_slips();
  c.mu = test::noisy(c.slip, [](double s) { return kMuD + (kMuPw - kMuD) * psi_test_curve(s); }, 0.0, 0.005, seed);
  return c;
}

TEST(WallFriction, MuDaggerIsThePlateauAtLowSlip) {
  const Curve c = curve(1);
  const MuDagger d = estimate_mu_dagger(c.slip, c.mu.y, c.mu.sigma);
  EXPECT_TRUE(d.threshold_reached);
  EXPECT_EQ(d.bins, 25u);  // slips 1e-3 .. 0.1 exclusive: the first half of the decades
  EXPECT_LT(d.slip_used_max, 0.1);
  EXPECT_NEAR(d.value, kMuD, 3.0 * d.err);
  EXPECT_NEAR(d.err, 0.005 / 5.0, 2e-4);  // 1/sqrt(25) of a bin's error (chi2/dof ~ 1)
}

TEST(WallFriction, FallsBackToTheLowestSlipBins) {
  const std::vector<double> slip{0.5, 2.0, 0.3, 5.0}, mu{0.2, 0.4, 0.18, 0.5}, err{0.01, 0.01, 0.01, 0.01};
  const MuDagger d = estimate_mu_dagger(slip, mu, err, {0.1, 2});
  EXPECT_FALSE(d.threshold_reached);
  EXPECT_EQ(d.bins, 2u);
  EXPECT_NEAR(d.value, 0.19, 1e-12);
  EXPECT_NEAR(d.slip_used_max, 0.5, 1e-12);
}

TEST(WallFriction, PsiFollowsTheMasterCurveWithUnitPulls) {
  std::vector<double> pulls;
  for (unsigned seed = 1; seed <= 200; ++seed) {
    const Curve c = curve(seed);
    const MuDagger d = estimate_mu_dagger(c.slip, c.mu.y, c.mu.sigma);
    const PsiProfile psi = rescaled_friction(c.mu.y, c.mu.sigma, kMuPw, d);
    for (std::size_t i = 30; i < c.slip.size(); i += 5) pulls.push_back((psi.psi[i] - psi_test_curve(c.slip[i])) / psi.psi_err[i]);
  }
  const auto [m, s] = test::mean_std(pulls);
  EXPECT_NEAR(m, 0.0, 0.1);
  EXPECT_NEAR(s, 1.0, 0.2);
}

// mu_dagger from no usable bin (every error bar zero) is undetermined, not 0 +- 0, and Psi
// is NaN in every bin then, as it is with frictionless walls (D = mu_pw - mu_dagger = 0).
TEST(WallFriction, UndeterminedMuDaggerOrZeroDLeaveNoPsi) {
  const std::vector<double> slip{0.01, 0.02, 0.05, 0.5}, mu{0.2, 0.21, 0.2, 0.4}, none(4, 0.0), err(4, 0.01);
  const MuDagger lost = estimate_mu_dagger(slip, mu, none);
  EXPECT_EQ(lost.bins, 0u);
  EXPECT_FALSE(psi_determined(0.5, lost));
  const PsiProfile p = rescaled_friction(mu, none, 0.5, lost);
  ASSERT_EQ(p.psi.size(), 4u);
  for (double v : p.psi) EXPECT_TRUE(std::isnan(v));
  const std::vector<double> zero(4, 0.0);
  const MuDagger flat = estimate_mu_dagger(slip, zero, err);  // frictionless walls: mu_tau_x = 0
  ASSERT_EQ(flat.bins, 3u);
  EXPECT_FALSE(psi_determined(0.0, flat));
  for (double v : rescaled_friction(zero, err, 0.0, flat).psi_err) EXPECT_TRUE(std::isnan(v));
  EXPECT_TRUE(psi_determined(0.5, flat));
  // D within 3 sigma of 0: the ratio would be noise over noise.
  MuDagger near{flat};
  near.value = 0.47;
  near.err = 0.011;
  EXPECT_FALSE(psi_determined(0.5, near));
  near.err = 0.009;
  EXPECT_TRUE(psi_determined(0.5, near));
}

// The test curve (psi_test_curve.hpp) is steepest at s = 1: the steepest half decade (slips 0.56-1.8, a chord of slope 1.08) takes
// Psi from 0.2 to 0.8 in 0.55 decades, with both plateaus in the data (slips 1e-3 .. 10).
// The curve is symmetric in log10 s about s = 1, where it is 0.5: the chord crosses 0.5
// there. Slips three times larger move that to log10 3.
TEST(PsiRise, TheTestCurvesSteepestHalfDecade) {
  for (unsigned seed = 1; seed <= 50; ++seed) {
    const Curve c = curve(seed);
    const MuDagger d = estimate_mu_dagger(c.slip, c.mu.y, c.mu.sigma);
    const PsiProfile psi = rescaled_friction(c.mu.y, c.mu.sigma, kMuPw, d);
    const std::vector<double> slip_err(c.slip.size(), 0.0);
    const PsiRise r = steepest_psi_rise(c.slip, slip_err, psi.psi, psi.psi_err);
    ASSERT_TRUE(r.ok());
    EXPECT_NEAR(r.line.slope, 1.08, 0.12);
    EXPECT_NEAR(r.decades, 0.55, 0.07);
    EXPECT_GT(r.s_from, 0.25);
    EXPECT_LT(r.s_to, 4.0);
    EXPECT_GE(r.below, 15u);  // Psi + 2 sigma < 0.2 up to s ~ 0.4
    EXPECT_GE(r.above, 5u);  // past 0.8 beyond 2 sigma from the window on
    EXPECT_NEAR(r.log10_slip_half, 0.0, std::max(0.05, 3 * r.log10_slip_half_err));
    EXPECT_LT(r.log10_slip_half_err, 0.05);
    std::vector<double> tripled(c.slip);
    for (double& s : tripled) s *= 3.0;
    const PsiRise moved = steepest_psi_rise(tripled, slip_err, psi.psi, psi.psi_err);
    EXPECT_NEAR(moved.log10_slip_half - r.log10_slip_half, std::log10(3.0), 1e-9);
  }
}

// A rise spread evenly over four decades (Psi = (log10 s + 2) / 4 from s = 0.01 to 100) has
// no steep part: 0.25 per decade, 2.4 decades from 0.2 to 0.8. Bins whose slip is not known
// to be positive (0.02 +- 0.02, like the low-slip bins of a real wall) are left out, so a wrong
// Psi on them does not make a step.
TEST(PsiRise, AnEvenRiseAndUndeterminedSlips) {
  std::vector<double> slip, slip_err, psi, psi_err;
  for (int i = 0; i <= 40; ++i) {
    const double x = -2.0 + 4.0 * i / 40.0;
    slip.push_back(std::pow(10.0, x));
    slip_err.push_back(0.01 * slip.back());
    psi.push_back((x + 2.0) / 4.0);
    psi_err.push_back(0.01);
  }
  const PsiRise even = steepest_psi_rise(slip, slip_err, psi, psi_err);
  ASSERT_TRUE(even.ok());
  EXPECT_NEAR(even.line.slope, 0.25, 1e-9);
  EXPECT_NEAR(even.decades, 2.4, 1e-6);
  EXPECT_NEAR(even.log10_slip_half, 0.0, 1e-9);  // Psi = 0.5 at s = 1
  for (int k = 0; k < 10; ++k) {  // among the even rise's bins at Psi ~ 0.1, one Psi of 0.9
    slip.push_back(0.02 + 0.002 * k);
    slip_err.push_back(0.02);
    psi.push_back(0.9);
    psi_err.push_back(0.01);
  }
  const PsiRise with_noise = steepest_psi_rise(slip, slip_err, psi, psi_err);
  EXPECT_NEAR(with_noise.line.slope, 0.25, 1e-9);
  // a steep rise on undetermined slips alone is no rise
  std::vector<double> s2, s2_err, p2, p2_err;
  for (int k = 0; k < 10; ++k) {
    s2.push_back(0.02 + 0.002 * k);
    s2_err.push_back(0.02);
    p2.push_back(0.1 + 0.08 * k);
    p2_err.push_back(0.01);
  }
  EXPECT_FALSE(steepest_psi_rise(s2, s2_err, p2, p2_err).ok());
}

// The plateaus are counted on their own sides of the steepest window: a bin at 0.9 among
// the low slips is not the upper plateau, nor a bin at 0.05 among the high slips the lower.
TEST(PsiRise, EachPlateauOnItsOwnSide) {
  std::vector<double> slip = test::psi_test_slips(), slip_err, psi, psi_err;
  for (const double s : slip) {
    slip_err.push_back(0.01 * s);
    psi.push_back(psi_test_curve(s));
    psi_err.push_back(0.01);
  }
  const PsiRise clean = steepest_psi_rise(slip, slip_err, psi, psi_err);
  ASSERT_TRUE(clean.ok());
  slip.insert(slip.end(), {0.002, 8.0});
  slip_err.insert(slip_err.end(), {0.0, 0.0});
  psi.insert(psi.end(), {0.9, 0.05});
  psi_err.insert(psi_err.end(), {0.01, 0.01});
  const PsiRise spiked = steepest_psi_rise(slip, slip_err, psi, psi_err);
  EXPECT_EQ(spiked.below, clean.below);
  EXPECT_EQ(spiked.above, clean.above);
  EXPECT_GT(clean.below, 20u);
  EXPECT_GT(clean.above, 5u);
}

}  // namespace
}  // namespace granflow
