#include "granflow/run/validate_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "granflow/core/error.hpp"
#include "granflow/state/domain.hpp"

namespace granflow {
namespace {

// Each check names the key, the allowed range and the value found. The conditions are
// written so that NaN fails them, and non-finite values are rejected up front, so that no
// inf or NaN reaches the physics code.
void check_real(const char* key, double value, bool in_range, std::string_view allowed) {
  if (!std::isfinite(value) || !in_range) {
    throw InputError(key, fmt::format("must be {}, got {}", allowed, value));
  }
}

template <class Int>
void check_integer(const char* key, Int value, bool in_range, std::string_view allowed) {
  if (!in_range) throw InputError(key, fmt::format("must be {}, got {}", allowed, value));
}

void check_run(const RunSpec& r) {
  // A seed must be writable back as a TOML integer (signed 64-bit) for to_toml to round-trip.
  constexpr auto max_seed = static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max());
  check_integer("run.seed", r.seed, r.seed <= max_seed, "in [0, 9223372036854775807]");
  check_real("run.duration", r.duration, r.duration > 0, "> 0 (time, sqrt(<d>/g))");
  // Below 5 steps per collision the velocity Verlet integration of a contact is inaccurate;
  // above 1e5 a run would take forever for no gain.
  check_integer("run.dt_divisor", r.dt_divisor, r.dt_divisor >= 5 && r.dt_divisor <= 100000, "in [5, 100000]");
  check_real("run.guard_interval", r.guard_interval, r.guard_interval > 0, "> 0 (time, sqrt(<d>/g))");
}

void check_contact(const ContactSpec& c) {
  check_real("contact.kn", c.kn, c.kn > 0, "> 0 (stiffness, m g/<d>)");
  check_real("contact.en", c.en, c.en > 0 && c.en <= 1, "in (0, 1]");
  // A tangential spring stiffer than the normal one has no physical counterpart
  // (Hertz–Mindlin gives 2/3..1 for Poisson ratios in [0, 0.5]).
  check_real("contact.kt_over_kn", c.kt_over_kn, c.kt_over_kn > 0 && c.kt_over_kn <= 1, "in (0, 1]");
  check_real("contact.mu_pp", c.mu_pp, c.mu_pp >= 0, ">= 0");
  check_real("contact.mu_pw", c.mu_pw, c.mu_pw >= 0, ">= 0");
}

void check_neighbor(const NeighborSpec& n) {
  // The skin is compared with the grain size: beyond one diameter the lists get huge.
  check_real("neighbor.skin", n.skin, n.skin > 0 && n.skin < 1, "in (0, 1) (length, <d>)");
  check_integer("neighbor.sort_every", n.sort_every, n.sort_every >= 0, ">= 0");
  check_real("neighbor.skin_max", n.skin_max, n.skin_max == 0 || (n.skin_max >= n.skin && n.skin_max < 1),
             "0 (a fixed skin) or in [neighbor.skin, 1) (length, <d>)");
  check_integer("neighbor.rebuild_steps", n.rebuild_steps, n.rebuild_steps >= 1, ">= 1");
}

void check_bumpy_walls(const BumpyBaseSpec& b, const char* table) {
  const auto key = [table](const char* name) { return fmt::format("{}.{}", table, name); };
  check_real(key("pour_layers").c_str(), b.pour_layers, b.pour_layers > 0, "> 0 (layers of grains)");
  check_real(key("pour_kn").c_str(), b.pour_kn, b.pour_kn > 0, "> 0 (stiffness, m g/<d>)");
  check_real(key("pour_en").c_str(), b.pour_en, b.pour_en > 0 && b.pour_en <= 1, "in (0, 1]");
  check_real(key("pour_time").c_str(), b.pour_time, b.pour_time > 0, "> 0 (time, sqrt(<d>/g))");
  check_real(key("glue_gap").c_str(), b.glue_gap, b.glue_gap > 0, "> 0 (length, <d>)");
}

void check_cell_sides(const char* lx_key, double lx, const char* width_key, double width) {
  const std::string allowed = fmt::format("<= {:g} (length, <d>: double-precision positions then resolve 1e-8 <d>)",
                                          kMaxCellSide);
  check_real(lx_key, lx, lx <= kMaxCellSide, allowed);
  check_real(width_key, width, width <= kMaxCellSide, allowed);
}

void check_chute(const ChuteSpec& c, const NeighborSpec& n) {
  check_integer("chute.n_grains", c.n_grains, c.n_grains >= 1 && c.n_grains <= 50'000'000, "in [1, 50000000]");
  check_real("chute.theta_deg", c.theta_deg, c.theta_deg >= 0 && c.theta_deg < 90, "in [0, 90) (degrees)");
  // The diameters come first: width and lx are bounded by d_max.
  check_real("chute.d_max", c.d_max, c.d_max > 0, "> 0 (length, <d>)");
  check_real("chute.d_min", c.d_min, c.d_min > 0 && c.d_min <= c.d_max,
             fmt::format("in (0, chute.d_max = {}] (length, <d>)", c.d_max));
  check_real("chute.width", c.width, c.width > c.d_max,
             fmt::format("> chute.d_max = {} so that a grain fits between the sidewalls (length, <d>)", c.d_max));
  // A grain's periodic image must lie beyond its own interaction range (d_max + skin) on
  // both sides with a margin, or the ghost layer would make a grain touch its own image.
  const double min_lx = 3 * (c.d_max + std::max(n.skin, n.skin_max));
  check_real("chute.lx", c.lx, c.lx > min_lx,
             fmt::format("> 3 * (chute.d_max + the largest neighbor.skin) = {} so that no grain sees its own periodic "
                         "image (length, <d>)",
                         min_lx));
  check_cell_sides("chute.lx", c.lx, "chute.width", c.width);
  check_real("chute.initial_speed", c.initial_speed, c.initial_speed >= 0, ">= 0 (velocity, sqrt(g<d>))");

  check_bumpy_walls(c.base, "chute.base");
}

void check_shear_cell(const ShearCellSpec& c, const NeighborSpec& n) {
  check_integer("shear_cell.n_grains", c.n_grains, c.n_grains >= 1 && c.n_grains <= 50'000'000, "in [1, 50000000]");
  check_real("shear_cell.d_max", c.d_max, c.d_max > 0, "> 0 (length, <d>)");
  check_real("shear_cell.d_min", c.d_min, c.d_min > 0 && c.d_min <= c.d_max,
             fmt::format("in (0, shear_cell.d_max = {}] (length, <d>)", c.d_max));
  check_real("shear_cell.width", c.width, c.width > c.d_max,
             fmt::format("> shear_cell.d_max = {} so that a grain fits between the sidewalls (length, <d>)", c.d_max));
  const double min_lx = 3 * (c.d_max + std::max(n.skin, n.skin_max));
  check_real("shear_cell.lx", c.lx, c.lx > min_lx,
             fmt::format("> 3 * (shear_cell.d_max + the largest neighbor.skin) = {} so that no grain sees its own periodic "
                         "image (length, <d>)",
                         min_lx));
  check_cell_sides("shear_cell.lx", c.lx, "shear_cell.width", c.width);
  check_real("shear_cell.en", c.en, c.en > 0 && c.en <= 1, "in (0, 1]");
  check_real("shear_cell.wall_velocity", c.wall_velocity, true, "finite (velocity, sqrt(g<d>))");
  check_real("shear_cell.top_mass", c.top_mass, c.top_mass > 0, "> 0 (M / (N m))");
  check_real("shear_cell.initial_speed", c.initial_speed, c.initial_speed >= 0, ">= 0 (velocity, sqrt(g<d>))");
  check_real("shear_cell.top_gap", c.top_gap, c.top_gap >= 0, ">= 0 (length, <d>)");
  check_bumpy_walls(c.walls, "shear_cell.walls");
}

// The scene and solver choice. The contact dynamics settings are checked whatever the
// method, as every key written is (a value out of range is an error even where it is not
// used); the candidate distance must lie inside the Verlet skin (every pair closer than it
// is in the list) only when contact dynamics runs.
void check_scene_and_method(const SimulationSpec& spec) {
  if (spec.run.scene != SceneKind::chute && spec.run.scene != SceneKind::shear_cell) {
    throw InputError("run.scene", fmt::format("must be \"chute\" or \"shear_cell\", got enum value {}",
                                              static_cast<int>(spec.run.scene)));
  }
  validate(spec.contact_dynamics);
  if (spec.run.method == Method::contact_dynamics) {
    if (!(spec.contact_dynamics.alert_distance < spec.neighbor.skin))
      throw InputError("contact_dynamics.alert_distance",
                       fmt::format("must be below neighbor.skin ({}), got {}", spec.neighbor.skin,
                                   spec.contact_dynamics.alert_distance));
    if (!spec.input.lammps_data.empty())
      throw InputError("input.lammps_data", "must be \"\" with run.method = \"contact_dynamics\"");
    // The skin follows the soft-sphere step's fastest grain; contact dynamics has no such check.
    if (spec.neighbor.skin_max != 0.0)
      throw InputError("neighbor.skin_max", "must be 0 with run.method = \"contact_dynamics\" (a soft-sphere option)");
  } else if (spec.run.method != Method::soft_sphere) {
    throw InputError("run.method", fmt::format("must be \"soft_sphere\" or \"contact_dynamics\", got enum value {}",
                                               static_cast<int>(spec.run.method)));
  }
  if (spec.run.scene == SceneKind::shear_cell && !spec.input.lammps_data.empty()) {
    throw InputError("input.lammps_data", "must be \"\" with run.scene = \"shear_cell\": a LAMMPS data file "
                                          "gives a chute's grains (docs/lammps.md)");
  }
}

void check_output(const OutputSpec& o) {
  if (o.dir.empty()) throw InputError("output.dir", "must be a non-empty directory name, got \"\"");
  // POSIX paths cannot hold a NUL byte; a string with one would silently be cut short.
  if (o.dir.find('\0') != std::string::npos) throw InputError("output.dir", "must not contain a NUL character");
  check_real("output.thermo_interval", o.thermo_interval, o.thermo_interval > 0, "> 0 (time, sqrt(<d>/g))");
  check_real("output.snapshot_interval", o.snapshot_interval, o.snapshot_interval >= 0,
             ">= 0 (time, sqrt(<d>/g); 0: no snapshots)");
  check_real("output.checkpoint_interval", o.checkpoint_interval, o.checkpoint_interval >= 0,
             ">= 0 (time, sqrt(<d>/g); 0: only at the end)");
  check_real("output.progress_interval", o.progress_interval, o.progress_interval >= 0,
             ">= 0 (wall-clock seconds; 0: lines at tenths of the run only)");
  switch (o.progress) {
    case ProgressMode::automatic:
    case ProgressMode::bar:
    case ProgressMode::lines:
    case ProgressMode::none:
      return;
  }
  throw InputError("output.progress", fmt::format("must be one of \"auto\", \"bar\", \"lines\", \"none\", got enum value {}",
                                                  static_cast<int>(o.progress)));
}

void check_safety(const SafetyLimits& s) {
  check_real("safety.max_overlap", s.max_overlap_fraction, s.max_overlap_fraction > 0 && s.max_overlap_fraction <= 1,
             "in (0, 1] (fraction of the smallest grain diameter)");
  check_real("safety.max_speed", s.max_speed, s.max_speed > 0, "> 0 (velocity, sqrt(g<d>))");
}

// The keys of the LAMMPS interoperability (docs/lammps.md). The data file itself is read,
// and its errors reported with file:line, when the run starts.
void check_lammps_keys(const SimulationSpec& spec) {
  if (spec.input.lammps_data.find('\0') != std::string::npos) {
    throw InputError("input.lammps_data", "must not contain a NUL character");
  }
  for (const int type : spec.input.glued_types) {
    check_integer("input.glued_types", type, type >= 1, "a list of LAMMPS atom types, each >= 1");
  }
  if (spec.lever_arm != LeverArm::mid_overlap && spec.lever_arm != LeverArm::full_radius) {
    throw InputError("contact.lever_arm", fmt::format("must be \"mid_overlap\" or \"full_radius\", got enum value {}",
                                                      static_cast<int>(spec.lever_arm)));
  }
  if (spec.output.dump_format != DumpFormat::vtu && spec.output.dump_format != DumpFormat::lammps &&
      spec.output.dump_format != DumpFormat::both) {
    throw InputError("output.dump_format", fmt::format("must be \"vtu\", \"lammps\" or \"both\", got enum value {}",
                                                       static_cast<int>(spec.output.dump_format)));
  }
  if (spec.output.dump_columns != DumpColumns::state && spec.output.dump_columns != DumpColumns::forces) {
    throw InputError("output.dump_columns", fmt::format("must be \"state\" or \"forces\", got enum value {}",
                                                        static_cast<int>(spec.output.dump_columns)));
  }
}

// The [measure] table (docs/config.md). The SFD window must hold enough samples for its
// test (SteadyStateDetector::min_samples = 16), the averaging at least a few.
void check_measure(const MeasureSpec& m) {
  check_real("measure.sample_interval", m.sample_interval, m.sample_interval > 0, "> 0 (time, sqrt(<d>/g))");
  check_real("measure.bin_width", m.bin_width, m.bin_width > 0 && m.bin_width <= 10, "in (0, 10] (length, <d>)");
  check_real("measure.yz_bin_height", m.yz_bin_height, m.yz_bin_height > 0 && m.yz_bin_height <= 10,
             "in (0, 10] (length, <d>)");
  check_integer("measure.yz_bins_y", m.yz_bins_y, m.yz_bins_y >= 1 && m.yz_bins_y <= 1000, "in [1, 1000]");
  check_real("measure.wall_bin_height", m.wall_bin_height, m.wall_bin_height > 0 && m.wall_bin_height <= 10,
             "in (0, 10] (length, <d>)");
  check_real("measure.gamma_half_width", m.gamma_half_width, m.gamma_half_width > 0, "> 0 (length, <d>)");
  check_real("measure.sfd_window", m.sfd_window, m.sfd_window >= 16 * m.sample_interval,
             fmt::format(">= 16 * measure.sample_interval = {} so that the test has 16 samples (time, sqrt(<d>/g))",
                         16 * m.sample_interval));
  check_real("measure.sfd_tolerance", m.sfd_tolerance, m.sfd_tolerance > 0, "> 0 (relative change)");
  check_real("measure.sfd_sigmas", m.sfd_sigmas, m.sfd_sigmas > 0, "> 0 (standard errors)");
  check_real("measure.sfd_change_sigmas", m.sfd_change_sigmas, m.sfd_change_sigmas >= 0, ">= 0 (standard errors)");
  check_real("measure.averaging_duration", m.averaging_duration, m.averaging_duration >= 2 * m.sample_interval,
             fmt::format(">= 2 * measure.sample_interval = {} (time, sqrt(<d>/g))", 2 * m.sample_interval));
  check_real("measure.unsteady_averaging_start", m.unsteady_averaging_start, m.unsteady_averaging_start >= 0,
             ">= 0 (time, sqrt(<d>/g); 0: never average an unsteady flow)");
}

// The explicit dashpot's damping per step is dt gamma_n / m_eff = 2 |ln e_n| / dt_divisor
// (dt = t_c / dt_divisor, t_c the damped collision time, which grows without bound as
// e_n -> 0). Above 1 the step no longer resolves a collision: a review measured rebounds of
// 0.22 at e_n = 1e-13 and 1.53 (energy gained) at 1e-20, with dt_divisor 50.
void check_damping_resolved(const char* key, double en, int dt_divisor) {
  const double floor = std::exp(-0.5 * dt_divisor);
  check_real(key, en, en >= floor,
             fmt::format(">= exp(-run.dt_divisor / 2) = {:.3g}: below it the dashpot takes more than the whole "
                         "approach speed in one step (2 |ln e_n| / dt_divisor > 1) and collisions are not "
                         "resolved; raise run.dt_divisor, or use contact dynamics for e = 0",
                         floor));
}

// What the soft-sphere step needs of the restitutions and the shear cell's lid. The pours
// are soft-sphere whatever the method.
void check_soft_sphere_resolution(const SimulationSpec& spec) {
  const int n = spec.run.dt_divisor;
  check_damping_resolved("chute.base.pour_en", spec.chute.base.pour_en, n);
  check_damping_resolved("shear_cell.walls.pour_en", spec.shear_cell.walls.pour_en, n);
  if (spec.run.method != Method::soft_sphere) return;
  check_damping_resolved("contact.en", spec.contact.en, n);
  check_damping_resolved("shear_cell.en", spec.shear_cell.en, n);
  // dt comes from grain pairs; a lid lighter than the lightest grain would have a faster
  // contact oscillation than any pair (a review launched a 1e-6 lid at 352 sqrt(g<d>)).
  const ShearCellSpec& c = spec.shear_cell;
  const double lightest = c.d_min * c.d_min * c.d_min;  // m, a grain of diameter <d> weighing 1
  check_real("shear_cell.top_mass", c.top_mass, c.top_mass * static_cast<double>(c.n_grains) >= lightest,
             fmt::format(">= shear_cell.d_min^3 / shear_cell.n_grains = {:.3g} with run.method = \"soft_sphere\": "
                         "a lid lighter than the lightest grain is not resolved by dt, which grain pairs set",
                         lightest / static_cast<double>(c.n_grains)));
}

}  // namespace

void validate_spec(const SimulationSpec& spec) {
  check_run(spec.run);
  check_contact(spec.contact);
  check_neighbor(spec.neighbor);
  check_scene_and_method(spec);
  check_chute(spec.chute, spec.neighbor);
  check_shear_cell(spec.shear_cell, spec.neighbor);
  check_output(spec.output);
  check_safety(spec.safety);
  check_lammps_keys(spec);
  check_measure(spec.measure);
  check_soft_sphere_resolution(spec);
}

}  // namespace granflow
