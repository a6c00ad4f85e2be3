// The vectorised sweep (solver/contact_dynamics/contact_lanes.hpp, lane_solve.hpp), checked
// against the contact-by-contact sweep it replaces:
// - the packing, recomputed by brute force from the contacts: every contact of a block is
//   in exactly one lane of that block's batches, with its own fields; the lanes of a batch
//   share no mobile grain; two contacts of one mobile grain keep their block order;
// - sweeps of the batches give bit for bit the velocities and impulses of solve_contact
//   over the blocks in order, at both vector levels, with and without relaxation, and the
//   two levels give the same check sums and per-contact residuals (DVDVRR, equal to
//   solve_contact's); the plain-order sums agree to round-off;
// - a period so short that a grain would touch its own image is refused;
// - whole runs at the scalar and every vector level the CPU runs (AVX2, AVX-512) are bit-identical.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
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

void check_packing(const ContactSet& set, const SolverVelocities& vel, const ContactLanes& lanes, bool independent) {
  const std::size_t blocks = set.block_start.size() - 1;
  ASSERT_EQ(lanes.batch_start.size(), blocks + 1);
  std::size_t packed = 0;
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    std::map<std::uint32_t, std::uint32_t> batch_of;  // contact → its batch
    for (std::uint32_t b = lanes.batch_start[blk]; b < lanes.batch_start[blk + 1]; ++b) {
      const CdLanes& lb = lanes.batch[b];
      const int used = std::popcount(lb.active);
      ASSERT_GT(used, 0);
      ASSERT_EQ(lb.active, (1u << used) - 1u) << "lanes are filled from lane 0";
      std::set<std::uint32_t> grains;
      for (int l = 0; l < used; ++l) {
        const std::uint32_t k = lb.contact[l];
        ASSERT_GE(k, set.block_start[blk]);
        ASSERT_LT(k, set.block_start[blk + 1]);
        ASSERT_TRUE(batch_of.emplace(k, b).second) << "contact " << k << " packed twice";
        const CdContact& c = set.hot[k];
        EXPECT_EQ(lb.i[l], c.i);
        EXPECT_EQ(lb.j[l], c.j);
        EXPECT_EQ(lb.nx[l], c.n.x);
        EXPECT_EQ(lb.rtz[l], c.rt.z);
        EXPECT_EQ(lb.rn[l], c.rn);
        EXPECT_EQ(lb.bias[l], c.bias);
        EXPECT_EQ(lb.inv_wtt[l], c.inv_wtt);
        EXPECT_EQ(((lb.write_j >> l) & 1u) != 0, mobile(vel, c.j));
        ASSERT_TRUE(grains.insert(c.i).second) << "batch " << b << " has grain " << c.i << " twice";
        if (mobile(vel, c.j)) {
          ASSERT_TRUE(grains.insert(c.j).second) << "batch " << b << " has grain " << c.j << " twice";
        }
      }
      if (independent && b + 1 < lanes.batch_start[blk + 1]) {
        EXPECT_EQ(used, kLanes) << "a colour's block is cut in eights";
      }
    }
    ASSERT_EQ(batch_of.size(), set.block_start[blk + 1] - set.block_start[blk]);
    packed += batch_of.size();
    // two contacts of one mobile grain: the earlier one in the block is in an earlier batch
    for (std::uint32_t a = set.block_start[blk]; a < set.block_start[blk + 1]; ++a)
      for (std::uint32_t b = a + 1; b < set.block_start[blk + 1]; ++b) {
        const CdContact& x = set.hot[a];
        const CdContact& y = set.hot[b];
        const auto shares = [&](std::uint32_t g) { return mobile(vel, g) && (g == y.i || g == y.j); };
        if (shares(x.i) || shares(x.j)) {
          ASSERT_LT(batch_of[a], batch_of[b]) << "contacts " << a << ", " << b;
        }
      }
  }
  EXPECT_EQ(packed + (set.group_start.back() - set.group_start[set.groups() - 1]), set.size());
}

