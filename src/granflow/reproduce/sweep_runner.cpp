#include "granflow/reproduce/sweep_runner.hpp"

#include <chrono>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <signal.h>  // kill, SIGTERM

#include "granflow/core/atomic_file.hpp"
#include "granflow/core/checksum.hpp"
#include "granflow/io/cd_records_io.hpp"
#include "granflow/io/checkpoint.hpp"
#include "granflow/io/read_file.hpp"
#include "granflow/reproduce/child_process.hpp"
#include "granflow/reproduce/run_results.hpp"
#include "granflow/run/run_record.hpp"

namespace granflow {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// How often the sweep looks for ended runs and a stop request while its runs go on.
constexpr auto kPollInterval = std::chrono::milliseconds(100);

// A file the sweep wrote for itself; "" when it is not there (yet).
std::string read_text(const fs::path& file) { return read_file_if_present(file, "sweep file").value_or(""); }

// reproduce.done: the config's checksum on the first line, the wall time in seconds on the second.
std::string config_checksum_line(const std::string& config_text) {
  return fmt::format("{:016x}\n", fnv1a64(config_text));
}

std::string done_marker(const std::string& config_text, double seconds) {
  return config_checksum_line(config_text) + fmt::format("{:.1f}\n", seconds);
}

double recorded_seconds(const fs::path& done) {
  std::istringstream in(read_text(done));
  std::string checksum;
  double seconds = 0;
  in >> checksum >> seconds;
  return in ? seconds : 0.0;
}

std::vector<std::string> run_command(const SweepJob& job, JobState state, int threads) {
  std::vector<std::string> argv{self_executable().string(), "run", (job.dir / "input.toml").string(), "-o",
                                job.dir.string(), "--threads", std::to_string(threads), "--stop-with-parent"};
  if (state == JobState::resumable) {
    argv.push_back("--restart");
    argv.push_back((job.dir / "checkpoint.gfc").string());
  }
  return argv;
}

// Why `granflow run --restart` would refuse this checkpoint ("" when it can read it):
// unreadable, corrupt, of another format version, or with a run record or solver records
// of an older granflow. The config's agreement with it is not checked here: input.toml,
// which wrote it, must equal the job's config for the job to be resumable at all.
std::string checkpoint_problem(const fs::path& checkpoint) {
  try {
    const LoadedCheckpoint c = read_checkpoint(checkpoint);
    const RunRecord r = RunRecord::parse(c.run_blob, checkpoint.string());
    if (!r.solver_state.empty()) (void)cd_state_from_records(decode_cd_records(r.solver_state, checkpoint.string()));
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

struct Running {
  std::size_t job = 0;
  Clock::time_point start;
};

}  // namespace

namespace {
// The job's state; `problem` says why a checkpoint of its config was not usable.
JobState classify(const SweepJob& job, std::string& problem) {
  if (finished_with_current_config(job)) {
    // Finished only while its results can be read: a deleted or damaged summary or profile
    // makes the run resume from its last checkpoint, which writes them again.
    std::string why;
    if (load_run_results(job.name, job.dir, why)) return JobState::finished;
    problem = "finished, but its results cannot be read (" + why + ")";
  }
  const fs::path checkpoint = job.dir / "checkpoint.gfc";
  if (read_text(job.dir / "input.toml") != job.config_text || !fs::exists(checkpoint)) return JobState::fresh;
  const std::string unusable = checkpoint_problem(checkpoint);
  if (!unusable.empty()) problem = unusable;
  return unusable.empty() ? JobState::resumable : JobState::fresh;
}

// The job as it stands before this invocation: its state, the wall time it recorded if it
// finished earlier, and what was wrong with its checkpoint if that is why it starts afresh.
JobResult standing(const SweepJob& job) {
  JobResult r;
  r.name = job.name;
  r.state_before = classify(job, r.unusable_checkpoint);
  if (r.state_before == JobState::finished) r.seconds = recorded_seconds(job.dir / "reproduce.done");
  return r;
}
}  // namespace

JobState job_state(const SweepJob& job) { return standing(job).state_before; }

bool finished_with_current_config(const SweepJob& job) {
  return read_text(job.dir / "reproduce.done").starts_with(config_checksum_line(job.config_text));
}

std::vector<JobResult> job_results_without_running(const std::vector<SweepJob>& jobs) {
  std::vector<JobResult> out;
  for (const SweepJob& j : jobs) out.push_back(standing(j));
  return out;
}

std::vector<JobResult> run_sweep(const std::vector<SweepJob>& jobs, int parallel, int threads, std::ostream& log,
                                 const StopRequest* stop) {
  std::vector<JobResult> results(jobs.size());
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  const auto start_next = [&]() {
    for (; next < jobs.size() && stop_signal(stop) == 0; ++next) {
      const SweepJob& job = jobs[next];
      JobResult& r = results[next];
      r = standing(job);
      if (r.state_before == JobState::finished) {
        log << fmt::format("reproduce: {} already finished, skipped\n", job.name);
        continue;
      }
      std::string how = r.state_before == JobState::resumable ? "resumed from its checkpoint" : "started";
      if (!r.unusable_checkpoint.empty())
        how += fmt::format(" afresh (its checkpoint cannot be continued: {})", r.unusable_checkpoint);
      fs::create_directories(job.dir);
      fs::remove(job.dir / "reproduce.done");
      if (r.state_before == JobState::fresh) write_file_atomic(job.dir / "input.toml", job.config_text);
      pid_t pid = 0;
      try {
        pid = spawn_process(run_command(job, r.state_before, threads), job.dir / "run.log");
      } catch (const std::runtime_error& e) {
        r.status = 127;
        log << fmt::format("reproduce: {} FAILED to start: {}\n", job.name, e.what());
        continue;
      }
      log << fmt::format("reproduce: {} {} (log: {})\n", job.name, how, (job.dir / "run.log").string());
      log.flush();
      r.invoked = true;
      running[pid] = {next++, Clock::now()};
      return;
    }
  };
  for (int k = 0; k < parallel; ++k) start_next();
  bool told_to_stop = false;
  while (!running.empty()) {
    // Checked after a start too: a request that came between start_next's look and its
    // spawn reaches that run here.
    if (!told_to_stop && stop_signal(stop) != 0) {
      told_to_stop = true;
      log << fmt::format("reproduce: {}: asking the {} running run(s) to stop at a checkpoint\n",
                         signal_name(stop_signal(stop)), running.size());
      log.flush();
      for (const auto& [pid, job] : running) ::kill(pid, SIGTERM);
    }
    const auto ended = ended_process();
    if (!ended) {
      std::this_thread::sleep_for(kPollInterval);
      continue;
    }
    const auto [pid, status] = *ended;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const SweepJob& job = jobs[it->second.job];
    JobResult& r = results[it->second.job];
    r.status = status;
    r.stopped = told_to_stop && (status == 128 + SIGTERM || status == 128 + SIGINT || status == 128 + SIGHUP);
    r.seconds = std::chrono::duration<double>(Clock::now() - it->second.start).count();
    running.erase(it);
    if (status == 0) write_file_atomic(job.dir / "reproduce.done", done_marker(job.config_text, r.seconds));
    const std::string how = status == 0   ? "finished"
                            : !r.stopped  ? fmt::format("FAILED (exit status {}, see run.log)", status)
                            : fs::exists(job.dir / "checkpoint.gfc") ? "stopped at its checkpoint (resumable)"
                                                                      : "stopped before its first checkpoint";
    log << fmt::format("reproduce: {} {} after {:.0f} s\n", job.name, how, r.seconds);
    log.flush();
    start_next();
  }
  for (; next < jobs.size(); ++next) results[next] = standing(jobs[next]);  // not started: stopped before
  return results;
}

}  // namespace granflow
