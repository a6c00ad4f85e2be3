// The soft-sphere pair loop as a whole (solver/soft_sphere/force_stage.cpp with the batched
// law of pair_batch.hpp): on a dense periodic packing with tangential springs built up,
// ghosts across the period and, on two threads, spill buffers, one force evaluation must
// give every grain the forces and torques of a plain loop over the Verlet list that applies
// contact/contact_model.hpp to one contact at a time, and every list entry the spring that
// loop leaves. Gathering, scattering, the spill and ghost slots and the batch flushes are
// all on the path; a slot written to the wrong grain or a lost flush fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <omp.h>

#include "../support/dense_world.hpp"
#include "../support/one_pair.hpp"
#include "../support/same_motion.hpp"
#include "granflow/core/simd_level.hpp"
#include "granflow/solver/soft_sphere/force_stage.hpp"
#include "granflow/solver/soft_sphere/overlap_check.hpp"
#include "granflow/solver/soft_sphere/pair_batch.hpp"
#include "granflow/solver/soft_sphere/step.hpp"
#include "granflow/solver/soft_sphere/threading.hpp"

namespace granflow {
namespace {

struct Reference {
  std::vector<Vec3> force, torque, shear;
  std::uint64_t contacts = 0;
  double max_overlap = 0;
};

// Gravity plus every list pair, one contact at a time, reactions on the ghosts' owners.
Reference one_contact_at_a_time(const World& w) {
  const Particles& p = w.particles;
  Reference ref;
  ref.force.resize(p.n_real);
  ref.torque.assign(p.n_real, Vec3{});
  ref.shear = w.list.shear;
  for (std::size_t i = 0; i < p.n_real; ++i) ref.force[i] = p.mass[i] * w.gravity;
  const auto owner = [&](std::uint32_t j) { return j < p.n_real ? j : p.ghost_owner[j - p.n_real]; };
  for (std::uint32_t i = 0; i < p.n_real; ++i)
    for (std::uint32_t k = w.list.row_start[i]; k < w.list.row_start[i + 1]; ++k) {
      const std::uint32_t j = w.list.neighbor[k];
      const Vec3 d = p.pos[i] - p.pos[j];
      const double rsum = p.radius[i] + p.radius[j];
      if (norm2(d) >= rsum * rsum) {
        ref.shear[k] = {};
        continue;
      }
      const test::GrainPair pair{d, p.vel[i] - p.vel[j], p.omega[i], p.omega[j],
                                 p.radius[i], p.radius[j], p.inv_mass[i], p.inv_mass[j]};
      const test::PairForce f = test::one_pair(w.contact, pair, w.dt, ref.shear[k]);
      ref.force[i] += f.f;
      ref.torque[i] -= f.ti;
      ref.force[owner(j)] -= f.f;
      ref.torque[owner(j)] -= f.tj;
      ref.max_overlap = std::max(ref.max_overlap, f.delta);
      ++ref.contacts;
    }
  return ref;
}

// Rows longer than a check chunk (8 entries) need a wide skin: the dense lattice's half
// rows hold ~3 entries at the default 0.2.
std::uint32_t longest_row(const VerletList& list) {
  std::uint32_t longest = 0;
  for (std::size_t i = 0; i + 1 < list.row_start.size(); ++i)
    longest = std::max(longest, list.row_start[i + 1] - list.row_start[i]);
  return longest;
}

void check_on(int threads, SimdLevel simd, double skin = 0.2) {
  omp_set_num_threads(threads);
  World w = test::dense_world();
  w.simd = simd;
  w.skin = skin;
  ASSERT_GE(w.particles.n_real, kMinGrainsForThreads);
  prepare(w);
  for (int s = 0; s < 200; ++s) step(w, SafetyLimits{});
  w.walls.clear();  // the pair loop alone (walls have their own loop)
  w.wall_shear.clear();
  w.wall_contact_force.clear();
  const Reference ref = one_contact_at_a_time(w);
  compute_forces(w);
  const Particles& p = w.particles;
  double f_scale = 0.0, t_scale = 0.0, df = 0.0, dt = 0.0;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    f_scale = std::max(f_scale, norm(ref.force[i]));
    t_scale = std::max(t_scale, norm(ref.torque[i]));
    df = std::max(df, norm(p.force[i] - ref.force[i]));
    dt = std::max(dt, norm(p.torque[i] - ref.torque[i]));
  }
  // Sums over a grain's contacts run in another order (direct rows, spills, ghost folds):
  // round-off only.
  EXPECT_LT(df, 1e-12 * f_scale) << threads << " threads";
  EXPECT_LT(dt, 1e-12 * t_scale) << threads << " threads";
  std::size_t springs = 0;
  for (std::size_t k = 0; k < ref.shear.size(); ++k) {
    ASSERT_EQ(w.list.shear[k], ref.shear[k]) << "entry " << k;  // each spring alone: bit for bit
    springs += norm2(ref.shear[k]) > 0.0 ? 1 : 0;
  }
  EXPECT_GT(springs, 300u);
  EXPECT_GT(ref.contacts, 2u * PairBatch::kSlots);  // several batches per thread range
  EXPECT_EQ(w.stats.contacts, ref.contacts);
  EXPECT_EQ(w.stats.max_overlap, ref.max_overlap);
  EXPECT_GT(p.size(), p.n_real);  // ghosts were on the path
  if (skin > 0.5) {
    EXPECT_GT(longest_row(w.list), 2 * kCheckChunk) << "rows of several chunks";
  }
}

TEST(PairLoop, OneThreadEqualsOneContactAtATime) { check_on(1, SimdLevel::scalar); }
TEST(PairLoop, TwoThreadsEqualOneContactAtATime) { check_on(2, SimdLevel::scalar); }

TEST(PairLoop, VectorCheckEqualsOneContactAtATime) {
  if (!cpu_runs(SimdLevel::avx2)) GTEST_SKIP() << "this CPU has no vector level";
  for (const SimdLevel level : kVectorLevels) {
    if (!cpu_runs(level)) continue;
    SCOPED_TRACE(simd_name(level));
    check_on(1, level);
    check_on(2, level);
  }
}

TEST(PairLoop, RowsOfSeveralChunksEqualOneContactAtATime) {
  check_on(1, SimdLevel::scalar, 1.0);
  for (const SimdLevel level : kVectorLevels)
    if (cpu_runs(level)) check_on(2, level, 1.0);
}

// The vector overlap check must leave the run bit for bit where the scalar one does.
TEST(PairLoop, VectorAndScalarCheckRunBitIdentical) {
  if (!cpu_runs(SimdLevel::avx2)) GTEST_SKIP() << "this CPU has no vector level";
  omp_set_num_threads(1);
  const auto run = [](SimdLevel simd) {
    World w = test::dense_world();
    w.simd = simd;
    prepare(w);
    for (int s = 0; s < 300; ++s) step(w, SafetyLimits{});
    return w;
  };
  const World a = run(SimdLevel::scalar);
  ASSERT_GT(a.rebuilds, 1u);  // the list was rebuilt on the way: history carried over too
  for (const SimdLevel level : kVectorLevels) {
    if (!cpu_runs(level)) continue;
    SCOPED_TRACE(simd_name(level));
    const World b = run(level);
    test::expect_same_motion(a, b);
    ASSERT_EQ(a.list.shear.size(), b.list.shear.size());
    for (std::size_t k = 0; k < a.list.shear.size(); ++k) ASSERT_EQ(a.list.shear[k], b.list.shear[k]) << "entry " << k;
  }
}

// The near list (neighbor/near_list.hpp) only skips entries that cannot touch: a run that
// checks near entries is bit for bit the run that checks the whole list, through list
// rebuilds and many near choices between them, on 1 and 2 threads; with the near skin
// pinned (near_lifetime 0) and with the widening of fast flows.
TEST(PairLoop, NearListRunsBitIdenticalToTheWholeList) {
  const auto run = [](double near_skin, double lifetime, int threads) {
    omp_set_num_threads(threads);
    World w = test::dense_world();
    w.near_skin = near_skin;
    w.near_lifetime = lifetime;
    prepare(w);
    for (int s = 0; s < 300; ++s) step(w, SafetyLimits{});
    return w;
  };
  const World whole = run(0.0, 0.0, 1);
  ASSERT_GT(whole.rebuilds, 1u);
  EXPECT_EQ(whole.near.num_entries(), whole.list.num_entries());
  struct Case {
    double near_skin, lifetime;
  };
  for (const Case c : {Case{0.02, 0.0}, Case{0.005, 0.0}, Case{0.005, 8.0}}) {
    SCOPED_TRACE(testing::Message() << "near skin " << c.near_skin << ", lifetime " << c.lifetime);
    const World near = run(c.near_skin, c.lifetime, 1);
    if (c.lifetime == 0.0) {
      EXPECT_EQ(near.near.skin, c.near_skin) << "pinned";
    }
    EXPECT_GE(near.near.choices, near.rebuilds + 5) << "choices between rebuilds";
    EXPECT_LT(near.near.num_entries(), near.list.num_entries());
    test::expect_same_motion(whole, near);
    ASSERT_EQ(whole.list.shear.size(), near.list.shear.size());
    for (std::size_t k = 0; k < whole.list.shear.size(); ++k)
      ASSERT_EQ(whole.list.shear[k], near.list.shear[k]) << "entry " << k;
  }
  test::expect_same_motion(run(0.0, 0.0, 2), run(0.02, 0.0, 2));
}

}  // namespace
}  // namespace granflow
