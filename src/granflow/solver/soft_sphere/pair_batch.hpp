#pragma once
// A batch of grain–grain contacts, gathered structure-of-arrays so that the contact law
// runs on several contacts at once (SIMD lanes: 2 doubles with SSE2, 4 with AVX2, 8 with AVX-512).
//
// The pair loop (force_stage.cpp) walks the near list; each entry in contact copies what
// the law needs into the next slot of the batch. When the batch is full, `apply_contact_law` applies
// the law to every slot, then the loop adds the forces to the grains in the order the
// contacts were found. Each lane does the same operations in the same order as one contact
// alone (no reassociation; no FMA contraction: -ffp-contract=off, CMakeLists.txt), so the
// forces and their sums are bit-identical to a contact-by-contact loop, whatever the CPU.
//
// Per slot, with d = x_i - x_j and n = d/|d| the unit normal towards i:
//   delta = r_i + r_j - |d|,   a_i = r_i - f delta,   a_j = r_j - f delta,
//   v_rel = (v_i - v_j) - (a_i ω_i + a_j ω_j) × n,
// gamma_n the pair's dashpot coefficient (pair_damping.hpp, from m_eff = 1/(1/m_i + 1/m_j)),
// and the law of contact/contact_model.hpp gives F (on i) and F_t; the torques are
//   τ_i = -a_i n × F_t,   τ_j = -a_j n × F_t.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "granflow/contact/contact_model.hpp"
#include "granflow/core/vec3.hpp"

namespace granflow {

struct PairBatch {
  // 64 slots × (31 doubles + 3 indices) ≈ 16.6 KB: the batch stays in the L1 cache.
  static constexpr std::size_t kSlots = 64;
  std::size_t count = 0;

  // Gathered inputs.
  double dx[kSlots], dy[kSlots], dz[kSlots];     // x_i - x_j
  double dist2[kSlots];                          // |d|², already computed by the overlap check
  double ri[kSlots], rj[kSlots];                 // radii
  double dvx[kSlots], dvy[kSlots], dvz[kSlots];  // v_i - v_j
  double wix[kSlots], wiy[kSlots], wiz[kSlots];  // ω_i
  double wjx[kSlots], wjy[kSlots], wjz[kSlots];  // ω_j
  double gamma_n[kSlots];                        // the pair's dashpot coefficient
  double xix[kSlots], xiy[kSlots], xiz[kSlots];  // tangential history: in, then updated

  // Results.
  double fx[kSlots], fy[kSlots], fz[kSlots];     // F on i
  double tix[kSlots], tiy[kSlots], tiz[kSlots];  // a_i n × F_t (τ_i = -this)
  double tjx[kSlots], tjy[kSlots], tjz[kSlots];  // a_j n × F_t (τ_j = -this)
  double delta[kSlots];                          // overlap

  // Handed between the law's passes (contact_law_lanes).
  double inv_dist[kSlots];                       // 1/|d|
  double fn[kSlots];                             // signed normal force

  // Where each slot came from: its grains and its near entry (where its spring goes back).
  std::uint32_t i[kSlots], j[kSlots], entry[kSlots];

  bool full() const { return count == kSlots; }
};

// Applies the contact law to slots [0, count): the CPU's best clone of the loop below
// (pair_batch.cpp).
void apply_contact_law(PairBatch& b, const ContactModel& law, double dt);

// Slot m's unit normal and lever arms, from the overlap and 1/|d| of the law's first pass.
struct SlotFrame {
  Vec3 n;
  double arm_i, arm_j;
};

[[gnu::always_inline]] inline SlotFrame slot_frame(const PairBatch& b, std::size_t m, double lever) {
  const double delta = b.delta[m];
  return {Vec3{b.dx[m], b.dy[m], b.dz[m]} * b.inv_dist[m], b.ri[m] - lever * delta, b.rj[m] - lever * delta};
}

// The loop itself, as three passes over the slots. One pass for the whole law was bound by
// latency: a contact's chain of dependent square roots and divisions (|d|, 1/|d|, the
// spring's rotation, the Coulomb cut: ~195 cycles for four lanes on Zen 1) is longer than
// the reorder buffer holds, so the next slots' chains could not start beside it. Each pass
// below holds one or two of them, so several slots' chains are in flight at once. The
// values handed between passes (1/|d|, delta, F_n, the trial spring) are stored as the
// doubles they were, and n and the lever arms are recomputed by the same operations, so
// every result has the bits of the one-pass form.
// Always inlined, so each caller compiles it for its own instruction set (the clones of
// apply_contact_law; the tests, which run every clone this CPU has).
[[gnu::always_inline]] inline void contact_law_lanes(PairBatch& b, const ContactModel& law, double dt) {
  const ContactModel lw = law;  // a local copy: stores to the batch cannot alias it
  const double lever = lw.lever_overlap_fraction;
  // Plain loops: g++ vectorises them by itself (-fopt-info-vec); `omp simd` stops it here.
  const std::size_t n_slots = b.count;
  // 1. |d|, 1/|d| and the overlap.
  for (std::size_t m = 0; m < n_slots; ++m) {
    const double dist = std::sqrt(b.dist2[m]);
    b.inv_dist[m] = 1.0 / dist;
    b.delta[m] = (b.ri[m] + b.rj[m]) - dist;
  }
  // 2. The normal force and the trial spring.
  for (std::size_t m = 0; m < n_slots; ++m) {
    const auto [n, arm_i, arm_j] = slot_frame(b, m, lever);
    const Vec3 w_i{b.wix[m], b.wiy[m], b.wiz[m]};
    const Vec3 w_j{b.wjx[m], b.wjy[m], b.wjz[m]};
    const Vec3 v_rel = Vec3{b.dvx[m], b.dvy[m], b.dvz[m]} - cross(arm_i * w_i + arm_j * w_j, n);
    const double v_n = dot(v_rel, n);
    b.fn[m] = lw.normal.force(b.delta[m], v_n, b.gamma_n[m]);
    const Vec3 v_t = v_rel - v_n * n;
    const Vec3 xi = TangentialSpring::rotated_and_advanced(Vec3{b.xix[m], b.xiy[m], b.xiz[m]}, n, v_t, dt);
    b.xix[m] = xi.x; b.xiy[m] = xi.y; b.xiz[m] = xi.z;
  }
  // 3. The Coulomb cut, the force on i and the torques' vectors.
  for (std::size_t m = 0; m < n_slots; ++m) {
    const auto [n, arm_i, arm_j] = slot_frame(b, m, lever);
    const double fn = b.fn[m];
    Vec3 xi{b.xix[m], b.xiy[m], b.xiz[m]};
    const Vec3 ft = lw.tangential.coulomb_cut(xi, lw.mu_pp, std::abs(fn));
    const Vec3 n_x_ft = cross(n, ft);
    const Vec3 ti = arm_i * n_x_ft;
    const Vec3 tj = arm_j * n_x_ft;
    b.xix[m] = xi.x; b.xiy[m] = xi.y; b.xiz[m] = xi.z;
    b.fx[m] = fn * n.x + ft.x; b.fy[m] = fn * n.y + ft.y; b.fz[m] = fn * n.z + ft.z;
    b.tix[m] = ti.x; b.tiy[m] = ti.y; b.tiz[m] = ti.z;
    b.tjx[m] = tj.x; b.tjy[m] = tj.y; b.tjz[m] = tj.z;
  }
}

}  // namespace granflow
