#include "granflow/solver/contact_dynamics/contact_lanes.hpp"

#include <algorithm>
#include <bit>
#include <cassert>

namespace granflow {

namespace {

// The first group at or after b with a free lane: next_open is a union–find forest
// (path halving) whose roots are the open groups; next_open.size() stands for a group
// still to be appended.
std::uint32_t find_open(std::vector<std::uint32_t>& next_open, std::uint32_t b) {
  const auto n = static_cast<std::uint32_t>(next_open.size());
  while (b < n && next_open[b] != b) {
    const std::uint32_t up = next_open[b];
    const std::uint32_t skip = up < n ? next_open[up] : n;
    next_open[b] = skip;
    b = skip;
  }
  return b;
}

// Lane l holds contact k (= c); the lane's mask bits are set by the caller.
void put(CdLanes& b, int l, const CdContact& c, std::uint32_t k) {
  b.nx[l] = c.n.x; b.ny[l] = c.n.y; b.nz[l] = c.n.z;
  b.rtx[l] = c.rt.x; b.rty[l] = c.rt.y; b.rtz[l] = c.rt.z;
  b.rn[l] = c.rn;
  b.arm_i[l] = c.arm_i; b.arm_j[l] = c.arm_j;
  b.inv_wnn[l] = c.inv_wnn; b.inv_wtt[l] = c.inv_wtt;
  b.mu[l] = c.mu; b.bias[l] = c.bias;
  b.i[l] = c.i; b.j[l] = c.j;
  b.contact[l] = k;
}

// Unused lanes repeat lane 0's contact, so they compute finite numbers (no 1/0 from a zero
// Delassus entry), and are never written back or counted (their mask bits stay clear).
void pad(CdLanes& b, const ContactSet& set) {
  for (int l = 1; l < kLanes; ++l)
    if (((b.active >> l) & 1u) == 0) put(b, l, set.hot[b.contact[0]], b.contact[0]);
}

// Group g of a block is lanes (g % groups_per_batch) × width … of batch g / groups_per_batch;
// the block's groups start at a batch boundary.
void pack_block(const ContactSet& set, const SolverVelocities& vel, std::uint32_t begin, std::uint32_t end,
                ContactLanes& out) {
  const auto width = static_cast<std::uint32_t>(out.width);
  const std::uint32_t per_batch = kLanes / width;
  const auto first_batch = static_cast<std::uint32_t>(out.batch.size());
  const std::uint32_t first = first_batch * per_batch;
  for (std::uint32_t k = begin; k < end; ++k) {
    const CdContact& c = set.hot[k];
    const bool j_mobile = vel.g[c.j].im > 0.0;
    const std::uint32_t after = std::max({first, out.after[c.i], j_mobile ? out.after[c.j] : 0u});
    const std::uint32_t g = find_open(out.next_open, after);
    if (g == out.next_open.size()) {
      if (g % per_batch == 0) out.batch.emplace_back();
      out.next_open.push_back(g);
      out.fill.push_back(0);
    }
    CdLanes& lanes = out.batch[g / per_batch];
    const auto lane = static_cast<int>((g % per_batch) * width + out.fill[g]);
    const unsigned bit = 1u << lane;
    put(lanes, lane, c, k);
    lanes.active = static_cast<std::uint8_t>(lanes.active | bit);
    if (j_mobile) lanes.write_j = static_cast<std::uint8_t>(lanes.write_j | bit);
    out.slot[k] = (g / per_batch) * kLanes + static_cast<std::uint32_t>(lane);
    if (++out.fill[g] == width) out.next_open[g] = g + 1;
    out.after[c.i] = g + 1;
    if (j_mobile) out.after[c.j] = g + 1;
  }
  // the last batch's empty groups, closed: the next block starts at the next batch
  while (out.next_open.size() % per_batch != 0) {
    out.next_open.push_back(static_cast<std::uint32_t>(out.next_open.size()) + 1);
    out.fill.push_back(0);
  }
  for (std::size_t b = first_batch; b < out.batch.size(); ++b) pad(out.batch[b], set);
}

}  // namespace

double ContactLanes::occupancy() const {
  std::size_t used = 0;
  for (const CdLanes& b : batch) used += static_cast<std::size_t>(std::popcount(static_cast<unsigned>(b.active)));
  return batch.empty() ? 1.0 : static_cast<double>(used) / static_cast<double>(kLanes * batch.size());
}

void pack_lanes(const ContactSet& set, const SolverVelocities& vel, ContactLanes& out, int width) {
  assert(width == kLanes || width == kLanes / 2);
  out.width = width;
  out.batch.clear();
  out.next_open.clear();
  out.fill.clear();
  out.after.assign(vel.g.size(), 0);
  const std::size_t blocks = set.block_start.empty() ? 0 : set.block_start.size() - 1;
  out.slot.assign(blocks == 0 ? 0 : set.block_start.back(), 0);
  out.batch_start.assign(1, 0);
  for (std::size_t b = 0; b < blocks; ++b) {
    pack_block(set, vel, set.block_start[b], set.block_start[b + 1], out);
    out.batch_start.push_back(static_cast<std::uint32_t>(out.batch.size()));
  }
  out.terms.resize(out.batch.size());
}

CheckSums sum_terms(const ContactLanes& lanes, std::uint32_t begin, std::uint32_t end) {
  CheckSums s;
  for (std::uint32_t k = begin; k < end; ++k) {
    const std::uint32_t code = lanes.slot[k];
    const LaneTerms& t = lanes.terms[code / kLanes];
    const std::uint32_t l = code % kLanes;
    add(s, {t.dvdv[l], t.dvdvrr[l], t.dvor[l], t.wrr[l], t.wrwr[l], t.counted[l] != 0.0});
  }
  return s;
}

void unpack_impulses(const ContactLanes& lanes, ContactSet& set) {
  for (const CdLanes& b : lanes.batch)
    for_each_lane(b, [&](int l) {
      CdContact& c = set.hot[b.contact[l]];
      c.rn = b.rn[l];
      c.rt = {b.rtx[l], b.rty[l], b.rtz[l]};
    });
}

}  // namespace granflow
