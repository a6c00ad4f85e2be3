// `granflow bench` reports the contacts after half its timed steps and at the end, and warns
// when they differ by more than 10 %: a rate timed on a state that changes under it (a
// packing still popping after a stiffening, run/dense_chute_state.hpp) is not the rate of
// a steady flow.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include <fmt/format.h>
#include <unistd.h>

#include "granflow/io/checkpoint.hpp"
#include "granflow/run/contact_steadiness.hpp"
#include "granflow/solver/soft_sphere/step.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"
#include "../analysis/cli_support.hpp"  // run_granflow
#include "../support/dense_world.hpp"
#include "../support/world_builder.hpp"

namespace granflow {
namespace {

struct BenchReport {
  long start = -1;  // of the state's first force evaluation (prepare)
  long mid = -1;
  long end = -1;
  bool warned = false;
  std::string log;
  // the bench line's rebuilds, near choices and seconds, and its "stages:" line
  long rebuilds = -1, choices = -1;
  double seconds = -1;
  double force_stage = -1, list_rebuilds = -1, near_choices = -1, tests = -1, rest = -1;
  long stage_rebuilds = -1, stage_choices = -1;
};

BenchReport bench_report(World w, const std::string& name, int steps) {
  const auto dir = std::filesystem::temp_directory_path() / ("granflow_bench_steadiness_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto state = dir / (name + ".gfc");
  const auto log = dir / (name + ".txt");
  prepare(w);
  write_checkpoint(state, w, "");
  BenchReport c;
  c.start = static_cast<long>(w.stats.contacts);
  const test::Result r =
      test::run_granflow(fmt::format("bench --state '{}' --steps {} --threads 1", state.string(), steps), log);
  c.log = r.output;
  EXPECT_EQ(r.code, 0) << c.log;
  std::smatch m;
  if (std::regex_search(c.log, m, std::regex(R"(contacts: (\d+) after half the steps, (\d+) at the end)"))) {
    c.mid = std::stol(m[1]);
    c.end = std::stol(m[2]);
  }
  c.warned = c.log.find("warning: the contacts changed by more than 10 %") != std::string::npos;
  if (std::regex_search(c.log, m, std::regex(R"((\d+) list rebuilds, .* (\d+) near choices, ([0-9.]+) s:)"))) {
    c.rebuilds = std::stol(m[1]);
    c.choices = std::stol(m[2]);
    c.seconds = std::stod(m[3]);
  }
  const std::regex stages(R"(stages: force stage ([0-9.]+) s, list rebuilds ([0-9.]+) s \((\d+)\), near choices )"
                          R"(between them ([0-9.]+) s \((\d+)\), neighbour tests ([0-9.]+) s, the rest (-?[0-9.]+) s)");
  if (std::regex_search(c.log, m, stages)) {
    c.force_stage = std::stod(m[1]);
    c.list_rebuilds = std::stod(m[2]);
    c.stage_rebuilds = std::stol(m[3]);
    c.near_choices = std::stod(m[4]);
    c.stage_choices = std::stol(m[5]);
    c.tests = std::stod(m[6]);
    c.rest = std::stod(m[7]);
  }
  std::filesystem::remove_all(dir);
  return c;
}

// The rule itself: a change of 10 % of the larger count is still steady, one more contact
// is not, either way round.
TEST(BenchSteadiness, TenPercentOfTheLargerCountIsTheLimit) {
  EXPECT_TRUE(contacts_steady(1000, 900));
  EXPECT_FALSE(contacts_steady(1000, 899));
  EXPECT_TRUE(contacts_steady(900, 1000));
  EXPECT_FALSE(contacts_steady(899, 1000));
  EXPECT_TRUE(contacts_steady(0, 0));
  EXPECT_FALSE(contacts_steady(0, 1));
  EXPECT_DOUBLE_EQ(contact_change(800, 1000), 0.2);
}

// A lattice packed closer than its diameters (overlaps up to 3 % of d, k_n = 1e5) bursts
// apart: its contacts keep falling, by a sixth from step 100 to step 200 (four collision
// times). The count after half the steps lies between the first evaluation's and the
// end's, so it was taken in the middle.
TEST(BenchSteadiness, WarnsOnAPackingThatBurstsUnderTheTimedSteps) {
  const BenchReport c = bench_report(test::dense_world(), "burst", 200);
  ASSERT_GT(c.mid, 0) << c.log;
  EXPECT_LT(c.mid, c.start) << c.log;
  EXPECT_GT(c.mid, c.end) << c.log;
  EXPECT_GT(std::abs(c.mid - c.end), c.mid / 10) << c.log;
  EXPECT_TRUE(c.warned) << c.log;
}

// The stages' line (state/stage_times.hpp) accounts for the timed steps: its parts add up to
// the bench's time, it counts the same rebuilds, and each rebuild's own near choice is left
// to the rebuild's time.
TEST(BenchSteadiness, StageTimesAddUpToTheTimedSteps) {
  const BenchReport c = bench_report(test::dense_world(), "stages", 200);
  ASSERT_GT(c.seconds, 0) << c.log;
  ASSERT_GE(c.force_stage, 0) << c.log;
  EXPECT_GT(c.force_stage, 0.5 * c.seconds) << c.log;
  EXPECT_GT(c.rebuilds, 0) << "a bursting packing rebuilds its list: " << c.log;
  EXPECT_EQ(c.stage_rebuilds, c.rebuilds) << c.log;
  EXPECT_EQ(c.stage_choices + c.rebuilds, c.choices) << c.log;
  const double parts = c.force_stage + c.list_rebuilds + c.near_choices + c.tests;
  EXPECT_LE(parts, c.seconds + 0.002) << c.log;  // printed to the millisecond
  EXPECT_NEAR(parts + c.rest, c.seconds, 0.003) << c.log;
}

// One grain resting on the base at its static overlap m g / k_n keeps its one contact.
TEST(BenchSteadiness, DoesNotWarnOnAGrainAtRest) {
  World w = test::make_world(1.0e5, 0.5, 0.5);
  w.domain.lx = 10.0;
  w.gravity = {0.0, 0.0, -1.0};
  test::add_wall(w, "base", {0, 0, 1}, 0.0, 0.5);
  const double r = 0.5;
  test::add_grain(w, r, {5.0, 0.0, 0.0}, {}, {});
  const double overlap = w.particles.mass[0] / w.contact.normal.kn;
  w.particles.pos[0].z = r - overlap;
  w.dt = shortest_collision_time(w) / 50.0;
  const BenchReport c = bench_report(w, "rest", 200);
  EXPECT_EQ(c.mid, 1) << c.log;
  EXPECT_EQ(c.end, 1) << c.log;
  EXPECT_FALSE(c.warned) << c.log;
}

}  // namespace
}  // namespace granflow
