#pragma once
// LMGC90's convergence check of the nonlinear Gauss–Seidel loop (nlgs module: the check
// quantities of solve_nlgs, compute_convergence_norms_nlgs, check_convergence_nlgs).
//
// For each contact, with r_b and r_a its impulse before and after the local solve,
// r = (r_b + r_a)/2 and ΔV = -W (r_a - r_b) (the change of its local velocity, W the
// diagonal local Delassus block of local_solve.hpp):
//   DVDV = |ΔV|²,   DVDVRR = DVDV |r|²,   DVoR = r·ΔV,
//   WRR = (r_b·W r_b + r_a·W r_a)/2,   WRWR = (|W r_b|² + |W r_a|²)/2,
// summed (and maximised) over the N_act contacts with r ≠ 0. Then, with tol the tolerance,
//   QuadWR = sqrt(ΣWRWR/N),  MeanWRR = ΣWRR/N,
//   QuadDV = sqrt(ΣDVDV/N)/(QuadWR tol),      MaxmDV = sqrt(max DVDV)/(QuadWR tol),
//   QuadDVR = sqrt(ΣDVDVRR/N)/(MeanWRR tol),  MaxmDVR = sqrt(max DVDVRR)/(MeanWRR tol),
//   MeanDVoR = ΣDVoR/(ΣWRR tol),
// and the loop has converged when |MeanDVoR| < 1, QuadDV < 1 and QuadDVR < 1 (norm Quad) or
// |MeanDVoR| < 1, MaxmDV < 1 and MaxmDVR < 1 (norm Maxm). DVoR/WRR is dimensionless
// (velocity change over mean velocity scale W r). LMGC90 computes them in a separate pass
// that does not update; here they are gathered in the checking sweep itself, which updates
// as usual (one pass saved per check; the quantities are those of that sweep's updates). With
// relaxation ω ≠ 1, r_a is the plain Gauss–Seidel update of local_solve.hpp, not the relaxed
// step the sweep applies.
#include <cstdint>

#include "granflow/core/vec3.hpp"
#include "granflow/solver/contact_dynamics/cd_settings.hpp"
#include "granflow/solver/contact_dynamics/contact_set.hpp"

namespace granflow {

struct CheckSums {
  double sum_dvdv = 0, max_dvdv = 0, sum_dvdvrr = 0, max_dvdvrr = 0, sum_dvor = 0, sum_wrr = 0, sum_wrwr = 0;
  std::uint64_t active = 0;  // N_act: contacts with a nonzero mean impulse
};

struct CheckNorms {
  double quad_dv = 0, maxm_dv = 0, quad_dvr = 0, maxm_dvr = 0, mean_dvor = 0;  // all already / tol
  bool converged = false;
  // the deciding value: max of the three the norm uses, times tol (comparable to the tolerance)
  double error = 0;
};

// One contact's quantities of the check, for the update of its impulse from r_b (c's stored
// one) to r_a = (rn, rt); counted = false (and every quantity 0) when the mean impulse is zero.
struct CheckTerms {
  double dvdv = 0, dvdvrr = 0, dvor = 0, wrr = 0, wrwr = 0;
  bool counted = false;
};

inline CheckTerms check_terms(const CdContact& c, double rn, const Vec3& rt, double drn, const Vec3& drt) {
  const double wnn = 1.0 / c.inv_wnn;
  const double wtt = 1.0 / c.inv_wtt;
  const double mrn = 0.5 * (c.rn + rn);
  const Vec3 mrt = 0.5 * (c.rt + rt);
  const double dvn = -wnn * drn;
  const Vec3 dvt = -wtt * drt;
  const double rr = mrn * mrn + norm2(mrt);
  if (rr == 0.0) return {};
  CheckTerms t;
  t.dvdv = dvn * dvn + norm2(dvt);
  t.dvdvrr = t.dvdv * rr;
  t.dvor = mrn * dvn + dot(mrt, dvt);
  const double rb_n2 = c.rn * c.rn, rb_t2 = norm2(c.rt), ra_n2 = rn * rn, ra_t2 = norm2(rt);
  t.wrr = 0.5 * (wnn * (rb_n2 + ra_n2) + wtt * (rb_t2 + ra_t2));
  t.wrwr = 0.5 * (wnn * wnn * (rb_n2 + ra_n2) + wtt * wtt * (rb_t2 + ra_t2));
  t.counted = true;
  return t;
}

// Adds one contact's terms to the sums. Without a branch: a contact not counted has +0 in
// every quantity, and s + (+0) = s for every sum s (a sum that starts at +0 is never −0),
// so adding it changes no bit; the maxima are of non-negative quantities. (A branch on
// `counted` mispredicted about every other contact in sum_terms: 4.6 % of a run on the
// reference shear cell.)
inline void add(CheckSums& s, const CheckTerms& t) {
  s.sum_dvdv += t.dvdv;
  s.max_dvdv = t.dvdv > s.max_dvdv ? t.dvdv : s.max_dvdv;
  s.sum_dvdvrr += t.dvdvrr;
  s.max_dvdvrr = t.dvdvrr > s.max_dvdvrr ? t.dvdvrr : s.max_dvdvrr;
  s.sum_dvor += t.dvor;
  s.sum_wrr += t.wrr;
  s.sum_wrwr += t.wrwr;
  s.active += t.counted ? 1u : 0u;
}

// Sums b into a (sums add, maxima take the larger: order-independent up to the sums' rounding).
void merge(CheckSums& a, const CheckSums& b);
// The norms and the verdict; no active contact (all impulses zero) counts as converged.
CheckNorms evaluate(const CheckSums& s, const ContactDynamicsSettings& settings);

}  // namespace granflow
