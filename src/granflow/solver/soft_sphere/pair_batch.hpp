#pragma once
// A batch of grain–grain contacts, gathered structure-of-arrays so that the contact law
// runs on several contacts at once (SIMD lanes: 2 doubles with SSE2, 4 with AVX2, 8 with AVX-512).
//
// The pair loop (force_stage.cpp) walks the Verlet list; each entry in contact copies what
// the law needs into the next slot of the batch. When the batch is full, `apply_contact_law` applies
// the law to every slot, then the loop adds the forces to the grains in the order the
// contacts were found. Each lane does the same operations in the same order as one contact
// alone (no reassociation; no FMA contraction: -ffp-contract=off, CMakeLists.txt), so the
// forces and their sums are bit-identical to a contact-by-contact loop, whatever the CPU.
//
// Per slot, with d = x_i - x_j and n = d/|d| the unit normal towards i:
//   delta = r_i + r_j - |d|,   a_i = r_i - f delta,   a_j = r_j - f delta,
//   v_rel = (v_i - v_j) - (a_i ω_i + a_j ω_j) × n,    m_eff = 1/(1/m_i + 1/m_j),
// and the law of contact/contact_model.hpp gives F (on i) and F_t; the torques are
//   τ_i = -a_i n × F_t,   τ_j = -a_j n × F_t.
#include <cstddef>
#include <cstdint>

#include "granflow/contact/contact_model.hpp"
#include "granflow/core/vec3.hpp"

namespace granflow {

struct PairBatch {
  // 64 slots × (29 doubles + 3 indices) ≈ 15.6 KB: the batch stays in the L1 cache.
  static constexpr std::size_t kSlots = 64;
  std::size_t count = 0;

  // Gathered inputs.
  double dx[kSlots], dy[kSlots], dz[kSlots];     // x_i - x_j
  double dist2[kSlots];                          // |d|², already computed by the overlap check
  double ri[kSlots], rj[kSlots];                 // radii
  double dvx[kSlots], dvy[kSlots], dvz[kSlots];  // v_i - v_j
  double wix[kSlots], wiy[kSlots], wiz[kSlots];  // ω_i
  double wjx[kSlots], wjy[kSlots], wjz[kSlots];  // ω_j
  double im_sum[kSlots];                         // 1/m_i + 1/m_j
  double xix[kSlots], xiy[kSlots], xiz[kSlots];  // tangential history: in, then updated

  // Results.
  double fx[kSlots], fy[kSlots], fz[kSlots];     // F on i
  double tix[kSlots], tiy[kSlots], tiz[kSlots];  // a_i n × F_t (τ_i = -this)
  double tjx[kSlots], tjy[kSlots], tjz[kSlots];  // a_j n × F_t (τ_j = -this)
  double delta[kSlots];                          // overlap

  // Where each slot came from.
  std::uint32_t i[kSlots], j[kSlots], entry[kSlots];

  bool full() const { return count == kSlots; }
};

// Applies the contact law to slots [0, count).
void apply_contact_law(PairBatch& b, const ContactModel& law, double dt);

}  // namespace granflow
