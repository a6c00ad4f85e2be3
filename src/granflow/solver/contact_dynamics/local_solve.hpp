#pragma once
// The local problem of one contact in the nonlinear Gauss–Seidel loop (Jean 1999, "The
// non-smooth contact dynamics method", CMAME 177; Moreau 1994; LMGC90's nlgs): the other
// contacts' impulses are frozen, this one is solved exactly, and its change is added back
// to the velocities of the two bodies (velocity-based Gauss–Seidel).
//
// Relative velocity of i with respect to j at the contact point (lever arms a_i, a_j along
// -n and +n from the centres):
//   u = v_i - v_j - (a_i ω_i + a_j ω_j) × n,   u_n = u·n,   u_t = u - u_n n.
// An impulse R on i (and -R on j) at the contact point changes
//   v_i += R/m_i,  ω_i -= (a_i/I_i) n × R,   v_j -= R/m_j,  ω_j -= (a_j/I_j) n × R,
// so, for R = r_n n + r_t with r_t ⊥ n, u changes by W R with the diagonal Delassus block
//   W_nn = 1/m_i + 1/m_j,   W_tt = 1/m_i + 1/m_j + a_i²/I_i + a_j²/I_j
// (spheres: no normal–tangential coupling; glued grains and walls have 1/m = 1/I = 0).
// The local solve is then exact:
//   r_n ← max(0, r_n - (u_n + b)/W_nn)                       (Signorini, e = 0)
//   r_t ← proj_{|r_t| ≤ μ r_n}(r_t - u_t/W_tt)              (Coulomb disc)
// with b = max(g_pred, 0)/(θ dt) the gap bias (cd_step.hpp). Its fixed points are exactly
// the contact laws: r_n > 0 ⇒ u_n + b = 0, r_n = 0 ⇒ u_n + b ≥ 0; |r_t| < μ r_n ⇒ u_t = 0,
// |r_t| = μ r_n ⇒ u_t = -λ r_t with λ ≥ 0 (sliding opposite to the friction impulse).
// Relaxation ω in (0, 2) scales the step before the projection (projected SOR):
//   r_n ← max(0, r_n - ω (u_n + b)/W_nn),   r_t ← proj(r_t - ω u_t/W_tt),
// so every iterate is in the cone and the fixed points are the same contact laws for any ω.
//
// A contact with a member of LoadedBody b, or with its flat plane (free along the unit axis
// a, mass M): j moves
// with V_b a and the impulse changes V_b by -(a·R)/M, which couples every contact of the
// body. The full local block is W + (1/M) â âᵀ with â = (a·n, a·t1, a·t2). We keep its
// diagonal in the local solve, as scalars that keep the fixed point exact:
//   W_nn = 1/m_i + (a·n)²/M,   W_tt = 1/m_i + a_i²/I_i + (1 - (a·n)²)/M
// (the tangential scalar bounds both tangential diagonal entries, so the isotropic disc
// projection stays a correct Coulomb fixed point), and the off-diagonal body terms are
// handled by Gauss–Seidel: V_b is a shared unknown, updated after every local solve that
// touches it and read by the next one. These contacts run in the serial group (colouring.hpp).
#include <algorithm>
#include <cmath>

#include "granflow/solver/contact_dynamics/contact_set.hpp"
#include "granflow/solver/contact_dynamics/convergence_norms.hpp"

namespace granflow {

struct LocalImpulse {
  double rn = 0;
  Vec3 rt;
};

// The projected step of relaxation ω from c's impulse, for the relative velocity (u_n, u_t)
// of the contact point (the local solve above; ω = 1 is plain Gauss–Seidel).
inline LocalImpulse projected_step(const CdContact& c, double un, const Vec3& ut, double relax) {
  LocalImpulse r;
  r.rn = std::max(0.0, c.rn - relax * (un + c.bias) * c.inv_wnn);
  r.rt = c.rt - (relax * c.inv_wtt) * ut;
  const double bound = c.mu * r.rn;
  const double rt2 = norm2(r.rt);
  if (rt2 > bound * bound) r.rt *= bound / std::sqrt(rt2);  // rt2 > 0 here
  return r;
}

// Solves contact c given the current velocities, updates its impulse and the velocities.
// With kCheck, `terms` gets the contact's LMGC90 check quantities (check_terms); it is left
// as it was otherwise.
template <bool kCheck>
inline void solve_contact(CdContact& c, SolverVelocities& s, double relax, CheckTerms& terms) {
  const Vec3& n = c.n;
  const bool on_body = c.body >= 0;
  const auto b = static_cast<std::size_t>(on_body ? c.body : 0);
  SolverGrain& gi = s.g[c.i];
  SolverGrain& gj = s.g[c.j];
  const Vec3 vj = on_body ? s.body_v[b] * s.body_axis[b] : gj.v;
  const Vec3 u = gi.v - vj - cross(c.arm_i * gi.w + c.arm_j * gj.w, n);
  const double un = dot(u, n);
  const Vec3 ut = u - un * n;

  const LocalImpulse r = projected_step(c, un, ut, relax);
  if constexpr (kCheck) {
    // The check measures the plain Gauss–Seidel update at this iterate (LMGC90's
    // quantity), not the relaxed step, which is ω times longer near the fixed point.
    const LocalImpulse g = relax == 1.0 ? r : projected_step(c, un, ut, 1.0);
    terms = check_terms(c, g.rn, g.rt, g.rn - c.rn, g.rt - c.rt);
  }
  const double drn = r.rn - c.rn;
  const Vec3 drt = r.rt - c.rt;
  c.rn = r.rn;
  c.rt = r.rt;

  const Vec3 dr = drn * n + drt;
  const Vec3 n_x_dr = cross(n, dr);
  gi.v += gi.im * dr;
  gi.w -= (c.arm_i * gi.ii) * n_x_dr;
  if (on_body) {
    s.body_v[b] -= s.body_im[b] * dot(s.body_axis[b], dr);
  } else if (gj.im > 0.0) {  // glued grains and walls are never written (shared by a group's blocks)
    gj.v -= gj.im * dr;
    gj.w -= (c.arm_j * gj.ii) * n_x_dr;
  }
}

// The same, with kCheck adding the terms to `sums`; returns the contact's DVDVRR (0 when it
// is not counted, or without kCheck), the share of QuadDVR the focus sweeps rank by.
template <bool kCheck>
inline double solve_contact(CdContact& c, SolverVelocities& s, double relax, CheckSums& sums) {
  CheckTerms t;
  solve_contact<kCheck>(c, s, relax, t);
  if constexpr (kCheck) add(sums, t);
  return t.dvdvrr;
}

}  // namespace granflow
