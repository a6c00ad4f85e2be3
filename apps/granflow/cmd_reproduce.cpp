// `granflow reproduce [--quick|--full]`: the paper's study in one command. Runs the sweep
// of examples/paper/sweep.toml (several runs at once, resumable after a kill), analyses
// each run, draws every figure and writes report.md with the table of the paper's claims
// (docs/reproduce.md).
#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include "commands.hpp"
#include "stop_signals.hpp"
#include "granflow/core/atomic_file.hpp"
#include "granflow/core/error.hpp"
#include "granflow/io/config.hpp"
#include "granflow/io/config_overlay.hpp"
#include "granflow/io/read_file.hpp"
#include "granflow/io/sweep_manifest.hpp"
#include "granflow/reproduce/child_process.hpp"
#include "granflow/reproduce/report_md.hpp"

namespace granflow::cli {

namespace {

namespace fs = std::filesystem;

struct ReproduceArgs {
  bool quick = false;
  bool full = false;
  bool dry_run = false;
  bool report_only = false;
  bool no_figures = false;
  std::string sweep = std::string(GRANFLOW_SOURCE_DIR) + "/examples/paper/sweep.toml";
  std::string out;
  int jobs = 0;
  int threads = 1;
  std::vector<std::string> only;
  std::string command;
};

std::string read_text(const fs::path& file) { return read_input_file(file, "quick overlay"); }

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

// An exclusive lock on DIR/reproduce.lock for the sweep's lifetime, and its runs': a second
// sweep into the same directory would write the same runs and figures at once. The runs
// inherit the descriptor (no O_CLOEXEC), so the lock holds until the last of them has
// ended, even if the sweep was killed first.
class OutputLock {
 public:
  explicit OutputLock(const fs::path& dir) {
    const fs::path file = dir / "reproduce.lock";
    fd_ = ::open(file.c_str(), O_CREAT | O_RDWR, 0644);
    if (fd_ < 0) throw InputError(file.string(), "cannot open the sweep's lock file");
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw InputError(dir.string(), "(-o) another granflow reproduce is running into this directory");
    }
  }
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  ~OutputLock() { ::close(fd_); }

