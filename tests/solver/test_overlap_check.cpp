// The overlap check and gather of the pair loop (solver/soft_sphere/overlap_check.hpp) on
// a hand-made row, for both levels: exactly the entries with |d|² < (r_i + r_j)² get
// slots, in list order, each with the values written out here independently (d, |d|²,
// radii, v_i - v_j, ω_i, ω_j, 1/m_i + 1/m_j, spring, indices); the springs of the others,
// and only those, are zeroed. Boundary cases decide alike: a pair at exactly r_i + r_j is
// out of contact, a NaN position counts as touching (the blow-up guard then names it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "../support/world_builder.hpp"
#include "granflow/solver/soft_sphere/overlap_check.hpp"

namespace granflow {
namespace {

struct Row {
  World w;  // grain 0 and its neighbours
  std::vector<std::uint32_t> neighbor;
  std::vector<Vec3> shear;
};

// Grain 0 at the origin (radius 0.5), neighbours g = 1..n at x by g mod 4: apart (1.2),
// exactly at contact (x = 1.0 on the axis, radius 0.5), touching (0.6), touching (0.9).
// Velocities, spins and masses differ per grain; grain 3 (touching) is glued (1/m = 0). With
// with_nan, grain 1 (apart) gets a NaN coordinate. Entry e refers to grain n - e.
Row make_row(std::uint32_t n, bool with_nan) {
  Row r;
  test::add_grain(r.w, 0.5, {}, {0.1, -0.2, 0.3}, {1.0, 2.0, -3.0});
  const double gaps[4] = {0.9, 1.2, 1.0, 0.6};
  for (std::uint32_t g = 1; g <= n; ++g) {
    const bool on_axis = g % 4 == 2;
    const Vec3 at{gaps[g % 4], on_axis ? 0.0 : 0.01 * g, on_axis ? 0.0 : -0.02 * g};
    const double radius = on_axis ? 0.5 : 0.45 + 0.01 * g;
    test::add_grain(r.w, radius, at, {0.3 * g, -0.1 * g, 0.05}, {-0.5 * g, 0.25, 0.125 * g}, g == 3);
  }
  if (with_nan) r.w.particles.pos[1].y = std::numeric_limits<double>::quiet_NaN();
  for (std::uint32_t e = 0; e < n; ++e) r.neighbor.push_back(n - e);
  for (std::uint32_t e = 0; e < n + 2; ++e) r.shear.push_back({1.0 + e, 2.0, 3.0});  // 2 past the chunk
  return r;
}

// The entries that touch, by the definition.
std::vector<std::uint32_t> touching(const Row& r, std::uint32_t n) {
  const Particles& p = r.w.particles;
  std::vector<std::uint32_t> t;
  for (std::uint32_t e = 0; e < n; ++e) {
    const std::uint32_t j = r.neighbor[e];
    const double dx = p.pos[0].x - p.pos[j].x, dy = p.pos[0].y - p.pos[j].y, dz = p.pos[0].z - p.pos[j].z;
    const double rs = p.radius[0] + p.radius[j];
    if (!(dx * dx + dy * dy + dz * dz >= rs * rs)) t.push_back(e);
  }
  return t;
}

// a == b, or both NaN.
void expect_same(double a, double b) {
  if (std::isnan(b)) EXPECT_TRUE(std::isnan(a));
  else EXPECT_EQ(a, b);
}

void check_level(SimdLevel level, std::uint32_t n, bool with_nan) {
  Row r = make_row(n, with_nan);
  const std::vector<Vec3> springs_before = r.shear;
  const std::vector<std::uint32_t> x = touching(r, n);
  const Particles& p = r.w.particles;
  PairBatch b;
  b.count = 3;  // slots already taken by an earlier row are kept
  check_chunk(level, b, p, ListColumns{r.neighbor.data(), r.shear.data()}, 0, 0, n);
  ASSERT_EQ(b.count, 3 + x.size()) << "n = " << n;
  for (std::size_t s = 0; s < x.size(); ++s) {
    const std::size_t m = 3 + s;
    const std::uint32_t e = x[s];
    const std::uint32_t j = r.neighbor[e];
    SCOPED_TRACE(testing::Message() << "n = " << n << ", slot " << m << ", grain " << j);
    EXPECT_EQ(b.entry[m], e);
    EXPECT_EQ(b.j[m], j);
    EXPECT_EQ(b.i[m], 0u);
    EXPECT_EQ(b.ri[m], 0.5);
    EXPECT_EQ(b.rj[m], p.radius[j]);
    const double dx = -p.pos[j].x, dy = -p.pos[j].y, dz = -p.pos[j].z;
    expect_same(b.dx[m], dx);
    expect_same(b.dy[m], dy);
    expect_same(b.dz[m], dz);
    expect_same(b.dist2[m], dx * dx + dy * dy + dz * dz);
    EXPECT_EQ(b.dvx[m], 0.1 - p.vel[j].x);
    EXPECT_EQ(b.dvy[m], -0.2 - p.vel[j].y);
    EXPECT_EQ(b.dvz[m], 0.3 - p.vel[j].z);
    EXPECT_EQ(b.wix[m], 1.0);
    EXPECT_EQ(b.wiy[m], 2.0);
    EXPECT_EQ(b.wiz[m], -3.0);
    EXPECT_EQ(b.wjx[m], p.omega[j].x);
    EXPECT_EQ(b.wjy[m], p.omega[j].y);
    EXPECT_EQ(b.wjz[m], p.omega[j].z);
    EXPECT_EQ(b.im_sum[m], p.inv_mass[0] + p.inv_mass[j]);
    EXPECT_EQ(b.xix[m], springs_before[e].x);
    EXPECT_EQ(b.xiy[m], springs_before[e].y);
    EXPECT_EQ(b.xiz[m], springs_before[e].z);
  }
  for (std::uint32_t e = 0; e < n + 2; ++e) {
    bool in_contact = false;
    for (std::uint32_t t : x) in_contact = in_contact || t == e;
    if (e >= n || in_contact) EXPECT_EQ(r.shear[e], springs_before[e]) << "entry " << e << ", n = " << n;
    else EXPECT_EQ(r.shear[e], Vec3{}) << "entry " << e << ", n = " << n;
  }
}

TEST(OverlapCheck, ScalarGathersTheTouchingEntries) {
  for (std::uint32_t n = 1; n <= kCheckChunk; ++n) {
    check_level(SimdLevel::scalar, n, false);
    check_level(SimdLevel::scalar, n, true);
  }
  // The row has touching, separated and exactly-at-contact entries, and a glued grain.
  const Row r = make_row(8, false);
  EXPECT_EQ(touching(r, 8).size(), 4u);
  EXPECT_EQ(touching(make_row(8, true), 8).size(), 5u);
  EXPECT_EQ(r.w.particles.inv_mass[3], 0.0);
}

TEST(OverlapCheck, VectorGathersTheSameEntries) {
  if (detect_simd_level() != SimdLevel::avx512) GTEST_SKIP() << "this CPU has no AVX-512";
  for (std::uint32_t n = 1; n <= kCheckChunk; ++n) {
    check_level(SimdLevel::avx512, n, false);
    check_level(SimdLevel::avx512, n, true);
  }
}

}  // namespace
}  // namespace granflow
