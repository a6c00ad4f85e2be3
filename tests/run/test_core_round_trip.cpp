// core_round_trip_ns (run/core_round_trip.hpp), the probe `granflow bench` prints: with two
// threads it times round trips, a finite time between the cost of two atomic stores on one
// core and what a crowded machine's time slices could give.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include <omp.h>

#include "granflow/run/core_round_trip.hpp"

namespace granflow {
namespace {

TEST(CoreRoundTrip, TwoThreadsPassTheLineInAFiniteTime) {
  int team = 1;
#pragma omp parallel num_threads(2)
#pragma omp single
  team = omp_get_num_threads();
  if (team < 2) GTEST_SKIP() << "OpenMP grants one thread here (OMP_THREAD_LIMIT, OMP_DYNAMIC)";
  const auto t0 = std::chrono::steady_clock::now();
  const double ns = core_round_trip_ns(0.01);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(std::isfinite(ns));
  EXPECT_GT(ns, 1.0);    // a round trip is two stores and two loads seen across threads
  EXPECT_LT(ns, 1.0e8);  // 0.1 s: even time-sliced threads answer faster
  EXPECT_LT(secs, 5.0);  // bounded on a crowded machine too
}

}  // namespace
}  // namespace granflow
