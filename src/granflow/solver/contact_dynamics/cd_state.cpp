#include "granflow/solver/contact_dynamics/cd_state.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "granflow/core/error.hpp"

namespace granflow {

namespace {
void check_sorted(const std::vector<ImpulseRecord>& r, const char* which) {
  for (std::size_t k = 1; k < r.size(); ++k)
    if (!(r[k - 1].key < r[k].key))
      throw InputError("contact_dynamics.records", std::string(which) + " keys are not strictly increasing");
  for (const ImpulseRecord& rec : r)
    if (!is_finite(rec.impulse)) throw InputError("contact_dynamics.records", std::string(which) + " has a non-finite impulse");
}
}  // namespace

std::string sweep_histogram_text(const std::vector<std::uint64_t>& bins) {
  std::string text;
  for (std::size_t b = 0; b < bins.size(); ++b) {
    if (bins[b] == 0) continue;
    const std::uint64_t lo = b == 0 ? 0 : (1ULL << (b - 1)), hi = b == 0 ? 0 : (1ULL << b) - 1;
    text += fmt::format(" [{}-{}]:{}", lo, hi, bins[b]);
  }
  return text;
}

ContactDynamicsRecords cd_to_records(const ContactDynamicsState& s) {
  return {s.pair_impulses, s.wall_impulses, s.counters};
}

ContactDynamicsState cd_state_from_records(const ContactDynamicsRecords& r) {
  check_sorted(r.pair_impulses, "pair impulse");
  check_sorted(r.wall_impulses, "wall impulse");
  if (r.counters.iteration_histogram.size() != kSweepBins)
    throw InputError("contact_dynamics.records", "the iteration histogram must have 33 bins");
  ContactDynamicsState s;
  s.pair_impulses = r.pair_impulses;
  s.wall_impulses = r.wall_impulses;
  s.counters = r.counters;
  return s;
}

const Vec3* find_impulse(const std::vector<ImpulseRecord>& sorted, std::uint64_t key) {
  const auto it = std::lower_bound(sorted.begin(), sorted.end(), key,
                                   [](const ImpulseRecord& r, std::uint64_t v) { return r.key < v; });
  return it != sorted.end() && it->key == key ? &it->impulse : nullptr;
}

}  // namespace granflow
