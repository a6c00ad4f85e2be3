// The progress report's lines: when they come (tenths of the run, and at least every
// progress_interval seconds of wall clock in between), and what they count to once a
// measurement knows the run's end. The wall clock is given, so the tests do not wait.
#include <gtest/gtest.h>

#include <chrono>
#include <sstream>
#include <string>
#include <vector>

#include "granflow/run/progress.hpp"

namespace granflow {
namespace {

using Clock = Progress::Clock;
using std::chrono::seconds;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(Progress, LinesAtTenthsOnlyWithoutAnInterval) {
  std::ostringstream out;
  const Clock::time_point t0{};
  Progress p(ProgressMode::lines, 0, 1000, out, 0.0, t0);
  for (std::uint64_t s = 1; s <= 1000; ++s) p.update(s, 0.001 * static_cast<double>(s), t0 + seconds(s));
  const std::vector<std::string> lines = lines_of(out.str());
  ASSERT_EQ(lines.size(), 10u);
  EXPECT_NE(lines[0].find(" 10%  step 100/1000  t = 0.1  elapsed 1m40s  ETA 15m00s"), std::string::npos) << lines[0];
  EXPECT_NE(lines[9].find("100%  step 1000/1000"), std::string::npos) << lines[9];
}

TEST(Progress, ALineAtLeastEveryIntervalBetweenTenths) {
  std::ostringstream out;
  const Clock::time_point t0{};
  // A run planned to step 10^6 that moves 10 steps per wall-clock minute: no tenth in an hour.
  Progress p(ProgressMode::lines, 0, 1000000, out, 300.0, t0);
  for (int minute = 1; minute <= 60; ++minute)
    p.update(static_cast<std::uint64_t>(10 * minute), 0.1 * minute, t0 + seconds(60 * minute));
  const std::vector<std::string> lines = lines_of(out.str());
  ASSERT_EQ(lines.size(), 12u);  // at minutes 5, 10, ..., 60
  EXPECT_NE(lines[0].find("step 50/1000000  t = 0.5  elapsed 5m00s"), std::string::npos) << lines[0];
  EXPECT_NE(lines[11].find("step 600/1000000  t = 6  elapsed 1h00m"), std::string::npos) << lines[11];
}

TEST(Progress, CountsToAnEarlierEndAndShowsTheStage) {
  std::ostringstream out;
  const Clock::time_point t0{};
  Progress p(ProgressMode::lines, 0, 10000, out, 0.0, t0);
  p.update(100, 1.0, t0 + seconds(10));  // 1 %: no line
  EXPECT_TRUE(out.str().empty());
  p.set_end(400);  // the averaging ends at step 400
  p.set_stage("averaging since t = 1");
  p.update(200, 2.0, t0 + seconds(20));
  const std::vector<std::string> lines = lines_of(out.str());
  ASSERT_EQ(lines.size(), 1u);
  // half of 400 steps in 20 s: 20 s left
  EXPECT_NE(lines[0].find(" 50%  step 200/400  t = 2  elapsed 20s  ETA 20s  averaging since t = 1"),
            std::string::npos)
      << lines[0];
}

// A restart at its own end (a measured run whose averaging is done): first = last. The
// bar divided 0 by 0 there, and the NaN's string length threw, after the run had removed
// its earlier profiles.
TEST(Progress, ARunWithNothingLeftDrawsNothingAndDoesNotThrow) {
  std::ostringstream out;
  const Clock::time_point t0{};
  Progress bar(ProgressMode::bar, 300, 300, out, 0.0, t0);
  EXPECT_NO_THROW(bar.update(300, 3.0, t0 + seconds(1)));
  EXPECT_NO_THROW(bar.finish(300, 3.0));
  Progress lines(ProgressMode::lines, 0, 1000, out, 1.0, t0);
  lines.set_end(0);  // the averaging ended at the restart's step
  EXPECT_NO_THROW(lines.update(0, 0.0, t0 + seconds(5)));
  EXPECT_NO_THROW(lines.finish(0, 0.0));
  EXPECT_TRUE(out.str().empty()) << out.str();
}

TEST(Progress, NoneWritesNothing) {
  std::ostringstream out;
  const Clock::time_point t0{};
  Progress p(ProgressMode::none, 0, 100, out, 1.0, t0);
  for (std::uint64_t s = 1; s <= 100; ++s) p.update(s, 0.0, t0 + seconds(s));
  p.finish(100, 0.0);
  EXPECT_TRUE(out.str().empty());
}

}  // namespace
}  // namespace granflow
