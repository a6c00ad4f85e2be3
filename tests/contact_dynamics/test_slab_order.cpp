// The Slabs sweep order (solver/contact_dynamics/slab_order.hpp), checked from the
// contacts themselves: the slab count keeps every slab wider than the reach of a grain's
// contacts; two blocks of one group never share a mobile grain (recomputed here from the
// contacts' grain indices); every contact is kept once, sorted by height inside its block;
// runs on 1 and 2 threads are bit-identical; and on a pile loaded by its own weight the
// slab order converges in about as many sweeps as the colour orders.
#include <gtest/gtest.h>

#include <algorithm>

#include <omp.h>
#include <set>

#include "../support/same_motion.hpp"
#include "cd_scenes.hpp"
#include "granflow/solver/contact_dynamics/nlgs.hpp"
#include "granflow/solver/contact_dynamics/slab_order.hpp"

namespace granflow::test {
namespace {

TEST(CdSlabOrder, SlabCountKeepsSlabsWiderThanAGrainsReach) {
  EXPECT_EQ(slab_count(10.0, 0.55, 0.05), 8);  // w_min = 1.2: 8 slabs of 1.25
  EXPECT_EQ(slab_count(2.4, 0.55, 0.05), 1);   // two slabs of exactly w_min would touch
  EXPECT_EQ(slab_count(2.41, 0.55, 0.05), 2);
  for (double lx = 0.5; lx < 60.0; lx += 0.37) {
    const int n = slab_count(lx, 0.6, 0.05);
    const double w_min = 2.0 * (0.6 + 0.05);
    ASSERT_TRUE(n == 1 || n % 2 == 0) << lx;
    if (n > 1) {
      EXPECT_GT(lx / n, w_min) << lx;
    }
    EXPECT_LE(lx / (n + 2), w_min) << lx;  // the largest such count
  }
}

TEST(CdSlabOrder, BlocksOfAGroupShareNoMobileGrainAndAreSortedByHeight) {
  World w = periodic_heap(3);
  w.sort_every = 0;  // keep indices: heights are taken from the positions before the step
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s;
  s.order = CdOrder::Slabs;
  s.max_iterations = 300;
  std::size_t checked_pairs = 0;
  for (int step = 0; step < 40; ++step) {
    const std::vector<Vec3> x0 = w.particles.pos;
    cd_step(w, st, s);
    const ContactSet& set = st.contacts;
    const Particles& p = w.particles;
    ASSERT_EQ(set.groups(), 3u);  // 6 slabs of 1.25: even slabs, odd slabs, serial (empty)
    ASSERT_EQ(set.block_start.size(), 7u);
    ASSERT_EQ(set.block_start.back(), set.size());
    std::multiset<std::pair<CdContactKind, std::uint64_t>> keys;  // pair and wall keys may coincide
    for (const CdContactInfo& c : set.cold) keys.insert({c.kind, c.key});
    for (const CdContactInfo& c : set.cold) ASSERT_EQ(keys.count({c.kind, c.key}), 1u);
    const auto mobile_grains = [&](std::size_t b) {
      std::set<std::uint32_t> g;
      for (std::uint32_t k = set.block_start[b]; k < set.block_start[b + 1]; ++k) {
        const CdContact& c = set.hot[k];
        g.insert(c.i);
        if (c.j < p.n_real && p.inv_mass[c.j] > 0.0) g.insert(c.j);
      }
      return g;
    };
    for (std::size_t g = 0; g < 2; ++g)
      for (std::size_t a = set.group_block[g]; a < set.group_block[g + 1]; ++a)
        for (std::size_t b = a + 1; b < set.group_block[g + 1]; ++b) {
          const auto ga = mobile_grains(a), gb = mobile_grains(b);
          for (const std::uint32_t i : ga) ASSERT_EQ(gb.count(i), 0u) << "step " << step << " grain " << i;
          ++checked_pairs;
        }
    for (std::size_t b = 0; b + 1 < set.block_start.size(); ++b)
      for (std::uint32_t k = set.block_start[b] + 1; k < set.block_start[b + 1]; ++k) {
        const CdContact& lo = set.hot[k - 1];
        const CdContact& hi = set.hot[k];
        ASSERT_LE((x0[lo.i] - lo.arm_i * lo.n).z, (x0[hi.i] - hi.arm_i * hi.n).z);
      }
  }
  EXPECT_EQ(checked_pairs, 40u * 2u * 3u);  // three block pairs per group and step
}

// 14 columns (L_x = 15: 12 slabs, 6 blocks per group) and 10 layers: enough contacts for
// the threaded sweep, and blocks with contacts on both threads; over-relaxed, so the
// back-off runs too.
World run_slabs(int threads, int steps, CdRunCounters& counters, std::size_t& contacts) {
  World w = periodic_heap(11, 14, 10);
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s;
  s.order = CdOrder::Slabs;
  s.relaxation = 1.8;
  s.threads = threads;
  s.max_iterations = 300;
  for (int k = 0; k < steps; ++k) {
    cd_step(w, st, s);
    const ContactSet& set = st.contacts;
    for (std::size_t g = 0; g < 2; ++g) {  // contiguous halves of each group's blocks, two threads
      std::size_t on[2] = {0, 0};
      const std::size_t n = set.group_block[g + 1] - set.group_block[g];
      for (std::size_t b = set.group_block[g]; b < set.group_block[g + 1]; ++b)
        on[2 * (b - set.group_block[g]) < n ? 0 : 1] += set.block_start[b + 1] - set.block_start[b];
      EXPECT_GT(on[0], 0u);
      EXPECT_GT(on[1], 0u);
    }
  }
  counters = st.counters;
  contacts = st.contacts.size();
  return w;
}

// An explicit thread count is kept (from 1 024 contacts); the default takes one thread per
// 5 000 contacts with slabs and per 12 000 with colours, up to all OpenMP threads.
TEST(CdSlabOrder, TheDefaultThreadCountFollowsTheContacts) {
  ContactDynamicsSettings s;
  s.threads = 2;
  EXPECT_EQ(sweep_threads(1000, s), 1);
  EXPECT_EQ(sweep_threads(2000, s), 2);
  s.threads = 0;
  const int most = omp_get_max_threads();
  s.order = CdOrder::Slabs;
  EXPECT_EQ(sweep_threads(6325, s), 1);   // 2 threads measured slower here
  EXPECT_EQ(sweep_threads(11854, s), std::min(2, most));  // and faster here
  EXPECT_EQ(sweep_threads(1000000, s), most);
  s.order = CdOrder::RandomColours;
  EXPECT_EQ(sweep_threads(11854, s), 1);
  EXPECT_EQ(sweep_threads(24000, s), std::min(2, most));
}

TEST(CdSlabOrder, OneAndTwoThreadsAreBitIdentical) {
  CdRunCounters c1, c2;
  std::size_t contacts = 0;
  const World a = run_slabs(1, 8, c1, contacts);
  const World b = run_slabs(2, 8, c2, contacts);
  ASSERT_GT(contacts, 1024u);  // else the sweep would not use the second thread
  test::expect_same_motion(a, b);
  EXPECT_EQ(c1.total_iterations, c2.total_iterations);
  EXPECT_GT(c1.total_iterations, 8u * 5u);  // the sweeps did work
}

// Sweeps of the first step of a pyramid at rest under its own weight (no warm start: the
// whole load must be found by the sweeps).
int first_step_sweeps(CdOrder order) {
  World w = cd_world(0.5);
  add_pyramid(w, 9, 9, 0.5, 0.0);
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s;
  s.order = order;
  s.max_iterations = 20000;
  s.check_every = 1;
  const CdStepReport r = cd_step(w, st, s);
  EXPECT_TRUE(r.converged);
  return r.iterations;
}

// Measured: 91 sweeps with slabs, 86 with colours, 79 with random colours (sweeping by
// height up, down, or alternating gave 91–128: the order barely matters to convergence).
TEST(CdSlabOrder, ConvergesAboutAsFastAsColoursOnALoadedPile) {
  const int slabs = first_step_sweeps(CdOrder::Slabs);
  const int colours = first_step_sweeps(CdOrder::Colours);
  const int random = first_step_sweeps(CdOrder::RandomColours);
  std::printf("first-step sweeps: slabs %d, colours %d, random colours %d\n", slabs, colours, random);
  EXPECT_LT(slabs, 1.25 * colours);
  EXPECT_LT(slabs, 1.25 * random);
}

}  // namespace
}  // namespace granflow::test
