// The weighted fits recover the parameters of synthetic noisy profiles within their own
// 3 sigma, and the stated sigma is right: over many noise seeds the pulls
// (estimate - truth) / sigma have a standard deviation of 1 within 20 %.
#include <gtest/gtest.h>

#include <cmath>

#include "granflow/analysis/exponential_fit.hpp"
#include "granflow/analysis/linear_fit.hpp"
#include "granflow/analysis/local_exponent.hpp"
#include "granflow/analysis/power_law_fit.hpp"
#include "granflow/analysis/zone_kappa.hpp"
#include "synthetic.hpp"

namespace granflow {
namespace {

using test::bin_centres;
using test::mean_std;
using test::noisy;

constexpr unsigned kSeeds = 400;

TEST(LinearFit, ExactLineHasZeroChi2AndTheRoot) {
  const std::vector<double> x{0, 1, 2, 3}, y{1, 3, 5, 7}, s{0.1, 0.1, 0.1, 0.1};
  const LinearFit f = fit_linear(x, y, s);
  EXPECT_NEAR(f.slope, 2.0, 1e-12);
  EXPECT_NEAR(f.intercept, 1.0, 1e-12);
  EXPECT_NEAR(f.root(), -0.5, 1e-12);
  EXPECT_NEAR(f.chi2, 0.0, 1e-20);
  // sigma_b^2 = 1 / sum w (x - xm)^2 = 0.01 / 5.
  EXPECT_NEAR(f.slope_err(), std::sqrt(0.01 / 5.0), 1e-12);
}

TEST(LinearFit, PullsOfSlopeInterceptAndRootAreUnitGaussian) {
  const std::vector<double> z = bin_centres(10.0, 0.5);
  std::vector<double> pull_b, pull_a, pull_root, chi2dof;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const auto d = noisy(z, [](double x) { return 0.7 * x - 2.0; }, 0.0, 0.1, seed);
    const LinearFit f = fit_linear(d.x, d.y, d.sigma);
    pull_b.push_back((f.slope - 0.7) / f.slope_err());
    pull_a.push_back((f.intercept + 2.0) / f.intercept_err());
    pull_root.push_back((f.root() - 2.0 / 0.7) / f.root_err());
    chi2dof.push_back(f.chi2_per_dof());
    if (seed == 1) {
      EXPECT_LT(std::abs(pull_b.back()), 3.0);
    }
  }
  for (const auto* p : {&pull_b, &pull_a, &pull_root}) {
    const auto [m, s] = mean_std(*p);
    EXPECT_NEAR(m, 0.0, 0.2);
    EXPECT_NEAR(s, 1.0, 0.2);
  }
  EXPECT_NEAR(mean_std(chi2dof).first, 1.0, 0.07);  // 4 standard errors of the mean (sqrt(2/18/400))
}

TEST(ExponentialFit, RecoversLengthAndItsError) {
  const std::vector<double> z = bin_centres(12.0, 0.25);
  const double ell = 2.5, amp = 1e-3;
  std::vector<double> pulls;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const auto d = noisy(z, [&](double x) { return amp * std::exp(x / ell); }, 0.02, 0.0, seed);
    const ExponentialFit f = fit_exponential(d.x, d.y, d.sigma);
    ASSERT_TRUE(f.ok());
    pulls.push_back((f.length() - ell) / f.length_err());
    if (seed == 1) {
      EXPECT_NEAR(f.length(), ell, 3.0 * f.length_err());
      EXPECT_NEAR(f.amplitude(), amp, 3.0 * f.amplitude_err());
    }
  }
  const auto [m, s] = mean_std(pulls);
  EXPECT_NEAR(m, 0.0, 0.2);
  EXPECT_NEAR(s, 1.0, 0.2);
}

TEST(ExponentialFit, DecayingProfileHasNegativeLength) {
  const std::vector<double> z = bin_centres(10.0, 0.5);
  const auto d = noisy(z, [](double x) { return std::exp(-x / 4.0); }, 0.01, 0.0, 7);
  const ExponentialFit f = fit_exponential(d.x, d.y, d.sigma);
  EXPECT_NEAR(f.length(), -4.0, 3.0 * f.length_err());
}

// Errors on T and on gamma: the effective variance keeps the pulls unit.
TEST(PowerLawFit, RecoversExponentWithErrorsOnBothAxes) {
  std::vector<double> gamma;
  for (int i = 0; i < 30; ++i) gamma.push_back(1e-3 * std::pow(10.0, 3.0 * i / 29.0));
  std::vector<double> pulls;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const auto t = noisy(gamma, [](double g) { return 0.8 * std::pow(g, 1.5); }, 0.03, 0.0, seed);
    const auto g = noisy(gamma, [](double x) { return x; }, 0.02, 0.0, seed + 100000);
    const PowerLawFit f = fit_power_law(g.y, g.sigma, t.y, t.sigma);
    ASSERT_TRUE(f.ok());
    pulls.push_back((f.exponent() - 1.5) / f.exponent_err());
    if (seed == 1) {
      EXPECT_NEAR(f.exponent(), 1.5, 3.0 * f.exponent_err());
      EXPECT_NEAR(f.prefactor(), 0.8, 3.0 * f.prefactor_err());
    }
  }
  const auto [m, s] = mean_std(pulls);
  EXPECT_NEAR(m, 0.0, 0.2);
  EXPECT_NEAR(s, 1.0, 0.2);
}

