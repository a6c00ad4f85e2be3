// The `granflow run` command end to end: restart bit-exactness through the CLI, the
// blow-up guard (message, exit code, checkpoint of the last good state), bad input.
#include <gtest/gtest.h>

#include <cstdlib>
#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <unistd.h>

#include <fmt/format.h>

#include "granflow/io/checkpoint.hpp"
#include "../support/background_granflow.hpp"
#include "../support/read_text.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("granflow_cli_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string config(const fs::path& out, double duration, const std::string& extra = "",
                   const std::string& run_extra = "") {
  return fmt::format(R"([run]
seed = 3
duration = {}
{}
[contact]
kn = 1.0e4
[chute]
n_grains = 120
lx = 8.0
width = 5.0
theta_deg = 35.0
initial_speed = 3.0
[chute.base]
pour_layers = 1.5
pour_time = 2.0
[output]
dir = "{}"
progress = "none"
thermo_interval = 0.05
snapshot_interval = 0.25
checkpoint_interval = 0
{}
)",
                     duration, run_extra, out.string(), extra);
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

struct Result {
  int code;
  std::string output;
};

Result granflow(const std::string& args, const fs::path& dir) {
  const fs::path log = dir / "log.txt";
  const std::string cmd = fmt::format("{} {} > {} 2>&1", GRANFLOW_BINARY, args, log.string());
  const int status = std::system(cmd.c_str());
  return {WEXITSTATUS(status), test::read_text(log)};
}

// The grain states of two runs' final checkpoints agree bit for bit, and so do their
// thermo logs.
void expect_same_state(const fs::path& dir_a, const fs::path& dir_b) {
  const World a = read_checkpoint(dir_a / "checkpoint.gfc").world;
  const World b = read_checkpoint(dir_b / "checkpoint.gfc").world;
  ASSERT_EQ(a.step, b.step);
  ASSERT_EQ(a.particles.n_real, b.particles.n_real);
  EXPECT_EQ(std::memcmp(&a.time, &b.time, sizeof(double)), 0);
  const auto same = [](const std::vector<Vec3>& u, const std::vector<Vec3>& v, std::size_t n) {
    return std::memcmp(u.data(), v.data(), n * sizeof(Vec3)) == 0;
  };
  const std::size_t n = a.particles.n_real;
  EXPECT_TRUE(same(a.particles.pos, b.particles.pos, n));
  EXPECT_TRUE(same(a.particles.vel, b.particles.vel, n));
  EXPECT_TRUE(same(a.particles.omega, b.particles.omega, n));
  EXPECT_TRUE(same(a.particles.force, b.particles.force, n));
  EXPECT_TRUE(same(a.list.shear, b.list.shear, a.list.shear.size()));
  EXPECT_EQ(a.particles.id, b.particles.id);
  EXPECT_EQ(test::read_text(dir_a / "thermo.csv"), test::read_text(dir_b / "thermo.csv"));
}

TEST(RunCli, RestartIsBitIdentical) {
  const fs::path dir = scratch("restart");
  write(dir / "long.toml", config(dir / "long", 0.6));
  write(dir / "half.toml", config(dir / "half", 0.3));
  write(dir / "resumed.toml", config(dir / "resumed", 0.6));
  ASSERT_EQ(granflow("run " + (dir / "long.toml").string(), dir).code, 0);
  ASSERT_EQ(granflow("run " + (dir / "half.toml").string(), dir).code, 0);
  const Result r = granflow(
      fmt::format("run {} --restart {}", (dir / "resumed.toml").string(), (dir / "half" / "checkpoint.gfc").string()),
      dir);
  ASSERT_EQ(r.code, 0) << r.output;
  // (The checkpoint files themselves differ by the snapshot list: the interrupted run also
  // wrote a snapshot at its end, t = T.)
  expect_same_state(dir / "long", dir / "resumed");
  EXPECT_TRUE(fs::exists(dir / "long" / "grains.pvd"));
  EXPECT_FALSE(fs::exists(dir / "long" / "checkpoint.gfc.tmp"));
}

