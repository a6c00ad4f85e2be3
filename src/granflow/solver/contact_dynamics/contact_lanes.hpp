#pragma once
// The contacts of the parallel blocks packed eight to a batch, one lane per contact, for
// the vectorised local solve (lane_solve.hpp).
//
// Why: one local solve is a chain of ~100 dependent flops (relative velocity, step, disc
// projection with a square root and a division, the update of both grains), so a scalar
// sweep runs at the latency of that chain. Eight contacts that share no mobile grain can
// be solved at once, one per vector lane.
//
// The schedule keeps the sweep exactly the sequential one. Contact k of a block goes to
// the first batch that is not full and comes after every batch holding an earlier contact
// of its grains (glued grains and walls are read only and do not count). So each grain
// meets its contacts in the block's order, and the contacts of a batch touch disjoint
// grains. Two local solves on disjoint grains commute exactly (each reads and writes only
// its own two records), so sweeping the batches in order gives bit for bit the velocities
// and impulses of the contact-by-contact sweep in block order. For a colour's block every
// contact is independent and the batches are the block cut in eights.
//
// Layout: structure of arrays inside a batch (field f of lane l at f[l]), 64-byte
// aligned, so a field of eight contacts is one aligned vector load.
#include <bit>
#include <cstdint>
#include <vector>

#include "granflow/solver/contact_dynamics/contact_set.hpp"

namespace granflow {

constexpr int kLanes = 8;

struct alignas(64) CdLanes {
  double nx[kLanes], ny[kLanes], nz[kLanes];     // unit normal, from j to i
  double rtx[kLanes], rty[kLanes], rtz[kLanes];  // tangential impulse
  double rn[kLanes];                             // normal impulse
  double arm_i[kLanes], arm_j[kLanes], inv_wnn[kLanes], inv_wtt[kLanes], mu[kLanes], bias[kLanes];
  std::uint32_t i[kLanes], j[kLanes];  // indices into SolverVelocities; unused lanes repeat lane 0's i
  std::uint32_t contact[kLanes];       // index of the lane's contact in ContactSet::hot
  std::uint8_t active = 0;             // bit l: lane l holds a contact
  std::uint8_t write_j = 0;            // bit l: lane l's j is a mobile grain (written back)
};

struct ContactLanes {
  // block b of the ContactSet (every block but the serial group's) is swept as batches
  // [batch_start[b], batch_start[b + 1])
  std::vector<CdLanes> batch;
  std::vector<std::uint32_t> batch_start;
  // per lane (batch * 8 + lane): its DVDVRR at the last checking sweep (focus_sweeps.hpp);
  // apart from the batches so that the focus choice reads one contiguous array
  std::vector<double> residual;
  // scratch of the schedule, kept so that a step allocates only when the set grows
  std::vector<std::uint32_t> after;      // per grain: 1 + last batch holding one of its contacts
  std::vector<std::uint32_t> next_open;  // per batch: a batch at or after it that may have room
  std::vector<std::uint8_t> fill;        // per batch: lanes taken

  // lanes in use over all batches / (8 × batches): how full the vectors run
  double occupancy() const;
};

// The lanes in use: 0 … active_lanes(b) − 1. pack_lanes fills a batch from lane 0
// (test_contact_lanes checks it), so the mask's width is its count (a bsr, where popcount
// is a library call on baseline x86-64).
inline int active_lanes(const CdLanes& b) { return std::bit_width(static_cast<unsigned>(b.active)); }

// Reads lane l's impulse into c.
inline void load_impulse(const CdLanes& b, int l, CdContact& c) {
  c.rt = {b.rtx[l], b.rty[l], b.rtz[l]};
  c.rn = b.rn[l];
}

// Lane l's contact as a CdContact (no LoadedBody: those contacts are never in a batch).
inline CdContact lane_contact(const CdLanes& b, int l) {
  CdContact c;
  c.n = {b.nx[l], b.ny[l], b.nz[l]};
  load_impulse(b, l, c);
  c.arm_i = b.arm_i[l];
  c.arm_j = b.arm_j[l];
  c.inv_wnn = b.inv_wnn[l];
  c.inv_wtt = b.inv_wtt[l];
  c.mu = b.mu[l];
  c.bias = b.bias[l];
  c.i = b.i[l];
  c.j = b.j[l];
  return c;
}

// Writes c's impulse back into lane l.
inline void store_impulse(CdLanes& b, int l, const CdContact& c) {
  b.rn[l] = c.rn;
  b.rtx[l] = c.rt.x;
  b.rty[l] = c.rt.y;
  b.rtz[l] = c.rt.z;
}

// Packs the blocks of `set` (ordered by colouring.hpp or slab_order.hpp) into batches.
void pack_lanes(const ContactSet& set, const SolverVelocities& vel, ContactLanes& out);
// Writes the batches' impulses back into set.hot.
void unpack_impulses(const ContactLanes& lanes, ContactSet& set);

}  // namespace granflow
