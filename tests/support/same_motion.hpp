#pragma once
// Two runs that must agree bit for bit: every real grain's position, velocity and spin
// compared byte for byte (so -0 against +0, or two NaN payloads, count as different).
// Fails naming the first grain that differs.
#include <gtest/gtest.h>

#include <cstring>

#include "granflow/state/world.hpp"

namespace granflow::test {

inline void expect_same_motion(const World& a, const World& b) {
  const Particles& p = a.particles;
  const Particles& q = b.particles;
  ASSERT_EQ(p.n_real, q.n_real);
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const bool same = std::memcmp(&p.pos[i], &q.pos[i], sizeof(Vec3)) == 0 &&
                      std::memcmp(&p.vel[i], &q.vel[i], sizeof(Vec3)) == 0 &&
                      std::memcmp(&p.omega[i], &q.omega[i], sizeof(Vec3)) == 0;
    ASSERT_TRUE(same) << "grain " << i << " (id " << p.id[i] << ") differs";
  }
}

}  // namespace granflow::test
