#pragma once
// How a run proceeds and what it writes, as plain data with defaults (docs/config.md).
#include <cstdint>
#include <string>
#include <vector>

#include "granflow/measure/measure_spec.hpp"
#include "granflow/scene/chute_spec.hpp"
#include "granflow/scene/shear_cell_spec.hpp"
#include "granflow/solver/contact_dynamics/cd_settings.hpp"
#include "granflow/solver/soft_sphere/blowup_guard.hpp"

namespace granflow {

struct NeighborSpec {
  double skin = 0.2;   // Verlet skin, <d>
  int sort_every = 20; // reorder grains by cell every this many list rebuilds (0: never)
  // > skin: in a fast flow the skin of each new list grows up to this, so that the list
  // lasts about rebuild_steps steps (state/world.hpp); 0: the skin stays `skin`
  double skin_max = 0.0;
  int rebuild_steps = 10;
};

enum class ProgressMode { automatic, bar, lines, none };

// Snapshot file formats: ParaView .vtu, LAMMPS-style text dump (OVITO), or both (docs/lammps.md).
enum class DumpFormat { vtu, lammps, both };
// Columns of a LAMMPS-style dump: the state, or the state and the forces and torques.
enum class DumpColumns { state, forces };

struct OutputSpec {
  std::string dir = "results";       // all outputs go here
  double thermo_interval = 0.05;     // thermo log row every this much time, sqrt(<d>/g)
  double snapshot_interval = 1.0;    // VTU snapshot every this much time (0: none)
  double checkpoint_interval = 5.0;  // checkpoint every this much time (0: only at the end)
  ProgressMode progress = ProgressMode::automatic;  // bar on a terminal, lines otherwise
  double progress_interval = 300.0;  // lines: one at least this often, wall-clock seconds (0: at tenths only)
  DumpFormat dump_format = DumpFormat::vtu;         // format of the snapshots
  DumpColumns dump_columns = DumpColumns::state;    // columns of a LAMMPS-style dump
};

// Where the grains come from: the chute builder, or a LAMMPS data file (docs/lammps.md).
struct InputSpec {
  std::string lammps_data;          // "": build the chute; else read the grains from this file
  std::vector<int> glued_types{2};  // atom types of that file that are glued (immobile) grains
};

// Lever arm of the contact point from each centre (ContactModel::lever_overlap_fraction):
// mid-overlap (r - delta/2, conserves angular momentum) or the full radius r.
enum class LeverArm { mid_overlap, full_radius };

// The geometry a run builds: the gravity-driven chute (SPEC.md §1, [chute]) or the
// shear cell (SPEC.md §2, [shear_cell]).
enum class SceneKind { chute, shear_cell };
// The solver: soft-sphere MD (SPEC.md §3) or contact dynamics (SPEC.md §4, [contact_dynamics]).
enum class Method { soft_sphere, contact_dynamics };

struct RunSpec {
  SceneKind scene = SceneKind::chute;
  Method method = Method::soft_sphere;
  std::uint64_t seed = 1;       // seeds every random choice (sizes, positions, velocities)
  double duration = 10.0;       // simulated time of the run, sqrt(<d>/g)
  int dt_divisor = 50;          // dt = t_c / dt_divisor
  double guard_interval = 0.1;  // keep an in-memory copy of the last good state this often
};

// A whole simulation's input.
struct SimulationSpec {
  RunSpec run;
  ContactSpec contact;
  NeighborSpec neighbor;
  ChuteSpec chute;
  ShearCellSpec shear_cell;
  OutputSpec output;
  SafetyLimits safety;
  InputSpec input;
  LeverArm lever_arm = LeverArm::mid_overlap;  // [contact] lever_arm
  MeasureSpec measure;                         // [measure]: profiles, wall stresses, SFD detection
  ContactDynamicsSettings contact_dynamics;    // [contact_dynamics]: used when run.method = "contact_dynamics"
};

}  // namespace granflow
