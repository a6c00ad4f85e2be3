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

// Chooses grain `grain` if it qualifies and is not chosen yet.
void choose_grain(std::uint32_t grain, WedgedGrains& out) {
  const std::uint64_t key = static_cast<std::uint64_t>(grain) << 32;
  const auto lo = std::lower_bound(out.immobile.begin(), out.immobile.end(), key);
  const auto hi = std::upper_bound(out.immobile.begin(), out.immobile.end(), key | 0xffffffffu);
  const auto size = static_cast<std::uint32_t>(hi - lo);
  if (size < 2 || size > static_cast<std::uint32_t>(kMaxBlockContacts)) return;
  const std::pair<std::uint32_t, std::uint32_t> run{static_cast<std::uint32_t>(lo - out.immobile.begin()), size};
  if (std::find(out.chosen.begin(), out.chosen.end(), run) == out.chosen.end()) out.chosen.push_back(run);
}

BlockContact block_contact(const CdLanes& b, int l, const SolverVelocities& vel) {
  const CdContact c = lane_contact(b, l);
  const SolverGrain& j = vel.g[c.j];
  return {c.n, c.rn, c.rt, c.arm_i, c.inv_wnn, c.inv_wtt, c.mu, c.bias, j.v + c.arm_j * cross(j.w, c.n)};
}

}  // namespace

void reset_wedged(WedgedGrains& w) {
  w.indexed = false;
  w.chosen.clear();
}

void choose_wedged(const ContactSet& set, const ContactLanes& lanes, const SolverVelocities& vel,
                   const std::vector<CheckSums>& block_sums, int count, WedgedGrains& out) {
  if (!out.indexed) index_immobile(set, lanes, vel, out);
  out.chosen.clear();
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
  for (const auto& entry : out.top) {
    const CdContact& c = set.hot[entry.second];
    choose_grain(c.i, out);
    if (vel.g[c.j].im != 0.0) choose_grain(c.j, out);
  }
}

void solve_wedged(WedgedGrains& wedged, ContactLanes& lanes, SolverVelocities& vel) {
  BlockContact cs[kMaxBlockContacts];
  for (const auto& [first, size] : wedged.chosen) {
    const auto grain = static_cast<std::uint32_t>(wedged.immobile[first] >> 32);
    for (std::uint32_t q = 0; q < size; ++q) {
      const std::uint32_t code = lanes.slot[contact_of(wedged.immobile[first + q])];
      cs[q] = block_contact(lanes.batch[code / kLanes], static_cast<int>(code % kLanes), vel);
    }
    SolverGrain& g = vel.g[grain];
    BlockGrain bg{g.v, g.w, g.im, g.ii};
    const BlockResult r = solve_block(bg, std::span<BlockContact>(cs, size));
    ++wedged.solves;
    wedged.newton += static_cast<std::uint64_t>(r.iterations);
    if (!r.taken) continue;
    ++wedged.taken;
    g.v = bg.v;
    g.w = bg.w;
    for (std::uint32_t q = 0; q < size; ++q) {
      const std::uint32_t code = lanes.slot[contact_of(wedged.immobile[first + q])];
      CdLanes& b = lanes.batch[code / kLanes];
      const int l = static_cast<int>(code % kLanes);
      b.rn[l] = cs[q].rn;
      b.rtx[l] = cs[q].rt.x;
      b.rty[l] = cs[q].rt.y;
      b.rtz[l] = cs[q].rt.z;
    }
  }
}

}  // namespace granflow
