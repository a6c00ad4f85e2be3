#include "granflow/solver/contact_dynamics/focus_sweeps.hpp"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cstdint>

#include "granflow/solver/contact_dynamics/lane_solve.hpp"

namespace granflow {

namespace {

// The class of residual r as an index: 1 + its biased binary exponent (1 for subnormals,
// 2048 for inf and NaN), or 0 for r = 0, which is never chosen (r >= 0: a product of
// squares). Without a branch: a contact's residual is zero or not about as often as not
// (open candidates), and the branches of the first version mispredicted.
inline unsigned class_index(double r) {
  const auto e = static_cast<unsigned>((std::bit_cast<std::uint64_t>(r) >> 52) & 0x7ff);
  return (e + 1) & (0u - static_cast<unsigned>(r != 0.0));
}

// Calls f(class index, contact index) for every lane of the lanes, in storage order; a lane
// that holds no contact gets class 0 (its `contact` repeats lane 0's, pack_lanes).
template <class F>
void for_each_class(const ContactLanes& lanes, F f) {
  for (std::size_t q = 0; q < lanes.batch.size(); ++q) {
    const CdLanes& b = lanes.batch[q];
    const LaneTerms& t = lanes.terms[q];
    for (int l = 0; l < kLanes; ++l) {
      const unsigned active = (static_cast<unsigned>(b.active) >> l) & 1u;
      f(class_index(t.dvdvrr[l]) & (0u - active), b.contact[l]);
    }
  }
}

}  // namespace

// The classes are counted, and their contacts marked, in the lanes' storage order, which
// reads the batches' terms as they lie; the marks are then taken in contact order. In
// contact order throughout (each contact's lane looked up through `slot`) and with
// branches, the choice took 12 % of a run's time with focus sweeps at 8 %, and 6 % this
// way (docs/performance.md, "Focus sweeps vectorised, and their choice without branches").
void choose_focus(const ContactLanes& lanes, std::size_t k, FocusSet& out) {
  out.is_packed = false;
  out.lanes.clear();
  out.chosen.hot.clear();
  std::fill(out.per_class.begin(), out.per_class.end(), 0u);
  for_each_class(lanes, [&out](unsigned c, std::uint32_t) { ++out.per_class[c]; });
  // the smallest class whose contacts and those above are no more than k (kClasses: none)
  unsigned lowest = kClasses;
  std::size_t taken = 0;
  for (unsigned c = kClasses - 1; c >= 1; --c) {
    const std::size_t n = out.per_class[c];
    if (n == 0) continue;
    if (taken + n > k) {
      if (taken == 0) lowest = c;  // the top class alone is too many: its first k
      break;
    }
    taken += n;
    lowest = c;
  }
  out.marked.assign((lanes.slot.size() + 63) / 64, 0);
  for_each_class(lanes, [&out, lowest](unsigned c, std::uint32_t contact) {
    out.marked[contact / 64] |= std::uint64_t{c >= lowest} << (contact % 64);
  });
  for (std::size_t w = 0; w < out.marked.size() && out.lanes.size() < k; ++w)
    for (std::uint64_t bits = out.marked[w]; bits != 0 && out.lanes.size() < k; bits &= bits - 1) {
      const std::uint32_t code = lanes.slot[64 * w + static_cast<std::size_t>(std::countr_zero(bits))];
      out.lanes.push_back(code);
      out.chosen.hot.push_back(lane_contact(lanes.batch[code / kLanes], static_cast<int>(code % kLanes)));
    }
}

void sweep_focus(SimdLevel level, FocusSet& focus, ContactLanes& lanes, SolverVelocities& vel, int sweeps,
                 double relax) {
  const std::size_t n = focus.lanes.size();
  if (!focus.is_packed) {
    focus.chosen.block_start.assign({0u, static_cast<std::uint32_t>(n)});
    pack_lanes(focus.chosen, vel, focus.packed, lanes.width);
    focus.is_packed = true;
  }
  assert(focus.packed.slot.size() == n && focus.packed.width == lanes.width);
  CdContact c;  // carries one impulse between the lanes and the focus batches
  for (std::size_t q = 0; q < n; ++q) {
    const std::uint32_t code = focus.lanes[q], mine = focus.packed.slot[q];
    load_impulse(lanes.batch[code / kLanes], static_cast<int>(code % kLanes), c);
    store_impulse(focus.packed.batch[mine / kLanes], static_cast<int>(mine % kLanes), c);
  }
  for (int s = 0; s < sweeps; ++s) sweep_lanes(level, focus.packed, 0, vel, relax, false);
  for (std::size_t q = 0; q < n; ++q) {
    const std::uint32_t code = focus.lanes[q], mine = focus.packed.slot[q];
    load_impulse(focus.packed.batch[mine / kLanes], static_cast<int>(mine % kLanes), c);
    store_impulse(lanes.batch[code / kLanes], static_cast<int>(code % kLanes), c);
  }
}

}  // namespace granflow
