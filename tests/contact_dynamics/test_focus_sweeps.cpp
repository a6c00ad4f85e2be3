// The focus sweeps (solver/contact_dynamics/focus_sweeps.hpp):
// - the choice is by whole binary-exponent classes of the residual, from the top, as many
//   as hold no more than k contacts (the first k of the top class if it alone holds more),
//   NaN at the top, zeros never: recomputed here with std::frexp and a sort over hand-made
//   batches;
// - the choice and the focus sweeps follow the contact order, not the storage order of the
//   lanes (which depends on the packing width);
// - a focus sweep is solve_contact on the chosen contacts in contact order, M times over:
//   the same bits as that loop written out on a contact copy of each lane, at every vector
//   level and both packing widths, again on a second focus sweep of the same choice, and
//   after a new choice;
// - on a settled heap they cut the sweeps of a step (the reason they exist), and whole runs
//   with them agree bit for bit at every level (and so at both packing widths) and on 1 and
//   2 threads.
// That their results satisfy Signorini and Coulomb is asserted in test_contact_laws.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "../support/same_motion.hpp"
#include "cd_scenes.hpp"
#include "granflow/core/rng.hpp"
#include "granflow/core/simd_level.hpp"
#include "granflow/solver/contact_dynamics/focus_sweeps.hpp"
#include "granflow/solver/contact_dynamics/local_solve.hpp"

