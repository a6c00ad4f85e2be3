#pragma once
// Everything one simulation owns, as plain data: no global state, so several worlds can
// live in one process (a sweep, a test comparing two runs). Scenes build a World
// (scene/), solvers advance it (solver/), observers read it (measure/).
#include <cstdint>
#include <vector>

#include "granflow/contact/contact_model.hpp"
#include "granflow/core/simd_level.hpp"
#include "granflow/core/vec3.hpp"
#include "granflow/neighbor/cell_grid.hpp"
#include "granflow/neighbor/near_list.hpp"
#include "granflow/neighbor/verlet_list.hpp"
#include "granflow/state/domain.hpp"
#include "granflow/state/loaded_body.hpp"
#include "granflow/state/pair_damping.hpp"
#include "granflow/state/particles.hpp"
#include "granflow/state/stage_times.hpp"
#include "granflow/state/thread_scratch.hpp"
#include "granflow/state/wall.hpp"

namespace granflow {

// What the force stage saw, for the thermo log and the blow-up guard.
struct ContactStats {
  std::size_t contacts = 0;       // grain–grain + grain–wall contacts with delta > 0
  double max_overlap = 0;         // largest delta, <d>
  std::uint32_t max_overlap_grain = 0;  // id of a grain in that contact (the first found)
  std::uint32_t max_overlap_index = 0;  // that grain's index, while a stage runs (not saved)
};

// The statistics of one pass in index order over the grains of two passes over disjoint
// sets of grains, each in index order (the split-phase stage's wall contacts): on a tie the
// grain of the lower index is named, as a single pass names the first.
inline ContactStats merged_in_index_order(const ContactStats& a, const ContactStats& b) {
  ContactStats m = a;
  m.contacts = a.contacts + b.contacts;
  if (b.max_overlap > a.max_overlap || (b.max_overlap == a.max_overlap && b.max_overlap > 0 &&
                                        b.max_overlap_index < a.max_overlap_index)) {
    m.max_overlap = b.max_overlap;
    m.max_overlap_grain = b.max_overlap_grain;
    m.max_overlap_index = b.max_overlap_index;
  }
  return m;
}

struct World {
  Domain domain;
  Particles particles;
  std::vector<PlaneWall> walls;
  std::vector<LoadedBody> bodies;  // rigid bodies of glued grains free along one axis (shear-cell top)
  Vec3 gravity{0.0, 0.0, -1.0};  // g
  ContactModel contact;

  // neighbour search
  double skin = 0.2;          // Verlet skin of the current list, <d>
  // A fast flow rebuilds the list every few steps, while a longer list costs little per
  // step (the pair loop reads the near list). With skin_max > skin_base each new list gets
  // the skin that the fastest grain of the last step needs to go rebuild_steps steps before
  // the list is stale, within [skin_base, skin_max] (neighbor_update.cpp, next_skin). The
  // skin changes the cell size, hence the order of the sums: it is part of the results, and
  // a pure function of the state at the rebuild, so a restart follows the same skins.
  double skin_base = 0.2;     // <d>: the configured skin, the smallest
  double skin_max = 0;        // <d>; 0 (or <= skin_base): the skin stays skin_base
  double rebuild_steps = 10;  // steps a list should last
  int sort_every = 20;        // reorder grains by cell every this many rebuilds (0: never)
  // level of the overlap check and of the list build's row finder (core/simd_level.hpp,
  // neighbor/row_finder.hpp): any gives the same results
  SimdLevel simd = detect_simd_level();
  // near skin of the pair loop (neighbor/near_list.hpp), <d>: any value gives the same results.
  // The smallest one used: a fast flow widens it (solver/soft_sphere/neighbor_update.cpp) so
  // that a near list lasts about near_lifetime steps (0: never widened).
  double near_skin = 0.02;
  double near_lifetime = 8;
  // fastest real grain after the last step, sqrt(g<d>): widens the near skin and sizes the
  // next list's skin; not in checkpoints (rebuild_from_reference recomputes it)
  double max_speed = 0;
  VerletList list;
  PairDamping pair_damping;   // gamma_n of each entry of `list` (state/pair_damping.hpp)
  NearList near;              // the entries of `list` the pair loop checks
  CellGrid grid;
  std::vector<Vec3> ref_pos;  // real grains' positions at the last build
  std::uint64_t rebuilds = 0;

  // per real grain and wall (index i * walls.size() + w): tangential history xi
  std::vector<Vec3> wall_shear;
  // force exerted by the grains on each wall in the last force evaluation, m g
  std::vector<Vec3> wall_force;
  // per real grain and wall (same indexing as wall_shear): force of the wall on the grain
  // in the last force evaluation, m g (zero without contact); read by wall-stress observers
  std::vector<Vec3> wall_contact_force;

  ThreadScratch scratch;    // force-stage buffers of the threads (not part of the state)
  StageTimes times;         // seconds in the soft-sphere stages (not part of the state)

  double dt = 0;            // time step, sqrt(<d>/g)
  double time = 0;
  std::uint64_t step = 0;
  ContactStats stats;
};

// Index of the flat wall that is part of body b (its name is the body's: the plane behind
// the shear cell's bumpy top), or walls.size() if none. Both solvers move it with the body
// and count the grains' force on it in the body's.
inline std::size_t body_wall(const World& w, std::size_t b) {
  for (std::size_t q = 0; q < w.walls.size(); ++q)
    if (w.walls[q].name == w.bodies[b].name) return q;
  return w.walls.size();
}

// Body b moved by dz along its axis a: its displacement grows, and its plane n.x = offset
// (if it has one) follows, offset' = offset + dz (n . a). Both solvers' position updates.
inline void displace_body(World& w, std::size_t b, double dz) {
  LoadedBody& body = w.bodies[b];
  body.displacement += dz;
  const std::size_t q = body_wall(w, b);
  if (q < w.walls.size()) w.walls[q].offset += dz * dot(w.walls[q].normal, body.axis);
}

// Body b moves at v along its axis a, and so does its plane (PlaneWall::velocity = v a,
// what the contact laws see). Both solvers' velocity updates.
inline void set_body_velocity(World& w, std::size_t b, double v) {
  LoadedBody& body = w.bodies[b];
  body.velocity = v;
  const std::size_t q = body_wall(w, b);
  if (q < w.walls.size()) w.walls[q].velocity = v * body.axis;
}

}  // namespace granflow
