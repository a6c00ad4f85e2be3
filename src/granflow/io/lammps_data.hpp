#pragma once
// LAMMPS data files for atom_style sphere (docs/lammps.md): the grains of a World written
// for LAMMPS, and data files from LAMMPS (or built elsewhere) read back.
//
// Layout written and read (LAMMPS read_data; only what atom_style sphere needs):
//
//   <title line>
//   <blank>
//   N atoms
//   T atom types
//   xlo xhi xlo xhi      (and ylo yhi, zlo zhi)
//   <blank>
//   Atoms # sphere
//   <blank>
//   id type diameter density x y z [ix iy iz]     N lines
//   <blank>
//   Velocities
//   <blank>
//   id vx vy vz wx wy wz                          N lines (the section is optional)
//
// Granflow writes grain id k as LAMMPS id k + 1 (LAMMPS ids start at 1), mobile grains as
// type 1 and glued grains as type 2, and every double with 17 significant digits, so
// that reading the file gives back each value bit for bit. The density column is chosen
// so that sphere_mass(radius, density) reproduces the grain's mass exactly
// (exact_density()). Image flags are written as 0 0 0: granflow keeps x in [0, L_x) up to
// skin/2, and a position outside the box is the periodic image LAMMPS wraps back.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "granflow/core/vec3.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

struct LammpsAtom {
  std::int64_t id = 0;   // LAMMPS atom id, >= 1
  int type = 1;          // in [1, atom types]
  double diameter = 0;   // <d>, > 0
  double density = 0;    // m / <d>^3, > 0
  Vec3 pos;              // <d>
  Vec3 vel;              // sqrt(g<d>); zero without a Velocities section
  Vec3 omega;            // sqrt(g/<d>)
  std::size_t line = 0;  // line of its Atoms entry, for messages
  std::size_t velocity_line = 0;  // line of its Velocities entry (0: none)
};

struct LammpsData {
  std::size_t atom_types = 0;
  Vec3 lo, hi;  // box bounds, <d>
  std::vector<LammpsAtom> atoms;  // in file order
  bool has_velocities = false;
};

// Parses a data file held in memory; source_name prefixes the "name:line" of errors.
// Throws InputError(where = "name:line") on a missing header count, an unknown header
// line or section, a wrong column count, a non-numeric or out-of-range value, a duplicate
// or unknown id, or a truncated section.
LammpsData parse_lammps_data(std::string_view text, const std::string& source_name);
LammpsData read_lammps_data(const std::filesystem::path& file);

// The density that makes sphere_mass(radius, density) == mass bit for bit when one
// exists within a few ulps of mass / volume (always for grains made by Particles::add);
// otherwise the nearest value found.
double exact_density(double radius, double mass);

// Box of an exported world: x in [0, L_x) (periodic), y spanning the walls and grains,
// z from min(0, lowest grain bottom) to one diameter above the highest grain top.
struct LammpsBox {
  Vec3 lo, hi;
};
LammpsBox export_box(const World& w);

// The data file of w's real grains (ghosts excluded), in array order.
std::string lammps_data_document(const World& w);
void write_lammps_data(const std::filesystem::path& path, const World& w);

}  // namespace granflow
