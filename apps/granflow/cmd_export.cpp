// `granflow export --lammps CHECKPOINT.gfc -o DIR`: a checkpoint as a LAMMPS data file
// (DIR/data.lammps), an input script running the same physics (DIR/in.lammps) and, for a
// chute, the granflow config running the same physics from that data file
// (DIR/granflow.toml); docs/lammps.md.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "commands.hpp"
#include "granflow/core/atomic_file.hpp"
#include "granflow/core/error.hpp"
#include "granflow/io/checkpoint.hpp"
#include "granflow/io/config.hpp"
#include "granflow/io/lammps_data.hpp"
#include "granflow/io/lammps_input.hpp"
#include "granflow/scene/chute.hpp"
#include "granflow/scene/chute_walls.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"

namespace granflow::cli {

namespace {
struct ExportArgs {
  std::string checkpoint;
  std::string output_dir = ".";
};

// The incline of a chute's gravity, degrees: the shortest decimal (of 1 to 17 digits) that
// gives back the same gravity bit for bit, so that 30 is written as 30, not as the
// 29.999999999999996 that atan2 returns.
double theta_of(const Vec3& gravity) {
  const double exact = std::atan2(gravity.x, -gravity.z) * 180.0 / std::numbers::pi;
  for (int digits = 1; digits <= 17; ++digits) {
    const double t = std::stod(fmt::format("{:.{}g}", exact, digits));
    const Vec3 g = chute_gravity(t);
    if (g.x == gravity.x && g.y == gravity.y && g.z == gravity.z) return t;
  }
  return exact;
}

// The config that rebuilds w's physics from its exported data file: chute walls, gravity,
// contact law, lever arm, neighbour search and dt (as t_c / dt_divisor). nullopt with the
// reason when w is not a chute this way (other walls, a dt that is no t_c / integer).
std::optional<SimulationSpec> config_for(const World& w, std::string& why_not) {
  if (w.walls.size() != 3 || w.walls[base_wall].name != "base" || w.walls[sidewall_low].name != "sidewall_low" ||
      w.walls[sidewall_high].name != "sidewall_high") {
    why_not = "its walls are not the chute's base and two sidewalls";
    return std::nullopt;
  }
  SimulationSpec spec;
  spec.chute.width = -2.0 * w.walls[sidewall_low].offset;
  spec.chute.lx = w.domain.lx;
  spec.chute.theta_deg = theta_of(w.gravity);
  spec.contact.kn = w.contact.normal.kn;
  spec.contact.en = w.contact.en;
  spec.contact.kt_over_kn = w.contact.tangential.kt / w.contact.normal.kn;
  spec.contact.mu_pp = w.contact.mu_pp;
  spec.contact.mu_pw = w.walls[sidewall_low].mu;
  spec.lever_arm = w.contact.lever_overlap_fraction == 0.0 ? LeverArm::full_radius : LeverArm::mid_overlap;
  spec.neighbor.skin = w.skin;
  spec.neighbor.sort_every = w.sort_every;
  const double tc = shortest_collision_time(w);
  const auto divisor = static_cast<int>(std::lround(tc / w.dt));
  if (tc / divisor != w.dt) {
    why_not = "its dt is not t_c / an integer";
    return std::nullopt;
  }
  spec.run.dt_divisor = divisor;
  spec.run.duration = 1000 * w.dt;
  spec.output.dir = "granflow_run";
  spec.output.snapshot_interval = 0.0;
  spec.output.dump_format = DumpFormat::lammps;
  spec.input.lammps_data = "data.lammps";
  spec.input.glued_types = {2};
  return spec;
}
}  // namespace

Command add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* sub = app.add_subcommand("export", "Write a checkpoint in another code's format (LAMMPS)");
  sub->add_option("--lammps", args->checkpoint, "Checkpoint (.gfc) to write as LAMMPS data.lammps + in.lammps")
      ->required();
  sub->add_option("-o,--output", args->output_dir, "Directory for data.lammps, in.lammps and (a chute state) granflow.toml")
      ->capture_default_str();
  return [args]() {
    check_output_path("-o", args->output_dir, true);
    const World w = read_checkpoint(args->checkpoint).world;
    std::string script;
    try {
      script = lammps_input_script(w);
    } catch (const std::invalid_argument& e) {
      throw InputError(args->checkpoint, fmt::format("cannot be expressed in LAMMPS: {}", e.what()));
    }
    const std::filesystem::path dir(args->output_dir);
    std::filesystem::create_directories(dir);
    write_lammps_data(dir / "data.lammps", w);
    write_file_atomic(dir / "in.lammps", script);
    std::string why_not;
    if (const auto spec = config_for(w, why_not)) {
      write_file_atomic(dir / "granflow.toml", to_toml(*spec));
      std::cout << "granflow.toml runs the same physics from data.lammps (granflow run granflow.toml, from " << dir.string()
                << ")\n";
    } else {
      // One left by an earlier export into this directory would describe another state.
      const bool removed = std::filesystem::remove(dir / "granflow.toml");
      std::cout << "no granflow.toml" << (removed ? " (the one of an earlier export removed)" : "") << ": " << why_not
                << "\n";
    }
    std::size_t glued = 0;
    for (std::size_t i = 0; i < w.particles.n_real; ++i) glued += w.particles.glued[i];
    std::cout << fmt::format("exported step {} ({} grains, {} glued as type 2, dt = {:.17g}) to {} and {}\n", w.step,
                             w.particles.n_real, glued, w.dt, (dir / "data.lammps").string(),
                             (dir / "in.lammps").string());
    std::cout << "the data file carries no contact history: both codes start from fresh tangential springs\n";
    return 0;
  };
}

}  // namespace granflow::cli
