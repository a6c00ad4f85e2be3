#include "granflow/solver/contact_dynamics/colouring.hpp"

#include <algorithm>
#include <bit>
#include <numeric>

#include "granflow/core/rng.hpp"

namespace granflow {

namespace {

constexpr std::uint32_t kSerial = 64;  // group index of the serial contacts
constexpr std::uint32_t kBlock = 64;   // contacts per block of a colour

// Blocks of kBlock contacts over every colour but the serial group (the last).
void cut_blocks(ContactSet& set) {
  set.block_start.clear();
  set.group_block.assign(set.groups() + 1, 0);
  for (std::size_t g = 0; g + 1 < set.groups(); ++g) {
    set.group_block[g] = static_cast<std::uint32_t>(set.block_start.size());
    for (std::uint32_t b = set.group_start[g]; b < set.group_start[g + 1]; b += kBlock) set.block_start.push_back(b);
  }
  const auto blocks = static_cast<std::uint32_t>(set.block_start.size());
  set.block_start.push_back(set.groups() > 0 ? set.group_start[set.groups() - 1] : 0);
  if (set.groups() > 0) set.group_block[set.groups() - 1] = blocks;
  set.group_block[set.groups()] = blocks;
}

void visiting_order(ContactSet& set, std::uint64_t shuffle_seed) {
  const std::size_t n = set.size();
  set.order.resize(n);
  std::iota(set.order.begin(), set.order.end(), 0u);
  if (shuffle_seed == 0) return;
  Rng rng(shuffle_seed);
  for (std::size_t k = n; k > 1; --k) {  // Fisher–Yates
    const auto r = static_cast<std::size_t>(rng.next_u64() % k);
    std::swap(set.order[k - 1], set.order[r]);
  }
}

}  // namespace

void colour_contacts(ContactSet& set, const SolverVelocities& vel, std::uint64_t shuffle_seed) {
  const std::size_t n = set.size();
  visiting_order(set, shuffle_seed);
  set.colour.assign(n, kSerial);
  set.used.assign(vel.g.size(), 0);
  std::uint32_t colours = 0;
  for (const std::uint32_t k : set.order) {
    const CdContact& c = set.hot[k];
    if (c.body >= 0) continue;
    const bool j_mobile = vel.g[c.j].im > 0.0;
    const std::uint64_t mask = set.used[c.i] | (j_mobile ? set.used[c.j] : 0);
    const auto colour = static_cast<std::uint32_t>(std::countr_one(mask));
    if (colour >= kSerial) continue;
    const std::uint64_t bit = std::uint64_t{1} << colour;
    set.used[c.i] |= bit;
    if (j_mobile) set.used[c.j] |= bit;
    set.colour[k] = colour;
    colours = std::max(colours, colour + 1);
  }
  // Counting sort by colour (serial group last), stable in visiting order.
  std::vector<std::uint32_t>& start = set.group_start;
  start.assign(colours + 2, 0);
  for (const std::uint32_t k : set.order) ++start[(set.colour[k] == kSerial ? colours : set.colour[k]) + 1];
  for (std::size_t g = 1; g < start.size(); ++g) start[g] += start[g - 1];
  set.hot_tmp.resize(n);
  set.cold_tmp.resize(n);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (const std::uint32_t k : set.order) {
    const std::uint32_t g = set.colour[k] == kSerial ? colours : set.colour[k];
    set.hot_tmp[fill[g]] = set.hot[k];
    set.cold_tmp[fill[g]] = set.cold[k];
    ++fill[g];
  }
  set.hot.swap(set.hot_tmp);
  set.cold.swap(set.cold_tmp);
  cut_blocks(set);
}

}  // namespace granflow
