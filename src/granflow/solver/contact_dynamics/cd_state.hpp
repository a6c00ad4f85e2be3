#pragma once
// What the contact dynamics solver keeps from one step to the next, and its run counters.
//
// The warm start: the impulses of the last step's contacts, keyed by permanent grain ids so
// they survive list rebuilds, cell sorting and restarts. Impulses are world-frame vectors
// (normal + tangential part, m sqrt(g<d>)); a pair's impulse is the one acting on its
// lower-id grain, a wall contact's the one acting on the grain. The next step projects them
// onto its own contact frames. Together with the World these records are all a step reads,
// so a checkpoint that stores them restarts bit for bit.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "granflow/core/vec3.hpp"
#include "granflow/solver/contact_dynamics/contact_lanes.hpp"
#include "granflow/solver/contact_dynamics/contact_set.hpp"
#include "granflow/solver/contact_dynamics/focus_sweeps.hpp"

namespace granflow {

struct ImpulseRecord {
  std::uint64_t key;  // pair_key(id_a, id_b), or wall_key(id, wall index)
  Vec3 impulse;
};

// Key of the contact of grain `grain_id` with World::walls[wall].
inline std::uint64_t wall_key(std::uint32_t grain_id, std::uint32_t wall) {
  return (static_cast<std::uint64_t>(grain_id) << 32) | wall;
}

// Bins of the histogram of sweeps per step: bin b holds the steps whose sweep count k has
// bit_width(k) == b, i.e. b = 0 for k = 0 and k in [2^(b-1), 2^b) otherwise.
constexpr std::size_t kSweepBins = 33;
inline std::size_t sweep_bin(int sweeps) { return static_cast<std::size_t>(std::bit_width(static_cast<std::uint32_t>(sweeps))); }
// The non-empty bins as " [lo-hi]:count …" (the run summary, granflow convergence).
std::string sweep_histogram_text(const std::vector<std::uint64_t>& bins);

// Counters over the run (reported by the run loop, stored in checkpoints).
struct CdRunCounters {
  std::uint64_t steps = 0;
  std::uint64_t capped_steps = 0;      // steps that hit max_iterations without converging
  std::uint64_t total_iterations = 0;  // sweeps summed over the steps
  std::vector<std::uint64_t> iteration_histogram = std::vector<std::uint64_t>(kSweepBins, 0);  // by sweep_bin
  double max_penetration = 0;          // largest interpenetration seen, <d>
};

// Plain records of the state, for a checkpoint: both impulse lists sorted by key.
struct ContactDynamicsRecords {
  std::vector<ImpulseRecord> pair_impulses;
  std::vector<ImpulseRecord> wall_impulses;
  CdRunCounters counters;
};

struct ContactDynamicsState {
  std::vector<ImpulseRecord> pair_impulses;  // sorted by key
  std::vector<ImpulseRecord> wall_impulses;  // sorted by key
  CdRunCounters counters;
  // scratch of the step (rebuilt every step, not part of the state)
  ContactSet contacts;
  ContactLanes lanes;  // the blocks of `contacts` packed for the sweep (contact_lanes.hpp)
  SolverVelocities velocities;
  FocusSet focus;  // the focus sweeps' contacts (focus_sweeps.hpp)
  std::vector<Vec3> v_start;  // v^n of the real grains
  // copies the shadow solve works on (cd_settings.hpp, ShadowSolve), kept to reuse their capacity
  ContactSet shadow_contacts;
  ContactLanes shadow_lanes;
  SolverVelocities shadow_velocities;
  FocusSet shadow_focus;
};

ContactDynamicsRecords cd_to_records(const ContactDynamicsState& s);
// Throws InputError ("contact_dynamics.records") on unsorted or duplicate keys or a bad histogram.
ContactDynamicsState cd_state_from_records(const ContactDynamicsRecords& r);

// The impulse stored under key, or null.
const Vec3* find_impulse(const std::vector<ImpulseRecord>& sorted, std::uint64_t key);

}  // namespace granflow
