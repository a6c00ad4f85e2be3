// Shear-cell zones on synthetic profiles: the E/F break of two exponentials, the regime
// of a top-localised band and of a central plug.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "granflow/analysis/shear_cell_zones.hpp"
#include "synthetic.hpp"

namespace granflow {
namespace {

constexpr double kH = 0.25;

// Independent noise per bin (test::noisy) is judged with c = 1, so that its 3 sigma checks
// are 3 sigma; kernel-correlated noise (test::kernel_noisy) with the analysis' own c.
ShearCellRules independent_bins() {
  ShearCellRules r;
  r.bin_correlation = 1.0;
  return r;
}

// E: v = exp(-z / 2) below z = 8; F: exp(-4) exp(-(z - 8) / 20) above; 1 % noise.
double bottom_localised(double z) { return z < 8.0 ? std::exp(-z / 2.0) : std::exp(-4.0) * std::exp(-(z - 8.0) / 20.0); }

TEST(ShearCellZones, FindsTheBreakBetweenTwoExponentials) {
  int ok = 0;
  constexpr int seeds = 50;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    const auto v = test::noisy(test::bin_centres(40.0, kH), bottom_localised, 0.01, 0.0, seed);
    const ShearCellZones z = detect_shear_cell_zones({v.x, v.y, v.sigma}, independent_bins());
    ASSERT_EQ(z.regime, ShearRegime::bottom_localised);
    EXPECT_NEAR(z.ef_break.value, 8.0, 2 * kH) << "seed " << seed;
    EXPECT_GE(z.ef_break.err, kH / 2);
    ok += std::abs(z.e_fit.length() + 2.0) < 3.0 * z.e_fit.length_err() &&
          std::abs(z.f_fit.length() + 20.0) < 3.0 * z.f_fit.length_err();
    if (seed == 1) {
      EXPECT_NEAR(z.e.value, 8.0, 2 * kH);
      EXPECT_NEAR(z.f.value, 32.0, 2 * kH);
    }
  }
  EXPECT_GE(ok, 47);
}

// The bins of the moving bumpy wall (z < 1, moving at V) are skipped, not fitted as E.
TEST(ShearCellZones, TheMovingWallIsNotPartOfTheShearBand) {
  const auto f = [](double z) { return z < 1.0 ? 1.0 : 0.9 * bottom_localised(z - 1.0); };
  const auto v = test::noisy(test::bin_centres(41.0, kH), f, 0.01, 0.0, 3);
  const ShearCellZones z = detect_shear_cell_zones({v.x, v.y, v.sigma}, independent_bins());
  ASSERT_EQ(z.regime, ShearRegime::bottom_localised);
  ASSERT_TRUE(z.e_fit.ok());
  EXPECT_NEAR(z.e_fit.length(), -2.0, 3.0 * z.e_fit.length_err());
  EXPECT_NEAR(z.ef_break.value, 9.0, 2 * kH);
  EXPECT_NEAR(z.e.value, 8.0, 2 * kH);
  // E starts above the wall's bins, and its limits and thickness agree.
  EXPECT_NEAR(z.e_bottom.value, 1.0, 2 * kH);
  EXPECT_NEAR(z.e_bottom.value + z.e.value, z.ef_break.value, 1e-12);
}

// One exponential over the whole cell has no E/F limit: the least-chi2 split of a single
// exponential's noise is no break (before the slopes were compared it was reported, with
// a sub-bin error, at places as far apart as z = 12 and 36).
TEST(ShearCellZones, ASingleExponentialHasNoBreak) {
  int found = 0;
  constexpr int seeds = 100;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    const auto v = test::kernel_noisy(test::bin_centres(40.0, kH), kH, [](double z) { return std::exp(-z / 5.0); },
                                      0.01, 0.0, seed);
    const ShearCellZones z = detect_shear_cell_zones({v.x, v.y, v.sigma});
    ASSERT_EQ(z.regime, ShearRegime::bottom_localised);
    found += !std::isnan(z.ef_break.value);
  }
  EXPECT_LE(found, 5);
}