namespace granflow::test {
namespace {

// Hand-made batches whose contacts are numbered in a shuffled order (slot), so that the
// contact order differs from the storage order.
ContactLanes random_lanes(std::uint64_t seed, std::size_t batches) {
  Rng rng(seed);
  ContactLanes lanes;
  lanes.batch.resize(batches);
  lanes.terms.resize(batches);
  for (std::size_t q = 0; q < batches; ++q) {
    CdLanes& b = lanes.batch[q];
    const int used = 1 + static_cast<int>(rng.next_u64() % kLanes);
    b.active = static_cast<std::uint8_t>((1u << used) - 1u);
    for (int l = 0; l < kLanes; ++l) {
      // coarse values, so that ties occur; some zeros; padding lanes get large values
      // that must never be chosen
      const double r = static_cast<double>(rng.next_u64() % 20) * 0.25;
      lanes.terms[q].dvdvrr[l] = l < used ? r : 1e300;
      b.rn[l] = static_cast<double>(q * kLanes + static_cast<std::size_t>(l));
      if (l < used) lanes.slot.push_back(static_cast<std::uint32_t>(q * kLanes + static_cast<std::size_t>(l)));
    }
  }
  for (std::size_t k = lanes.slot.size(); k > 1; --k)
    std::swap(lanes.slot[k - 1], lanes.slot[static_cast<std::size_t>(rng.next_u64() % k)]);
  // each lane names its contact and a padding lane lane 0's, as pack_lanes makes them
  for (std::uint32_t k = 0; k < lanes.slot.size(); ++k)
    lanes.batch[lanes.slot[k] / kLanes].contact[lanes.slot[k] % kLanes] = k;
  for (CdLanes& b : lanes.batch)
    for (int l = 1; l < kLanes; ++l)
      if (((b.active >> l) & 1u) == 0) b.contact[l] = b.contact[0];
  const auto set = [&lanes](std::uint32_t k, double r) {
    lanes.terms[lanes.slot[k] / kLanes].dvdvrr[lanes.slot[k] % kLanes] = r;
  };
  set(3, std::numeric_limits<double>::quiet_NaN());
  set(5, std::numeric_limits<double>::infinity());
  set(7, std::numeric_limits<double>::denorm_min());  // subnormals: one class
  set(9, 4.0 * std::numeric_limits<double>::denorm_min());
  return lanes;
}

// The chosen lanes, in contact order.
std::vector<std::uint32_t> brute_force_choice(const ContactLanes& lanes, std::size_t k) {
  std::vector<std::pair<int, std::uint32_t>> all;  // (−class, contact)
  for (std::uint32_t c = 0; c < lanes.slot.size(); ++c) {
    const double r = lanes.residual(c);
    if (r == 0.0) continue;
    int e = std::numeric_limits<int>::max();  // inf and NaN: the top class
    if (std::isfinite(r)) std::frexp(r, &e);
    if (r < std::numeric_limits<double>::min()) e = std::numeric_limits<int>::min() + 1;  // below every normal
    all.emplace_back(e == std::numeric_limits<int>::max() ? std::numeric_limits<int>::min() : -e, c);
  }
  std::sort(all.begin(), all.end());
  std::vector<std::uint32_t> chosen;
  std::size_t q = 0;
  while (q < all.size()) {
    std::size_t end = q;
    while (end < all.size() && all[end].first == all[q].first) ++end;
    if (chosen.size() + (end - q) > k) {
      if (chosen.empty())
        for (std::size_t t = q; t < q + k; ++t) chosen.push_back(all[t].second);
      break;
    }
    for (std::size_t t = q; t < end; ++t) chosen.push_back(all[t].second);
    q = end;
  }
  std::sort(chosen.begin(), chosen.end());
  std::vector<std::uint32_t> out;
  for (const std::uint32_t c : chosen) out.push_back(lanes.slot[c]);
  return out;
}

TEST(CdFocusSweeps, ChoiceIsTheLargestResidualsByExponentClass) {
  const ContactLanes lanes = random_lanes(11, 40);
  FocusSet focus;
  std::size_t most = 0;
  for (const std::size_t k : {0, 1, 2, 7, 33, 60, 100, 1000}) {
    SCOPED_TRACE(k);
    choose_focus(lanes, k, focus);
    EXPECT_EQ(focus.lanes, brute_force_choice(lanes, k));
    EXPECT_LE(focus.lanes.size(), k);
    ASSERT_EQ(focus.chosen.hot.size(), focus.lanes.size());
    for (std::size_t q = 0; q < focus.lanes.size(); ++q) {
      const CdLanes& b = lanes.batch[focus.lanes[q] / kLanes];
      EXPECT_EQ(focus.chosen.hot[q].rn, b.rn[focus.lanes[q] % kLanes]);
      EXPECT_EQ(focus.chosen.hot[q].rn, static_cast<double>(focus.lanes[q])) << "the lane's own contact";
    }
    most = std::max(most, focus.lanes.size());
  }
  choose_focus(lanes, 2, focus);
  EXPECT_EQ(focus.lanes, (std::vector<std::uint32_t>{lanes.slot[3], lanes.slot[5]})) << "NaN and inf rank first";
  choose_focus(lanes, 1, focus);
  EXPECT_EQ(focus.lanes, (std::vector<std::uint32_t>{lanes.slot[3]}))
      << "the top class alone overflows: its first in contact order";
  choose_focus(lanes, 3, focus);
  EXPECT_EQ(focus.lanes.size(), 2u) << "the next class (4.0-4.75) holds more than the one place left: not taken";
  EXPECT_LT(most, lanes.slot.size()) << "zeros and padding lanes are never chosen";
}

// Every third contact of `lanes` in contact order, with stale impulses in each copy (a
// focus sweep starts from the lanes' impulses).
FocusSet every_third(const ContactLanes& lanes) {
  FocusSet focus;
  for (std::size_t k = 0; k < lanes.slot.size(); k += 3) {
    const std::uint32_t code = lanes.slot[k];
    focus.lanes.push_back(code);
    focus.chosen.hot.push_back(lane_contact(lanes.batch[code / kLanes], static_cast<int>(code % kLanes)));
    focus.chosen.hot.back().rn = 1e3;
    focus.chosen.hot.back().rt = {1e3, -1e3, 1e3};
  }
  return focus;
}

// The reference: solve_contact on each chosen lane in contact order, `sweeps` times over,
// on a contact copy of the lane.
void solve_in_order(ContactLanes& lanes, SolverVelocities& vel, const std::vector<std::uint32_t>& chosen, int sweeps,
                    double relax) {
  CheckSums unused;
  for (int m = 0; m < sweeps; ++m)
    for (const std::uint32_t code : chosen) {
      CdLanes& b = lanes.batch[code / kLanes];
      const int l = static_cast<int>(code % kLanes);
      CdContact c = lane_contact(b, l);
      solve_contact<false>(c, vel, relax, unused);
      store_impulse(b, l, c);
    }
}

// The grain records and the batches of a focus sweep's result against the reference's.
void expect_same(const SolverVelocities& vel, const SolverVelocities& ref_vel, const ContactLanes& lanes,
                 const ContactLanes& ref_lanes) {
  for (std::size_t g = 0; g < vel.g.size(); ++g)
    ASSERT_EQ(std::memcmp(&vel.g[g], &ref_vel.g[g], sizeof(SolverGrain)), 0) << "grain " << g;
  for (std::size_t b = 0; b < lanes.batch.size(); ++b)
    ASSERT_EQ(std::memcmp(&lanes.batch[b], &ref_lanes.batch[b], sizeof(CdLanes)), 0) << "batch " << b;
}

// How many of the chosen contacts share a mobile grain with an earlier one.
int shared_grains(const FocusSet& focus, const SolverVelocities& vel) {
  std::vector<int> seen(vel.g.size(), 0);
  int shared = 0;
  for (const CdContact& c : focus.chosen.hot) {
    shared += seen[c.i]++ > 0 ? 1 : 0;
    if (vel.g[c.j].im > 0.0) shared += seen[c.j]++ > 0 ? 1 : 0;
  }
  return shared;
}

TEST(CdFocusSweeps, AFocusSweepIsSolveContactOnTheChosenContactsInOrder) {
  const ContactDynamicsState st = settled_heap(CdOrder::Slabs);
  ASSERT_GT(st.lanes.batch.size(), 20u);
  for (const SimdLevel level : {SimdLevel::scalar, SimdLevel::avx2, SimdLevel::avx512}) {
    if (!cpu_runs(level)) {
      std::printf("this CPU does not run the %s level: not compared\n", simd_name(level));
      continue;
    }
    for (const int width : {kLanes, kLanes / 2}) {
      SCOPED_TRACE(std::string(simd_name(level)) + " width " + std::to_string(width));
      ContactLanes lanes;
      pack_lanes(st.contacts, st.velocities, lanes, width);
      FocusSet focus = every_third(lanes);
      ASSERT_GT(shared_grains(focus, st.velocities), 10) << "the order of the chosen contacts matters";
      ContactLanes ref_lanes = lanes;
      SolverVelocities vel = st.velocities, ref_vel = st.velocities;
      sweep_focus(level, focus, lanes, vel, 3, 1.8);
      solve_in_order(ref_lanes, ref_vel, focus.lanes, 3, 1.8);
      expect_same(vel, ref_vel, lanes, ref_lanes);
      bool moved = false;
      for (std::size_t g = 0; g < vel.g.size(); ++g)
        moved = moved || std::memcmp(&vel.g[g], &st.velocities.g[g], sizeof(SolverGrain)) != 0;
      EXPECT_TRUE(moved) << "the sweep had work to do";

      // A second focus sweep of the same choice reuses the packing and starts from the
      // lanes' impulses as they are now: one closed contact's impulse is zeroed first.
      const auto closed = std::find_if(focus.lanes.begin(), focus.lanes.end(), [&](std::uint32_t code) {
        return lanes.batch[code / kLanes].rn[code % kLanes] > 0.0;
      });
      ASSERT_NE(closed, focus.lanes.end());
      for (ContactLanes* l : {&lanes, &ref_lanes})
        store_impulse(l->batch[*closed / kLanes], static_cast<int>(*closed % kLanes), CdContact{});
      sweep_focus(level, focus, lanes, vel, 1, 1.0);
      solve_in_order(ref_lanes, ref_vel, focus.lanes, 1, 1.0);
      expect_same(vel, ref_vel, lanes, ref_lanes);

      // A new choice (every third contact from the second) is packed again.
      for (std::uint32_t k = 0; k < lanes.slot.size(); ++k)
        lanes.terms[lanes.slot[k] / kLanes].dvdvrr[lanes.slot[k] % kLanes] = k % 3 == 1 ? 1.0 : 0.0;
      choose_focus(lanes, lanes.slot.size(), focus);
      ASSERT_EQ(focus.lanes.size(), (lanes.slot.size() + 1) / 3);
      EXPECT_EQ(focus.lanes.front(), lanes.slot[1]);
      sweep_focus(level, focus, lanes, vel, 2, 1.8);
      solve_in_order(ref_lanes, ref_vel, focus.lanes, 2, 1.8);
      expect_same(vel, ref_vel, lanes, ref_lanes);
    }
  }
}

// A periodic heap run with slabs at ω = 1.8 and the given focus fraction.
struct HeapRun {
  std::uint64_t seed = 13;
  int layers = 8;
  double fraction = 0.08;
  int max_iterations = 2000;
  int threads = 1;
  SimdLevel level = SimdLevel::scalar;
  int steps = 40;
};

struct HeapResult {
  World world;
  CdRunCounters counters;
  std::size_t fewest_contacts = SIZE_MAX;  // over the steps
};

HeapResult run_heap(const HeapRun& r) {
  HeapResult out{periodic_heap(r.seed, 14, r.layers), {}, SIZE_MAX};
  out.world.simd = r.level;
  ContactDynamicsState st;
  cd_prepare(out.world, st);
  ContactDynamicsSettings s;
  s.order = CdOrder::Slabs;
  s.relaxation = 1.8;
  s.focus_fraction = r.fraction;
  s.max_iterations = r.max_iterations;
  s.threads = r.threads;
  for (int k = 0; k < r.steps; ++k) {
    cd_step(out.world, st, s);
    out.fewest_contacts = std::min(out.fewest_contacts, st.contacts.size());
  }
  out.counters = st.counters;
  return out;
}

TEST(CdFocusSweeps, CutTheSweepsOfASettledHeapAndAgreeAtBothLevels) {
  const HeapResult plain = run_heap({.fraction = 0.0});
  const HeapResult focus = run_heap({});
  std::printf("40 steps: %llu sweeps without focus sweeps, %llu with\n",
              static_cast<unsigned long long>(plain.counters.total_iterations),
              static_cast<unsigned long long>(focus.counters.total_iterations));
  EXPECT_LT(focus.counters.total_iterations, plain.counters.total_iterations);
  for (const SimdLevel level : kVectorLevels) {
    if (!cpu_runs(level)) {
      std::printf("this CPU has no %s: that level is not checked\n", simd_name(level));
      continue;
    }
    const HeapResult vector = run_heap({.level = level});
    expect_same_motion(focus.world, vector.world);
    EXPECT_EQ(focus.counters.total_iterations, vector.counters.total_iterations);
  }
}

// A step capped at its first check never runs focus sweeps (a capped step ends on a full
// sweep too): the same bits as without them.
TEST(CdFocusSweeps, NoneAfterTheLastSweep) {
  const int cap = ContactDynamicsSettings{}.check_every;
  const HeapResult plain = run_heap({.fraction = 0.0, .max_iterations = cap, .steps = 10});
  const HeapResult focus = run_heap({.fraction = 0.5, .max_iterations = cap, .steps = 10});
  EXPECT_GT(plain.counters.capped_steps, 5u) << "the cap was reached";
  expect_same_motion(plain.world, focus.world);
  EXPECT_EQ(plain.counters.capped_steps, focus.counters.capped_steps);
}

// The focus sweeps run on one thread between the threaded full sweeps: 1 and 2 threads
// give the same bits (a heap with enough contacts for two threads, as in test_slab_order).
TEST(CdFocusSweeps, OneAndTwoThreadsAreBitIdentical) {
  const HeapResult one = run_heap({.seed = 11, .layers = 10, .max_iterations = 300, .threads = 1, .steps = 15});
  const HeapResult two = run_heap({.seed = 11, .layers = 10, .max_iterations = 300, .threads = 2, .steps = 15});
  ASSERT_GE(one.fewest_contacts, 1024u) << "below 1 024 contacts a step uses one thread";
  expect_same_motion(one.world, two.world);
  EXPECT_EQ(one.counters.total_iterations, two.counters.total_iterations);
  EXPECT_EQ(one.fewest_contacts, two.fewest_contacts);
}

}  // namespace
}  // namespace granflow::test
