// `granflow reproduce` end to end on a tiny two-run sweep: it runs both, writes the report
// with its claims table, skips finished runs when started again, continues a run from its
// checkpoint when only the finish marker is missing (and afresh when that checkpoint is
// unusable), labels runs as they stand with
// --report-only, and rejects a bad sweep before
// running anything.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "../analysis/cli_support.hpp"
#include "../support/background_granflow.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;
using test::run_granflow;

// A chute small enough to reach SFD and average in about a second.
std::string tiny_chute(double mu_pw) {
  std::ostringstream s;
  s << "[run]\nduration = 30.0\n[contact]\nkn = 1.0e4\nmu_pw = " << mu_pw
    << "\n[chute]\nn_grains = 150\ntheta_deg = 38.0\nlx = 6.0\nwidth = 4.0\ninitial_speed = 0.0\n"
       "[chute.base]\npour_layers = 1.5\npour_time = 4.0\n"
       "[output]\nsnapshot_interval = 0.0\ncheckpoint_interval = 0.0\nprogress = \"none\"\n"
       "[measure]\nenabled = true\nsfd_window = 3.0\naveraging_duration = 4.0\n";
  return s.str();
}

fs::path make_sweep(const std::string& tag, bool bad_figure = false) {
  const fs::path dir = fs::temp_directory_path() / ("granflow_reproduce_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "a.toml") << tiny_chute(0.5);
  std::ofstream(dir / "b.toml") << tiny_chute(0.3);
  std::ofstream(dir / "quick.toml") << "[run]\nduration = 25.0\n";
  std::ofstream(dir / "quick_b.toml") << "[run]\nduration = 24.0\n";
  std::ofstream(dir / "sweep.toml")
      << "[quick]\nchute = \"quick.toml\"\nshear_cell = \"quick.toml\"\n"
         "[[run]]\nname = \"a\"\nconfig = \"a.toml\"\ngeometry = \"chute\"\n"
         "[[run]]\nname = \"b\"\nconfig = \"b.toml\"\ngeometry = \"chute\"\nquick = \"quick_b.toml\"\n"
         "[[figure]]\nname = \"both\"\ncaption = \"Two tiny chutes.\"\nruns = [\"a\", \""
      << (bad_figure ? "c" : "b") << "\"]\n";
  return dir;
}

TEST(ReproduceCli, RunsReportsSkipsAndResumes) {
  const fs::path dir = make_sweep("full");
  const fs::path out = dir / "out";
  const std::string cmd = "reproduce --quick --jobs 2 --sweep " + (dir / "sweep.toml").string() + " -o " + out.string();
  const auto first = run_granflow(cmd, dir / "log1.txt");
  ASSERT_EQ(first.code, 0) << first.output;
  for (const char* run : {"a", "b"}) {
    EXPECT_TRUE(fs::exists(out / "runs" / run / "summary.json")) << run;
    EXPECT_TRUE(fs::exists(out / "runs" / run / "reproduce.done")) << run;
  }
  // The quick overlay reached the runs: a's resolved config has the geometry overlay's
  // duration, b's that of its own overlay, set over the geometry's.
  EXPECT_NE(test::read_text(out / "runs" / "a" / "input.toml").find("duration = 25"), std::string::npos);
  EXPECT_NE(test::read_text(out / "runs" / "b" / "input.toml").find("duration = 24"), std::string::npos);
  EXPECT_EQ(test::read_text(out / "runs" / "b" / "input.toml").find("duration = 25"), std::string::npos);
  const std::string report = test::read_text(out / "report.md");
  EXPECT_NE(report.find("run b alone:\n```toml\n[run]\nduration = 24.0\n```"), std::string::npos) << report;
  EXPECT_NE(report.find("| chute | Flow localised near the free surface"), std::string::npos) << report;
  EXPECT_NE(report.find("quick sweep"), std::string::npos);
  // Each run's averaging window judged from its own thermo.csv, in the runs table.
  EXPECT_NE(report.find("| steady over the averaging |"), std::string::npos) << report;
  const auto summary_a = nlohmann::json::parse(test::read_text(out / "runs" / "a" / "summary.json"));
  ASSERT_TRUE(summary_a["averaging_stationarity"]["stationary"].is_boolean()) << summary_a["averaging_stationarity"];
  EXPECT_FALSE(fs::exists(out / "report.md.tmp"));
  EXPECT_TRUE(fs::exists(out / "figures" / "both" / "vx_z.png"));
  EXPECT_NE(report.find("](figures/both/vx_z.png)"), std::string::npos);

  const std::string again = cmd + " --no-figures";
  const auto second = run_granflow(again, dir / "log2.txt");
  ASSERT_EQ(second.code, 0) << second.output;
  EXPECT_NE(second.output.find("a already finished, skipped"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("b already finished, skipped"), std::string::npos) << second.output;

  // --only picks what runs now; the report still covers every run of the sweep (it was
  // rewritten with run a alone, and b's results dropped from the claims)
  const auto only_a = run_granflow(again + " --only a", dir / "log_only.txt");
  ASSERT_EQ(only_a.code, 0) << only_a.output;
  EXPECT_NE(only_a.output.find("1 of its 2 runs"), std::string::npos) << only_a.output;
  EXPECT_EQ(only_a.output.find("b already finished"), std::string::npos) << only_a.output;
  const std::string only_report = test::read_text(out / "report.md");
  EXPECT_NE(only_report.find("| b | chute θ = 38°, μ_pw = 0.3 | finished earlier (skipped) |"), std::string::npos)
      << only_report;
  EXPECT_EQ(only_report.find("b: not finished"), std::string::npos) << only_report;

  // A kill after the end-of-run checkpoint but before the marker: the run resumes from its
  // checkpoint (which is at its end) and gives the same summary.
  const std::string summary_b = test::read_text(out / "runs" / "b" / "summary.json");
  fs::remove(out / "runs" / "b" / "reproduce.done");

  // --report-only runs nothing and labels each run as it stands: a finished run with the wall
  // time it recorded, a run without its marker as unfinished.
  const auto report_only = run_granflow(again + " --report-only", dir / "log_report.txt");
  ASSERT_EQ(report_only.code, 0) << report_only.output;
  const std::string labelled = test::read_text(out / "report.md");
  EXPECT_NE(labelled.find("| a | chute θ = 38°, μ_pw = 0.5 | finished earlier (skipped) |"), std::string::npos)
      << labelled;
  std::istringstream done(test::read_text(out / "runs" / "a" / "reproduce.done"));
  std::string checksum;
  double seconds = 0;
  done >> checksum >> seconds;
  EXPECT_EQ(checksum.size(), 16u);
  EXPECT_GT(seconds, 0.0) << "reproduce.done records the run's wall time";
  // an unfinished run's files are not its results (they may be of another config): its row
  // has no case, and the claims leave it out
  EXPECT_NE(labelled.find("| b | — | unfinished (a checkpoint; not run now) |"), std::string::npos) << labelled;
  EXPECT_NE(labelled.find("b: not finished with its current config"), std::string::npos) << labelled;
  EXPECT_EQ(report_only.output.find("resumed"), std::string::npos) << report_only.output;

  const auto third = run_granflow(again, dir / "log3.txt");
  ASSERT_EQ(third.code, 0) << third.output;
  EXPECT_NE(third.output.find("b resumed from its checkpoint"), std::string::npos) << third.output;
  EXPECT_EQ(test::read_text(out / "runs" / "b" / "summary.json"), summary_b);

  // A checkpoint the run would refuse (here: corrupted) is not called resumable: the run
  // starts afresh, says why, and being deterministic gives the same summary.
  fs::remove(out / "runs" / "b" / "reproduce.done");
  fs::resize_file(out / "runs" / "b" / "checkpoint.gfc", fs::file_size(out / "runs" / "b" / "checkpoint.gfc") - 9);
  const auto fourth = run_granflow(again, dir / "log4.txt");
  ASSERT_EQ(fourth.code, 0) << fourth.output;
  EXPECT_NE(fourth.output.find("b started afresh (its checkpoint cannot be continued: "), std::string::npos)
      << fourth.output;
  EXPECT_NE(fourth.output.find("truncated"), std::string::npos) << fourth.output;
  EXPECT_EQ(test::read_text(out / "runs" / "b" / "summary.json"), summary_b);
}

TEST(ReproduceCli, ABadSweepIsRejectedBeforeAnyRun) {
  const fs::path dir = make_sweep("bad", true);
  const auto r = run_granflow("reproduce --quick --sweep " + (dir / "sweep.toml").string() + " -o " +
                                  (dir / "out").string(),
                              dir / "log.txt");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("figure[0].runs"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "runs"));
}

// A bad value in the quick overlay is named at the overlay's line (the merged text's line
// pointed into the run's own config), and a run whose config is not of its declared geometry
// (which picks the overlay) is refused.
TEST(ReproduceCli, OverlayErrorsNameTheOverlayAndGeometryMustMatch) {
  fs::path dir = make_sweep("overlay_line");
  std::ofstream(dir / "quick.toml") << "# the quick overlay\n\n[run]\nduration = -1.0\n";
  auto r = run_granflow("reproduce --quick --dry-run --sweep " + (dir / "sweep.toml").string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("run.duration: must be > 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(at " + (dir / "quick.toml").string() + ":4:12)"), std::string::npos) << r.output;
  std::ofstream(dir / "quick.toml") << "[chute]\nn_grain = 50\n";  // a key's error keeps its tail
  r = run_granflow("reproduce --quick --dry-run --sweep " + (dir / "sweep.toml").string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown key 'n_grain' in [chute] (at " + (dir / "quick.toml").string() + ":2:1); valid keys"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("did you mean 'n_grains'?"), std::string::npos) << r.output;
  std::ofstream(dir / "quick.toml") << "[run]\nduration = 25.0\n";
  std::ofstream(dir / "quick_b.toml") << "# run b's own overlay\n[measure]\nsfd_window = 0.0\n";
  r = run_granflow("reproduce --quick --dry-run --sweep " + (dir / "sweep.toml").string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("measure.sfd_window"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(at " + (dir / "quick_b.toml").string() + ":3:"), std::string::npos) << r.output;

  dir = make_sweep("overlay_geometry");
  std::string sweep = test::read_text(dir / "sweep.toml");
  sweep.replace(sweep.find("geometry = \"chute\""), 18, "geometry = \"shear_cell\"");
  std::ofstream(dir / "sweep.toml") << sweep;
  r = run_granflow("reproduce --quick --dry-run --sweep " + (dir / "sweep.toml").string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("run 'a' is declared geometry = \"shear_cell\" but its config"), std::string::npos)
      << r.output;
}

// A resume review's findings: a finished run whose results are gone is run again (it was
// skipped, and left out of the report for good); an unknown --only name, an -o that is a
// file, and a second sweep into a directory a sweep holds are input errors (exit 2).
TEST(ReproduceCli, LostResultsAreRedoneAndMisuseIsRefused) {
  const fs::path dir = make_sweep("resume_review");
  const fs::path out = dir / "out";
  const std::string cmd = "reproduce --quick --jobs 1 --no-figures --sweep " + (dir / "sweep.toml").string();
  ASSERT_EQ(run_granflow(cmd + " -o " + out.string(), dir / "log1.txt").code, 0);
  const std::string summary_a = test::read_text(out / "runs" / "a" / "summary.json");
  fs::remove(out / "runs" / "a" / "summary.json");
  auto r = run_granflow(cmd + " -o " + out.string(), dir / "log2.txt");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("a resumed from its checkpoint"), std::string::npos) << r.output;
  EXPECT_EQ(test::read_text(out / "runs" / "a" / "summary.json"), summary_a);

  r = run_granflow(cmd + " -o " + out.string() + " --only a zzz", dir / "log3.txt");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--only: 'zzz' is no run of the sweep"), std::string::npos) << r.output;

  std::ofstream(dir / "a_file") << "not a directory";
  for (const std::string extra : {"", " --dry-run"}) {
    r = run_granflow(cmd + " -o " + (dir / "a_file").string() + extra, dir / "log4.txt");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find("(-o) exists and is not a directory"), std::string::npos) << r.output;
  }

  // a figure whose plot fails (here its directory is a file) makes the sweep exit 1, and the
  // report says why instead of "no results"
  const std::string with_figures = "reproduce --quick --jobs 1 --sweep " + (dir / "sweep.toml").string();
  fs::create_directories(out / "figures");
  std::ofstream(out / "figures" / "both") << "not a directory";
  r = run_granflow(with_figures + " -o " + out.string(), dir / "log6.txt");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("figure both failed"), std::string::npos) << r.output;
  EXPECT_NE(test::read_text(out / "report.md").find("(no figure: its plot failed, see figures/both.log)"), std::string::npos);

  const int fd = ::open((out / "reproduce.lock").c_str(), O_CREAT | O_RDWR, 0644);  // a sweep holds out
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  r = run_granflow(cmd + " -o " + out.string(), dir / "log5.txt");
  ::close(fd);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("another granflow reproduce is running into this directory"), std::string::npos)
      << r.output;
}

// Ctrl-C (or SIGTERM) to a sweep stops its running runs at their checkpoints, instead of
// leaving them running without it (they were not told) or killing them without one; no
// report is written, and the same command resumes them.
// Runs that would go on for minutes: the quick overlay of a sweep of make_sweep, made long.
void make_runs_long(const fs::path& dir) {
  for (const char* overlay : {"quick.toml", "quick_b.toml"})  // b's own overlay is set over the geometry's
    std::ofstream(dir / overlay) << "[run]\nduration = 1.0e4\n[measure]\naveraging_duration = 1.0e4\n";
}

TEST(ReproduceCli, AnInterruptStopsTheRunsAtTheirCheckpoints) {
  const fs::path dir = make_sweep("interrupt_" + std::to_string(::getpid()));
  make_runs_long(dir);
  const fs::path out = dir / "out";
  const std::vector<std::string> args{"reproduce", "--quick", "--jobs", "2", "--sweep", (dir / "sweep.toml").string(),
                                      "-o", out.string()};
  test::BackgroundGranflow sweep(args, dir / "sweep.log");
  ASSERT_TRUE(sweep.started());
  for (const char* run : {"a", "b"})
    ASSERT_TRUE(test::wait_for_text(out / "runs" / run / "run.log", "collision time t_c", 120.0)) << sweep.log();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  sweep.signal(SIGINT);
  EXPECT_EQ(sweep.exit_code(), 128 + SIGINT) << sweep.log();
  const std::string log = sweep.log();
  EXPECT_NE(log.find("SIGINT: asking the 2 running run(s) to stop at a checkpoint"), std::string::npos) << log;
  EXPECT_NE(log.find("2 run(s) stopped, no report written"), std::string::npos) << log;
  for (const char* run : {"a", "b"}) {
    EXPECT_NE(log.find(std::string(run) + " stopped at its checkpoint (resumable)"), std::string::npos) << log;
    EXPECT_NE(test::read_text(out / "runs" / run / "run.log").find("stopped by SIGTERM at step"), std::string::npos) << run;
    EXPECT_TRUE(fs::exists(out / "runs" / run / "checkpoint.gfc")) << run;
    EXPECT_FALSE(fs::exists(out / "runs" / run / "reproduce.done")) << run;
  }
  EXPECT_EQ(test::processes_mentioning((out / "runs").string()), 0) << "a run outlived its sweep";
  EXPECT_FALSE(fs::exists(out / "report.md"));
  const auto plan = run_granflow("reproduce --quick --dry-run --sweep " + (dir / "sweep.toml").string() + " -o " +
                                     out.string(),
                                 dir / "plan.txt");
  ASSERT_EQ(plan.code, 0) << plan.output;
  EXPECT_NE(plan.output.find("a                                resumable"), std::string::npos) << plan.output;
  EXPECT_NE(plan.output.find("b                                resumable"), std::string::npos) << plan.output;
}

// A sweep killed outright (SIGKILL: no handler runs) does not leave its runs going on
// unwatched: they stop at a checkpoint too (granflow run --stop-with-parent), and until
// they have, a second sweep into the directory is refused (they hold its lock).
TEST(ReproduceCli, ASweepKilledOutrightStopsItsRunsToo) {
  const fs::path dir = make_sweep("killed_" + std::to_string(::getpid()));
  make_runs_long(dir);
  const fs::path out = dir / "out";
  const std::string sweep_toml = (dir / "sweep.toml").string();
  test::BackgroundGranflow sweep({"reproduce", "--quick", "--jobs", "2", "--sweep", sweep_toml, "-o", out.string()},
                                 dir / "sweep.log");
  ASSERT_TRUE(sweep.started());
  for (const char* run : {"a", "b"})
    ASSERT_TRUE(test::wait_for_text(out / "runs" / run / "run.log", "collision time t_c", 120.0)) << sweep.log();
  sweep.signal(SIGKILL);
  EXPECT_EQ(sweep.exit_code(), 128 + SIGKILL);
  for (const char* run : {"a", "b"}) {
    EXPECT_TRUE(test::wait_for_text(out / "runs" / run / "run.log", "stopped by SIGTERM at step", 120.0))
        << test::read_text(out / "runs" / run / "run.log");
    EXPECT_TRUE(fs::exists(out / "runs" / run / "checkpoint.gfc")) << run;
  }
  for (int k = 0; k < 600 && test::processes_mentioning((out / "runs").string()) > 0; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(test::processes_mentioning((out / "runs").string()), 0) << "a run outlived its sweep";
}

// A stop while the figures are drawn (the runs all finished) ends the sweep after the
// figure under way, as stopped, not as a failed figure, and says the figures may be newer
// than the report.
TEST(ReproduceCli, AStopWhileDrawingIsNotAFailedFigure) {
  const fs::path dir = make_sweep("drawing_" + std::to_string(::getpid()));
  const fs::path out = dir / "out";
  const std::string sweep_toml = (dir / "sweep.toml").string();
  ASSERT_EQ(run_granflow("reproduce --quick --no-figures --sweep " + sweep_toml + " -o " + out.string(),
                         dir / "first.txt")
                .code,
            0);
  test::BackgroundGranflow sweep({"reproduce", "--quick", "--sweep", sweep_toml, "-o", out.string()},
                                 dir / "sweep.log");
  ASSERT_TRUE(sweep.started());
  for (int k = 0; k < 1200 && !fs::exists(out / "figures" / "both.log"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(out / "figures" / "both.log")) << sweep.log();
  sweep.signal(SIGTERM);  // the sweep alone: its plot goes on to its end
  EXPECT_EQ(sweep.exit_code(), 128 + SIGTERM) << sweep.log();
  EXPECT_NE(sweep.log().find("while the figures were drawn"), std::string::npos) << sweep.log();
  EXPECT_EQ(sweep.log().find("failed"), std::string::npos) << sweep.log();
}

TEST(ReproduceCli, QuickOrFullMustBeChosen) {
  const fs::path dir = make_sweep("mode");
  const auto r = run_granflow("reproduce --sweep " + (dir / "sweep.toml").string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--quick"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace granflow
