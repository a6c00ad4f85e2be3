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
  const auto rows = static_cast<std::ptrdiff_t>(list.num_rows());
#pragma omp parallel for schedule(static) num_threads(stage_threads(p.n_real))
  for (std::ptrdiff_t i = 0; i < rows; ++i) {
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k)
      d.gamma_n[k] = law.damping(1.0 / (p.inv_mass[i] + p.inv_mass[list.neighbor[k]]));
  }
  d.list_build = list.builds;
  d.kn = law.kn;
  d.damping_factor = law.damping_factor;
  return true;
}

}  // namespace granflow
