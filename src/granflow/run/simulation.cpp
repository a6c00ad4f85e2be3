#include "granflow/run/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "granflow/analysis/analyze_result_dir.hpp"
#include "granflow/core/append_log.hpp"
#include "granflow/core/atomic_file.hpp"
#include "granflow/core/error.hpp"
#include "granflow/io/checkpoint.hpp"
#include "granflow/io/config.hpp"
#include "granflow/io/lammps_data.hpp"
#include "granflow/io/lammps_dump.hpp"
#include "granflow/io/vtu_writer.hpp"
#include "granflow/measure/measurement.hpp"
#include "granflow/measure/thermo.hpp"
#include "granflow/measure/trigger.hpp"
#include "granflow/run/output_dir.hpp"
#include "granflow/run/progress.hpp"
#include "granflow/run/restart_check.hpp"
#include "granflow/run/run_record.hpp"
#include "granflow/run/stepper.hpp"
#include "granflow/scene/chute.hpp"
#include "granflow/scene/from_lammps_data.hpp"
#include "granflow/scene/neighbor_settings.hpp"
#include "granflow/scene/shear_cell.hpp"
#include "granflow/solver/soft_sphere/step.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"

namespace granflow {

namespace {

namespace fs = std::filesystem;

// What measure.json says about the run: the geometry and its control parameters.
MeasureContext measure_context(const SimulationSpec& spec, std::size_t mobile) {
  MeasureContext c;
  c.mu_pw = spec.contact.mu_pw;
  c.mu_pp = spec.contact.mu_pp;
  c.n_grains = mobile;
  c.method = spec.run.method == Method::contact_dynamics ? "contact_dynamics" : "soft_sphere";
  if (spec.run.scene == SceneKind::shear_cell) {
    c.geometry = "shear_cell";
    c.lx = spec.shear_cell.lx;
    c.width = spec.shear_cell.width;
    c.wall_velocity = spec.shear_cell.wall_velocity;
    c.top_mass = spec.shear_cell.top_mass;
    return c;
  }
  c.theta_deg = spec.chute.theta_deg;
  c.lx = spec.chute.lx;
  c.width = spec.chute.width;
  return c;
}

// The observers of a run and where they write. Each is scheduled by its trigger.
class RunOutputs {
 public:
  // Checks what it continues (a restart's measurement state against the config) and
  // touches no file: open_logs() does, once the output directory is made.
  RunOutputs(const SimulationSpec& spec, const World& w, RunRecord record, Stepper& stepper,
             const std::optional<fs::path>& restart, std::ostream& log)
      : dir_(spec.output.dir),
        thermo_(PeriodicTrigger::from_interval(spec.output.thermo_interval, w.dt)),
        snapshot_(PeriodicTrigger::from_interval(spec.output.snapshot_interval, w.dt)),
        checkpoint_(PeriodicTrigger::from_interval(spec.output.checkpoint_interval, w.dt)),
        record_(std::move(record)),
        dump_format_(spec.output.dump_format),
        dump_forces_(spec.output.dump_columns == DumpColumns::forces),
        with_top_(!w.bodies.empty()),
        stepper_(stepper),
        log_(log) {
    if (spec.measure.enabled) start_measurement(spec, w, restart);
  }

  // thermo.csv and solver.csv: new, or continued from the checkpoint's at its lengths
  // (restart_dir: the directory of the checkpoint a restart continues).
  void open_logs(const std::optional<fs::path>& restart_dir) {
    thermo_log_.open(dir_, "thermo.csv", restart_dir, record_.thermo_bytes, thermo_csv_header(with_top_), log_);
    stepper_.open_log(dir_, restart_dir, log_);
  }

