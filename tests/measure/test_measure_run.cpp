// A run with [measure]: it stops at t_SFD + averaging_duration, writes the four files of
// profiles/ in their documented formats, and a run restarted from a checkpoint taken
// during the averaging writes byte-identical profiles (the accumulators are checkpointed).
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "granflow/core/error.hpp"
#include "granflow/io/config.hpp"
#include "granflow/run/simulation.hpp"
#include "../support/read_text.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

std::string config(const fs::path& dir, double duration) {
  return "[run]\nduration = " + std::to_string(duration) +
         "\n[contact]\nkn = 1.0e4\n[chute]\nn_grains = 100\ntheta_deg = 38.0\nlx = 8.0\nwidth = 5.0\n"
         "initial_speed = 0.0\n[chute.base]\npour_time = 4.0\n[output]\ndir = \"" +
         dir.string() +
         "\"\nsnapshot_interval = 0.0\ncheckpoint_interval = 0.0\nprogress = \"none\"\n"
         "[measure]\nenabled = true\nsfd_window = 1.0\nsfd_tolerance = 10.0\nsfd_sigmas = 100.0\n"
         "averaging_duration = 1.0\nsample_interval = 0.02\n";
}

// The first line that does not start with '#'.
std::string header_of(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  while (std::getline(in, line) && line.starts_with('#')) {
  }
  return line;
}

TEST(MeasureRun, StopsAfterAveragingAndRestartsBitIdentically) {
  const fs::path root = fs::temp_directory_path() / "granflow_test_measure_run";
  fs::remove_all(root);
  std::ostringstream log;
  const RunOutcome whole = run_simulation(parse_config(config(root / "whole", 10.0), "whole"), std::nullopt, log);
  ASSERT_FALSE(whole.blew_up) << whole.message;
  const fs::path p = root / "whole" / "profiles";
  const std::string json = test::read_text(p / "measure.json");
  EXPECT_NE(json.find("\"sfd_reached\":true"), std::string::npos) << json;
  // SFD after the window (1), averaging 1: the run ends at t_SFD + 1, not at run.duration = 10
  const std::size_t at = log.str().find("reached at t = ");
  ASSERT_NE(at, std::string::npos) << log.str();
  const double t_sfd = std::stod(log.str().substr(at + 15));
  EXPECT_GE(t_sfd, 1.0);
  EXPECT_LT(t_sfd, 5.0);
  std::ostringstream().swap(log);

  EXPECT_EQ(header_of(test::read_text(p / "profile_z.csv")),
            "z,phi,phi_err,vx,vx_err,vy,vy_err,vz,vz_err,Txx,Txx_err,Tyy,Tyy_err,Tzz,Tzz_err,Txz,Txz_err,T,T_err,"
            "gamma_dot,gamma_dot_err");
  EXPECT_EQ(header_of(test::read_text(p / "profile_yz.csv")),
            "y,z,phi,vx,vx_err,T,T_err,vx_over_mean,vx_over_mean_err,T_over_mean,T_over_mean_err");
  EXPECT_EQ(header_of(test::read_text(p / "wall_z.csv")),
            "z,side,sigma_yy,sigma_yy_err,sigma_yx,sigma_yx_err,sigma_yz,sigma_yz_err,mu_tau,mu_tau_err,mu_tau_x,"
            "mu_tau_x_err,vx_w,vx_w_err,Txx_w,Txx_w_err,slip,slip_err,samples");
  EXPECT_EQ(test::read_text(p / "profile_z.csv").find("nan"), std::string::npos);
  EXPECT_EQ(test::read_text(p / "wall_z.csv").find("nan"), std::string::npos);
  EXPECT_NEAR(static_cast<double>(whole.steps_taken) * 0.000319796, t_sfd + 1.0, 0.001);

  // the same run cut in the middle of the averaging, then restarted to the end
  const SimulationSpec first = parse_config(config(root / "split", t_sfd + 0.5), "split");
  ASSERT_FALSE(run_simulation(first, std::nullopt, log).blew_up);
  const SimulationSpec rest = parse_config(config(root / "split", 10.0), "split");
  ASSERT_FALSE(run_simulation(rest, root / "split" / "checkpoint.gfc", log).blew_up);
  for (const char* f : {"profile_z.csv", "profile_yz.csv", "wall_z.csv", "measure.json"}) {
    EXPECT_EQ(test::read_text(p / f), test::read_text(root / "split" / "profiles" / f)) << f;
  }
  // a restart must keep the [measure] settings its accumulators were made with
  SimulationSpec changed = rest;
  changed.measure.bin_width = 0.5;
  try {
    run_simulation(changed, root / "split" / "checkpoint.gfc", log);
    FAIL() << "restarted with another bin width";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "measure");
  }
  // ... unless it starts the measurement afresh: detection from the restart on, then the
  // averaging, with the new bin width
  std::ostringstream().swap(log);
  changed.output.dir = (root / "afresh").string();
  const RunOutcome afresh = run_simulation(changed, root / "split" / "checkpoint.gfc", log, true);
  ASSERT_FALSE(afresh.blew_up) << afresh.message;
  const std::size_t from = log.str().find("(t = ");  // "restarting from ... (t = ...)": the split run's end
  ASSERT_NE(from, std::string::npos) << log.str();
  const double t_restart = std::stod(log.str().substr(from + 5));
  EXPECT_NEAR(t_restart, t_sfd + 1.0, 0.001);
  EXPECT_NE(log.str().find("SFD detection and averaging start afresh at t = "), std::string::npos) << log.str();
  const std::size_t again = log.str().find("reached at t = ");
  ASSERT_NE(again, std::string::npos) << log.str();
  const double t_sfd_again = std::stod(log.str().substr(again + 15));
  EXPECT_GE(t_sfd_again, t_restart + 1.0 - 1e-3);  // a whole window after the restart
  EXPECT_NEAR(static_cast<double>(afresh.steps_taken) * 0.000319796, t_sfd_again + 1.0 - t_restart, 0.001);
  const std::string afresh_json = test::read_text(root / "afresh" / "profiles" / "measure.json");
  EXPECT_NE(afresh_json.find("\"bin_width\":0.5"), std::string::npos) << afresh_json;
  // afresh with nothing to measure, or with an unsteady fallback that would average at once
  SimulationSpec at_end = changed;
  at_end.run.duration = t_restart;
  SimulationSpec early_fallback = changed;
  early_fallback.measure.unsteady_averaging_start = t_restart + 0.5;  // before restart + sfd_window (1)
  for (const auto& [spec, key] : {std::pair{at_end, "run.duration"},
                                  std::pair{early_fallback, "measure.unsteady_averaging_start"}}) {
    try {
      run_simulation(spec, root / "split" / "checkpoint.gfc", log, true);
      ADD_FAILURE() << "accepted, " << key;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), key) << e.what();
    }
  }
  try {
    run_simulation(rest, std::nullopt, log, true);
    FAIL() << "measured afresh without a restart";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "--measure-afresh");
  }
  fs::remove_all(root);
}

