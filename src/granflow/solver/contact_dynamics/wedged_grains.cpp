#include "granflow/solver/contact_dynamics/wedged_grains.hpp"

#include <algorithm>

namespace granflow {

namespace {

constexpr std::uint32_t contact_of(std::uint64_t entry) { return static_cast<std::uint32_t>(entry & 0xffffffffu); }

void index_immobile(const ContactSet& set, const ContactLanes& lanes, const SolverVelocities& vel,
                    WedgedGrains& out) {
  out.immobile.clear();
  const auto in_blocks = static_cast<std::uint32_t>(lanes.slot.size());
  for (std::uint32_t k = 0; k < in_blocks; ++k) {
    const CdContact& c = set.hot[k];
    if (vel.g[c.j].im != 0.0) continue;
    out.immobile.push_back(static_cast<std::uint64_t>(c.i) << 32 | k);
  }
  std::sort(out.immobile.begin(), out.immobile.end());
  out.indexed = true;
}

// The run of grain g's contacts with immobile partners in out.immobile.
std::pair<std::uint32_t, std::uint32_t> immobile_run(std::uint32_t g, const WedgedGrains& out) {
  const std::uint64_t key = static_cast<std::uint64_t>(g) << 32;
  const auto lo = std::lower_bound(out.immobile.begin(), out.immobile.end(), key);
  const auto hi = std::upper_bound(out.immobile.begin(), out.immobile.end(), key | 0xffffffffu);
  return {static_cast<std::uint32_t>(lo - out.immobile.begin()), static_cast<std::uint32_t>(hi - lo)};
}

bool chosen_already(std::uint32_t g, const WedgedGrains& out) {
  for (const WedgedBlock& b : out.chosen)
    for (std::uint32_t q = 0; q < b.grains; ++q)
      if (b.grain[q] == g) return true;
  return false;
}

// Chooses the block of contact k: grain i's contacts with immobile partners when j is
// immobile; else grains i and j, contact k and both grains' contacts with immobile
// partners. Skipped when it has fewer than two contacts, too many, or a grain of a block
// already chosen.
void choose_block(const ContactSet& set, const SolverVelocities& vel, std::uint32_t k, WedgedGrains& out) {
  const CdContact& c = set.hot[k];
  const bool pair = vel.g[c.j].im != 0.0;
  if (chosen_already(c.i, out) || (pair && chosen_already(c.j, out))) return;
  const auto [first_i, count_i] = immobile_run(c.i, out);
  const auto [first_j, count_j] = pair ? immobile_run(c.j, out) : std::pair<std::uint32_t, std::uint32_t>{0, 0};
  const std::uint32_t count = count_i + count_j + (pair ? 1u : 0u);
  if (count < 2 || count > static_cast<std::uint32_t>(kMaxBlockContacts)) return;
  WedgedBlock b;
  b.grain[0] = c.i;
  b.grain[1] = c.j;
  b.grains = pair ? 2u : 1u;
  b.first = static_cast<std::uint32_t>(out.contacts.size());
  b.count = count;
  if (pair) out.contacts.push_back(k);
  for (std::uint32_t q = 0; q < count_i; ++q) out.contacts.push_back(contact_of(out.immobile[first_i + q]));
  for (std::uint32_t q = 0; q < count_j; ++q) out.contacts.push_back(contact_of(out.immobile[first_j + q]));
  out.chosen.push_back(b);
}

// Contact `k` of block b as a BlockContact, from its lane.
BlockContact block_contact(const WedgedBlock& b, const CdContact& c, const SolverVelocities& vel) {
  BlockContact out{c.n, c.rn, c.rt, c.arm_i, c.inv_wnn, c.inv_wtt, c.mu, c.bias, {}};
  out.a = c.i == b.grain[0] ? 0 : 1;
  if (b.grains == 2 && c.j == b.grain[1]) {
    out.b = 1;
    out.arm_b = c.arm_j;
  } else {
    const SolverGrain& j = vel.g[c.j];
    out.partner = j.v + c.arm_j * cross(j.w, c.n);
  }
  return out;
}

}  // namespace

void reset_wedged(WedgedGrains& w) {
  w.indexed = false;
  w.chosen.clear();
  w.contacts.clear();
}

void choose_wedged(const ContactSet& set, const ContactLanes& lanes, const SolverVelocities& vel,
                   const std::vector<CheckSums>& block_sums, int count, WedgedGrains& out) {
  if (!out.indexed) index_immobile(set, lanes, vel, out);
  out.chosen.clear();
  out.contacts.clear();
  // the `count` blocks of largest max DVDVRR (ties: the lower contact index), their contacts
  out.top.clear();
  for (const CheckSums& s : block_sums)
    if (s.max_dvdvrr > 0.0 && s.max_dvdvrr_contact != CheckSums::kNoContact)
      out.top.push_back({s.max_dvdvrr, s.max_dvdvrr_contact});
  const auto before = [](const std::pair<double, std::uint32_t>& a, const std::pair<double, std::uint32_t>& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  };
  const auto keep = std::min(out.top.size(), static_cast<std::size_t>(count));
  std::partial_sort(out.top.begin(), out.top.begin() + static_cast<std::ptrdiff_t>(keep), out.top.end(), before);
  out.top.resize(keep);
  for (const auto& entry : out.top) choose_block(set, vel, entry.second, out);
}

void solve_wedged(WedgedGrains& wedged, const ContactSet& set, ContactLanes& lanes, SolverVelocities& vel) {
  BlockContact cs[kMaxBlockContacts];
  for (const WedgedBlock& b : wedged.chosen) {
    for (std::uint32_t q = 0; q < b.count; ++q) {
      const std::uint32_t k = wedged.contacts[b.first + q];
      const std::uint32_t code = lanes.slot[k];
      CdContact c = set.hot[k];
      load_impulse(lanes.batch[code / kLanes], static_cast<int>(code % kLanes), c);
      cs[q] = block_contact(b, c, vel);
    }
    BlockGrain bg[kMaxBlockGrains];
    for (std::uint32_t q = 0; q < b.grains; ++q) {
      const SolverGrain& g = vel.g[b.grain[q]];
      bg[q] = {g.v, g.w, g.im, g.ii};
    }
    const BlockResult r = solve_block(std::span<BlockGrain>(bg, b.grains), std::span<BlockContact>(cs, b.count));
    ++wedged.solves;
    wedged.newton += static_cast<std::uint64_t>(r.iterations);
    if (!r.taken) continue;
    ++wedged.taken;
    for (std::uint32_t q = 0; q < b.grains; ++q) {
      vel.g[b.grain[q]].v = bg[q].v;
      vel.g[b.grain[q]].w = bg[q].w;
    }
    for (std::uint32_t q = 0; q < b.count; ++q) {
      const std::uint32_t code = lanes.slot[wedged.contacts[b.first + q]];
      CdContact c;
      c.rn = cs[q].rn;
      c.rt = cs[q].rt;
      store_impulse(lanes.batch[code / kLanes], static_cast<int>(code % kLanes), c);
    }
  }
}

}  // namespace granflow
