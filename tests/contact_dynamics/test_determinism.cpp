// The coloured parallel Gauss–Seidel is deterministic: two runs on 2 threads are bit
// identical, 1 and 2 threads agree (the colouring and the chunked check sums do not depend
// on the thread count, so in fact they agree bit for bit too); and a run continued from the
// plain records of its state (a checkpoint) repeats the uninterrupted run bit for bit.
#include <gtest/gtest.h>

#include "cd_scenes.hpp"
#include "granflow/core/error.hpp"
#include "granflow/solver/soft_sphere/neighbor_update.hpp"

namespace granflow::test {
namespace {

World shaken_pile() {
  World w = cd_world(0.5);
  add_pyramid(w, 9, 9, 0.5, 0.3);
  Rng rng(5);
  for (std::size_t i = 0; i < w.particles.n_real; ++i)
    w.particles.vel[i] = {0.05 * rng.normal(), 0.05 * rng.normal(), 0.05 * rng.normal()};
  return w;
}

World run(int threads, int steps) {
  World w = shaken_pile();
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s;
  s.threads = threads;
  s.max_iterations = 200;  // the shaken pile converges slowly; equal caps are all this needs
  for (int k = 0; k < steps; ++k) cd_step(w, st, s);
  return w;
}

TEST(CdDeterminism, TwoThreadsTwiceBitIdenticalAndOneThreadAgrees) {
  const World a = run(2, 15);
  const World b = run(2, 15);
  const World c = run(1, 15);
  double max_diff = 0.0;
  for (std::size_t i = 0; i < a.particles.n_real; ++i) {
    EXPECT_EQ(a.particles.pos[i], b.particles.pos[i]);
    EXPECT_EQ(a.particles.vel[i], b.particles.vel[i]);
    max_diff = std::max(max_diff, norm(a.particles.vel[i] - c.particles.vel[i]));
  }
  EXPECT_LT(max_diff, 1e-9);
}

TEST(CdDeterminism, RestartFromRecordsIsBitIdentical) {
  ContactDynamicsSettings s;
  s.max_iterations = 200;
  World full = shaken_pile();
  ContactDynamicsState full_state;
  cd_prepare(full, full_state);
  for (int k = 0; k < 20; ++k) cd_step(full, full_state, s);

  World first = shaken_pile();
  ContactDynamicsState first_state;
  cd_prepare(first, first_state);
  for (int k = 0; k < 10; ++k) cd_step(first, first_state, s);
  // What a checkpoint keeps: the world's plain state and the solver's records; the list is
  // rebuilt from the stored reference positions.
  World resumed = first;
  resumed.list = {};
  rebuild_from_reference(resumed, {});
  ContactDynamicsState resumed_state = cd_state_from_records(cd_to_records(first_state));
  for (int k = 0; k < 10; ++k) cd_step(resumed, resumed_state, s);

  ASSERT_EQ(full.particles.n_real, resumed.particles.n_real);
  for (std::size_t i = 0; i < full.particles.n_real; ++i) {
    EXPECT_EQ(full.particles.id[i], resumed.particles.id[i]);
    EXPECT_EQ(full.particles.pos[i], resumed.particles.pos[i]);
    EXPECT_EQ(full.particles.vel[i], resumed.particles.vel[i]);
    EXPECT_EQ(full.particles.omega[i], resumed.particles.omega[i]);
  }
  EXPECT_EQ(full_state.counters.total_iterations, resumed_state.counters.total_iterations);
}

TEST(CdDeterminism, RecordsRejectUnsortedKeys) {
  ContactDynamicsRecords r;
  r.pair_impulses = {{5, {1, 0, 0}}, {3, {1, 0, 0}}};
  EXPECT_THROW(cd_state_from_records(r), InputError);
}

}  // namespace
}  // namespace granflow::test
