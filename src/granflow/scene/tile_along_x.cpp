#include "granflow/scene/tile_along_x.hpp"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "granflow/core/error.hpp"
#include "granflow/solver/soft_sphere/neighbor_update.hpp"

namespace granflow {

namespace {

template <class T>
void repeat(const std::vector<T>& in, std::size_t n, int copies, std::vector<T>& out) {
  out.clear();
  for (int c = 0; c < copies; ++c) out.insert(out.end(), in.begin(), in.begin() + static_cast<std::ptrdiff_t>(n));
}

void shift_copies(std::vector<Vec3>& x, std::size_t n, double lx) {
  for (std::size_t k = 0; k < x.size(); ++k) x[k].x += static_cast<double>(k / n) * lx;
}

// The springs of the copies, keyed by the new ids (in key order, as collect_history
// gives them for files: restore_history itself takes any order).
std::vector<HistoryRecord> tiled_history(const World& w, int copies, std::uint32_t span) {
  const Particles& p = w.particles;
  std::vector<std::size_t> index(span, 0);
  for (std::size_t i = 0; i < p.n_real; ++i) index[p.id[i]] = i;
  const double half = 0.5 * w.domain.lx;
  std::vector<HistoryRecord> out;
  for (const HistoryRecord& r : collect_history(w.list, p)) {
    const auto a = static_cast<std::uint32_t>(r.key >> 32);  // pair_key: smaller id high
    const auto b = static_cast<std::uint32_t>(r.key & 0xffffffffu);
    const double dx = w.ref_pos[index[b]].x - w.ref_pos[index[a]].x;
    const int shift = dx > half ? -1 : (dx < -half ? 1 : 0);  // b's copy relative to a's
    for (int c = 0; c < copies; ++c) {
      const std::uint32_t ta = a + static_cast<std::uint32_t>(c) * span;
      const std::uint32_t tb = b + static_cast<std::uint32_t>((c + shift + copies) % copies) * span;
      out.push_back({pair_key(ta, tb), ta < tb ? r.xi : -r.xi});
    }
  }
  std::sort(out.begin(), out.end(), [](const HistoryRecord& l, const HistoryRecord& r) { return l.key < r.key; });
  return out;
}

}  // namespace

World tile_along_x(const World& w, int copies) {
  if (copies < 1) throw InputError("tile", fmt::format("the number of copies must be >= 1, got {}", copies));
  if (!w.bodies.empty()) throw InputError("tile", "a world with loaded bodies cannot be tiled (its body would become one per copy)");
  const Particles& p = w.particles;
  const std::size_t n = p.n_real;
  if (w.ref_pos.size() != n) throw InputError("tile", "the world has no neighbour list yet (prepare it first)");
  for (const PlaneWall& wall : w.walls)
    if (wall.normal.x != 0.0)
      throw InputError("tile", fmt::format("wall '{}' is not parallel to x: copies along x would cut it", wall.name));
  // A spring's image is chosen as the one within L_x / 2, which is unique only if no
  // pair reaches that far.
  if (!(w.domain.lx > 2.0 * neighbor_cutoff(p, w.skin)))
    throw InputError("tile", fmt::format("the period {} is too short to tell a spring's periodic image (needs > {})",
                                         w.domain.lx, 2.0 * neighbor_cutoff(p, w.skin)));
  std::uint32_t max_id = 0;
  for (std::size_t i = 0; i < n; ++i) max_id = std::max(max_id, p.id[i]);
  const std::uint64_t span = std::uint64_t{max_id} + 1;
  if (span * static_cast<std::uint64_t>(copies) > std::numeric_limits<std::uint32_t>::max())
    throw InputError("tile", fmt::format("{} copies of ids up to {} overflow 32-bit grain ids", copies, max_id));
  const auto span32 = static_cast<std::uint32_t>(span);

  World out;
  out.domain.lx = w.domain.lx * copies;
  out.walls = w.walls;
  out.gravity = w.gravity;
  out.contact = w.contact;
  out.skin = w.skin;
  out.skin_base = w.skin_base;
  out.skin_max = w.skin_max;
  out.rebuild_steps = w.rebuild_steps;
  out.sort_every = w.sort_every;
  out.near_skin = w.near_skin;
  out.rebuilds = 0;  // a new world: its first rebuild sorts the copies by cell (neighbor_update.cpp)
  out.dt = w.dt;
  out.time = w.time;
  out.step = w.step;

  Particles& q = out.particles;
  repeat(p.pos, n, copies, q.pos);
  shift_copies(q.pos, n, w.domain.lx);
  repeat(p.vel, n, copies, q.vel);
  repeat(p.omega, n, copies, q.omega);
  repeat(p.force, n, copies, q.force);
  repeat(p.torque, n, copies, q.torque);
  repeat(p.radius, n, copies, q.radius);
  repeat(p.inv_mass, n, copies, q.inv_mass);
  repeat(p.inv_inertia, n, copies, q.inv_inertia);
  repeat(p.mass, n, copies, q.mass);
  repeat(p.glued, n, copies, q.glued);
  repeat(p.id, n, copies, q.id);
  for (std::size_t k = 0; k < q.id.size(); ++k) q.id[k] += static_cast<std::uint32_t>(k / n) * span32;
  q.n_real = n * static_cast<std::size_t>(copies);

  repeat(w.ref_pos, n, copies, out.ref_pos);
  shift_copies(out.ref_pos, n, w.domain.lx);
  repeat(w.wall_shear, w.wall_shear.size(), copies, out.wall_shear);
  repeat(w.wall_contact_force, w.wall_contact_force.size(), copies, out.wall_contact_force);
  out.wall_force.assign(w.walls.size(), Vec3{});
  rebuild_from_reference(out, tiled_history(w, copies, span32));
  return out;
}

}  // namespace granflow
