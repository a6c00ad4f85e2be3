// convergence_stats on small solver.csv files written here: every number is counted by hand.
#include <filesystem>
#include <fstream>
#include <cmath>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "granflow/analysis/convergence_stats.hpp"
#include "granflow/core/error.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

const char* kHeader = "step,time,iterations,error,converged,contacts,active,colours,serial,max_penetration\n";

fs::path write_log(const std::string& name, const std::string& rows) {
  const fs::path dir = fs::temp_directory_path() / ("granflow_convergence_" + std::to_string(::getpid()) + "_" + name);
  fs::create_directories(dir);
  std::ofstream(dir / "solver.csv") << "# contact dynamics, one row per step\n" << kHeader << rows;
  return dir / "solver.csv";
}

// Sweeps 5, 40, 310, 1000 (capped), 64 at t = 0.1 … 0.5.
const char* kRows =
    "1,0.1,5,0,1,100,50,2,3,0.001\n"
    "2,0.2,40,1e-4,1,110,60,2,3,0.002\n"
    "3,0.3,310,1.6e-4,1,120,70,2,3,0.004\n"
    "4,0.4,1000,3e-3,0,130,80,2,3,0.003\n"
    "5,0.5,64,1e-4,1,140,90,2,3,0.001\n";

TEST(ConvergenceStats, CountsTheWholeLog) {
  const ConvergenceStats s = convergence_stats(write_log("whole", kRows), {});
  EXPECT_EQ(s.steps, 5u);
  EXPECT_DOUBLE_EQ(s.mean_sweeps, (5 + 40 + 310 + 1000 + 64) / 5.0);
  EXPECT_EQ(s.max_sweeps, 1000);
  EXPECT_DOUBLE_EQ(s.max_sweeps_time, 0.4);
  EXPECT_EQ(s.over_budget, 2u);  // 310 and 1000 > 300
  EXPECT_EQ(s.capped, 1u);
  EXPECT_DOUBLE_EQ(s.mean_contacts, 120.0);
  EXPECT_DOUBLE_EQ(s.mean_active, 70.0);
  EXPECT_DOUBLE_EQ(s.max_penetration, 0.004);
  // bins [2^(b-1), 2^b): 5 -> b = 3, 40 -> 6, 64 -> 7, 310 -> 9, 1000 -> 10
  for (std::size_t b = 0; b < s.histogram.size(); ++b) {
    const bool filled = b == 3 || b == 6 || b == 7 || b == 9 || b == 10;
    EXPECT_EQ(s.histogram[b], filled ? 1u : 0u) << "bin " << b;
  }
}

TEST(ConvergenceStats, CountsOnlyTheWindowAndItsBudget) {
  ConvergenceWindow w;
  w.from = 0.2;
  w.to = 0.3;
  w.budget = 40;  // 40 is not over it, 310 is
  const ConvergenceStats s = convergence_stats(write_log("window", kRows), w);
  EXPECT_EQ(s.steps, 2u);
  EXPECT_DOUBLE_EQ(s.first_time, 0.2);
  EXPECT_DOUBLE_EQ(s.last_time, 0.3);
  EXPECT_DOUBLE_EQ(s.mean_sweeps, 175.0);
  EXPECT_EQ(s.over_budget, 1u);
  EXPECT_EQ(s.capped, 0u);
  const std::string text = format_convergence(s, w);
  EXPECT_NE(text.find("mean 175.0, max 310"), std::string::npos) << text;
  EXPECT_NE(text.find("[32-63]:1 [256-511]:1"), std::string::npos) << text;
}

