#pragma once
// The contacts of the parallel blocks packed into batches of eight lanes, one lane per
// contact, for the vectorised local solve (lane_solve.hpp).
//
// Why: one local solve is a chain of ~100 dependent flops (relative velocity, step, disc
// projection with a square root and a division, the update of both grains), so a scalar
// sweep runs at the latency of that chain. Contacts that share no mobile grain can be
// solved at once, one per vector lane.
//
// The schedule keeps the sweep exactly the sequential one. The unit of the schedule is a
// group of `width` lanes (8: a whole batch, for eight-lane vectors; 4: each half of a
// batch, for four-lane vectors, swept half after half). Contact k of a block goes to the
// first group that is not full and comes after every group holding an earlier contact of
// its grains (glued grains and walls are read only and do not count). So each grain meets
// its contacts in the block's order, and the contacts of a group touch disjoint grains.
// Two local solves on disjoint grains commute exactly (each reads and writes only its own
// two records), so sweeping the groups in order gives bit for bit the velocities and
// impulses of the contact-by-contact sweep in block order, at either width. For a colour's
// block every contact is independent and the groups are the block cut in eights (fours).
//
// Why two widths: a group fills only as far as the grains' chains of contacts allow, and a
// four-lane vector runs only the halves that hold a contact. On the reference shear cell
// (2 000 grains, slabs) batches of eight held 3.19 contacts per non-empty half, groups of
// four 3.97 (docs/performance.md).
//
// The check quantities of each lane (LaneTerms) are summed afterwards in contact order
// (sum_terms), and the focus sweeps choose in contact order (focus_sweeps.hpp), so the
// norms, the sweep count and every iterate are the same at either width and any level.
//
// Layout: structure of arrays inside a batch (field f of lane l at f[l]), 64-byte
// aligned, so a field of eight (four) contacts is one aligned vector load.
#include <bit>
#include <cstdint>
#include <vector>

#include "granflow/solver/contact_dynamics/contact_set.hpp"
#include "granflow/solver/contact_dynamics/convergence_norms.hpp"

namespace granflow {

constexpr int kLanes = 8;

struct alignas(64) CdLanes {
  double nx[kLanes], ny[kLanes], nz[kLanes];     // unit normal, from j to i
  double rtx[kLanes], rty[kLanes], rtz[kLanes];  // tangential impulse
  double rn[kLanes];                             // normal impulse
  double arm_i[kLanes], arm_j[kLanes], inv_wnn[kLanes], inv_wtt[kLanes], mu[kLanes], bias[kLanes];
  std::uint32_t i[kLanes], j[kLanes];  // indices into SolverVelocities; unused lanes repeat lane 0's contact
  std::uint32_t contact[kLanes];       // index of the lane's contact in ContactSet::hot
  std::uint8_t active = 0;             // bit l: lane l holds a contact (lane 0 always does)
  std::uint8_t write_j = 0;            // bit l: lane l's j is a mobile grain (written back)
};

// The check quantities (convergence_norms.hpp) of a batch's lanes at the last checking
// sweep; counted is 1 or 0 (then every quantity is 0). Every checking sweep writes every
// active lane (the vector levels write whole halves or batches, unused lanes as 0).
struct alignas(64) LaneTerms {
  double dvdv[kLanes], dvdvrr[kLanes], dvor[kLanes], wrr[kLanes], wrwr[kLanes], counted[kLanes];
};

struct ContactLanes {
  int width = kLanes;  // lanes per group of the schedule: 8 or 4
  // block b of the ContactSet (every block but the serial group's) is swept as batches
  // [batch_start[b], batch_start[b + 1])
  std::vector<CdLanes> batch;
  std::vector<std::uint32_t> batch_start;
  std::vector<LaneTerms> terms;  // per batch, apart from the batches (written on checking sweeps only)
  // per contact of the blocks (index into ContactSet::hot): its lane, batch * 8 + lane
  std::vector<std::uint32_t> slot;
  // scratch of the schedule (in groups), kept so that a step allocates only when the set grows
  std::vector<std::uint32_t> after;      // per grain: 1 + last group holding one of its contacts
  std::vector<std::uint32_t> next_open;  // per group: a group at or after it that may have room
  std::vector<std::uint8_t> fill;        // per group: lanes taken

  // lanes in use over all batches / (8 × batches): how full the vectors run
  double occupancy() const;
  // contact k's DVDVRR at the last checking sweep, the focus sweeps' ranking
  double residual(std::uint32_t k) const { return terms[slot[k] / kLanes].dvdvrr[slot[k] % kLanes]; }
};

// Calls f(l) for each lane l that holds a contact, in lane order.
template <class F>
void for_each_lane(const CdLanes& b, F f) {
  for (unsigned m = b.active; m != 0; m &= m - 1) f(std::countr_zero(m));
}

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

// Writes one contact's check terms into lane l.
inline void store_terms(LaneTerms& t, int l, const CheckTerms& c) {
  t.dvdv[l] = c.dvdv;
  t.dvdvrr[l] = c.dvdvrr;
  t.dvor[l] = c.dvor;
  t.wrr[l] = c.wrr;
  t.wrwr[l] = c.wrwr;
  t.counted[l] = c.counted ? 1.0 : 0.0;
}

// Packs the blocks of `set` (ordered by colouring.hpp or slab_order.hpp) into batches, in
// groups of `width` lanes (8 or 4).
void pack_lanes(const ContactSet& set, const SolverVelocities& vel, ContactLanes& out, int width = kLanes);
// The check sums of contacts [begin, end) of the blocks, added in contact order from their
// lanes' terms.
CheckSums sum_terms(const ContactLanes& lanes, std::uint32_t begin, std::uint32_t end);
// Writes the batches' impulses back into set.hot.
void unpack_impulses(const ContactLanes& lanes, ContactSet& set);

}  // namespace granflow