TEST(RunCli, RunawaySpeedStopsWithCheckpointOfLastGoodState) {
  const fs::path dir = scratch("speed");
  // Grains start with rms speed 3 and fall: a speed limit of 6 is crossed within a few
  // tenths of a time unit, after the guard has stored a good state.
  write(dir / "c.toml", config(dir / "out", 2.0, "[safety]\nmax_speed = 6.0\n", "guard_interval = 0.01"));
  const Result r = granflow("run " + (dir / "c.toml").string(), dir);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("safety.max_speed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("grain "), std::string::npos) << r.output;
  const LoadedCheckpoint ck = read_checkpoint(dir / "out" / "blowup_last_good.gfc");
  double vmax = 0.0;
  for (std::size_t i = 0; i < ck.world.particles.n_real; ++i)
    vmax = std::max(vmax, std::sqrt(norm2(ck.world.particles.vel[i])));
  EXPECT_LE(vmax, 6.0);
  EXPECT_GT(ck.world.step, 0u);
}

TEST(RunCli, HugeOverlapStopsTheRun) {
  const fs::path dir = scratch("overlap");
  write(dir / "c.toml", config(dir / "out", 1.0, "[safety]\nmax_overlap = 1e-6\n"));
  const Result r = granflow("run " + (dir / "c.toml").string(), dir);
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("overlap"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "blowup_last_good.gfc"));
}

