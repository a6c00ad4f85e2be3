// The trigger's period in steps from a period in time: rounded, at least one step, and an
// interval longer than any run (more than 2^53 steps) never fires within one instead of
// overflowing the step count.
#include <gtest/gtest.h>

#include <cstdint>

#include "granflow/measure/trigger.hpp"

namespace granflow {
namespace {

TEST(PeriodicTrigger, PeriodIsTheRoundedStepsAndAtLeastOne) {
  EXPECT_EQ(PeriodicTrigger::from_interval(0.05, 1e-3).period, 50u);
  EXPECT_EQ(PeriodicTrigger::from_interval(1e-6, 1e-3).period, 1u);
  EXPECT_EQ(PeriodicTrigger::from_interval(0.0, 1e-3).period, 0u);
  const PeriodicTrigger t = PeriodicTrigger::from_interval(0.05, 1e-3);
  EXPECT_TRUE(t(100));
  EXPECT_FALSE(t(101));
  EXPECT_EQ(t.next_after(101), 150u);
}

TEST(PeriodicTrigger, IntervalBeyondAnyRunNeverFiresWithinOne) {
  const PeriodicTrigger t = PeriodicTrigger::from_interval(1e20, 1e-4);  // 1e24 steps
  EXPECT_EQ(t.period, std::uint64_t{1} << 53);
  EXPECT_FALSE(t(12345));
  EXPECT_EQ(t.next_after(12345), std::uint64_t{1} << 53);
  EXPECT_EQ(steps_in(1e300, 1e-3), std::uint64_t{1} << 53);
  EXPECT_EQ(steps_in(2.5, 1.0), 3u);  // std::round: halves away from zero
}

}  // namespace
}  // namespace granflow