// kappa(z) on T = gamma^kappa(z) with kappa stepping from 1 (lower half) to 2 (upper half).
TEST(LocalExponent, FollowsAStepInKappa) {
  const std::vector<double> z = bin_centres(20.0, 0.5);
  std::vector<double> g, ge, t, te;
  for (double zi : z) {
    g.push_back(std::exp(0.3 * zi) * 1e-3);
    ge.push_back(0.01 * g.back());
    const double kappa = zi < 10.0 ? 1.0 : 2.0;
    const double t_at_10 = std::pow(std::exp(3.0) * 1e-3, 1.0);
    t.push_back(zi < 10.0 ? std::pow(g.back(), kappa) : t_at_10 * std::pow(g.back() / (std::exp(3.0) * 1e-3), kappa));
    te.push_back(0.01 * t.back());
  }
  const LocalExponent k = local_exponent(z, g, ge, t, te, 2);
  EXPECT_NEAR(k.kappa[5], 1.0, 1e-9);
  EXPECT_NEAR(k.kappa[35], 2.0, 1e-9);
  EXPECT_EQ(k.points[5], 5u);
  EXPECT_EQ(k.points[0], 3u);
  EXPECT_GT(k.kappa_err[5], 0.0);
}

// A zone's kappa needs two finite limits and three qualifying bins; an undetermined limit
// (NaN) filtered no bin, so the whole profile was fitted as the zone.
TEST(ZoneKappa, UndeterminedLimitsOrTooFewBinsGiveNoFit) {
  ProfileZ p;
  for (int i = 0; i < 10; ++i) {
    const double z = 0.5 + i;
    p.z.push_back(z);
    p.gamma_dot.push_back(0.1 * z);
    p.gamma_dot_err.push_back(1e-4);
    p.t.push_back(0.01 * z * z);
    p.t_err.push_back(1e-5);
  }
  const ZoneKappa whole = fit_zone_kappa(p, 0.0, 10.0);
  ASSERT_TRUE(whole.fit.ok());
  EXPECT_NEAR(whole.fit.exponent(), 2.0, 1e-6);
  EXPECT_FALSE(fit_zone_kappa(p, std::nan(""), 10.0).fit.ok());
  EXPECT_FALSE(fit_zone_kappa(p, 0.0, std::nan("")).fit.ok());
  EXPECT_FALSE(fit_zone_kappa(p, 0.0, 2.0).fit.ok());  // two bins, z = 0.5 and 1.5
  EXPECT_TRUE(fit_zone_kappa(p, 0.0, 3.0).fit.ok());   // three
  // The zones' c scales the kappa error as it scales the zone fits' (variance x c): bins of
  // 1 <d> take c = 1 from their width, and c = 4 given by the zones doubles the error.
  const double err1 = whole.fit.exponent_err();
  EXPECT_DOUBLE_EQ(fit_zone_kappa(p, 0.0, 10.0, 1.0).fit.exponent_err(), err1);
  EXPECT_NEAR(fit_zone_kappa(p, 0.0, 10.0, 4.0).fit.exponent_err(), 2.0 * err1, 1e-12 * err1);
  EXPECT_DOUBLE_EQ(fit_zone_kappa(p, 0.0, 10.0, 4.0).fit.exponent(), whole.fit.exponent());
}

// Next to the moving wall T rises while |gamma_dot| falls; above T's peak (z = 3) T =
// 0.01 gamma_dot^1.25. The shear band's kappa is fitted above the peak and finds 1.25;
// over the whole band the fit takes in the wall layer and misses it.
TEST(ZoneKappa, ShearBandKappaFromTsPeakUp) {
  ProfileZ p;
  for (int i = 0; i < 40; ++i) {
    const double z = 0.125 + 0.25 * i;
    const double g = std::exp(-z / 2.0);
    p.z.push_back(z);
    p.gamma_dot.push_back(g);
    p.gamma_dot_err.push_back(1e-3 * g);
    const double above = 0.01 * std::pow(g, 1.25);
    const double at_peak = 0.01 * std::pow(std::exp(-3.0 / 2.0), 1.25);
    p.t.push_back(z < 3.0 ? at_peak * (0.5 + 0.5 * z / 3.0) : above);
    p.t_err.push_back(1e-3 * p.t.back());
  }
  const ZoneKappa band = fit_shear_band_kappa(p, 0.0, 10.0);
  ASSERT_TRUE(band.fit.ok());
  EXPECT_NEAR(band.fit.exponent(), 1.25, 1e-3);
  EXPECT_NEAR(band.z_lo, 3.0, 0.25);
  EXPECT_GT(std::abs(fit_zone_kappa(p, 0.0, 10.0).fit.exponent() - 1.25), 0.1);
  EXPECT_FALSE(fit_shear_band_kappa(p, std::nan(""), 10.0).fit.ok());
}

}  // namespace
}  // namespace granflow
