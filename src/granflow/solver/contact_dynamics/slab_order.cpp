#include "granflow/solver/contact_dynamics/slab_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace granflow {

namespace {

double largest_mobile_radius(const Particles& p) {
  double r = 0.0;
  for (std::size_t i = 0; i < p.n_real; ++i)
    if (p.glued[i] == kFreeGrain) r = std::max(r, p.radius[i]);
  return r;
}

// Rank of slab s among the blocks: the even slabs first (group 0), then the odd ones.
std::uint32_t block_of_slab(int s, int n) {
  return static_cast<std::uint32_t>(s % 2 == 0 ? s / 2 : n / 2 + s / 2);
}

}  // namespace

int slab_count(double lx, double r_max, double alert_distance) {
  const double w_min = 2.0 * (r_max + alert_distance);
  if (!(w_min > 0.0)) return 1;
  // the largest half-count h with lx / (2h) > w_min
  const auto h = static_cast<int>(std::ceil(lx / (2.0 * w_min))) - 1;
  return h >= 1 ? 2 * h : 1;
}

void order_in_slabs(ContactSet& set, const World& w, double alert_distance) {
  const std::size_t n_contacts = set.size();
  const Particles& p = w.particles;
  const int n = slab_count(w.domain.lx, largest_mobile_radius(p), alert_distance);
  const double slab_width = w.domain.lx / n;
  const auto serial = static_cast<std::uint32_t>(n);  // block index of the serial group
  std::vector<std::uint32_t>& block = set.colour;      // scratch: block of each contact
  std::vector<double>& height = set.height;
  height.resize(n_contacts);
  block.resize(n_contacts);
  for (std::size_t k = 0; k < n_contacts; ++k) {
    const CdContact& c = set.hot[k];
    const Vec3 point = p.pos[c.i] - c.arm_i * c.n;
    height[k] = point.z;
    if (c.body >= 0) {
      block[k] = serial;
      continue;
    }
    const int s = std::min(n - 1, static_cast<int>(w.domain.wrap_x(point.x) / slab_width));
    block[k] = block_of_slab(s, n);
  }
  set.order.resize(n_contacts);
  std::iota(set.order.begin(), set.order.end(), 0u);
  std::sort(set.order.begin(), set.order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (block[a] != block[b]) return block[a] < block[b];
    if (height[a] != height[b]) return height[a] < height[b];
    return a < b;
  });
  set.hot_tmp.resize(n_contacts);
  set.cold_tmp.resize(n_contacts);
  set.block_start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (std::size_t k = 0; k < n_contacts; ++k) {
    const std::uint32_t src = set.order[k];
    set.hot_tmp[k] = set.hot[src];
    set.cold_tmp[k] = set.cold[src];
    if (block[src] < serial) ++set.block_start[block[src] + 1];
  }
  std::partial_sum(set.block_start.begin(), set.block_start.end(), set.block_start.begin());
  set.hot.swap(set.hot_tmp);
  set.cold.swap(set.cold_tmp);
  const auto blocks = static_cast<std::uint32_t>(n);
  // groups: the even slabs, the odd slabs (none if n = 1), the serial group
  if (n == 1) set.group_block = {0, 1, 1};
  else set.group_block = {0, blocks / 2, blocks, blocks};
  set.group_start.clear();
  for (std::size_t g = 0; g + 1 < set.group_block.size(); ++g) set.group_start.push_back(set.block_start[set.group_block[g]]);
  set.group_start.push_back(static_cast<std::uint32_t>(n_contacts));
}

}  // namespace granflow
