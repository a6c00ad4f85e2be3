#pragma once
// Tangential contact force: a linear spring on the elastic tangential displacement xi,
// truncated by Coulomb (SPEC.md §3, paper §2.1; Cundall & Strack, Géotechnique 29 (1979)).
//
//   F_t = -k_t xi,   k_t = (2/7) k_n,   |F_t| <= mu |F_n|
//
// xi is kept from the first step of contact and, every step,
//   1. rotated into the current tangent plane: projected, xi <- xi - (xi.n) n, then
//      rescaled to its former length (a rigid rotation of the contact frame must not
//      change the stored elastic energy);
//   2. advanced by the tangential relative velocity of the contact points, xi += v_t dt;
//   3. if k_t |xi| > mu |F_n| (sliding), cut back to the Coulomb cone: xi <- xi mu|F_n| / (k_t |xi|).
// Within the cone the spring is elastic (sticking, no dissipation); on the cone the
// contact slides and dissipates mu |F_n| |v_t| per unit time.
#include <cmath>

#include "granflow/core/vec3.hpp"

namespace granflow {

struct TangentialSpring {
  double kt = 1.6e6;  // tangential stiffness, m g / <d>

  // Updates xi in place and returns the tangential force on grain i. Written without
  // branches (both sides computed, one chosen: the same values as the if/else form), so the
  // batched pair loop runs it on several contacts at once (solver/soft_sphere/pair_batch.hpp).
  Vec3 force(Vec3& xi, const Vec3& n, const Vec3& v_t, double dt, double mu, double fn_abs) const {
    xi = rotated_and_advanced(xi, n, v_t, dt);
    return coulomb_cut(xi, mu, fn_abs);
  }
  // Steps 1 and 2: the trial spring.
  static Vec3 rotated_and_advanced(const Vec3& xi, const Vec3& n, const Vec3& v_t, double dt) {
    const double len2 = norm2(xi);
    const Vec3 proj = xi - dot(xi, n) * n;
    const double p2 = norm2(proj);
    const Vec3 rotated = select(p2 > 0.0, proj * std::sqrt(len2 / p2), Vec3{});
    return select(len2 > 0.0, rotated, xi) + v_t * dt;
  }
  // Step 3 on the trial spring xi, in place; returns the force -k_t xi.
  Vec3 coulomb_cut(Vec3& xi, double mu, double fn_abs) const {
    // A sticking contact is scaled by exactly 1, so its xi is kept bit for bit.
    const double f_trial2 = kt * kt * norm2(xi);
    const double f_max = mu * fn_abs;
    xi *= f_trial2 > f_max * f_max ? f_max / std::sqrt(f_trial2) : 1.0;
    return -kt * xi;
  }
};

}  // namespace granflow