  // The first step after `step` at which observe or measurement_finished acts: the run
  // loop advances the world that far at once (solver/soft_sphere/step.hpp, steps).
  std::uint64_t next_event_after(std::uint64_t step) const {
    std::uint64_t next = std::min({thermo_.next_after(step), snapshot_.next_after(step), checkpoint_.next_after(step)});
    if (measure_) next = std::min(next, measure_->next_event_after(step));
    return next;
  }
  void observe(const World& w) {
    if (measure_) measure_->observe(w, log_);
    if (thermo_(w.step)) add_thermo(w);
    if (snapshot_(w.step)) write_snapshot(w);
    if (checkpoint_(w.step)) write_state(w, "checkpoint.gfc");
  }
  void add_thermo(const World& w) {
    thermo_log_.add(thermo_csv_line(sample_thermo(w)));
    if (++rows_since_flush_ >= 100) flush_logs();
  }
  void write_snapshot(const World& w) {
    if (!record_.snapshots.empty() && record_.snapshots.back().first == w.time) return;
    // The record lists one file per snapshot: the .vtu (for the .pvd) when one is written.
    std::string file;
    if (dump_format_ != DumpFormat::vtu) {
      file = fmt::format("snapshots/grains_{:010}.lammpstrj", w.step);
      write_lammps_dump(dir_ / file, w, dump_forces_);
    }
    if (dump_format_ != DumpFormat::lammps) {
      file = fmt::format("snapshots/grains_{:010}.vtu", w.step);
      write_vtu(dir_ / file, w.particles);
    }
    record_.snapshots.emplace_back(w.time, file);
    if (dump_format_ != DumpFormat::lammps) write_pvd(dir_ / "grains.pvd", record_.snapshots);
  }
  // The logs are flushed first, so the files hold every row the checkpoint counts.
  void write_state(const World& w, const char* name) {
    flush_logs();
    write_checkpoint(dir_ / name, w, full_record().serialize());
  }
  // The record with the logs' lengths and the measurement's and the solver's states: what a
  // checkpoint holds. Small: the rows stay in the log files.
  RunRecord full_record() const {
    RunRecord full = record_;
    full.thermo_bytes = thermo_log_.length();
    if (measure_) full.measure_state = measure_->save();
    stepper_.save(full);
    return full;
  }
  // What the run waits for, for the progress report: its last step (the averaging's end,
  // once it has begun, else `planned`) and the measurement's stage ("" without one).
  std::uint64_t planned_end(std::uint64_t planned) const {
    return measure_ && measure_->averaging() ? std::min(planned, measure_->end_step()) : planned;
  }
  std::string measurement_stage() const {
    if (!measure_) return "";
    if (!measure_->averaging()) return "no steady state yet";
    return fmt::format("{} since t = {:.6g}", measure_->unsteady() ? "averaging (unsteady)" : "averaging",
                       measure_->averaging_start());
  }
  // [measure]: the run ends once the averaging (after the SFD time, or unsteady) is complete.
  bool measurement_finished(std::uint64_t step) const { return measure_ && measure_->finished(step); }
  void write_measurement() const {
    if (!measure_) return;
    measure_->write(dir_);
    if (measure_->has_profiles()) {
      log_ << fmt::format("profiles{}: {} samples from t = {:.6g}, written to {}\n",
                          measure_->unsteady() ? " (UNSTEADY: no SFD state)" : "", measure_->samples(),
                          measure_->averaging_start(), (dir_ / "profiles").string());
      analyze_result_dir(dir_);
      log_ << fmt::format("analysis: zones, lengths, kappa and mu_dagger in {}\n", (dir_ / "summary.json").string());
    } else {
      log_ << (measure_->averaging() ? "the run ended as the averaging began: no profiles averaged\n"
                                     : "steady state (SFD) never reached: no profiles averaged (profiles/measure.json "
                                       "says so)\n");
    }
  }
  void flush_logs() {
    thermo_log_.flush();
    stepper_.flush_log();
    rows_since_flush_ = 0;
  }
  const RunRecord& record() const { return record_; }
  bool snapshot_due(std::uint64_t step) const { return snapshot_(step); }
  bool checkpoint_due(std::uint64_t step) const { return checkpoint_(step); }

 private:
  fs::path dir_;
  PeriodicTrigger thermo_, snapshot_, checkpoint_;
  RunRecord record_;
  AppendLog thermo_log_;  // thermo.csv
  int rows_since_flush_ = 0;
  DumpFormat dump_format_;
  bool dump_forces_;
  bool with_top_;  // thermo.csv has the top wall's columns (a shear cell)
  Stepper& stepper_;
  std::ostream& log_;
  std::optional<Measurement> measure_;

