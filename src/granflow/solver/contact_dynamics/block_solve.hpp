#pragma once
// The exact solve of a few contacts taken together (a block), the other contacts' impulses
// frozen: one grain's contacts with immobile partners (glued grains, walls), or two grains'
// with the contact between them. A semismooth Newton method on the fixed-point equation of
// the local solve.
//
// Why: a grain pressed into a pocket of the bumpy bottom by two to four glued grains is a
// small problem the contact-by-contact sweep solves very slowly. Its contacts share one
// grain's six velocities, so the local solve of each changes the relative velocity of the
// others; when the contacts' laws cannot all hold with every contact sticking and closed
// (a gap bias on one of them, or partners at different velocities) the sweep moves the
// impulses toward the contact that must slide or open by a constant step per sweep, and
// the check waits for it (docs/performance.md, "Block solves of wedged grains"). Newton
// finds that contact's status in a few iterations.
//
// The problem. Contact c has the local frame (n_c, t1_c, t2_c) and the local impulse
// x_c = (r_n, r_t1, r_t2); it acts with R on grain a and -R on grain b (a block grain, or
// an immobile partner). Block grain g has velocity U_g = (v, ω), inverse mass and inertia
// 1/m, 1/I. The impulse of x_c is the wrench G_c x_c with, for each local axis e, the
// column (e, -a_c n_c × e) on grain a and (-e, -b_c n_c × e) on grain b (local_solve.hpp:
// Δv_i = R/m_i, Δω_i = -(a_i/I_i) n × R, Δv_j = -R/m_j, Δω_j = -(a_j/I_j) n × R), and the
// relative velocity is u_c = G_cᵀ U - E_cᵀ P_c, P_c = v_j + a_j ω_j × n_c an immobile
// partner's velocity at the contact point (0 for a block grain). So u = u⁰ + W (x - x⁰)
// with the block's Delassus matrix W = Gᵀ M⁻¹ G (3k × 3k, rank <= 6 per grain: singular
// as soon as a grain has two contacts or more, the self-stress).
//
// The equation. x = P(x), P the projected step of local_solve.hpp at ω = 1 and
// ρ_n = 1/W_nn, ρ_t = 1/W_tt of each contact:
//   y_n = x_n - ρ_n (u_n + b),  P_n = max(0, y_n);
//   z = x_t - ρ_t u_t,          P_t = proj_{|·| <= μ P_n}(z).
// Its solutions are exactly the contact laws (Signorini with the gap bias b, Coulomb), the
// fixed points of the sweep. Newton on F(x) = x - P(x), with the generalised Jacobian
// of each contact's branch:
//   open  (y_n <= 0):        dF = dx (F = x_c);
//   stick (|z| <= μ y_n):     dF = ρ W_c dx (row by row: ρ_n for n, ρ_t for t);
//   slide (|z| >  μ y_n):     dF_n = ρ_n W_n dx,
//                            dF_t = dx_t - μ ẑ dy_n - (μ y_n/|z|)(1 - ẑẑᵀ) dz,
//                            dy_n = dx_n - ρ_n W_n dx,  dz = dx_t - ρ_t W_t dx.
// The step is the least-norm least-squares solution of J Δ = -F (Eigen's complete
// orthogonal decomposition: J is singular along the self-stress, and the least-norm step
// leaves it as it is), with a backtracking line search on |F|². Where Newton stalls from
// the current impulses, it restarts with contacts opened, and keeps the solution nearest
// to the current impulses. After the last iterate, x ← P(x), so every impulse is in its
// cone, and the grains' velocities move by the impulses' change, as in the local solve.
//
// The result is taken only when |F| has reached the round-off of the impulses; a block
// already there is left as it is (not taken), so the fixed points are those of the sweep.
// Compiled without Eigen's vectorisation (CMakeLists.txt), so that the result is the same
// bits in a -march=native build.
#include <span>

#include "granflow/core/vec3.hpp"

namespace granflow {

constexpr int kMaxBlockContacts = 12;  // contacts of a block, at most
constexpr int kMaxBlockGrains = 2;     // grains of a block, at most

// One contact of the block, in the global frame (as in CdContact): the impulse R acts on
// block grain `a`, and -R on block grain `b` or on an immobile partner (b = -1).
struct BlockContact {
  Vec3 n;             // unit normal, from the partner to grain a
  double rn = 0;      // normal impulse
  Vec3 rt;            // tangential impulse (⊥ n)
  double arm = 0;     // lever arm of the contact point from grain a's centre
  double inv_wnn = 0, inv_wtt = 0, mu = 0, bias = 0;
  Vec3 partner;       // an immobile partner's velocity at the contact point, v_j + a_j ω_j × n
  int a = 0;          // index of grain a in the block
  int b = -1;         // index of grain b in the block, or -1
  double arm_b = 0;   // lever arm from grain b's centre
};

struct BlockGrain {
  Vec3 v, w;          // the grain's velocity and spin, with every impulse on it
  double im = 0, ii = 0;
};

struct BlockResult {
  bool taken = false;       // the impulses and the grain's velocity were changed
  int iterations = 0;       // Newton iterations, of all starts together
  int start = 0;            // the start of the solution: 0 the current impulses, else the contacts opened (bit c: contact c)
  double residual_before = 0, residual_after = 0;  // |F| (impulse units)
};

// Solves the block of `contacts` (2 to kMaxBlockContacts) on `grains` (1 to
// kMaxBlockGrains) in place.
BlockResult solve_block(std::span<BlockGrain> grains, std::span<BlockContact> contacts, int max_iterations = 20);
// The block of one grain.
inline BlockResult solve_block(BlockGrain& g, std::span<BlockContact> contacts, int max_iterations = 20) {
  return solve_block(std::span<BlockGrain>(&g, 1), contacts, max_iterations);
}

}  // namespace granflow