 private:
  int fd_ = -1;
};

// The config each run of the sweep executes (sweep_run_config, which parses it: a bad config
// stops the sweep before any run). Every run of the sweep is planned: --only picks those run
// now (selected_jobs), the report still covers them all.
std::vector<SweepJob> plan_jobs(const SweepSpec& sweep, const ReproduceArgs& a, const fs::path& out) {
  std::vector<SweepJob> jobs;
  for (const SweepRun& r : sweep.runs)
    jobs.push_back({r.name, out / "runs" / r.name, sweep_run_config(sweep, r, a.quick)});
  for (const std::string& name : a.only)
    if (std::none_of(sweep.runs.begin(), sweep.runs.end(), [&](const SweepRun& r) { return r.name == name; }))
      throw InputError("--only", fmt::format("'{}' is no run of the sweep {}", name, a.sweep));
  return jobs;
}

// The jobs this invocation runs: those --only names, or all.
std::vector<SweepJob> selected_jobs(const std::vector<SweepJob>& jobs, const ReproduceArgs& a) {
  std::vector<SweepJob> selected;
  for (const SweepJob& j : jobs)
    if (a.only.empty() || std::find(a.only.begin(), a.only.end(), j.name) != a.only.end()) selected.push_back(j);
  return selected;
}

// One result per job of the sweep, in its order: of this invocation's run for a selected job,
// else as the job stands (a run of an earlier invocation, finished or not). Only the jobs
// not run now are looked at again (each look reads the run's checkpoint and results).
std::vector<JobResult> every_job(const std::vector<SweepJob>& jobs, const std::vector<JobResult>& ran) {
  const auto ran_now = [&](const std::string& name) {
    return std::find_if(ran.begin(), ran.end(), [&](const JobResult& r) { return r.name == name; });
  };
  std::vector<SweepJob> others;
  for (const SweepJob& j : jobs)
    if (ran_now(j.name) == ran.end()) others.push_back(j);
  const std::vector<JobResult> standing = job_results_without_running(others);
  std::vector<JobResult> out;
  auto next_other = standing.begin();
  for (const SweepJob& j : jobs) {
    const auto now = ran_now(j.name);
    out.push_back(now != ran.end() ? *now : *next_other++);
  }
  return out;
}

// One `granflow plot` per figure, over the figure's runs that have results; the names of
// the figures that failed.
std::vector<std::string> draw_figures(const SweepSpec& sweep, const std::vector<RunResults>& results,
                                      const fs::path& out, const StopRequest& stop) {
  std::vector<std::string> failed;
  fs::create_directories(out / "figures");
  for (const SweepFigure& f : sweep.figures) {
    if (stop_signal(&stop) != 0) break;
    std::vector<std::string> argv{self_executable().string(), "plot", "-o", (out / "figures" / f.name).string()};
    for (const std::string& name : f.runs)
      for (const RunResults& r : results)
        if (r.name == name) argv.push_back(r.dir.string());
    if (argv.size() == 4) continue;
    const int rc = wait_process(spawn_process(argv, out / "figures" / (f.name + ".log")));
    if (stop_signal(&stop) != 0) break;  // a Ctrl-C reached the plot too: stopped, not failed
    if (rc != 0) {
      std::cerr << fmt::format("reproduce: figure {} failed (see figures/{}.log)\n", f.name, f.name);
      failed.push_back(f.name);
    }
  }
  return failed;
}

// A sweep asked to stop (SIGINT, SIGTERM) writes no report: its runs stopped at their
// checkpoints, and the same command resumes them.
int stopped_sweep(const std::vector<JobResult>& ran, int signal, bool while_drawing = false) {
  const auto stopped = std::count_if(ran.begin(), ran.end(), [](const JobResult& r) { return r.stopped; });
  std::cout << fmt::format("reproduce: stopped by {}: {} run(s) stopped, no report written{}; the same command "
                           "resumes the sweep\n",
                           signal_name(signal), stopped,
                           while_drawing ? " (while the figures were drawn: figures/ may be newer than report.md)"
                                         : "");
  return 128 + signal;
}

int reproduce(const ReproduceArgs& a) {
  const StopRequest& stop = install_stop_signals();  // first: a stop during the planning counts too
  if (a.quick == a.full) throw InputError("reproduce", "choose exactly one of --quick and --full");
  const SweepSpec sweep = load_sweep_manifest(a.sweep);
  const std::string mode = a.quick ? "quick" : "full";
  const fs::path out = a.out.empty() ? fs::path("results") / ("paper-" + mode) : fs::path(a.out);
  check_output_path("-o", out.string(), true);
  const std::vector<SweepJob> jobs = plan_jobs(sweep, a, out);
  const std::vector<SweepJob> selected = selected_jobs(jobs, a);
  const int parallel = a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::cout << fmt::format("reproduce: {} sweep, {} of its {} runs, {} at a time with {} thread(s) each, into {}\n",
                           mode, selected.size(), jobs.size(), parallel, a.threads, out.string());
  if (a.dry_run) {
    for (const SweepJob& j : selected) {
      const JobState s = job_state(j);
      std::cout << fmt::format("  {:32} {}\n", j.name,
                               s == JobState::finished ? "finished" : s == JobState::resumable ? "resumable" : "to run");
    }
    return 0;
  }
  fs::create_directories(out);
  const OutputLock lock(out);  // one sweep at a time into a directory
  const auto started = std::chrono::steady_clock::now();
  const std::vector<JobResult> ran =
      a.report_only ? std::vector<JobResult>{} : run_sweep(selected, parallel, a.threads, std::cout, &stop);
  if (stop_signal(&stop) != 0) return stopped_sweep(ran, stop_signal(&stop));
  const double sweep_seconds =
      a.report_only ? 0.0 : std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  ReportInput in;
  in.mode = mode;
  in.command = a.command;
  in.date = utc_now();
  in.sweep = &sweep;
  in.jobs = every_job(jobs, ran);  // the report covers the whole sweep, whatever --only ran now
  in.sweep_seconds = sweep_seconds;
  if (a.quick) {
    in.quick_chute_overlay = read_text(sweep.quick_chute);
    in.quick_shear_overlay = read_text(sweep.quick_shear_cell);
    for (const SweepRun& r : sweep.runs)
      if (!r.quick.empty()) in.quick_run_overlays.emplace_back(r.name, read_text(r.quick));
  }
  for (const SweepJob& j : jobs) {
    std::string why;
    if (!finished_with_current_config(j)) {  // not run, failed, or run with another config
      in.missing.push_back(j.name + ": not finished with its current config");
      continue;
    }
    if (auto r = load_run_results(j.name, j.dir, why)) {
      in.results.push_back(std::move(*r));
    } else {
      in.missing.push_back(j.name + ": " + why);
    }
  }
  if (!a.no_figures) in.failed_figures = draw_figures(sweep, in.results, out, stop);
  if (stop_signal(&stop) != 0) return stopped_sweep(ran, stop_signal(&stop), !a.no_figures);
  in.claims = evaluate_paper_claims(in.results);
  in.figure_files = {"vx_z.png",      "vx_z_semilog.png", "vx_transverse.png", "T_z.png",     "T_transverse.png",
                     "T_vs_gamma.png", "kappa_z.png",      "mu_tau_z.png",      "psi_vs_slip.png"};
  write_file_atomic(out / "report.md", render_report(in, out));
  std::cout << fmt::format("reproduce: report in {}\n", (out / "report.md").string());
  auto failed = static_cast<int>(in.failed_figures.size());
  for (const JobResult& r : ran) failed += r.status != 0;
  return failed == 0 ? 0 : 1;
}

}  // namespace

Command add_reproduce_command(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* sub = app.add_subcommand("reproduce", "Run the paper's study: sweep, analysis, figures and report.md");
  sub->add_flag("--quick", args->quick, "Reduced runs (examples/paper/quick_*.toml); 41 min on 2 cores of a Zen 5 EPYC (its 16 runs, 2026-12-25), ~79 min estimated on a Zen 1 (docs/reproduce.md)");
  sub->add_flag("--full", args->full, "The paper's parameters (expected wall time: docs/reproduce.md)");
  sub->add_option("--sweep", args->sweep, "Sweep manifest")->capture_default_str();
  sub->add_option("-o,--out", args->out, "Output directory (default results/paper-quick or results/paper-full)");
  sub->add_option("--jobs", args->jobs, "Runs at once (default: one per core)")->check(CLI::NonNegativeNumber);
  sub->add_option("--threads", args->threads, "OpenMP threads per run")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--only", args->only, "Run only these runs of the sweep (names); the report covers every finished run");
  sub->add_flag("--dry-run", args->dry_run, "Check every config and print the plan; run nothing");
  sub->add_flag("--report-only", args->report_only, "Redraw the figures and report from finished runs");
  sub->add_flag("--no-figures", args->no_figures, "Write the report without (re)drawing the figures");
  return [args]() {
    args->command = fmt::format("granflow reproduce {}", args->quick ? "--quick" : "--full");
    return reproduce(*args);
  };
}

}  // namespace granflow::cli
