#include "granflow/neighbor/near_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace granflow {

namespace {
constexpr Vec3 kZero{};
}  // namespace

bool near_outdated(const NearList& near, const VerletList& list, double near_skin) {
  return near.list_build != list.builds || near.requested != near_skin ||
         near.row_start.size() != list.row_start.size();
}

void choose_near(NearList& near, VerletList& list, const Particles& p, const std::vector<Vec3>& list_ref,
                 double near_skin, double list_skin, double requested) {
  const bool all = near_keeps_all(near_skin, list_skin);
  const std::size_t rows = list.row_start.empty() ? 0 : list.row_start.size() - 1;
  near.row_start.assign(rows + 1, 0);
  near.first.clear();
  near.neighbor.clear();
  near.entry.clear();
  near.touched.clear();
  // room for every entry: a choice between two builds never allocates
  near.first.reserve(list.num_entries());
  near.neighbor.reserve(list.num_entries());
  near.entry.reserve(list.num_entries());
  near.touched.reserve(list.num_entries());
  for (std::uint32_t i = 0; i < rows; ++i) {
    near.row_start[i] = static_cast<std::uint32_t>(near.neighbor.size());
    const Vec3 x_i = p.pos[i];
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t j = list.neighbor[k];
      const double reach = p.radius[i] + p.radius[j] + near_skin;
      // Not (|d|² >= reach²): a NaN distance is kept, as the check counts it as touching.
      if (all || !(norm2(x_i - p.pos[j]) >= reach * reach)) {
        near.first.push_back(i);
        near.neighbor.push_back(j);
        near.entry.push_back(k);
        // by the bits: a spring of -0 components is flagged too, so it is zeroed as before
        near.touched.push_back(std::memcmp(&list.shear[k], &kZero, sizeof(Vec3)) == 0 ? 0 : 1);
      } else {
        list.shear[k] = {};
      }
    }
  }
  near.row_start[rows] = static_cast<std::uint32_t>(near.neighbor.size());
  near.ref_pos.assign(p.pos.begin(), p.pos.begin() + static_cast<std::ptrdiff_t>(p.n_real));
  double drift2 = list_ref.size() == p.n_real ? 0.0 : INFINITY;
  for (std::size_t i = 0; i < list_ref.size() && i < p.n_real; ++i) drift2 = std::max(drift2, norm2(p.pos[i] - list_ref[i]));
  near.drift = std::sqrt(drift2);
  near.list_build = list.builds;
  near.skin = near_skin;
  near.requested = requested;
  ++near.choices;
}

}  // namespace granflow
