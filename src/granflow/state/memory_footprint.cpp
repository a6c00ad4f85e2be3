#include "granflow/state/memory_footprint.hpp"

namespace granflow {

namespace {
template <class T>
std::size_t bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}
}  // namespace

MemoryFootprint memory_footprint(const World& w) {
  MemoryFootprint m;
  const Particles& p = w.particles;
  m.grains = bytes(p.pos) + bytes(p.vel) + bytes(p.omega) + bytes(p.force) + bytes(p.torque) + bytes(p.radius) +
             bytes(p.inv_mass) + bytes(p.inv_inertia) + bytes(p.mass) + bytes(p.id) + bytes(p.glued) +
             bytes(p.ghost_owner);
  m.neighbor_list = bytes(w.list.row_start) + bytes(w.list.neighbor) + bytes(w.list.shear) + bytes(w.ref_pos) +
                   bytes(w.near.row_start) + bytes(w.near.first) + bytes(w.near.neighbor) + bytes(w.near.entry) +
                   bytes(w.near.touched) + bytes(w.near.keep) + bytes(w.near.ref_pos) + bytes(w.near.shear) +
                   bytes(w.near.gamma_n) +
                   bytes(w.pair_damping.gamma_n) + w.list.member_columns.heap_bytes();
  m.cell_grid = w.grid.heap_bytes();
  m.walls = bytes(w.wall_shear) + bytes(w.wall_force) + bytes(w.wall_contact_force);
  const ThreadScratch& s = w.scratch;
  for (const ThreadSpill& t : s.spill) m.scratch += bytes(t.force) + bytes(t.torque);
  for (const RowBuffer& b : w.list.parts) m.scratch += bytes(b.data);
  m.scratch += bytes(w.list.parts);
  m.scratch += bytes(s.spill) + bytes(s.row_split) + bytes(s.spill_end) + bytes(s.wall.grain) + bytes(s.wall.normal) +
               bytes(s.wall.offset) + bytes(s.wall_partial) + bytes(s.pair_stats) + bytes(s.wall_stats);
  return m;
}

}  // namespace granflow
