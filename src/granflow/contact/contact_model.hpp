#pragma once
// The grain–grain and grain–wall contact law of a world: a normal spring–dashpot and a
// tangential Coulomb spring (SPEC.md §3). Walls use the same law with their own mu.
#include "granflow/contact/spring_dashpot.hpp"
#include "granflow/contact/tangential_spring.hpp"
#include "granflow/core/vec3.hpp"

namespace granflow {

struct ContactModel {
  SpringDashpot normal;
  TangentialSpring tangential;
  double mu_pp = 0.5;  // grain–grain friction
  double en = 0.88;    // normal restitution (kept to report and to rebuild `normal`)
  // Contact point at lever arm a = r - f delta from each centre. f = 1/2 (default) puts it
  // mid-overlap, so a_i + a_j = |x_i - x_j| and angular momentum is conserved exactly;
  // f = 0 uses the full radii, as LAMMPS gran/hooke/history does (for comparisons).
  double lever_overlap_fraction = 0.5;

  static ContactModel make(double kn, double en, double kt_over_kn, double mu_pp) {
    return {SpringDashpot::from_restitution(kn, en), TangentialSpring{kt_over_kn * kn}, mu_pp, en, 0.5};
  }
};

// The force on grain i of one contact, and its tangential part (for the torques).
struct ContactForce {
  Vec3 total;
  Vec3 tangential;
};

// Applies the law to one contact: n unit normal towards i, delta > 0 overlap, v_rel the
// relative velocity of i's contact point with respect to j's, gamma_n the pair's dashpot
// coefficient (SpringDashpot::damping of its m_eff), xi the contact's history.
inline ContactForce contact_force(const ContactModel& law, const Vec3& n, double delta, const Vec3& v_rel,
                                  double gamma_n, double mu, double dt, Vec3& xi) {
  const double v_n = dot(v_rel, n);
  const double fn = law.normal.force(delta, v_n, gamma_n);
  const Vec3 v_t = v_rel - v_n * n;
  const Vec3 ft = law.tangential.force(xi, n, v_t, dt, mu, std::abs(fn));
  // Filled member by member: g++ 12 does not vectorise a loop over contacts that copies
  // the Vec3s in as aggregates (the batched pair loop, solver/soft_sphere/pair_batch.cpp).
  ContactForce f;
  f.total.x = fn * n.x + ft.x;
  f.total.y = fn * n.y + ft.y;
  f.total.z = fn * n.z + ft.z;
  f.tangential.x = ft.x;
  f.tangential.y = ft.y;
  f.tangential.z = ft.z;
  return f;
}

}  // namespace granflow