std::string error_of(const fs::path& file, const ConvergenceWindow& w = {}) {
  try {
    convergence_stats(file, w);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ConvergenceStats, KeepsABlownUpStepAndTheSlowestOfEqualSteps) {
  const ConvergenceStats s =
      convergence_stats(write_log("nan", "1,0.1,0,0,1,10,0,2,0,0.001\n2,0.2,0,0,1,10,0,2,0,nan\n3,0.3,0,0,1,10,0,2,0,0.002\n"),
                        {});
  EXPECT_TRUE(std::isnan(s.max_penetration));
  EXPECT_EQ(s.max_sweeps, 0);
  EXPECT_DOUBLE_EQ(s.max_sweeps_time, 0.1);  // the first of the steps that tie
}

TEST(ConvergenceStats, NamesTheBadLineAndTheEmptyWindow) {
  // line 1 comment, 2 header, 3 and 4 rows
  const std::string bad = error_of(write_log("bad", "1,0.1,5,0,1,100,50,2,3,0\n2,0.2,4.5,0,1,100,50,2,3,0\n"));
  EXPECT_NE(bad.find("solver.csv:4"), std::string::npos) << bad;
  EXPECT_NE(bad.find("iterations"), std::string::npos) << bad;
  const std::string text = error_of(write_log("text", "1,0.1,five,0,1,100,50,2,3,0\n"));
  EXPECT_NE(text.find("solver.csv:3"), std::string::npos) << text;
  const std::string time = error_of(write_log("time", "1,0.1,5,0,1,100,50,2,3,0\n2,nan,5,0,1,100,50,2,3,0\n"));
  EXPECT_NE(time.find("solver.csv:4"), std::string::npos) << time;
  const std::string contacts = error_of(write_log("contacts", "1,0.1,5,0,1,100,50,2,3,0\n2,0.2,5,0,1,nan,50,2,3,0\n"));
  EXPECT_NE(contacts.find("solver.csv:4: column 'contacts': 'nan' is not a finite number"), std::string::npos)
      << contacts;
  const std::string active = error_of(write_log("active", "1,0.1,5,0,1,100,150,2,3,0\n"));
  EXPECT_NE(active.find("solver.csv:3: columns 'contacts' and 'active'"), std::string::npos) << active;
  ConvergenceWindow late;
  late.from = 10.0;
  const std::string empty = error_of(write_log("empty", kRows), late);
  EXPECT_NE(empty.find("no step between"), std::string::npos) << empty;
  EXPECT_NE(error_of(fs::temp_directory_path() / "granflow_convergence_none" / "no_such.csv").find("cannot open"),
            std::string::npos);
}

// With a shadow solve's columns, its figures over the same steps and the step-by-step
// comparison, counted by hand: shadow sweeps 5, 60, 200, 1000 (capped), 64 against the
// run's 5, 40, 310, 1000, 64.
TEST(ConvergenceStats, ShadowColumnsAreComparedStepByStep) {
  const fs::path dir = fs::temp_directory_path() / ("granflow_convergence_" + std::to_string(::getpid()) + "_shadow");
  fs::create_directories(dir);
  std::ofstream(dir / "solver.csv")
      << "step,time,iterations,error,converged,contacts,active,colours,serial,max_penetration,shadow_iterations,"
         "shadow_error,shadow_converged,solve_seconds,shadow_seconds\n"
         "1,0.1,5,0,1,100,50,2,3,0.001,5,0,1,0.001,0.002\n"
         "2,0.2,40,1e-4,1,110,60,2,3,0.002,60,1e-4,1,0.002,0.003\n"
         "3,0.3,310,1.6e-4,1,120,70,2,3,0.004,200,1e-4,1,0.003,0.004\n"
         "4,0.4,1000,3e-3,0,130,80,2,3,0.003,1000,2e-3,0,0.004,0.005\n"
         "5,0.5,64,1e-4,1,140,90,2,3,0.001,64,1e-4,1,0.005,0.006\n";
  const ConvergenceStats s = convergence_stats(dir / "solver.csv", {});
  ASSERT_TRUE(s.has_shadow);
  EXPECT_DOUBLE_EQ(s.shadow_mean_sweeps, (5 + 60 + 200 + 1000 + 64) / 5.0);
  EXPECT_EQ(s.shadow_max_sweeps, 1000);
  EXPECT_EQ(s.shadow_over_budget, 1u);
  EXPECT_EQ(s.shadow_capped, 1u);
  EXPECT_EQ(s.shadow_fewer, 1u);
  EXPECT_EQ(s.shadow_more, 1u);
  EXPECT_NEAR(s.solve_ms, 3.0, 1e-12);   // (1 + 2 + 3 + 4 + 5) ms / 5
  EXPECT_NEAR(s.shadow_ms, 4.0, 1e-12);
  const std::string text = format_convergence(s, {});
  EXPECT_NE(text.find("shadow solve, same steps: mean 265.8, max 1000"), std::string::npos) << text;
  EXPECT_NE(text.find("fewer sweeps than the run on 1 steps, more on 1"), std::string::npos) << text;
  EXPECT_NE(text.find("3.000 ms the run's sweeps, 4.000 ms the shadow's, its copies included (1.33x)"), std::string::npos) << text;
  EXPECT_FALSE(convergence_stats(write_log("no_shadow", kRows), {}).has_shadow);

  // a shadow's columns come together
  std::ofstream(dir / "half.csv") << "step,time,iterations,error,converged,contacts,active,colours,serial,"
                                     "max_penetration,shadow_iterations\n1,0.1,5,0,1,100,50,2,3,0.001,5\n";
  EXPECT_THROW(convergence_stats(dir / "half.csv", {}), InputError);
  std::ofstream(dir / "one_time.csv")
      << "step,time,iterations,error,converged,contacts,active,colours,serial,max_penetration,shadow_iterations,"
         "shadow_error,shadow_converged,solve_seconds\n1,0.1,5,0,1,100,50,2,3,0.001,5,0,1,0.001\n";
  EXPECT_THROW(convergence_stats(dir / "one_time.csv", {}), InputError);
}

}  // namespace
}  // namespace granflow
