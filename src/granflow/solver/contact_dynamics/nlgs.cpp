#include "granflow/solver/contact_dynamics/nlgs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <omp.h>

#include "granflow/core/rng.hpp"
#include "granflow/solver/contact_dynamics/focus_sweeps.hpp"
#include "granflow/solver/contact_dynamics/lane_solve.hpp"
#include "granflow/solver/contact_dynamics/local_solve.hpp"

namespace granflow {

namespace {

constexpr std::size_t kMinContactsForThreads = 1024;  // below: fork/join costs more than it saves

// With threads = 0 (all OpenMP threads), at most one thread per so many contacts: below it
// a thread costs more in barriers and in grains moving between the cores' caches than its
// share of the sweep saves. Measured on a 2-core machine (docs/performance.md, "Threads
// against the cell's size"): slabs lose on 2 threads at 6 300 contacts (22.3 ms against
// 19.4) and gain at 11 800 (32.3 against 39.8); random colours, one barrier per colour, lose
// at 11 800 (145 against 87) and break even at 23 700.
constexpr std::size_t contacts_per_thread(CdOrder order) { return order == CdOrder::Slabs ? 5000 : 12000; }

template <bool kCheck>
void sweep_range(ContactSet& set, SolverVelocities& vel, std::uint32_t begin, std::uint32_t end, double relax,
                 CheckSums& sums) {
  for (std::uint32_t k = begin; k < end; ++k) solve_contact<kCheck>(set.hot[k], vel, relax, sums);
}

void sweep_range(ContactSet& set, SolverVelocities& vel, std::uint32_t begin, std::uint32_t end, double relax,
                 bool check, CheckSums& sums) {
  if (check) sweep_range<true>(set, vel, begin, end, relax, sums);
  else sweep_range<false>(set, vel, begin, end, relax, sums);
}

// The order in which the groups are swept in a given sweep (the same on every thread):
// reshuffled every sweep for RandomColours, in storage order otherwise.
void group_sequence(std::vector<std::uint32_t>& seq, CdOrder order, std::uint64_t step_seed, int sweep) {
  std::iota(seq.begin(), seq.end(), 0u);
  if (order != CdOrder::RandomColours || seq.size() < 2) return;
  Rng rng(step_seed ^ (0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(sweep)));
  for (std::size_t k = seq.size(); k > 1; --k) std::swap(seq[k - 1], seq[static_cast<std::size_t>(rng.next_u64() % k)]);
}

}  // namespace

int sweep_threads(std::size_t contacts, const ContactDynamicsSettings& s) {
  if (contacts < kMinContactsForThreads) return 1;
  if (s.threads > 0) return s.threads;
  const auto most = static_cast<std::size_t>(omp_get_max_threads());
  return static_cast<int>(std::clamp<std::size_t>(contacts / contacts_per_thread(s.order), 1, most));
}

void apply_impulses(const ContactSet& set, SolverVelocities& vel) {
  for (const CdContact& c : set.hot) {
    const Vec3 r = c.rn * c.n + c.rt;
    if (r == Vec3{}) continue;
    const Vec3 n_x_r = cross(c.n, r);
    SolverGrain& gi = vel.g[c.i];
    SolverGrain& gj = vel.g[c.j];
    gi.v += gi.im * r;
    gi.w -= (c.arm_i * gi.ii) * n_x_r;
    if (c.body >= 0) {
      const auto b = static_cast<std::size_t>(c.body);
      vel.body_v[b] -= vel.body_im[b] * dot(vel.body_axis[b], r);
    } else {
      gj.v -= gj.im * r;
      gj.w -= (c.arm_j * gj.ii) * n_x_r;
    }
  }
}

NlgsResult run_nlgs(ContactSet& set, ContactLanes& lanes, SolverVelocities& vel, const ContactDynamicsSettings& s,
                    std::uint64_t step_seed, SimdLevel level, FocusSet& focus) {
  NlgsResult result;
  if (set.size() == 0) {
    result.converged = true;
    return result;
  }
  const std::size_t n_blocks = set.block_start.empty() ? 0 : set.block_start.size() - 1;
  std::vector<CheckSums> block_sums(n_blocks);
  CheckSums serial_sums;
  const std::uint32_t groups = static_cast<std::uint32_t>(set.groups());
  const std::uint32_t serial = groups - 1;
  const int threads = sweep_threads(set.size(), s);
  bool stop = false;
  // Over-relaxation backs off while it overshoots: when the norm at a check is above the
  // last check's, ω ← 1 + (ω − 1)/2 for the rest of the step (shared; changed in a single).
  double relax = s.relaxation;
  double last_error = std::numeric_limits<double>::infinity();
  focus.lanes.clear();  // chosen at the first check
  bool focus_on = false;  // shared: set in the checking single, read by every thread after its barrier
  const auto focus_k = static_cast<std::size_t>(std::ceil(s.focus_fraction * static_cast<double>(set.size())));
#pragma omp parallel num_threads(threads)
  {
    std::vector<std::uint32_t> seq(groups);
    for (int sweep = 1; sweep <= s.max_iterations; ++sweep) {
      const bool check = sweep % s.check_every == 0 || sweep == s.max_iterations;
      group_sequence(seq, s.order, step_seed, sweep);
      for (const std::uint32_t g : seq) {
        if (g == serial) {
          if (set.group_start[g] == set.group_start[g + 1]) continue;  // no LoadedBody: spare its barrier
#pragma omp single
          {
            serial_sums = {};
            sweep_range(set, vel, set.group_start[g], set.group_start[g + 1], relax, check, serial_sums);
          }
          continue;
        }
        const auto first = static_cast<std::ptrdiff_t>(set.group_block[g]);
        const auto last = static_cast<std::ptrdiff_t>(set.group_block[g + 1]);
        // Blocks dealt in contiguous halves: with slabs, each thread keeps one stretch of x,
        // so only the grains at the two ends of its stretch move between the cores' caches
        // (dealt round-robin, every slab border was a thread border: 25 ms per step against
        // 20.6, docs/performance.md). Blocks are independent: the result is the same.
#pragma omp for schedule(static)
        for (std::ptrdiff_t b = first; b < last; ++b) {
          const auto k = static_cast<std::size_t>(b);
          sweep_lanes(level, lanes, k, vel, relax, check);
          if (check) block_sums[k] = sum_terms(lanes, set.block_start[k], set.block_start[k + 1]);
        }
      }
      if (!check) continue;
#pragma omp single
      {
        CheckSums all;
        for (const CheckSums& c : block_sums) merge(all, c);
        merge(all, serial_sums);
        result.norms = evaluate(all, s);
        result.iterations = sweep;
        result.converged = result.norms.converged;
        stop = result.converged;
        if (relax > 1.0 && result.norms.error > last_error) relax = 1.0 + 0.5 * (relax - 1.0);
        last_error = result.norms.error;
        if (!stop && focus_k > 0 && sweep < s.max_iterations) choose_focus(lanes, focus_k, focus);
        focus_on = !focus.lanes.empty();
      }
      if (stop) break;
      // never after the last sweep: a capped step also ends on a full sweep
      if (focus_on && sweep < s.max_iterations) {
#pragma omp single
        sweep_focus(level, focus, lanes, vel, s.focus_sweeps, s.focus_relaxation);
      }
    }
  }
  return result;
}

}  // namespace granflow
