#include "granflow/measure/measurement.hpp"

#include <array>
#include <cmath>

#include <fmt/format.h>

#include "granflow/core/atomic_file.hpp"
#include "granflow/core/error.hpp"
#include "granflow/measure/profile_z.hpp"
#include "granflow/measure/thermo.hpp"

namespace granflow {
namespace {

constexpr const char* kernel_name = "sphere slab volume in z (exact, mass-conserving), mass-weighted";

// The spec values that shape the accumulators; a restart must use the same.
std::vector<double> signature(const MeasureSpec& s) {
  return {s.sample_interval, s.bin_width, s.yz_bin_height, static_cast<double>(s.yz_bins_y), s.wall_bin_height,
          s.sfd_window,      s.sfd_tolerance, s.sfd_sigmas, s.averaging_duration};
}

std::string json_number(double x) { return std::isfinite(x) ? fmt::format("{:.10g}", x) : "null"; }

// The sidewalls are found by name, so any scene's wall list is measured alike.
std::size_t wall_named(const World& w, std::string_view name) {
  for (std::size_t q = 0; q < w.walls.size(); ++q)
    if (w.walls[q].name == name) return q;
  return w.walls.size();
}

}  // namespace

Measurement::Measurement(const MeasureSpec& spec, const MeasureContext& context, double dt)
    : spec_(spec),
      context_(context),
      dt_(dt),
      trigger_(PeriodicTrigger::from_interval(spec.sample_interval, dt)),
      detector_(sfd_signal_names(context.geometry == "shear_cell"),
                SteadyStateSpec{spec.sfd_window, spec.sfd_tolerance, spec.sfd_sigmas, spec.sfd_change_sigmas}),
      z_grid_{spec.bin_width},
      wall_grid_{spec.wall_bin_height},
      yz_grid_{BinGrid{spec.yz_bin_height}, static_cast<std::size_t>(spec.yz_bins_y), context.width},
      z_(pz::dim, 1),
      yz_(pyz::dim, yz_grid_.ny),
      yz_rows_(pyz::dim, 1) {}

void Measurement::observe(const World& w, std::ostream& log) {
  if (!trigger_(w.step)) return;
  if (averaging()) {
    if (w.step > sfd_step_ && w.step <= end_step_) average(w);
    return;
  }
  const ThermoRow t = sample_thermo(w);
  std::vector<double> signals{t.kinetic_translational, t.flow_rate};
  if (with_top()) signals.push_back(t.top_height);
  if (!detector_.add(w.time, signals)) {
    // Compared in steps: the time, a sum of dt, can fall just short of the start.
    if (spec_.unsteady_averaging_start > 0 &&
        w.step >= steps_in(spec_.unsteady_averaging_start, dt_)) {
      unsteady_ = true;
      unsteady_start_time_ = w.time;
      begin_averaging(w);
      log << fmt::format("no steady state (SFD) by t = {:.6g}: averaging anyway, labelled unsteady, until t = {:.6g}\n",
                         w.time, w.time + spec_.averaging_duration);
    }
    return;
  }
  begin_averaging(w);
  log << fmt::format("steady state (SFD) reached at t = {:.6g}: no significant drift over the last {:.6g}\n", w.time,
                     spec_.sfd_window)
      << detector_.describe()
      << fmt::format("averaging until t = {:.6g}\n", w.time + spec_.averaging_duration);
}

void Measurement::begin_averaging(const World& w) {
  sfd_step_ = w.step;
  end_step_ = w.step + steps_in(spec_.averaging_duration, dt_);
}

void Measurement::average(const World& w) {
  z_.add(sample_profile_z(w, z_grid_));
  const YzSample yz = sample_profile_yz(w, yz_grid_);
  yz_.add(yz.bins);
  yz_rows_.add(yz.rows);
  const std::size_t sidewall_low = wall_named(w, "sidewall_low");
  const std::size_t sidewall_high = wall_named(w, "sidewall_high");
  if (sidewall_low < w.walls.size() && sidewall_high < w.walls.size()) {
    const BinnedSample low = sample_wall(w, sidewall_low, wall_grid_);
    const BinnedSample high = sample_wall(w, sidewall_high, wall_grid_);
    walls_.low.add(low);
    walls_.high.add(high);
    walls_.both.add(combine_walls(low, high));
  }
  forces_.add(sample_forces(w));
  last_sample_time_ = w.time;
}

std::string Measurement::comments(const char* what, double bin) const {
  return fmt::format(
      "# {}: granflow, averaged over time {} and along x\n"
      "# units: lengths <d>; velocities sqrt(g<d>); temperatures g<d>; gamma_dot sqrt(g/<d>); stresses m g/<d>^2\n"
      "# kernel: {}; bin width {} <d>\n"
      "# averaging window: t = {:.10g} to {:.10g} sqrt(<d>/g), {} samples every {} sqrt(<d>/g)\n"
      "# errors: one standard error, blocking of the per-sample sums (variance of the mean extrapolated to "
      "infinitely long blocks) and the delta method\n",
      what, unsteady_ ? "in an UNSTEADY flow (no SFD state was reached)" : "in the SFD state", kernel_name, bin,
      averaging_start(), last_sample_time_, samples(), spec_.sample_interval);
}

std::string Measurement::json() const {
  const bool ok = has_profiles();
  const auto value = [ok](double x) { return ok ? json_number(x) : std::string("null"); };
  using F = ForceBalance;
  std::string scene;
  std::string top;
  if (with_top()) {
    scene = fmt::format("\"wall_velocity\":{},\"M_tilde\":{},", json_number(context_.wall_velocity),
                        json_number(context_.top_mass));
    top = fmt::format(
        ",\"top_x\":{},\"top_x_err\":{},\"top_contact_z\":{},\"top_contact_z_err\":{},\"top_load\":{}",
        value(forces_.mean(F::top)), value(forces_.error(F::top)), value(forces_.mean(F::top_contact)),
        value(forces_.error(F::top_contact)), json_number(context_.top_load));
  } else {
    scene = fmt::format("\"theta_deg\":{},", json_number(context_.theta_deg));
  }
  return fmt::format(
      "{{\"geometry\":\"{}\",\"method\":\"{}\",{}\"mu_pw\":{},\"mu_pp\":{},\"lx\":{},\"width\":{},\"n_grains\":{},"
      "\"sfd_reached\":{},\"sfd_time\":{},\"sfd_window\":{},\"sfd_tolerance\":{},\"unsteady\":{},"
      "\"averaging_start\":{},\"averaging_end\":{},\"samples\":{},\"bin_width\":{},\"kernel\":\"{}\","
      "\"forces\":{{\"base_x\":{},\"base_x_err\":{},\"sidewalls_x\":{},"
      "\"sidewalls_x_err\":{},\"gravity_x\":{}{}}}}}\n",
      context_.geometry, context_.method, scene, json_number(context_.mu_pw), json_number(context_.mu_pp), json_number(context_.lx),
      json_number(context_.width), context_.n_grains, sfd_reached() ? "true" : "false",
      sfd_reached() ? json_number(sfd_time()) : "null", json_number(spec_.sfd_window), json_number(spec_.sfd_tolerance),
      unsteady_ ? "true" : "false", value(averaging_start()), value(last_sample_time_), samples(),
      json_number(spec_.bin_width), kernel_name, value(forces_.mean(F::base)), value(forces_.error(F::base)),
      value(forces_.mean(F::sidewalls)), value(forces_.error(F::sidewalls)), value(forces_.mean(F::gravity)), top);
}

void Measurement::write(const std::filesystem::path& dir) const {
  const std::filesystem::path out = dir / "profiles";
  std::filesystem::create_directories(out);
  write_file_atomic(out / "measure.json", json());
  if (!has_profiles()) return;
  const ProfileGeometry g{context_.lx, context_.width};
  write_file_atomic(out / "profile_z.csv", comments("profile_z", spec_.bin_width) +
                                               fmt::format("# gamma_dot: central difference over +-{} <d>\n",
                                                           spec_.gamma_half_width) +
                                               profile_z_header() +
                                               profile_z_rows(z_, z_grid_, g, spec_.gamma_half_width));
  write_file_atomic(out / "profile_yz.csv",
                    comments("profile_yz", spec_.yz_bin_height) +
                        fmt::format("# y bins: {} across the gap, grain by its centre\n", yz_grid_.ny) +
                        profile_yz_header() + profile_yz_rows(yz_, yz_rows_, yz_grid_, context_.lx));
  write_file_atomic(out / "wall_z.csv", comments("wall_z", spec_.wall_bin_height) +
                                            "# sigma_yy compressive positive; sigma_yx, sigma_yz: force of the grains "
                                            "on the wall per area, same sign on both walls\n" +
                                            wall_z_header() + wall_z_rows(walls_, wall_grid_, context_.lx));
}

std::string Measurement::save() const {
  ByteSink out;
  out.f64s(signature(spec_));
  detector_.save(out);
  out.u64(sfd_step_);
  out.u64(end_step_);
  out.u64(unsteady_ ? 1 : 0);
  out.f64(unsteady_start_time_);
  out.f64(last_sample_time_);
  for (const BinnedSeries* s : {&z_, &yz_, &yz_rows_, &walls_.low, &walls_.high, &walls_.both}) s->save(out);
  forces_.save(out);
  return out.bytes();
}

void Measurement::load(std::string_view bytes, const std::string& where) {
  ByteSource in(bytes, where);
  if (in.f64s() != signature(spec_)) {
    throw InputError("measure", fmt::format("the [measure] settings differ from those of the checkpoint {}; a "
                                            "restart must keep them",
                                            where));
  }
  detector_.load(in);
  sfd_step_ = in.u64();
  end_step_ = in.u64();
  unsteady_ = in.u64() != 0;
  unsteady_start_time_ = in.f64();
  last_sample_time_ = in.f64();
  for (BinnedSeries* s : {&z_, &yz_, &yz_rows_, &walls_.low, &walls_.high, &walls_.both}) s->load(in);
  forces_.load(in);
  if (!in.at_end()) throw InputError(where, "run record: trailing bytes after the measurement state");
}

}  // namespace granflow
