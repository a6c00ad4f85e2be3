#pragma once
// The contact law on one grain pair, one contact at a time, as the soft-sphere pair loop
// applied it before batching (solver/soft_sphere/pair_batch.hpp has the equations): the
// reference the batched loop is checked against, bit for bit.
#include <cmath>

#include "granflow/contact/contact_model.hpp"

namespace granflow::test {

// A pair in contact: d = x_i - x_j, dv = v_i - v_j, the spins, radii and inverse masses.
struct GrainPair {
  Vec3 d, dv, wi, wj;
  double ri = 0, rj = 0, im_i = 0, im_j = 0;
};

// F on i; the torques are τ_i = -ti and τ_j = -tj; delta the overlap.
struct PairForce {
  Vec3 f, ti, tj;
  double delta = 0;
};

// Applies the law to the pair and advances its spring xi.
inline PairForce one_pair(const ContactModel& law, const GrainPair& c, double dt, Vec3& xi) {
  const double dist = std::sqrt(norm2(c.d));
  const Vec3 n = c.d * (1.0 / dist);
  const double delta = (c.ri + c.rj) - dist;
  const double arm_i = c.ri - law.lever_overlap_fraction * delta;
  const double arm_j = c.rj - law.lever_overlap_fraction * delta;
  const Vec3 v_rel = c.dv - cross(arm_i * c.wi + arm_j * c.wj, n);
  const double gamma_n = law.normal.damping(1.0 / (c.im_i + c.im_j));
  const ContactForce f = contact_force(law, n, delta, v_rel, gamma_n, law.mu_pp, dt, xi);
  const Vec3 n_x_ft = cross(n, f.tangential);
  return {f.total, arm_i * n_x_ft, arm_j * n_x_ft, delta};
}

}  // namespace granflow::test
