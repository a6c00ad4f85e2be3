// The vectorised sweep (solver/contact_dynamics/contact_lanes.hpp, lane_solve.hpp), checked
// against the contact-by-contact sweep it replaces:
// - the packing, at widths 8 and 4, recomputed by brute force from the contacts: every
//   contact of a block is in exactly one lane of that block's batches, with its own fields
//   and slot; the lanes of a group share no mobile grain; two contacts of one mobile grain
//   keep their block order;
// - sweeps of the batches give bit for bit the velocities, impulses, check sums and
//   per-contact residuals (DVDVRR) of solve_contact over the blocks in order, at every
//   level and in groups of eight or of four lanes, with and without relaxation;
// - a period so short that a grain would touch its own image is refused;
// - whole runs at the scalar level (groups of 8) and every vector level the CPU runs (AVX2
//   in groups of 4, AVX-512 in groups of 8) are bit-identical.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <set>

#include "../support/same_motion.hpp"
#include "granflow/core/error.hpp"
#include "cd_scenes.hpp"
#include "granflow/solver/contact_dynamics/lane_solve.hpp"
#include "granflow/solver/contact_dynamics/local_solve.hpp"

namespace granflow::test {
namespace {

bool mobile(const SolverVelocities& vel, std::uint32_t g) { return vel.g[g].im > 0.0; }

// The batches whose second group (lanes 4–7) shares a mobile grain with the first: there
// the halves must be solved in order.
int dependent_batches(const ContactLanes& lanes, const SolverVelocities& vel) {
  int dependent = 0;
  for (const CdLanes& lb : lanes.batch) {
    std::set<std::uint32_t> low;
    bool shares = false;
    for_each_lane(lb, [&](int l) {
      for (const std::uint32_t x : {lb.i[l], lb.j[l]}) {
        if (!mobile(vel, x)) continue;
        if (l < kLanes / 2) low.insert(x);
        else shares = shares || low.count(x) > 0;
      }
    });
    dependent += shares ? 1 : 0;
  }
  return dependent;
}

// Group g of a batch: lanes [g × width, (g + 1) × width); its index in the schedule is
// batch × (8 / width) + g.
void check_packing(const ContactSet& set, const SolverVelocities& vel, const ContactLanes& lanes, bool independent) {
  const std::size_t blocks = set.block_start.size() - 1;
  ASSERT_EQ(lanes.batch_start.size(), blocks + 1);
  const int width = lanes.width;
  const int per_batch = kLanes / width;
  const unsigned group_mask = (1u << width) - 1u;
  ASSERT_EQ(lanes.slot.size(), set.block_start.back());
  std::size_t packed = 0;
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    std::map<std::uint32_t, std::uint32_t> group_of;  // contact → its group
    std::vector<int> fills;  // contacts of each non-empty group, in schedule order
    for (std::uint32_t b = lanes.batch_start[blk]; b < lanes.batch_start[blk + 1]; ++b) {
      const CdLanes& lb = lanes.batch[b];
      ASSERT_NE(lb.active & 1u, 0u) << "lane 0 holds a contact";
      for (int g = 0; g < per_batch; ++g) {
        const unsigned bits = (static_cast<unsigned>(lb.active) >> (g * width)) & group_mask;
        const int used = std::popcount(bits);
        ASSERT_EQ(bits, (1u << used) - 1u) << "a group is filled from its first lane";
        if (used == 0) {
          EXPECT_EQ(b + 1, lanes.batch_start[blk + 1]) << "only the block's last batch has an empty group";
          continue;
        }
        const std::uint32_t group = b * static_cast<std::uint32_t>(per_batch) + static_cast<std::uint32_t>(g);
        std::set<std::uint32_t> grains;
        for (int l = g * width; l < g * width + used; ++l) {
          const std::uint32_t k = lb.contact[l];
          ASSERT_GE(k, set.block_start[blk]);
          ASSERT_LT(k, set.block_start[blk + 1]);
          ASSERT_TRUE(group_of.emplace(k, group).second) << "contact " << k << " packed twice";
          EXPECT_EQ(lanes.slot[k], b * kLanes + static_cast<std::uint32_t>(l)) << "slot of contact " << k;
          const CdContact& c = set.hot[k];
          EXPECT_EQ(lb.i[l], c.i);
          EXPECT_EQ(lb.j[l], c.j);
          EXPECT_EQ(lb.nx[l], c.n.x);
          EXPECT_EQ(lb.rtz[l], c.rt.z);
          EXPECT_EQ(lb.rn[l], c.rn);
          EXPECT_EQ(lb.bias[l], c.bias);
          EXPECT_EQ(lb.inv_wtt[l], c.inv_wtt);
          EXPECT_EQ(((lb.write_j >> l) & 1u) != 0, mobile(vel, c.j));
          ASSERT_TRUE(grains.insert(c.i).second) << "group " << group << " has grain " << c.i << " twice";
          if (mobile(vel, c.j)) {
            ASSERT_TRUE(grains.insert(c.j).second) << "group " << group << " has grain " << c.j << " twice";
          }
        }
        fills.push_back(used);
      }
    }
    if (independent) {
      for (std::size_t g = 0; g + 1 < fills.size(); ++g) EXPECT_EQ(fills[g], width) << "a colour's block is cut in groups";
    }
    ASSERT_EQ(group_of.size(), set.block_start[blk + 1] - set.block_start[blk]);
    packed += group_of.size();
    // two contacts of one mobile grain: the earlier one in the block is in an earlier group
    for (std::uint32_t a = set.block_start[blk]; a < set.block_start[blk + 1]; ++a)
      for (std::uint32_t b = a + 1; b < set.block_start[blk + 1]; ++b) {
        const CdContact& x = set.hot[a];
        const CdContact& y = set.hot[b];
        const auto shares = [&](std::uint32_t g) { return mobile(vel, g) && (g == y.i || g == y.j); };
        if (shares(x.i) || shares(x.j)) {
          ASSERT_LT(group_of[a], group_of[b]) << "contacts " << a << ", " << b;
        }
      }
  }
  EXPECT_EQ(packed + (set.group_start.back() - set.group_start[set.groups() - 1]), set.size());
  if (lanes.width == kLanes) {
    EXPECT_EQ(dependent_batches(lanes, vel), 0) << "a batch of eight is one group";
  }
}

TEST(CdContactLanes, PackingKeepsEachGrainsOrderAndLanesIndependent) {
  for (const CdOrder order : {CdOrder::Slabs, CdOrder::RandomColours})
    for (const int width : {8, 4}) {
      SCOPED_TRACE(width);
      ContactDynamicsState st = settled_heap(order);
      ContactLanes lanes;
      pack_lanes(st.contacts, st.velocities, lanes, width);
      ASSERT_GT(st.contacts.size(), 500u);
      check_packing(st.contacts, st.velocities, lanes, order != CdOrder::Slabs);
      if (order == CdOrder::Slabs && width == 4) {
        EXPECT_GT(dependent_batches(lanes, st.velocities), 0)
            << "no batch whose second half depends on its first: the order of the halves is untested";
      }
      std::printf("%s, groups of %d: %zu contacts in %zu batches, lanes %.3f full\n",
                  order == CdOrder::Slabs ? "slabs" : "colours", width, st.contacts.size(), lanes.batch.size(),
                  lanes.occupancy());
      if (order != CdOrder::Slabs) {
        EXPECT_GT(lanes.occupancy(), 0.9);
      }
    }
}

struct Swept {
  SolverVelocities vel;
  ContactSet set;
  CheckSums sums;
  std::vector<double> residual;  // per contact of the blocks: its DVDVRR in the checking sweep
};

// Velocities disturbed so that every sweep changes the impulses.
SolverVelocities disturbed(const SolverVelocities& v) {
  SolverVelocities out = v;
  Rng rng(9);
  for (SolverGrain& g : out.g)
    if (g.im > 0.0) {
      g.v += Vec3{rng.normal(), rng.normal(), rng.normal()} * 0.05;
      g.w += Vec3{rng.normal(), rng.normal(), rng.normal()} * 0.05;
    }
  return out;
}

// Three sweeps over the blocks in order, the last one checking; its sums are each block's
// in contact order, merged in block order (as run_nlgs does).
Swept sweep_in_block_order(const ContactDynamicsState& st, double relax) {
  Swept out{disturbed(st.velocities), st.contacts, {}, {}};
  const std::uint32_t end = out.set.block_start.back();
  out.residual.resize(end);
  for (int sweep = 0; sweep < 3; ++sweep)
    for (std::size_t blk = 0; blk + 1 < out.set.block_start.size(); ++blk) {
      CheckSums block;
      for (std::uint32_t k = out.set.block_start[blk]; k < out.set.block_start[blk + 1]; ++k)
        if (sweep < 2) solve_contact<false>(out.set.hot[k], out.vel, relax, block);
        else out.residual[k] = solve_contact<true>(out.set.hot[k], out.vel, relax, block);
      if (sweep == 2) merge(out.sums, block);
    }
  return out;
}

LaneTerms nan_terms() {
  LaneTerms t;
  for (double* f : {t.dvdv, t.dvdvrr, t.dvor, t.wrr, t.wrwr, t.counted})
    std::fill(f, f + kLanes, std::numeric_limits<double>::quiet_NaN());
  return t;
}

Swept sweep_in_lanes(const ContactDynamicsState& st, double relax, SimdLevel level, int width) {
  Swept out{disturbed(st.velocities), st.contacts, {}, {}};
  ContactLanes lanes;
  pack_lanes(out.set, out.vel, lanes, width);
  // a lane the checking sweep fails to write would show as NaN in the sums
  std::fill(lanes.terms.begin(), lanes.terms.end(), nan_terms());
  for (int sweep = 0; sweep < 3; ++sweep)
    for (std::size_t blk = 0; blk + 1 < lanes.batch_start.size(); ++blk) {
      sweep_lanes(level, lanes, blk, out.vel, relax, sweep == 2);
      if (sweep == 2) merge(out.sums, sum_terms(lanes, out.set.block_start[blk], out.set.block_start[blk + 1]));
    }
  unpack_impulses(lanes, out.set);
  out.residual.resize(out.set.block_start.back());
  for (std::uint32_t k = 0; k < out.residual.size(); ++k) out.residual[k] = lanes.residual(k);
  return out;
}

void expect_same_bits(const Swept& a, const Swept& b) {
  ASSERT_EQ(a.vel.g.size(), b.vel.g.size());
  for (std::size_t g = 0; g < a.vel.g.size(); ++g)
    ASSERT_EQ(std::memcmp(&a.vel.g[g], &b.vel.g[g], sizeof(SolverGrain)), 0) << "grain " << g;
  for (std::size_t k = 0; k < a.set.size(); ++k) {
    ASSERT_EQ(std::memcmp(&a.set.hot[k].rn, &b.set.hot[k].rn, sizeof(double)), 0) << "contact " << k;
    ASSERT_EQ(std::memcmp(&a.set.hot[k].rt, &b.set.hot[k].rt, sizeof(Vec3)), 0) << "contact " << k;
  }
  EXPECT_EQ(std::memcmp(&a.sums, &b.sums, sizeof(CheckSums)), 0) << "check sums";
  ASSERT_EQ(a.residual.size(), b.residual.size());
  EXPECT_EQ(std::memcmp(a.residual.data(), b.residual.data(), a.residual.size() * sizeof(double)), 0) << "residuals";
}

TEST(CdContactLanes, SweepEqualsTheContactByContactSweep) {
  for (const CdOrder order : {CdOrder::Slabs, CdOrder::RandomColours}) {
    const ContactDynamicsState st = settled_heap(order);
    for (const double relax : {1.0, 1.8}) {
      SCOPED_TRACE(std::string(order == CdOrder::Slabs ? "slabs" : "colours") + ", relaxation " + std::to_string(relax));
      const Swept plain = sweep_in_block_order(st, relax);
      EXPECT_GT(*std::max_element(plain.residual.begin(), plain.residual.end()), 0.0);
      EXPECT_GT(plain.sums.active, 200u);
      EXPECT_LT(plain.sums.active, plain.set.block_start.back()) << "some contacts are not counted (zero impulse)";
      EXPECT_GT(plain.sums.sum_dvdv, 0.0);  // the disturbance left work to do
      // velocities, impulses, check sums and each contact's DVDVRR (the focus sweeps'
      // ranking): the same bits at every level and both widths
      for (const int width : {8, 4}) {
        SCOPED_TRACE(width);
        expect_same_bits(plain, sweep_in_lanes(st, relax, SimdLevel::scalar, width));
        for (const SimdLevel level : kVectorLevels) {
          if (level == SimdLevel::avx512 && width != kLanes) continue;  // eight independent lanes only
          if (!cpu_runs(level)) {
            std::printf("this CPU has no %s: that level is not checked\n", simd_name(level));
            continue;
          }
          expect_same_bits(plain, sweep_in_lanes(st, relax, level, width));
        }
      }
    }
  }
}

TEST(CdContactLanes, RunsAtEveryLevelAreBitIdentical) {
  if (!cpu_runs(SimdLevel::avx2)) GTEST_SKIP() << "this CPU has no vector level";
  for (const CdOrder order : {CdOrder::Slabs, CdOrder::RandomColours}) {
    const auto run = [order](SimdLevel level) {
      World w = periodic_heap(13, 14, 8);
      w.simd = level;
      ContactDynamicsState st;
      cd_prepare(w, st);
      ContactDynamicsSettings s;
      s.order = order;
      s.relaxation = 1.5;
      s.max_iterations = 300;
      for (int k = 0; k < 10; ++k) cd_step(w, st, s);
      return std::make_pair(w, st.counters.total_iterations);
    };
    const auto [a, sweeps_a] = run(SimdLevel::scalar);
    EXPECT_GT(sweeps_a, 10u * 5u);
    for (const SimdLevel level : kVectorLevels) {
      if (!cpu_runs(level)) continue;
      const auto [b, sweeps_b] = run(level);
      expect_same_motion(a, b);
      EXPECT_EQ(sweeps_a, sweeps_b);
    }
  }
}

// A grain would be both sides of a contact with its own image: refused, naming the key.
TEST(CdContactLanes, APeriodShorterThanAGrainsReachIsRefused) {
  World w = cd_world(0.5);
  w.domain.lx = 1.05;  // needs > 2 (0.5 + 0.05) = 1.1
  add_wall(w, "floor", {0, 0, 1}, 0.0, 0.5);
  add_grain(w, 0.5, {0.5, 0.5, 0.5});
  ContactDynamicsState st;
  cd_prepare(w, st);
  try {
    cd_step(w, st, ContactDynamicsSettings{});
    FAIL() << "a period of 1.05 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("domain.lx"), std::string::npos) << e.what();
  }
  w.domain.lx = 1.15;
  EXPECT_NO_THROW(cd_step(w, st, ContactDynamicsSettings{}));
}

}  // namespace
}  // namespace granflow::test