// The break of two exponentials holds on kernel-correlated noise too, with honest errors.
TEST(ShearCellZones, FindsTheBreakOnKernelCorrelatedNoise) {
  int ok = 0, found = 0;
  constexpr int seeds = 100;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    const auto v = test::kernel_noisy(test::bin_centres(40.0, kH), kH, bottom_localised, 0.01, 0.0, seed);
    const ShearCellZones z = detect_shear_cell_zones({v.x, v.y, v.sigma});
    if (std::isnan(z.ef_break.value)) continue;
    ++found;
    EXPECT_NEAR(z.ef_break.value, 8.0, 4 * kH) << "seed " << seed;
    ok += std::abs(z.e_fit.length() + 2.0) < 3.0 * z.e_fit.length_err() &&
          std::abs(z.f_fit.length() + 20.0) < 3.0 * z.f_fit.length_err();
  }
  EXPECT_EQ(found, seeds);
  EXPECT_GE(ok, 95);
}

// u falling linearly from the bottom to the top (a Couette-like profile): u = 1/2 at
// mid-height, so neither wall holds the shear and no regime is claimed.
TEST(ShearCellZones, ALinearProfileHasNoRegime) {
  const auto v = test::noisy(test::bin_centres(40.0, kH), [](double z) { return 1.0 - z / 40.0 + 0.001; }, 0.002,
                             0.0, 4);
  const ShearCellZones z = detect_shear_cell_zones({v.x, v.y, v.sigma}, independent_bins());
  EXPECT_EQ(z.regime, ShearRegime::undetermined);
  EXPECT_NEAR(z.z_half, 20.0, 0.5);
}

// Plug at V = 1 up to z = 32, then a band where the deficit grows as 0.01 exp((z-32)/2).
TEST(ShearCellZones, TopLocalisedBandLength) {
  const auto f = [](double z) { return z < 32.0 ? 1.0 : 1.0 - 0.01 * std::exp((z - 32.0) / 2.0); };
  const auto v = test::noisy(test::bin_centres(40.0, kH), f, 0.002, 0.0, 5);
  const ShearCellZones z = detect_shear_cell_zones({v.x, v.y, v.sigma}, independent_bins());
  ASSERT_EQ(z.regime, ShearRegime::top_localised);
  EXPECT_NEAR(z.plug_velocity.value, 1.0, 3.0 * z.plug_velocity.err);
  ASSERT_TRUE(z.top_band_fit.ok());
  EXPECT_NEAR(z.top_band_fit.length(), 2.0, 3.0 * z.top_band_fit.length_err());
  // The flatness test (u within 10 % of the plug) ends the plug where the deficit reaches
  // ~0.055 of V, i.e. 2 ln 5.5 = 3.4 <d> above 32.
  EXPECT_NEAR(z.plug_top.value, 32.0 + 2.0 * std::log(5.5), 2 * kH);
}

// The band reaches the top wall: from z = 30 + 2 ln 100 = 39.2 up, the grains move with the
// top (v = 0) and the deficit stays at v_plug. Those bins are the wall, not the band: with
// them in the fit the length came out 10.3 +- 4.5 for a true 2 (tried).
TEST(ShearCellZones, TheTopWallsBinsAreNotPartOfTheTopBand) {
  const auto f = [](double z) { return z < 30.0 ? 1.0 : std::max(0.0, 1.0 - 0.01 * std::exp((z - 30.0) / 2.0)); };
  const auto v = test::noisy(test::bin_centres(42.0, kH), f, 0.002, 1e-3, 6);
  const ShearCellZones z = detect_shear_cell_zones({v.x, v.y, v.sigma}, independent_bins());
  ASSERT_EQ(z.regime, ShearRegime::top_localised);
  ASSERT_TRUE(z.top_band_fit.ok());
  EXPECT_NEAR(z.top_band_fit.length(), 2.0, 3.0 * z.top_band_fit.length_err());
  EXPECT_LT(std::abs(z.top_band_fit.length() - 2.0), 0.2) << z.top_band_fit.length() << " +- " << z.top_band_fit.length_err();
}

