// mu_dagger and Psi on a synthetic S-shaped friction curve
//   mu_tau,x(s) = mu_d + (mu_pw - mu_d) s^2 / (1 + s^2),  s = v_x,w / sqrt(T_xx,w).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "granflow/analysis/wall_friction.hpp"
#include "synthetic.hpp"

namespace granflow {
namespace {

constexpr double kMuD = 0.17, kMuPw = 0.5;

double s_curve(double s) { return s * s / (1.0 + s * s); }

struct Curve {
  std::vector<double> slip;
  test::Noisy mu;
};

Curve curve(unsigned seed) {
  Curve c;
  for (int i = 0; i < 50; ++i) c.slip.push_back(1e-3 * std::pow(10.0, 4.0 * i / 49.0));
  c.mu = test::noisy(c.slip, [](double s) { return kMuD + (kMuPw - kMuD) * s_curve(s); }, 0.0, 0.005, seed);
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
    for (std::size_t i = 30; i < c.slip.size(); i += 5) pulls.push_back((psi.psi[i] - s_curve(c.slip[i])) / psi.psi_err[i]);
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

}  // namespace
}  // namespace granflow
