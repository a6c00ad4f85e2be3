// Blocking error of the mean on AR(1) series, whose variance of the mean is known:
// x_t = a x_{t-1} + sqrt(1 - a^2) e_t (unit variance) has
//   n Var(mean) -> (1 + a) / (1 - a)  (minus 2a (1 - a^n) / (n (1 - a)^2) at finite n).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "granflow/core/rng.hpp"
#include "granflow/measure/block_average.hpp"

namespace granflow {
namespace {

std::vector<double> ar1(double a, std::size_t n, Rng& rng) {
  std::vector<double> x(n);
  double v = rng.normal();
  for (double& xi : x) {
    v = a * v + std::sqrt(1.0 - a * a) * rng.normal();
    xi = v;
  }
  return x;
}

double exact_error(double a, std::size_t n) {
  const double nd = static_cast<double>(n);
  const double var = ((1.0 + a) / (1.0 - a) - 2.0 * a * (1.0 - std::pow(a, nd)) / (nd * (1.0 - a) * (1.0 - a))) / nd;
  return std::sqrt(var);
}

// Over `series` AR(1) series of n samples: the root mean square of the error estimates
// over the exact error, and the fraction of series whose |mean| < 1.96 error.
struct Calibration {
  double rms_over_exact = 0;
  double coverage = 0;
};

Calibration calibrate(double a, std::size_t n, int series, std::uint64_t seed) {
  Rng rng(seed);
  double sum_sq = 0.0;
  int covered = 0;
  for (int s = 0; s < series; ++s) {
    BlockAverage b;
    for (double x : ar1(a, n, rng)) b.add(x);
    const double e = b.error(0);
    sum_sq += e * e;
    covered += std::abs(b.mean(0)) < 1.96 * e ? 1 : 0;
  }
  return {std::sqrt(sum_sq / series) / exact_error(a, n), covered / static_cast<double>(series)};
}

// A correlation time of 19 samples against series of 16 384: the error is the exact one.
TEST(BlockAverage, Ar1ErrorOfTheMeanMatchesTheExactValue) {
  const Calibration c = calibrate(0.9, std::size_t{1} << 14, 200, 7);
  RecordProperty("ar1_error_over_exact", std::to_string(c.rms_over_exact));
  EXPECT_NEAR(c.rms_over_exact, 1.0, 0.08);
}

// Series only 15 correlation times long, as a profile's average at sample_interval 0.05
// in a slow flow: a = 0.975 has an integrated correlation time (1 + a) / (1 - a) of 79
// samples. The plateau rule read s_k^2 at blocks too short for it and gave 0.60 of the
// true error (coverage 72 %, 2 000 series); the extrapolation in 1 / b gives 0.89 (88 %).
TEST(BlockAverage, ShortSeriesOfASlowProcessKeepTheirError) {
  const Calibration c = calibrate(0.975, 1200, 400, 13);
  RecordProperty("ar1_error_over_exact", std::to_string(c.rms_over_exact));
  RecordProperty("coverage_1_96_sigma", std::to_string(c.coverage));
  EXPECT_NEAR(c.rms_over_exact, 1.0, 0.15);
  EXPECT_GT(c.coverage, 0.85);
}

TEST(BlockAverage, IndependentSamplesGiveSigmaOverRootN) {
  Rng rng(3);
  const std::size_t n = 1 << 12;
  const int series = 200;
  double sum_sq = 0.0, worst_mean = 0.0;
  for (int s = 0; s < series; ++s) {
    BlockAverage b;
    for (std::size_t k = 0; k < n; ++k) b.add(2.0 + 0.5 * rng.normal());
    sum_sq += b.error(0) * b.error(0);
    worst_mean = std::max(worst_mean, std::abs(b.mean(0) - 2.0));
  }
  const double exact = 0.5 / 64.0;
  EXPECT_LT(worst_mean, 4.5 * exact);
  // No correlation to extrapolate: 1.07 of the exact error (2 000 series of 1 200 or 4 800).
  const double ratio = std::sqrt(sum_sq / series) / exact;
  RecordProperty("error_over_exact", std::to_string(ratio));
  EXPECT_GT(ratio, 0.92);
  EXPECT_LT(ratio, 1.18);
}

// Calibration: over many AR(1) series, |mean| < 1.96 error about 95% of the time.
TEST(BlockAverage, ErrorBarsCoverTheTrueMean) {
  const Calibration c = calibrate(0.8, std::size_t{1} << 13, 300, 11);
  RecordProperty("coverage_1_96_sigma", std::to_string(c.coverage));
  EXPECT_GT(c.coverage, 0.89);
  EXPECT_LT(c.coverage, 0.99);
}

// The delta method on a ratio of correlated means: r = <a>/<b> with a = 2 b + noise.
TEST(BlockAverage, RatioErrorByDeltaMethod) {
  Rng rng(5);
  const std::size_t n = 1 << 12;
  const int series = 100;
  double sum_sq = 0.0;
  for (int s = 0; s < series; ++s) {
    BlockAverage b(2);
    for (std::size_t k = 0; k < n; ++k) {
      const double den = 10.0 + rng.normal();
      const double num = 2.0 * den + 0.1 * rng.normal();
      b.add(std::vector<double>{num, den});
    }
    const auto ratio = [](std::span<const double> m) { return m[0] / m[1]; };
    sum_sq += b.error_of(ratio) * b.error_of(ratio);
  }
  // r - 2 = (0.1 <e>) / <b>: error 0.1 / (10 sqrt(n)); the common fluctuation cancels (the
  // error of <a> alone is 2 / sqrt(n), 20 times larger).
  EXPECT_NEAR(std::sqrt(sum_sq / series) / (0.1 / (10.0 * 64.0)), 1.0, 0.12);
}

TEST(BlockAverage, SaveLoadRoundTrip) {
  Rng rng(1);
  BlockAverage b(3);
  for (int k = 0; k < 1000; ++k) b.add(std::vector<double>{rng.normal(), rng.normal(), rng.normal()});
  ByteSink out;
  b.save(out);
  BlockAverage c(3);
  ByteSource in(out.bytes(), "test");
  c.load(in);
  EXPECT_TRUE(in.at_end());
  for (int k = 0; k < 37; ++k) {
    const std::vector<double> x{rng.normal(), rng.normal(), rng.normal()};
    b.add(x);
    c.add(x);
  }
  EXPECT_EQ(b.mean(), c.mean());
  EXPECT_EQ(b.error(1), c.error(1));
}

}  // namespace
}  // namespace granflow
