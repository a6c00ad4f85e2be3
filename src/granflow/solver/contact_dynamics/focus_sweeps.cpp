#include "granflow/solver/contact_dynamics/focus_sweeps.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>

#include "granflow/solver/contact_dynamics/lane_solve.hpp"

namespace granflow {

namespace {

// The biased binary exponent of r > 0 (0 for subnormals, 2047 for inf and NaN); -1 for
// r = 0, which is never chosen (r >= 0: a product of squares).
int exponent_class(double r) {
  if (r == 0.0) return -1;
  return static_cast<int>((std::bit_cast<std::uint64_t>(r) >> 52) & 0x7ff);
}

}  // namespace

void choose_focus(const ContactLanes& lanes, std::size_t k, FocusSet& out) {
  out.is_packed = false;
  out.lanes.clear();
  out.contacts.clear();
  std::fill(out.per_exponent.begin(), out.per_exponent.end(), 0u);
  const auto contacts = static_cast<std::uint32_t>(lanes.slot.size());
  for (std::uint32_t c = 0; c < contacts; ++c) {
    const int e = exponent_class(lanes.residual(c));
    if (e >= 0) ++out.per_exponent[static_cast<std::size_t>(e)];
  }
  // e*: the smallest exponent whose class and those above hold no more than k contacts
  int lowest = 2048;
  std::size_t taken = 0;
  for (int e = 2047; e >= 0; --e) {
    const std::size_t n = out.per_exponent[static_cast<std::size_t>(e)];
    if (n == 0) continue;
    if (taken + n > k) {
      if (taken == 0) lowest = e;  // the top class alone is too many: its first k
      break;
    }
    taken += n;
    lowest = e;
  }
  for (std::uint32_t c = 0; c < contacts && out.lanes.size() < k; ++c) {
    if (exponent_class(lanes.residual(c)) < lowest) continue;
    const std::uint32_t code = lanes.slot[c];
    out.lanes.push_back(code);
    out.contacts.push_back(lane_contact(lanes.batch[code / kLanes], static_cast<int>(code % kLanes)));
  }
}

void sweep_focus(SimdLevel level, FocusSet& focus, ContactLanes& lanes, SolverVelocities& vel, int sweeps,
                 double relax) {
  const std::size_t n = focus.lanes.size();
  if (!focus.is_packed) {
    focus.packed_set.hot = focus.contacts;
    focus.packed_set.block_start.assign({0u, static_cast<std::uint32_t>(n)});
    pack_lanes(focus.packed_set, vel, focus.packed, lanes.width);
    focus.is_packed = true;
  }
  const auto copy_impulse = [](const CdLanes& from, std::uint32_t a, CdLanes& to, std::uint32_t b) {
    to.rn[b] = from.rn[a];
    to.rtx[b] = from.rtx[a];
    to.rty[b] = from.rty[a];
    to.rtz[b] = from.rtz[a];
  };
  for (std::size_t q = 0; q < n; ++q) {
    const std::uint32_t code = focus.lanes[q], mine = focus.packed.slot[q];
    copy_impulse(lanes.batch[code / kLanes], code % kLanes, focus.packed.batch[mine / kLanes], mine % kLanes);
  }
  for (int s = 0; s < sweeps; ++s) sweep_lanes(level, focus.packed, 0, vel, relax, false);
  for (std::size_t q = 0; q < n; ++q) {
    const std::uint32_t code = focus.lanes[q], mine = focus.packed.slot[q];
    copy_impulse(focus.packed.batch[mine / kLanes], mine % kLanes, lanes.batch[code / kLanes], code % kLanes);
  }
}

}  // namespace granflow
