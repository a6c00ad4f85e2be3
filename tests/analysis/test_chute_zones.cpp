// Zone detection on the synthetic chute of chute_synthetic.hpp recovers the known limits
// within two bins and the creep length within 3 sigma, over many noise seeds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "chute_synthetic.hpp"
#include "granflow/analysis/chute_zones.hpp"

namespace granflow {
namespace {

constexpr double kH = 0.25;

// Independent noise per bin (chute_synthetic's default) is judged with c = 1, so that its
// 3 sigma checks are 3 sigma; kernel-correlated noise with the analysis' own c.
ChuteZoneRules independent_bins() {
  ChuteZoneRules r;
  r.bin_correlation = 1.0;
  return r;
}

ChuteZones zones_of(const test::ChuteSynthetic& c, const ChuteZoneRules& r = independent_bins()) {
  return detect_chute_zones({c.z, c.phi, c.vx, c.vx_err}, r);
}

TEST(ChuteZones, RecoversTheKnownLimits) {
  const test::ChuteSynthetic c = test::chute_synthetic(11);
  const ChuteZones z = zones_of(c);
  ASSERT_TRUE(z.flow_found);
  ASSERT_TRUE(z.creep_found);
  EXPECT_DOUBLE_EQ(z.bin_width, kH);
  EXPECT_NEAR(z.surface.value, 36.25, 1e-9);  // upper edge of the last bin with phi >= 1e-3
  EXPECT_NEAR(z.a_bottom.value, 30.0, 2 * kH);
  EXPECT_NEAR(z.b_bottom.value, 18.0, std::max(3.0 * z.b_bottom.err, kH / 2));
  EXPECT_NEAR(z.flow_fit.slope, 1.0, 3.0 * z.flow_fit.slope_err() + 0.01);
  EXPECT_NEAR(z.d_top.value, 15.0, 2 * kH);
  EXPECT_NEAR(z.d_bottom.value, 0.0, 1e-9);
  EXPECT_NEAR(z.creep_fit.length(), 2.0, 3.0 * z.creep_fit.length_err());
  EXPECT_NEAR(z.c.value, 3.0, 4 * kH);
  EXPECT_NEAR(z.b.value, 12.0, 3 * kH);
  EXPECT_NEAR(z.a.value, 6.25, 3 * kH);
}

// Over 100 seeds: every limit within two bins, l within 3 sigma in >= 97 % of the seeds.
TEST(ChuteZones, LimitsAreStableOverNoiseSeeds) {
  int ell_ok = 0;
  constexpr int seeds = 100;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    const ChuteZones z = zones_of(test::chute_synthetic(seed));
    ASSERT_TRUE(z.flow_found && z.creep_found) << "seed " << seed;
    EXPECT_NEAR(z.a_bottom.value, 30.0, 2 * kH) << "seed " << seed;
    EXPECT_NEAR(z.b_bottom.value, 18.0, kH / 2) << "seed " << seed;
    EXPECT_NEAR(z.d_top.value, 15.0, 2 * kH) << "seed " << seed;
    ell_ok += std::abs(z.creep_fit.length() - 2.0) < 3.0 * z.creep_fit.length_err();
  }
  EXPECT_GE(ell_ok, 97);
}

// The fits' errors allow for bins that share grains: on noise correlated between bins as the
// sphere kernel correlates it, the pulls (l - 2) / sigma_l of the creep length and
// (z0 - 18) / sigma_z0 of the flow zone's intercept over 200 seeds spread by about 1
// (by 1.6 when the fits took the bins as independent: tried).
TEST(ChuteZones, FitErrorsHoldOnKernelCorrelatedNoise) {
  std::vector<double> ell, z0;
  for (unsigned seed = 1; seed <= 200; ++seed) {
    const ChuteZones z = zones_of(test::chute_synthetic(seed, true), ChuteZoneRules{});
    ASSERT_TRUE(z.flow_found && z.creep_found) << "seed " << seed;
    ell.push_back((z.creep_fit.length() - 2.0) / z.creep_fit.length_err());
    z0.push_back((z.b_bottom.value - 18.0) / z.b_bottom.err);
  }
  const auto [ell_mean, ell_sd] = test::mean_std(ell);
  const auto [z0_mean, z0_sd] = test::mean_std(z0);
  EXPECT_NEAR(ell_sd, 1.0, 0.3);
  EXPECT_NEAR(ell_mean, 0.0, 0.3);
  EXPECT_NEAR(z0_sd, 1.0, 0.3);
  EXPECT_NEAR(z0_mean, 0.0, 0.3);
}

// Deep creep sinks into a noise floor (sigma = 0.5 % of v + 1e-3): below z ~ 5.8 the bins
// pass v > 2 sigma only by chance. The creep fit must keep to the signal: over 200 seeds
// every l within 0.3 of 2 and D's bottom above z = 4. (Seeded on the lowest signal bins
// and grown through the gaps, as before, the worst l was 26.6 and D reached z = 0: tried.)
TEST(ChuteZones, CreepAtANoiseFloorIsFittedOnTheSignal) {
  double lowest_bottom = INFINITY, worst = 0.0;
  for (unsigned seed = 1; seed <= 200; ++seed) {
    const ChuteZones z = zones_of(test::chute_synthetic(seed, false, 1e-3));
    ASSERT_TRUE(z.creep_found) << "seed " << seed;
    EXPECT_LT(std::abs(z.creep_fit.length() - 2.0), 3.0 * z.creep_fit.length_err()) << "seed " << seed;
    lowest_bottom = std::min(lowest_bottom, z.d_bottom.value);
    worst = std::max(worst, std::abs(z.creep_fit.length() - 2.0));
  }
  EXPECT_LT(worst, 0.3);
  EXPECT_GT(lowest_bottom, 4.0);
}

// Frictionless-like case: one line from the base to the surface, no exponential creep:
// B reaches down to the lowest bins and z0 sits at the base.
TEST(ChuteZones, WholeHeightFlowHasItsInterceptAtTheBase) {
  const auto v = test::noisy(test::bin_centres(20.0, kH), [](double z) { return 0.5 + 0.4 * z; }, 0.005, 0.0, 3);
  std::vector<double> phi(v.x.size(), 0.55);
  const ChuteZones z = detect_chute_zones({v.x, phi, v.y, v.sigma}, independent_bins());
  ASSERT_TRUE(z.flow_found);
  EXPECT_NEAR(z.b_bottom.value, -1.25, 3.0 * z.b_bottom.err);
  EXPECT_NEAR(z.a_bottom.value, 20.0, 1e-9);
}

// A Bagnold profile, v = 16 (1 - (1 - z/h)^(3/2)) over dense grains up to h = 57, then
// gas: sheared over its whole depth with no linear zone under a gaseous layer. The steepest
// window is at the base and its line ends far inside the dense grains, so no B (nor an A of
// dense grains above it) is reported. (The synthetic chute above, whose line ends 1.75 <d>
// below its dense grains' top, is the case found.)
TEST(ChuteZones, ABagnoldProfileHasNoFlowZoneUnderGas) {
  const auto v = test::noisy(test::bin_centres(60.0, kH),
                             [](double z) { return z < 57.0 ? 16.0 * (1.0 - std::pow(1.0 - z / 57.0, 1.5)) : 16.0; },
                             0.002, 0.0, 7);
  std::vector<double> phi(v.x.size());
  for (std::size_t i = 0; i < phi.size(); ++i) phi[i] = v.x[i] < 57.0 ? 0.57 : 5e-4;
  const ChuteZones z = detect_chute_zones({v.x, phi, v.y, v.sigma}, independent_bins());
  EXPECT_FALSE(z.flow_found);
  EXPECT_FALSE(z.creep_found);  // D lies below z0, and without B there is no z0
  EXPECT_TRUE(std::isnan(z.a_bottom.value));
  EXPECT_TRUE(std::isnan(z.a.value));
  EXPECT_TRUE(std::isnan(z.d_top.value));
  EXPECT_NEAR(z.surface.value, 57.0, 1e-9);
}

// Degenerate but valid profiles (a fuzzing review, 2026-12-24): no zone is reported that the
// data do not have, and a zone not found has no limits.
ChuteZones zones_with(std::vector<double> phi, double (*vx)(double)) {
  static test::ChuteSynthetic c;
  c = test::chute_synthetic(5);
  for (std::size_t i = 0; i < c.z.size(); ++i) {
    if (!phi.empty()) c.phi[i] = phi[0];
    if (vx != nullptr) c.vx[i] = vx(c.z[i]);
    c.vx_err[i] = 0.01;
  }
  return zones_of(c);
}

TEST(ChuteZones, NowhereDenseHasNoZones) {
  test::ChuteSynthetic c = test::chute_synthetic(5);
  for (double& f : c.phi) f = 0.05;
  c.phi[60] = 0.06;  // the densest bin, still gaseous: it counted every bin below it as dense
  const ChuteZones z = zones_of(c);
  EXPECT_FALSE(z.flow_found);
  EXPECT_FALSE(z.creep_found);
  EXPECT_TRUE(std::isnan(z.b_bottom.value));
  EXPECT_TRUE(std::isnan(z.d_top.value));
  EXPECT_NEAR(z.surface.value, 40.0, 1e-9);  // the grains are there, only none dense
}

TEST(ChuteZones, APlugHasNoCreepZoneAndNoCreepLimits) {
  const ChuteZones z = zones_with({}, [](double) { return 1.0; });
  EXPECT_FALSE(z.creep_found);
  EXPECT_TRUE(std::isnan(z.d_bottom.value));
  EXPECT_TRUE(std::isnan(z.d_top.value));
  EXPECT_TRUE(std::isnan(z.c.value));
}

TEST(ChuteZones, ASlidingPlugHasNoFlowZone) {
  const ChuteZones z = zones_with({}, [](double zz) { return 5.0 + 1e-4 * zz; });  // z0 = -50 000
  EXPECT_FALSE(z.flow_found);
  EXPECT_TRUE(std::isnan(z.b_bottom.value));
  EXPECT_TRUE(std::isnan(z.a_bottom.value));
}

TEST(ChuteZones, NoGrainsNoSurface) {
  const ChuteZones z = zones_with({0.0}, nullptr);
  EXPECT_TRUE(std::isnan(z.surface.value));
  EXPECT_FALSE(z.flow_found);
  EXPECT_FALSE(z.creep_found);
}

}  // namespace
}  // namespace granflow
