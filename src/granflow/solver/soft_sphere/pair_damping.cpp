#include "granflow/solver/soft_sphere/pair_damping.hpp"

#include "granflow/solver/soft_sphere/threading.hpp"

namespace granflow {

bool refresh_pair_damping(World& w) {
  PairDamping& d = w.pair_damping;
  const VerletList& list = w.list;
  const SpringDashpot& law = w.contact.normal;
  if (d.list_build == list.builds && d.gamma_n.size() == list.num_entries() && d.kn == law.kn &&
      d.damping_factor == law.damping_factor)
    return false;
  const Particles& p = w.particles;
  d.gamma_n.resize(list.num_entries());
  // each thread its own rows (neighbor/row_share.hpp)
#pragma omp parallel num_threads(stage_threads(p.n_real))
  {
    const GrainRange g = grain_share(w.scratch, list.num_rows(), omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t i = g.begin; i < g.end; ++i) {
      for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k)
        d.gamma_n[k] = law.damping(1.0 / (p.inv_mass[i] + p.inv_mass[list.neighbor[k]]));
    }
  }
  d.list_build = list.builds;
  d.kn = law.kn;
  d.damping_factor = law.damping_factor;
  return true;
}

}  // namespace granflow