TEST(CdContactLanes, PackingKeepsEachGrainsOrderAndLanesIndependent) {
  for (const CdOrder order : {CdOrder::Slabs, CdOrder::RandomColours}) {
    ContactDynamicsState st = settled_heap(order);
    ContactLanes lanes;
    pack_lanes(st.contacts, st.velocities, lanes);
    ASSERT_GT(st.contacts.size(), 500u);
    check_packing(st.contacts, st.velocities, lanes, order != CdOrder::Slabs);
    std::printf("%s: %zu contacts in %zu batches, lanes %.3f full\n", order == CdOrder::Slabs ? "slabs" : "colours",
                st.contacts.size(), lanes.batch.size(), lanes.occupancy());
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

// Three sweeps over the blocks in order, the last one checking.
Swept sweep_in_block_order(const ContactDynamicsState& st, double relax) {
  Swept out{disturbed(st.velocities), st.contacts, {}, {}};
  const std::uint32_t end = out.set.block_start.back();
  out.residual.resize(end);
  for (int sweep = 0; sweep < 3; ++sweep)
    for (std::uint32_t k = 0; k < end; ++k)
      if (sweep < 2) solve_contact<false>(out.set.hot[k], out.vel, relax, out.sums);
      else out.residual[k] = solve_contact<true>(out.set.hot[k], out.vel, relax, out.sums);
  return out;
}

Swept sweep_in_lanes(const ContactDynamicsState& st, double relax, SimdLevel level) {
  Swept out{disturbed(st.velocities), st.contacts, {}, {}};
  ContactLanes lanes;
  pack_lanes(out.set, out.vel, lanes);
  for (int sweep = 0; sweep < 3; ++sweep)
    for (std::size_t blk = 0; blk + 1 < lanes.batch_start.size(); ++blk)
      sweep_lanes(level, lanes.batch.data() + lanes.batch_start[blk], lanes.batch.data() + lanes.batch_start[blk + 1],
                  lanes.residual.data() + kLanes * lanes.batch_start[blk], out.vel, relax, sweep == 2, out.sums);
  unpack_impulses(lanes, out.set);
  out.residual.resize(out.set.block_start.back());
  for (std::size_t b = 0; b < lanes.batch.size(); ++b)
    for (int l = 0; l < std::popcount(lanes.batch[b].active); ++l)
      out.residual[lanes.batch[b].contact[l]] = lanes.residual[b * kLanes + static_cast<std::size_t>(l)];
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
}

void expect_same_sums(const CheckSums& a, const CheckSums& b) {
  EXPECT_EQ(std::memcmp(&a, &b, sizeof(CheckSums)), 0);
}

void expect_close_sums(const CheckSums& a, const CheckSums& b) {
  EXPECT_EQ(a.active, b.active);
  EXPECT_EQ(a.max_dvdv, b.max_dvdv);  // maxima do not depend on the order
  EXPECT_EQ(a.max_dvdvrr, b.max_dvdvrr);
  EXPECT_NEAR(a.sum_dvdv, b.sum_dvdv, 1e-12 * a.sum_dvdv);
  EXPECT_NEAR(a.sum_dvdvrr, b.sum_dvdvrr, 1e-12 * a.sum_dvdvrr);
  EXPECT_NEAR(a.sum_wrr, b.sum_wrr, 1e-12 * a.sum_wrr);
  EXPECT_NEAR(a.sum_wrwr, b.sum_wrwr, 1e-12 * a.sum_wrwr);
  EXPECT_NEAR(a.sum_dvor, b.sum_dvor, 1e-9 * a.sum_wrr);  // a signed sum: its scale is ΣWRR
}

TEST(CdContactLanes, SweepEqualsTheContactByContactSweep) {
  for (const CdOrder order : {CdOrder::Slabs, CdOrder::RandomColours}) {
    const ContactDynamicsState st = settled_heap(order);
    for (const double relax : {1.0, 1.8}) {
      SCOPED_TRACE(std::string(order == CdOrder::Slabs ? "slabs" : "colours") + ", relaxation " + std::to_string(relax));
      const Swept plain = sweep_in_block_order(st, relax);
      const Swept scalar = sweep_in_lanes(st, relax, SimdLevel::scalar);
      expect_same_bits(plain, scalar);
      expect_close_sums(plain.sums, scalar.sums);
      // each contact's DVDVRR, the focus sweeps' ranking, is its own check quantity
      ASSERT_EQ(plain.residual.size(), scalar.residual.size());
      EXPECT_EQ(std::memcmp(plain.residual.data(), scalar.residual.data(), plain.residual.size() * sizeof(double)), 0);
      EXPECT_GT(*std::max_element(scalar.residual.begin(), scalar.residual.end()), 0.0);
      EXPECT_GT(scalar.sums.active, 200u);
      EXPECT_GT(scalar.sums.sum_dvdv, 0.0);  // the disturbance left work to do
      for (const SimdLevel level : kVectorLevels) {
        if (!cpu_runs(level)) {
          std::printf("this CPU has no %s: that level is not checked\n", simd_name(level));
          continue;
        }
        const Swept vector = sweep_in_lanes(st, relax, level);
        expect_same_bits(scalar, vector);
        expect_same_sums(scalar.sums, vector.sums);
        EXPECT_EQ(std::memcmp(scalar.residual.data(), vector.residual.data(), scalar.residual.size() * sizeof(double)), 0);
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
