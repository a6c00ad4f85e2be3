#pragma once
// Whether a run's contact count held steady: the check `granflow bench` makes on its timed
// steps. A rate timed on a state whose contacts change under it (a packing still popping
// after a raise of its stiffness, run/dense_chute_state.hpp) is not the rate of a steady
// flow, since the pair loop's cost grows with the contacts.
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace granflow {

// Largest relative change of the contact count between two moments that a benchmark accepts.
inline constexpr double kSteadyContactChange = 0.10;

// The change of the contact count from a to b relative to the larger, |b - a| / max(a, b);
// 0 when both are 0.
inline double contact_change(std::size_t a, std::size_t b) {
  const double larger = static_cast<double>(std::max(a, b));
  return larger > 0 ? std::abs(static_cast<double>(b) - static_cast<double>(a)) / larger : 0.0;
}

inline bool contacts_steady(std::size_t a, std::size_t b) { return contact_change(a, b) <= kSteadyContactChange; }

}  // namespace granflow
