#pragma once
// Normal contact force: linear spring–dashpot (SPEC.md §3, paper §2.1).
//
//   F_n = k_n delta - gamma_n v_n,      v_n = (v_i - v_j) . n   (< 0 while approaching)
//
// with delta > 0 the overlap and n the unit normal from j to i. The dashpot is set per
// pair from the normal restitution e_n. A binary collision is then a damped oscillator
// m_eff delta'' + gamma_n delta' + k_n delta = 0, with m_eff = m_i m_j / (m_i + m_j); it
// lasts half a damped period and leaves with e_n = exp(-beta t_c):
//
//   omega_0 = sqrt(k_n / m_eff),  beta = gamma_n / (2 m_eff),
//   t_c = pi / sqrt(omega_0^2 - beta^2),
//   gamma_n = 2 sqrt(m_eff k_n) |ln e_n| / sqrt(pi^2 + ln^2 e_n)
//
// (Schäfer, Dippel & Wolf, J. Phys. I France 6, 5 (1996); Silbert et al., PRE 64,
// 051302 (2001), eqs. 2–3). The force is not clipped at zero at the end of the contact
// (as LAMMPS gran/hooke does not), so e_n and t_c above are exact for the model.
// A glued grain has 1/m = 0, so m_eff is the moving grain's mass; a wall likewise.
#include <cmath>
#include <numbers>

namespace granflow {

struct SpringDashpot {
  double kn = 5.6e6;          // normal stiffness, m g / <d>
  double damping_factor = 0;  // 2 |ln e_n| / sqrt(pi^2 + ln^2 e_n): gamma_n = factor sqrt(m_eff k_n)

  static SpringDashpot from_restitution(double kn, double en) {
    const double l = std::log(en);
    return {kn, 2.0 * std::abs(l) / std::sqrt(std::numbers::pi * std::numbers::pi + l * l)};
  }
  // Binary collision time of a pair of effective mass m_eff (time unit sqrt(<d>/g)).
  double collision_time(double m_eff) const {
    const double zeta = 0.5 * damping_factor;  // beta / omega_0
    return std::numbers::pi * std::sqrt(m_eff / kn) / std::sqrt(1.0 - zeta * zeta);
  }
  // The dashpot coefficient gamma_n of a pair of effective mass m_eff. It is fixed for a
  // pair, so the pair loop computes it once per list build, not every step
  // (solver/soft_sphere/pair_damping.hpp).
  double damping(double m_eff) const { return damping_factor * std::sqrt(m_eff * kn); }
  // Signed normal force magnitude along n (positive: repulsive), gamma_n = damping(m_eff).
  double force(double delta, double v_n, double gamma_n) const { return kn * delta - gamma_n * v_n; }
};

}  // namespace granflow
