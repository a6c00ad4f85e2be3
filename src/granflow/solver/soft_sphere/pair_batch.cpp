#include "granflow/solver/soft_sphere/pair_batch.hpp"

#include <cmath>

namespace granflow {

// Three clones, chosen once at load time by the CPU: AVX-512 (8 lanes, mask registers for
// the selects), AVX2 (4 lanes), else the x86-64 baseline (SSE2, 2 lanes). None contracts
// to FMA, so all round every operation alike (see pair_batch.hpp). Only the clone of the
// machine's CPU is tested here.
[[gnu::target_clones("avx512f", "avx2", "default")]] void apply_contact_law(PairBatch& b, const ContactModel& law, double dt) {
  const ContactModel lw = law;  // a local copy: stores to the batch cannot alias it
  const double lever = lw.lever_overlap_fraction;
  // A plain loop: g++ vectorises it by itself (-fopt-info-vec); `omp simd` stops it here.
  const std::size_t n_slots = b.count;
  for (std::size_t m = 0; m < n_slots; ++m) {
    const double dist = std::sqrt(b.dist2[m]);
    const Vec3 n = Vec3{b.dx[m], b.dy[m], b.dz[m]} * (1.0 / dist);
    const double delta = (b.ri[m] + b.rj[m]) - dist;
    const double arm_i = b.ri[m] - lever * delta;
    const double arm_j = b.rj[m] - lever * delta;
    const Vec3 w_i{b.wix[m], b.wiy[m], b.wiz[m]};
    const Vec3 w_j{b.wjx[m], b.wjy[m], b.wjz[m]};
    const Vec3 v_rel = Vec3{b.dvx[m], b.dvy[m], b.dvz[m]} - cross(arm_i * w_i + arm_j * w_j, n);
    const double m_eff = 1.0 / b.im_sum[m];
    Vec3 xi{b.xix[m], b.xiy[m], b.xiz[m]};
    const ContactForce f = contact_force(lw, n, delta, v_rel, m_eff, lw.mu_pp, dt, xi);
    const Vec3 n_x_ft = cross(n, f.tangential);
    const Vec3 ti = arm_i * n_x_ft;
    const Vec3 tj = arm_j * n_x_ft;
    b.xix[m] = xi.x; b.xiy[m] = xi.y; b.xiz[m] = xi.z;
    b.fx[m] = f.total.x; b.fy[m] = f.total.y; b.fz[m] = f.total.z;
    b.tix[m] = ti.x; b.tiy[m] = ti.y; b.tiz[m] = ti.z;
    b.tjx[m] = tj.x; b.tjy[m] = tj.y; b.tjz[m] = tj.z;
    b.delta[m] = delta;
  }
}

}  // namespace granflow