TEST(MeasureRun, NeverSteadyReportsIt) {
  const fs::path root = fs::temp_directory_path() / "granflow_test_measure_never";
  fs::remove_all(root);
  std::string c = config(root, 0.5);  // shorter than the SFD window
  std::ostringstream log;
  ASSERT_FALSE(run_simulation(parse_config(c, "never"), std::nullopt, log).blew_up);
  const std::string json = test::read_text(root / "profiles" / "measure.json");
  EXPECT_NE(json.find("\"sfd_reached\":false"), std::string::npos) << json;
  EXPECT_NE(log.str().find("never reached"), std::string::npos);
  EXPECT_FALSE(fs::exists(root / "profiles" / "profile_z.csv"));
  fs::remove_all(root);
}

// A flow that never settles can still be averaged when asked: from unsteady_averaging_start
// for averaging_duration, with every output saying it was not steady.
TEST(MeasureRun, UnsteadyAveragingWhenAskedAndLabelled) {
  const fs::path root = fs::temp_directory_path() / "granflow_test_measure_unsteady";
  fs::remove_all(root);
  std::string c = config(root, 10.0);
  const std::size_t w = c.find("sfd_window = 1.0");
  c.replace(w, 16, "sfd_window = 20.0");  // longer than the run: the SFD state never comes
  c += "unsteady_averaging_start = 0.5\n";
  std::ostringstream log;
  const RunOutcome out = run_simulation(parse_config(c, "unsteady"), std::nullopt, log);
  ASSERT_FALSE(out.blew_up) << out.message;
  const std::string json = test::read_text(root / "profiles" / "measure.json");
  EXPECT_NE(json.find("\"sfd_reached\":false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"unsteady\":true"), std::string::npos) << json;
  // one sample every 63 steps of 0.000319796 (0.02 rounded to whole steps) over 1.0: 49
  EXPECT_NE(json.find("\"samples\":49,"), std::string::npos) << json;
  EXPECT_NE(log.str().find("labelled unsteady"), std::string::npos) << log.str();
  EXPECT_NE(test::read_text(root / "profiles" / "profile_z.csv").find("UNSTEADY"), std::string::npos);
  // it ends after the averaging (t = 0.5 + 1.0), not at run.duration = 10
  EXPECT_NEAR(static_cast<double>(out.steps_taken) * 0.000319796, 1.5, 0.03);
  fs::remove_all(root);
}

TEST(MeasureConfig, KeysAreValidatedByName) {
  try {
    parse_config("[measure]\nenabled = true\nbin_width = -0.1\n", "bad.toml");
    FAIL() << "accepted a negative bin width";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "measure.bin_width");
  }
  try {
    parse_config("[measure]\nenabled = 1\n", "bad.toml");
    FAIL() << "accepted an integer for a boolean";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "measure.enabled");
  }
  try {
    parse_config("[measure]\nsfd_window = 0.5\n", "bad.toml");  // < 16 samples of 0.05
    FAIL() << "accepted a window of 10 samples";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "measure.sfd_window");
  }
  try {
    parse_config("[measure]\nunsteady_averaging_start = -1.0\n", "bad.toml");
    FAIL() << "accepted a negative start";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "measure.unsteady_averaging_start");
  }
  try {
    parse_config("[measure]\nsfd_change_sigmas = -1.0\n", "bad.toml");
    FAIL() << "accepted a negative bound";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "measure.sfd_change_sigmas");
  }
  EXPECT_EQ(parse_config("[measure]\nsfd_change_sigmas = 2.0\n", "ok.toml").measure.sfd_change_sigmas, 2.0);
  const SimulationSpec s = parse_config("[measure]\nenabled = true\nbin_width = 0.5\n", "ok.toml");
  EXPECT_TRUE(s.measure.enabled);
  EXPECT_EQ(s.measure.bin_width, 0.5);
  EXPECT_FALSE(parse_config("", "empty.toml").measure.enabled);
  const SimulationSpec back = parse_config(to_toml(s), "resolved.toml");  // the resolved config round-trips
  EXPECT_TRUE(back.measure.enabled);
  EXPECT_EQ(back.measure.bin_width, 0.5);
}

}  // namespace
}  // namespace granflow