// F decays into the noise floor below the top wall (v = 3e-5 at z = 40 against a floor of
// 1e-4): above the last signal bin, the bins that pass the 2 sigma test are the noise's
// upward fluctuations, and F's fit must stop at the first gap, or they flatten it.
TEST(ShearCellZones, TheCreepFitStopsAtTheNoiseFloor) {
  const auto f = [](double z) { return z < 8.0 ? std::exp(-z / 2.0) : std::exp(-4.0) * std::exp(-(z - 8.0) / 5.0); };
  std::vector<double> pulls;
  double worst = 0.0;
  for (unsigned seed = 1; seed <= 100; ++seed) {
    const auto v = test::kernel_noisy(test::bin_centres(40.0, kH), kH, f, 0.01, 1e-4, seed);
    const ShearCellZones z = detect_shear_cell_zones({v.x, v.y, v.sigma});
    ASSERT_EQ(z.regime, ShearRegime::bottom_localised);
    ASSERT_TRUE(z.f_fit.ok()) << "seed " << seed;
    pulls.push_back((z.f_fit.length() + 5.0) / z.f_fit.length_err());
    worst = std::max(worst, std::abs(z.f_fit.length() + 5.0));
  }
  // Pull mean -0.85 when the fit took every signal bin, -0.41 now (spread 0.93, 1.00); the
  // rest is the 2 sigma test's selection at the run's end.
  const auto [m, sd] = test::mean_std(pulls);
  EXPECT_LT(std::abs(m), 0.5) << "pull mean " << m << " sd " << sd << " worst " << worst;
  EXPECT_LT(sd, 1.3) << "pull mean " << m << " sd " << sd << " worst " << worst;
}

// A noisy plug (3 %): its flatness test ends it early, and the bins between its end and the
// band are plug bins whose deficit is noise. The band's fit carries on from the top wall
// down to the first bin without a deficit, and leaves them out.
TEST(ShearCellZones, TheTopBandFitStopsAtThePlugsNoise) {
  const auto f = [](double z) { return z < 30.0 ? 1.0 : std::max(0.0, 1.0 - 0.01 * std::exp((z - 30.0) / 2.0)); };
  std::vector<double> pulls;
  for (unsigned seed = 1; seed <= 100; ++seed) {
    const auto v = test::kernel_noisy(test::bin_centres(42.0, kH), kH, f, 0.03, 1e-3, seed);
    const ShearCellZones z = detect_shear_cell_zones({v.x, v.y, v.sigma});
    if (z.regime != ShearRegime::top_localised || !z.top_band_fit.ok()) continue;
    pulls.push_back((z.top_band_fit.length() - 2.0) / z.top_band_fit.length_err());
  }
  ASSERT_GE(pulls.size(), 90u);
  const auto [m, sd] = test::mean_std(pulls);
  // Pull mean 1.16 when the fit took every bin with a deficit, 0.42 now (spread 1.34).
  EXPECT_LT(std::abs(m), 0.7) << "pull mean " << m << " sd " << sd << " n " << pulls.size();
}

// Bands at both walls around a plug at V/2.
TEST(ShearCellZones, CentralPlug) {
  const auto f = [](double z) { return 0.5 + 0.5 * std::exp(-z / 2.0) - 0.5 * std::exp((z - 40.0) / 1.5); };
  const auto v = test::noisy(test::bin_centres(40.0, kH), f, 0.005, 0.0, 9);
  const ShearCellZones z = detect_shear_cell_zones({v.x, v.y, v.sigma}, independent_bins());
  ASSERT_EQ(z.regime, ShearRegime::central_plug);
  EXPECT_NEAR(z.plug_velocity.value, 0.5, 0.005);
  EXPECT_LT(z.plug_bottom.value, 10.0);
  EXPECT_GT(z.plug_top.value, 34.0);
  EXPECT_GT(z.bottom_band.value, 2.0);
  EXPECT_GT(z.top_band.value, 1.0);
}

}  // namespace
}  // namespace granflow
