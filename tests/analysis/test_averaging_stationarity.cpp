// The averaging window's stationarity, from a thermo.csv written here: a steady noisy flow
// passes; a flow that switches state inside the window (the quick central-plug cell's
// kinetic energy doubled and halved over 60 time units) and one drifting faster than the
// SFD test allows do not.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "granflow/analysis/averaging_stationarity.hpp"
#include "granflow/core/error.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

// thermo.csv over t in [0, 100] every 0.05: kinetic energy f(t) with 2 % noise, flow rate 10.
fs::path thermo(const std::string& name, const std::function<double(double)>& f) {
  const fs::path file = fs::temp_directory_path() / ("granflow_stationarity_" + name + ".csv");
  std::ofstream out(file);
  out << "# units\nstep,time,kinetic_translational,flow_rate\n";
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto rows = [&](int from, int to) {
    for (int k = from; k <= to; ++k) {
      const double t = 0.05 * k;
      out << k << ',' << t << ',' << f(t) * (1.0 + 0.02 * n01(rng)) << ',' << 10.0 * (1.0 + 0.02 * n01(rng)) << '\n';
    }
  };
  rows(0, 2000);
  return file;
}

TEST(AveragingStationarity, SteadyNoisyFlowPasses) {
  const auto s = averaging_stationarity(thermo("steady", [](double) { return 100.0; }), 40.0, 100.0, 20.0, 0.05);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->stationary);
  ASSERT_EQ(s->signals.size(), 2u);
  EXPECT_EQ(s->signals[0].name, "kinetic_translational");
  EXPECT_EQ(s->signals[0].samples, 1201u);
  EXPECT_LT(s->signals[0].spread, 0.01);
}

TEST(AveragingStationarity, AFlowSwitchingStateDoesNot) {
  const auto hump = [](double t) { return t < 70 ? 100.0 : t < 85 ? 200.0 : 100.0; };
  const auto s = averaging_stationarity(thermo("hump", hump), 40.0, 100.0, 20.0, 0.05);
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->stationary);
  EXPECT_FALSE(s->signals[0].stationary);
  EXPECT_TRUE(s->signals[1].stationary);
  EXPECT_GT(s->signals[0].spread, 0.3);
}

// 1 % per 20 time units is within the SFD test's rate (5 % per window): 3 % over 60 passes;
// 6 % per window (18 % over 60) does not.
TEST(AveragingStationarity, DriftAgainstTheSfdRate) {
  const auto slow = averaging_stationarity(thermo("slow", [](double t) { return 100.0 * (1.0 + 0.0005 * t); }), 40.0,
                                           100.0, 20.0, 0.05);
  ASSERT_TRUE(slow);
  EXPECT_TRUE(slow->stationary) << slow->signals[0].change;
  const auto fast = averaging_stationarity(thermo("fast", [](double t) { return 100.0 * (1.0 + 0.003 * t); }), 40.0,
                                           100.0, 20.0, 0.05);
  ASSERT_TRUE(fast);
  EXPECT_FALSE(fast->stationary);
  EXPECT_NEAR(fast->signals[0].change, 0.18 / 1.21, 0.02);  // 18 of a mean level 121
}

// An average one SFD window long: a linear drift of 10 % over it has a spread of 3.75 %,
// inside the tolerance, and fails on its change alone (5 % allowed over one window).
TEST(AveragingStationarity, OverOneWindowTheChangeDecides) {
  const auto s = averaging_stationarity(thermo("one_window", [](double t) { return 100.0 * (1.0 + 0.005 * (t - 80)); }),
                                        80.0, 100.0, 20.0, 0.05);
  ASSERT_TRUE(s);
  EXPECT_LT(s->signals[0].spread, 0.05);
  EXPECT_GT(s->signals[0].change, 0.05);
  EXPECT_FALSE(s->stationary);
  EXPECT_TRUE(averaging_stationarity(thermo("one_window_slow", [](double t) { return 100.0 * (1.0 + 0.001 * (t - 80)); }),
                                     80.0, 100.0, 20.0, 0.05)
                  ->stationary);
}

TEST(AveragingStationarity, TooFewRowsOrAMissingColumn) {
  EXPECT_FALSE(averaging_stationarity(thermo("short", [](double) { return 100.0; }), 99.5, 100.0, 20.0, 0.05));
  const fs::path bad = fs::temp_directory_path() / "granflow_stationarity_no_flow_rate.csv";
  std::ofstream(bad) << "step,time,kinetic_translational\n0,0,1\n";
  EXPECT_THROW(averaging_stationarity(bad, 0.0, 1.0, 20.0, 0.05), InputError);
}

}  // namespace
}  // namespace granflow
