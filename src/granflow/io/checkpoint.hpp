#pragma once
// Binary checkpoints: everything a World needs to continue bit for bit, plus an opaque
// blob the run loop fills with its own bookkeeping.
//
// Layout (format version 3, all integers and doubles little-endian, doubles as their
// IEEE-754 bit pattern, so a file is portable across hosts):
//
//   header    "GFCKPT" (6 bytes), u32 version, u64 total file size in bytes
//   settings  f64 domain.lx; 3 f64 gravity;
//             f64 normal.kn, normal.damping_factor, tangential.kt, mu_pp, en, lever_overlap_fraction;
//             f64 skin, i64 sort_every, u64 rebuilds; f64 dt, f64 time, u64 step;
//             u64 stats.contacts, f64 stats.max_overlap, u32 stats.max_overlap_grain
//   walls     u64 count, then per wall: u64 name length + name bytes, 3 f64 normal,
//             f64 offset, f64 mu, 3 f64 velocity, 3 f64 wall_force
//   bodies    u64 count, then per LoadedBody: u64 name length + name bytes, 3 f64 axis,
//             f64 mass, applied_force, velocity, displacement, contact_force
//   grains    u64 n_real, then one array after another, n_real entries each:
//             pos, vel, omega, force, torque (3 f64 each), radius, mass, inv_mass,
//             inv_inertia (f64), id (u32), glued (u8: 0, 1, or 2 + the index of
//             an existing body)
//   ref_pos   u64 count (= n_real), 3 f64 each
//   wall_shear u64 count (= n_real * walls), 3 f64 each
//   history   u64 count, then per record u64 pair key, 3 f64 xi (HistoryRecord: xi of
//             the smaller id; sorted by key, as collect_history returns them)
//   run blob  u64 length + bytes
//   checksum  u64 FNV-1a 64 (offset basis 0xcbf29ce484222325, prime 0x100000001b3)
//             over every preceding byte of the file
//
// Ghost grains, the Verlet list and the cell grid are not stored: the reader rebuilds
// them from ref_pos (rebuild_from_reference), which gives the list of the run that wrote
// the file. stats and wall_force are stored although the next step recomputes them, so
// observers reading them right after a restart see what they saw before it.
#include <filesystem>
#include <string>
#include <string_view>

#include "granflow/state/world.hpp"

namespace granflow {

// Writes w (a prepared world: ref_pos and wall_shear sized for its real grains) and
// run_blob to path atomically (core/atomic_file.hpp).
void write_checkpoint(const std::filesystem::path& path, const World& w, std::string_view run_blob);

struct LoadedCheckpoint {
  World world;
  std::string run_blob;
};

// Reads and verifies a checkpoint; the world is ready to step (list rebuilt, history
// restored, ghosts refreshed). Throws InputError(where = path) on any problem.
LoadedCheckpoint read_checkpoint(const std::filesystem::path& path);

}  // namespace granflow