TEST(RunCli, BadConfigIsRejectedBeforeAnyWork) {
  const fs::path dir = scratch("bad");
  std::string text = config(dir / "out", 1.0);
  text.replace(text.find("theta_deg = 35.0"), 16, "theta_deg = 95.0");
  write(dir / "c.toml", text);
  const Result r = granflow("run " + (dir / "c.toml").string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("chute.theta_deg"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(RunCli, CorruptRestartFileIsRejected) {
  const fs::path dir = scratch("corrupt");
  write(dir / "c.toml", config(dir / "out", 1.0));
  write(dir / "bad.gfc", "GFCKPT but not really a checkpoint");
  const Result r = granflow(fmt::format("run {} --restart {}", (dir / "c.toml").string(), (dir / "bad.gfc").string()), dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.gfc"), std::string::npos) << r.output;
}

TEST(RunCli, OutputDirThatIsAFileIsRejectedBeforeAnyWork) {
  const fs::path dir = scratch("dir_is_file");
  write(dir / "taken", "a file, not a directory");
  write(dir / "c.toml", config(dir / "taken", 1.0));
  Result r = granflow("run " + (dir / "c.toml").string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("output.dir: '" + (dir / "taken").string() + "' exists and is not a directory"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("building chute"), std::string::npos) << r.output;
  write(dir / "c.toml", config(dir / "taken" / "sub", 1.0));
  r = granflow("run " + (dir / "c.toml").string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("is not a directory"), std::string::npos) << r.output;
}

TEST(RunCli, NegativeThreadCountIsRejected) {
  const fs::path dir = scratch("threads");
  write(dir / "c.toml", config(dir / "out", 0.1));
  const Result r = granflow("run " + (dir / "c.toml").string() + " --threads -5", dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--threads"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(RunCli, DurationOfMoreStepsThanACounterHoldsIsRejected) {
  const fs::path dir = scratch("long_duration");
  std::string text = config(dir / "out", 1.0);
  text.replace(text.find("duration = 1"), 12, "duration = 1e20");
  write(dir / "c.toml", text);
  const Result r = granflow("run " + (dir / "c.toml").string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("run.duration: 1e+20 is"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(RunCli, RefusedRestartLeavesItsDirectoryAsItWas) {
  const fs::path dir = scratch("refused_restart");
  const std::string measure = "checkpoint_interval = 0.2\n[measure]\nenabled = true\nsample_interval = 0.02\nsfd_window = 0.4\n";
  std::string first = config(dir / "out", 0.4, "");
  first.replace(first.find("checkpoint_interval = 0\n"), 24, measure);
  write(dir / "a.toml", first);
  ASSERT_EQ(granflow("run " + (dir / "a.toml").string(), dir).code, 0);
  const std::string config_before = test::read_text(dir / "out" / "config.toml");
  const std::string thermo_before = test::read_text(dir / "out" / "thermo.csv");
  std::string second = first;
  second.replace(second.find("sfd_window = 0.4"), 16, "sfd_window = 0.8");
  write(dir / "b.toml", second);
  const std::string restart = fmt::format("--restart {}", (dir / "out" / "checkpoint.gfc").string());
  Result r = granflow(fmt::format("run {} {}", (dir / "b.toml").string(), restart), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("the [measure] settings differ from those of the checkpoint " +
                          (dir / "out" / "checkpoint.gfc").string()),
            std::string::npos)
      << r.output;
  EXPECT_EQ(test::read_text(dir / "out" / "config.toml"), config_before);
  EXPECT_EQ(test::read_text(dir / "out" / "thermo.csv"), thermo_before);
  r = granflow(fmt::format("run {} {} -o {}", (dir / "b.toml").string(), restart, (dir / "elsewhere").string()), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_FALSE(fs::exists(dir / "elsewhere"));
}

TEST(RunCli, FreshRunRemovesAnEarlierRunsProducts) {
  const fs::path dir = scratch("earlier_products");
  const fs::path out = dir / "out";
  fs::create_directories(out / "profiles");
  fs::create_directories(out / "snapshots");
  for (const fs::path& f : {out / "profiles" / "profile_z.csv", out / "profiles" / "measure.json", out / "summary.json",
                            out / "snapshots" / "grains_0000099999.vtu", out / "blowup_last_good.gfc",
                            out / "solver.csv"})
    write(f, "an earlier run's");
  write(out / "notes.txt", "the user's");
  write(out / "snapshots" / "camera.pvsm", "the user's");
  write(dir / "c.toml", config(out, 0.1));
  ASSERT_EQ(granflow("run " + (dir / "c.toml").string(), dir).code, 0);
  EXPECT_FALSE(fs::exists(out / "profiles"));  // no [measure]: nothing of its own there
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "snapshots" / "grains_0000099999.vtu"));
  EXPECT_FALSE(fs::exists(out / "blowup_last_good.gfc"));
  EXPECT_FALSE(fs::exists(out / "solver.csv"));  // a soft-sphere run writes none of its own
  EXPECT_EQ(test::read_text(out / "notes.txt"), "the user's");
  EXPECT_EQ(test::read_text(out / "snapshots" / "camera.pvsm"), "the user's");
  EXPECT_TRUE(fs::exists(out / "checkpoint.gfc"));
}

// Mistakes on the command line exit 2 with the option named, as a bad config does: NaN
// passed CLI11's range checks, and an output path that is a file (or empty) was a
// filesystem error (exit 1) or silently the config's own.
TEST(RunCli, CommandLineMistakesAreInputErrors) {
  const fs::path dir = scratch("command_line");
  write(dir / "c.toml", config(dir / "out", 0.1));
  write(dir / "a_file", "not a directory");
  const std::string file = (dir / "a_file").string();
  const struct {
    std::string args, fragment;
  } cases[] = {
      {"run " + (dir / "c.toml").string() + " -o ''", "-o: must name a path"},
      {"run " + (dir / "c.toml").string() + " -o " + file, "(-o) exists and is not a directory"},
      {"export --lammps " + (dir / "none.gfc").string() + " -o " + file, "(-o) exists and is not a directory"},
      {"compare " + dir.string() + " " + dir.string() + " -o " + dir.string(), "(-o) is a directory, not a file"},
      {"convergence " + dir.string() + " --from nan", "--from: must be a finite number, got nan"},
      {"compare " + dir.string() + " " + dir.string() + " --min-phi nan", "--min-phi: must be a finite number"},
      {"bench --kn inf --steps 1", "--kn: must be a finite number, got inf"},
      {"run --no-such-option", "--no-such-option"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const Result r = granflow(c.args, dir);
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(c.fragment), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
  EXPECT_EQ(test::read_text(dir / "a_file"), "not a directory");
}

// The exported granflow.toml writes the incline as the config gave it (30, not the
// 29.999999999999996 that atan2 gives back), and it still rebuilds the same gravity.
TEST(RunCli, ExportWritesTheInclineAsGiven) {
  const fs::path dir = scratch("export_theta");
  std::string c = config(dir / "out", 0.1);
  c.replace(c.find("theta_deg = 35.0"), 16, "theta_deg = 30.0");
  write(dir / "c.toml", c);
  ASSERT_EQ(granflow("run " + (dir / "c.toml").string(), dir).code, 0);
  const Result r = granflow(fmt::format("export --lammps {} -o {}", (dir / "out" / "checkpoint.gfc").string(),
                                        (dir / "ex").string()),
                            dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(test::read_text(dir / "ex" / "granflow.toml").find("theta_deg = 30.0 "), std::string::npos)
      << test::read_text(dir / "ex" / "granflow.toml");
}

// A state without a granflow config of its own (a contact-dynamics chute: its dt is no
// t_c / integer) exported into a directory of an earlier export removes that export's
// granflow.toml, which would describe the other state beside the new data file.
TEST(RunCli, ExportRemovesAnEarlierExportsConfig) {
  const fs::path dir = scratch("export_stale");
  write(dir / "md.toml", config(dir / "md", 0.1));
  write(dir / "cd.toml", config(dir / "cd", 0.02, "", "method = \"contact_dynamics\""));
  ASSERT_EQ(granflow("run " + (dir / "md.toml").string(), dir).code, 0);
  ASSERT_EQ(granflow("run " + (dir / "cd.toml").string(), dir).code, 0);
  const auto exported = [&](const char* run) {
    return granflow(fmt::format("export --lammps {} -o {}", (dir / run / "checkpoint.gfc").string(), (dir / "ex").string()),
                    dir);
  };
  ASSERT_EQ(exported("md").code, 0);
  ASSERT_TRUE(fs::exists(dir / "ex" / "granflow.toml"));
  const Result r = exported("cd");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("no granflow.toml (the one of an earlier export removed)"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "ex" / "granflow.toml"));
  EXPECT_TRUE(fs::exists(dir / "ex" / "data.lammps"));
}

// A restart that would record another run in config.toml (another grain count), or that
// ends before its checkpoint, and a run shorter than a step, are refused, naming the key.
TEST(RunCli, RestartsAndRunsThatWouldDoNothingOrMisrecordAreRefused) {
  const fs::path dir = scratch("misrecord");
  write(dir / "a.toml", config(dir / "out", 0.2));
  ASSERT_EQ(granflow("run " + (dir / "a.toml").string(), dir).code, 0);
  const std::string restart = fmt::format("--restart {}", (dir / "out" / "checkpoint.gfc").string());
  std::string more = config(dir / "more", 0.4);
  more.replace(more.find("n_grains = 120"), 14, "n_grains = 130");
  write(dir / "more.toml", more);
  Result r = granflow(fmt::format("run {} {}", (dir / "more.toml").string(), restart), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("chute.n_grains: is 130 in the config but checkpoint"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("holds 120 flowing grains"), std::string::npos) << r.output;
  write(dir / "short.toml", config(dir / "short", 0.1));
  r = granflow(fmt::format("run {} {}", (dir / "short.toml").string(), restart), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("run.duration: 0.1 ends at step"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "short"));
  write(dir / "none.toml", config(dir / "none", 1e-9));
  r = granflow("run " + (dir / "none.toml").string(), dir);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("run.duration: 1e-09 is under half a step"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "none"));
}

// Starts `granflow run` on `toml` in the background (one thread), its output into `log`,
// and waits up to a minute for `text` to appear there; then kills it. True if the text
// appeared. --stop-with-parent: should this test die first, the run stops with it.
bool appears_while_running(const fs::path& toml, const fs::path& log, const std::string& text) {
  const test::BackgroundGranflow run({"run", toml.string(), "--threads", "1", "--stop-with-parent"}, log);
  return run.started() && run.wait_for(text, 60.0);
}

// A run's messages reach a log file as they are printed, not when the run ends (the first
// paper chute's log stayed empty for hours), and lines come every progress_interval
// seconds even far from a tenth of the run.
TEST(RunCli, LogFileShowsTheRunWhileItGoes) {
  const fs::path dir = scratch("live_log");
  std::string quiet = config(dir / "quiet", 1.0e4);  // progress = "none"
  quiet.replace(quiet.find("snapshot_interval = 0.25"), 24, "snapshot_interval = 0.0");
  write(dir / "quiet.toml", quiet);
  EXPECT_TRUE(appears_while_running(dir / "quiet.toml", dir / "quiet.log", "collision time t_c"))
      << test::read_text(dir / "quiet.log");
  std::string lines = config(dir / "lines", 1.0e4);
  lines.replace(lines.find("snapshot_interval = 0.25"), 24, "snapshot_interval = 0.0");
  lines.replace(lines.find("progress = \"none\""), 17, "progress = \"lines\"\nprogress_interval = 0.2");
  write(dir / "lines.toml", lines);
  EXPECT_TRUE(appears_while_running(dir / "lines.toml", dir / "lines.log", "  0%  step ")) << test::read_text(dir / "lines.log");
}

// SIGTERM (from `kill`, a batch system's time limit or `timeout`) stops a run at the next
// step with a checkpoint and exit status 143, and the restart from that checkpoint ends with
// the same bits as a run never stopped. Without the handler the run dies with no checkpoint
// (checkpoint_interval = 0 here).
TEST(RunCli, ATermStopsTheRunAtACheckpointThatContinuesBitForBit) {
  const fs::path dir = scratch("term_" + std::to_string(::getpid()));
  write(dir / "long.toml", config(dir / "stopped", 1.0e4));
  test::BackgroundGranflow run({"run", (dir / "long.toml").string(), "--threads", "1"}, dir / "stopped.log");
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(run.wait_for("collision time t_c", 60.0)) << run.log();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  run.signal(SIGTERM);
  run.signal(SIGTERM);  // as GNU timeout does: to the process, then to its group
  EXPECT_EQ(run.exit_code(), 128 + SIGTERM) << run.log();
  const LoadedCheckpoint ck = read_checkpoint(dir / "stopped" / "checkpoint.gfc");
  EXPECT_GT(ck.world.step, 0u);
  EXPECT_NE(run.log().find(fmt::format("stopped by SIGTERM at step {} ", ck.world.step)), std::string::npos)
      << run.log();
  EXPECT_FALSE(fs::exists(dir / "stopped" / "checkpoint.gfc.tmp"));

  // Both end half a time unit after the stop: one straight through, one from the stop.
  const double end = ck.world.time + 0.5;
  write(dir / "straight.toml", config(dir / "straight", end));
  write(dir / "resumed.toml", config(dir / "stopped", end));
  ASSERT_EQ(granflow("run " + (dir / "straight.toml").string() + " --threads 1", dir).code, 0);
  const Result r = granflow(fmt::format("run {} --threads 1 --restart {}", (dir / "resumed.toml").string(),
                                        (dir / "stopped" / "checkpoint.gfc").string()),
                            dir);
  ASSERT_EQ(r.code, 0) << r.output;
  expect_same_state(dir / "straight", dir / "stopped");
}

// A stop during the pour of the chute's base (which has no state to checkpoint) ends the run
// at once with nothing written, instead of after the whole pour.
TEST(RunCli, AStopDuringThePourEndsTheRunAtOnce) {
  const fs::path dir = scratch("pour_stop_" + std::to_string(::getpid()));
  std::string text = config(dir / "out", 10.0);
  text.replace(text.find("pour_time = 2.0"), 15, "pour_time = 1.0e5");  // a pour of hours
  write(dir / "pour.toml", text);
  test::BackgroundGranflow run({"run", (dir / "pour.toml").string(), "--threads", "1"}, dir / "pour.log");
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(run.wait_for("building chute", 60.0)) << run.log();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto sent = std::chrono::steady_clock::now();
  run.signal(SIGTERM);
  EXPECT_EQ(run.exit_code(), 128 + SIGTERM) << run.log();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count(), 30.0);
  EXPECT_NE(run.log().find("stopped by SIGTERM while the scene's bumpy walls were poured: nothing written"),
            std::string::npos)
      << run.log();
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace granflow