  // A restart continues the checkpoint's accumulators (blowup_last_good.gfc holds the guard's
  // copy of them); without them (a checkpoint of a run without [measure]) detection and
  // averaging start afresh.
  void start_measurement(const SimulationSpec& spec, const World& w, const std::optional<fs::path>& restart) {
    std::size_t mobile = 0;
    for (std::size_t i = 0; i < w.particles.n_real; ++i) mobile += w.particles.glued[i] ? 0 : 1;
    MeasureContext context = measure_context(spec, mobile);
    if (!w.bodies.empty()) context.top_load = -w.bodies[0].applied_force;
    measure_.emplace(spec.measure, context, w.dt);
    if (!record_.measure_state.empty()) {
      measure_->load(record_.measure_state, restart ? restart->string() : std::string("being continued"));
      record_.measure_state.clear();
    } else if (w.step != 0) {
      log_ << fmt::format("measurement: none taken from the checkpoint (--measure-afresh, or a run without "
                          "[measure]); SFD detection and averaging start afresh at t = {:.6g}\n",
                          w.time);
    }
  }
};

struct Start {
  World world;
  RunRecord record;
  bool fresh = true;
};

Start start_world(const SimulationSpec& spec, const std::optional<fs::path>& restart, Stepper& stepper,
                  std::ostream& log, const StopRequest* stop) {
  if (restart) {
    LoadedCheckpoint ck = read_checkpoint(*restart);
    Start s{std::move(ck.world), RunRecord::parse(ck.run_blob, restart->string()), false};
    stepper.restore(s.record, restart->string());  // first: a different method explains every other mismatch
    check_restart_matches(spec, s.world, restart->string());
    // The skin's bounds are the config's; the skin of the current list is the checkpoint's.
    const double skin = s.world.skin;
    apply_neighbor_settings(s.world, spec.neighbor);
    s.world.skin = skin;
    log << fmt::format("restarting from {} at step {} (t = {:.6g})\n", restart->string(), s.world.step, s.world.time);
    return s;
  }
  if (!spec.input.lammps_data.empty()) {
    const std::string& file = spec.input.lammps_data;
    const LammpsData data = read_lammps_data(file);
    Start s{build_from_lammps_data(spec, data, file), {}, true};
    log << fmt::format("read {} grains from the LAMMPS data file {}: L_x = {}, theta = {} deg, W = {}\n",
                       s.world.particles.n_real, file, s.world.domain.lx, spec.chute.theta_deg, spec.chute.width);
    stepper.prepare_fresh(s.world);
    check_lammps_start(s.world, data, spec.safety, file);
    return s;
  }
  if (spec.run.scene == SceneKind::shear_cell) {
    const ShearCellSpec& c = spec.shear_cell;
    log << fmt::format("building shear cell: {} flowing grains, V~ = {}, M~ = {}, mu_pw = {}, L_x = {}, W = {} (seed {})\n",
                       c.n_grains, c.wall_velocity, c.top_mass, spec.contact.mu_pw, c.lx, c.width, spec.run.seed);
    log.flush();  // in a log file before the pour of the walls, which may take a while
    Start s{build_shear_cell(spec, stop), {}, true};
    s.world.contact.lever_overlap_fraction = lever_overlap_fraction(spec.lever_arm);
    stepper.prepare_fresh(s.world);
    return s;
  }
  log << fmt::format("building chute: {} flowing grains, theta = {} deg, L_x = {}, W = {} (seed {})\n",
                     spec.chute.n_grains, spec.chute.theta_deg, spec.chute.lx, spec.chute.width, spec.run.seed);
  log.flush();  // in a log file before the pour of the base, which may take a while
  Start s{build_chute(spec, stop), {}, true};
  s.world.contact.lever_overlap_fraction = lever_overlap_fraction(spec.lever_arm);
  stepper.prepare_fresh(s.world);
  return s;
}

void describe(const World& w, std::uint64_t end_step, const Stepper& stepper, std::ostream& log) {
  std::size_t glued = 0, members = 0;
  for (std::size_t i = 0; i < w.particles.n_real; ++i) {
    glued += w.particles.glued[i] == kGluedGrain ? 1 : 0;
    members += body_of_flag(w.particles.glued[i]) >= 0 ? 1 : 0;
  }
  if (stepper.contact_dynamics()) {
    log << fmt::format("contact dynamics (rigid grains): dt = {:.6g}, {} steps to t = {:.6g}\n", w.dt, end_step,
                       static_cast<double>(end_step) * w.dt);
    return;
  }
  const double tc = shortest_collision_time(w);
  log << fmt::format("grains: {} ({} glued in the bumpy base, {} flowing)\n", w.particles.n_real, glued,
                     w.particles.n_real - glued - members);
  for (const LoadedBody& b : w.bodies)
    log << fmt::format("loaded body '{}': {} member grains, mass {:.6g} m, applied force {:.6g} m g\n", b.name,
                       members, b.mass, b.applied_force);
  log << fmt::format("collision time t_c = {:.6g}, dt = {:.6g} (t_c/{:.4g}), {} steps to t = {:.6g}\n", tc, w.dt,
                     tc / w.dt, end_step, static_cast<double>(end_step) * w.dt);
}

}  // namespace

// The longest run of steps between two looks at the progress (a step of a small world
// takes microseconds, one of the paper's chutes ~1 ms on one core).
constexpr std::uint64_t kProgressSteps = 1000;

namespace {

// The steps of the next stretch when a stop request is watched: as many as the last
// stretch's pace fits in kStopLatencySeconds, between 1 and kProgressSteps, growing at most
// 4x a time (a first stretch may include a list build). Stretches do not change the
// bits (Stepper::advance of n steps is n single steps).
std::uint64_t stretch_within_latency(std::uint64_t previous, std::uint64_t steps_done,
                                     std::chrono::steady_clock::time_point start) {
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (steps_done == 0) return previous;
  const double fits = seconds > 0 ? kStopLatencySeconds * static_cast<double>(steps_done) / seconds : 1e300;
  const double next = std::clamp(fits, 1.0, static_cast<double>(std::min<std::uint64_t>(kProgressSteps, 4 * previous)));
  return static_cast<std::uint64_t>(next);
}

// The run's last step, duration / dt rounded; a duration of more steps than a step counter
// can count exactly (kMaxRunSteps, 2^53) is refused rather than left to overflow.
std::uint64_t last_step(const SimulationSpec& spec, double dt) {
  const double steps = std::round(spec.run.duration / dt);
  if (!(steps <= kMaxRunSteps))
    throw InputError("run.duration", fmt::format("{} is {:.6g} steps of dt = {:.6g}: more than 2^53, the most a run "
                                                 "can count exactly",
                                                 spec.run.duration, steps, dt));
  if (!(steps >= 1))
    throw InputError("run.duration", fmt::format("{} is under half a step of dt = {:.6g}: the run would take no step",
                                                 spec.run.duration, dt));
  return static_cast<std::uint64_t>(steps);
}

// A restart must not end before its checkpoint (it would take no step and rewrite the
// checkpoint as if it had run); ending at it is a finished run continued, which does nothing.
void check_end_after_start(const SimulationSpec& spec, const World& w, std::uint64_t end_step) {
  if (end_step < w.step)
    throw InputError("run.duration", fmt::format("{} ends at step {}, before the checkpoint's step {} (t = {:.6g}): "
                                                 "nothing to continue",
                                                 spec.run.duration, end_step, w.step, w.time));
}

// A measurement started afresh at a restart needs steps to measure, and an unsteady
// fallback (an absolute time, as in a run measured from its start) after the restart's
// time plus the SFD window, or it would average at once, labelled unsteady, before the SFD
// test had a window of its own.
void check_afresh_measurement(const SimulationSpec& spec, const World& w, std::uint64_t end_step) {
  if (end_step <= w.step)
    throw InputError("run.duration", fmt::format("{} ends at or before the checkpoint's t = {:.6g}: a measurement "
                                                 "started afresh there would take no sample",
                                                 spec.run.duration, w.time));
  const double fallback = spec.measure.unsteady_averaging_start;
  if (fallback > 0 && fallback < w.time + spec.measure.sfd_window)
    throw InputError("measure.unsteady_averaging_start",
                     fmt::format("{} comes before the restart's t = {:.6g} plus measure.sfd_window = {}: the afresh "
                                 "measurement would average at once, labelled unsteady; set it past {:.6g}, or 0",
                                 fallback, w.time, spec.measure.sfd_window, w.time + spec.measure.sfd_window));
}

}  // namespace

RunOutcome run_simulation(const SimulationSpec& spec, const std::optional<fs::path>& restart, std::ostream& log,
                          bool measure_afresh, const StopRequest* stop) {
  if (measure_afresh && !restart)
    throw InputError("--measure-afresh", "needs --restart: a fresh run measures afresh anyway");
  check_output_dir(spec.output.dir);
  Stepper stepper(spec);
  std::optional<Start> started;
  try {
    started.emplace(start_world(spec, restart, stepper, log, stop));
  } catch (const StopRequested& e) {
    log << fmt::format("stopped by {} while the scene's bumpy walls were poured: nothing written (a new start "
                       "pours them again)\n",
                       signal_name(e.signal));
    log.flush();
    RunOutcome stopped;
    stopped.stopped_by = e.signal;
    return stopped;
  }
  Start& s = *started;
  if (measure_afresh) {
    if (!spec.measure.enabled)
      throw InputError("--measure-afresh", "needs [measure] enabled = true: there is no measurement to start");
    s.record.measure_state.clear();  // start_measurement then says the detection starts afresh
  }
  World& w = s.world;
  const std::uint64_t end_step = last_step(spec, w.dt);
  check_end_after_start(spec, w, end_step);
  if (measure_afresh) check_afresh_measurement(spec, w, end_step);
  describe(w, end_step, stepper, log);

  // Everything the run continues is checked before the directory is touched: a refused
  // restart leaves its directory, config.toml and logs as they were.
  RunOutputs out(spec, w, std::move(s.record), stepper, restart, log);
  make_output_dir(spec.output.dir);
  clear_earlier_outputs(spec.output.dir, s.fresh);
  write_file_atomic(fs::path(spec.output.dir) / "config.toml", to_toml(spec));
  std::optional<fs::path> restart_dir;
  if (restart) restart_dir = restart->has_parent_path() ? restart->parent_path() : fs::path(".");
  out.open_logs(restart_dir);
  if (s.fresh) {
    out.add_thermo(w);
    if (out.snapshot_due(0)) out.write_snapshot(w);
  }
  const PeriodicTrigger guard = PeriodicTrigger::from_interval(spec.run.guard_interval, w.dt);
  World last_good = w;
  RunRecord last_good_record = out.full_record();

  RunOutcome outcome;
  outcome.grains = w.particles.n_real;
  Progress progress(spec.output.progress, w.step, end_step, log, spec.output.progress_interval);
  progress.set_end(out.planned_end(end_step));
  progress.set_stage(out.measurement_stage());
  log.flush();  // what the run is, in a log file too before its first step
  const auto t0 = std::chrono::steady_clock::now();
  const std::uint64_t first_step = w.step;
  std::uint64_t stretch = stop ? 1 : kProgressSteps;  // steps between two looks at the stop request
  while (w.step < end_step && !out.measurement_finished(w.step)) {
    if (stop_signal(stop) != 0) {
      outcome.stopped_by = stop_signal(stop);
      break;
    }
    // Up to the next step anything looks at the world (the guard's copy included), and at
    // most kProgressSteps at once, so that the progress line moves even in a run with
    // no outputs.
    const std::uint64_t before = w.step;
    const std::uint64_t until =
        std::min({end_step, out.next_event_after(w.step), guard.next_after(w.step), w.step + stretch});
    const auto stretch_start = std::chrono::steady_clock::now();
    try {
      stepper.advance(w, until - w.step);
    } catch (const BlowUpError& e) {
      outcome.blew_up = true;
      outcome.message = e.what();
      const fs::path file = fs::path(spec.output.dir) / "blowup_last_good.gfc";
      out.flush_logs();  // the logs must hold the rows the last good record counts
      write_checkpoint(file, last_good, last_good_record.serialize());
      outcome.message += fmt::format("\nlast good state (step {}) written to {}", last_good.step, file.string());
      break;
    }
    if (stop) stretch = stretch_within_latency(stretch, until - before, stretch_start);
    out.observe(w);
    if (guard(w.step)) {
      last_good = w;
      last_good_record = out.full_record();
    }
    progress.set_end(out.planned_end(end_step));
    progress.set_stage(out.measurement_stage());
    progress.update(w.step, w.time);
    log.flush();  // a message of this stretch (the SFD time) reaches a log file now, not at the end
  }
  outcome.steps_taken = w.step - first_step;
  outcome.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (outcome.stopped_by != 0) {
    outcome.checkpoint = fs::path(spec.output.dir) / "checkpoint.gfc";
    out.write_state(w, "checkpoint.gfc");
    log << fmt::format("stopped by {} at step {} (t = {:.6g}): checkpoint written to {}; continue with "
                       "--restart {} (no averages written)\n",
                       signal_name(outcome.stopped_by), w.step, w.time, outcome.checkpoint.string(),
                       outcome.checkpoint.string());
    log << stepper.summary();
    log.flush();
    return outcome;
  }
  if (!outcome.blew_up) {
    progress.finish(w.step, w.time);
    if (spec.output.snapshot_interval > 0.0) out.write_snapshot(w);
    if (!out.checkpoint_due(w.step)) out.write_state(w, "checkpoint.gfc");
  }
  out.flush_logs();
  log << stepper.summary();
  if (!outcome.blew_up) out.write_measurement();
  return outcome;
}

}  // namespace granflow
