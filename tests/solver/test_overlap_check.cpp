// The overlap check and gather of the pair loop (solver/soft_sphere/overlap_check.hpp) on
// a hand-made row of near entries, for both levels: exactly the entries with
// |d|² < (r_i + r_j)² get slots, in list order, each with the values written out here independently (d, |d|²,
// radii, v_i - v_j, ω_i, ω_j, the entry's dashpot coefficient, spring, indices); the springs of the others,
// and only those, are zeroed. Springs and coefficients are the near list's copies, indexed by
// near entry, and the chunk starts past entry 0: a slot's entry, and the spring it reads or
// zeroes, must be the absolute near entry, not the lane. Boundary cases decide alike: a pair
// at exactly r_i + r_j is out of contact, a NaN position counts as touching (the blow-up
// guard then names it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "../support/world_builder.hpp"
#include "granflow/solver/soft_sphere/overlap_check.hpp"

namespace granflow {
namespace {

// Entries of an earlier row sit before the chunk, and two more after it: the check must
// leave their springs alone.
constexpr std::uint32_t kBefore = 3;

struct Row {
  World w;                 // the neighbours, then the row's own grain
  std::uint32_t centre;    // the row's grain index (not 0, so a stored 0 shows)
  std::vector<std::uint32_t> first;     // grain i of each near entry: the centre's
  std::vector<std::uint32_t> neighbor;  // kBefore other near entries, then the chunk's n
  std::vector<Vec3> shear;              // near entry q's spring: (1 + q, 2, 3)
  std::vector<std::uint8_t> touched;    // every entry flagged: all springs nonzero
  std::vector<double> damping;          // near entry q's dashpot coefficient: 10 + q
};

// Neighbours g = 1..n at x by g mod 4 from the centre (radius 0.5, at the origin):
// apart (1.2), exactly at contact (x = 1.0 on the axis, radius 0.5), touching (0.6),
// touching (0.9). Velocities, spins and masses differ per grain; grain 3 (touching) is
// glued (1/m = 0). With with_nan, grain 1 (apart) gets a NaN coordinate. Neighbour g has
// index g - 1; chunk entry e (0-based) refers to grain n - e.
Row make_row(std::uint32_t n, bool with_nan) {
  Row r;
  const double gaps[4] = {0.9, 1.2, 1.0, 0.6};
  for (std::uint32_t g = 1; g <= n; ++g) {
    const bool on_axis = g % 4 == 2;
    const Vec3 at{gaps[g % 4], on_axis ? 0.0 : 0.01 * g, on_axis ? 0.0 : -0.02 * g};
    const double radius = on_axis ? 0.5 : 0.45 + 0.01 * g;
    test::add_grain(r.w, radius, at, {0.3 * g, -0.1 * g, 0.05}, {-0.5 * g, 0.25, 0.125 * g}, g == 3);
  }
  r.centre = test::add_grain(r.w, 0.5, {}, {0.1, -0.2, 0.3}, {1.0, 2.0, -3.0});
  if (with_nan) r.w.particles.pos[0].y = std::numeric_limits<double>::quiet_NaN();
  for (std::uint32_t e = 0; e < kBefore; ++e) r.neighbor.push_back(0);
  for (std::uint32_t e = 0; e < n; ++e) r.neighbor.push_back(n - e - 1);
  r.first.assign(kBefore + n + 2, r.centre);
  r.touched.assign(kBefore + n + 2, 1);
  for (std::uint32_t q = 0; q < kBefore + n + 2; ++q) {
    r.shear.push_back({1.0 + q, 2.0, 3.0});
    r.damping.push_back(10.0 + q);
  }
  return r;
}

// The near entries of the chunk that touch, by the definition.
std::vector<std::uint32_t> touching(const Row& r, std::uint32_t n) {
  const Particles& p = r.w.particles;
  const Vec3& c = p.pos[r.centre];
  std::vector<std::uint32_t> t;
  for (std::uint32_t q = kBefore; q < kBefore + n; ++q) {
    const std::uint32_t j = r.neighbor[q];
    const double dx = c.x - p.pos[j].x, dy = c.y - p.pos[j].y, dz = c.z - p.pos[j].z;
    const double rs = p.radius[r.centre] + p.radius[j];
    if (!(dx * dx + dy * dy + dz * dz >= rs * rs)) t.push_back(q);
  }
  return t;
}

// a == b, or both NaN.
void expect_same(double a, double b) {
  if (std::isnan(b)) EXPECT_TRUE(std::isnan(a));
  else EXPECT_EQ(a, b);
}

// The chunk checked into a batch already holding `taken` slots (up to 56: 8 stay free).
void check_level(SimdLevel level, std::uint32_t n, bool with_nan, std::size_t taken) {
  Row r = make_row(n, with_nan);
  const std::vector<Vec3> springs_before = r.shear;
  const std::vector<std::uint32_t> x = touching(r, n);
  const Particles& p = r.w.particles;
  PairBatch b;
  b.count = taken;  // slots of earlier rows are kept
  check_chunk(level, b, p, ListColumns{r.first.data(), r.neighbor.data(), r.touched.data(), r.shear.data(), r.damping.data()},
              kBefore, n);
  ASSERT_EQ(b.count, taken + x.size()) << "n = " << n;
  for (std::size_t s = 0; s < x.size(); ++s) {
    const std::size_t m = taken + s;
    const std::uint32_t q = x[s];
    const std::uint32_t j = r.neighbor[q];
    SCOPED_TRACE(testing::Message() << "n = " << n << ", slot " << m << ", grain " << j);
    EXPECT_EQ(b.entry[m], q);
    EXPECT_EQ(b.j[m], j);
    EXPECT_EQ(b.i[m], r.centre);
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
    EXPECT_EQ(b.gamma_n[m], 10.0 + q);
    EXPECT_EQ(b.xix[m], springs_before[q].x);
    EXPECT_EQ(b.xiy[m], springs_before[q].y);
    EXPECT_EQ(b.xiz[m], springs_before[q].z);
  }
  for (std::uint32_t q = 0; q < r.shear.size(); ++q) {
    bool in_contact = false;
    for (std::uint32_t t : x) in_contact = in_contact || t == q;
    const bool in_chunk = q >= kBefore && q < kBefore + n;
    if (!in_chunk || in_contact) EXPECT_EQ(r.shear[q], springs_before[q]) << "near entry " << q << ", n = " << n;
    else EXPECT_EQ(r.shear[q], Vec3{}) << "near entry " << q << ", n = " << n;
  }
  // each chunk entry's flag says whether it touches; the others keep theirs
  for (std::uint32_t q = 0; q < r.touched.size(); ++q) {
    bool in_contact = false;
    for (std::uint32_t t : x) in_contact = in_contact || t == q;
    const bool in_chunk = q >= kBefore && q < kBefore + n;
    EXPECT_EQ(r.touched[q], !in_chunk || in_contact ? 1 : 0) << "near entry " << q << ", n = " << n;
  }
}

void check_level(SimdLevel level) {
  for (std::uint32_t n = 1; n <= kCheckChunk; ++n)
    for (const std::size_t taken : {std::size_t{3}, PairBatch::kSlots - kCheckChunk}) {
      check_level(level, n, false, taken);
      check_level(level, n, true, taken);
    }
}

TEST(OverlapCheck, ScalarGathersTheTouchingEntries) {
  check_level(SimdLevel::scalar);
  // The row has touching, separated and exactly-at-contact entries, and a glued grain.
  const Row r = make_row(8, false);
  EXPECT_EQ(touching(r, 8).size(), 4u);
  EXPECT_EQ(touching(make_row(8, true), 8).size(), 5u);
  EXPECT_EQ(r.w.particles.inv_mass[2], 0.0);
  EXPECT_EQ(r.centre, 8u);
}

TEST(OverlapCheck, VectorGathersTheSameEntries) {
  if (!cpu_runs(SimdLevel::avx2)) GTEST_SKIP() << "this CPU has no vector level";
  for (const SimdLevel level : kVectorLevels) {
    if (!cpu_runs(level)) continue;
    SCOPED_TRACE(simd_name(level));
    check_level(level);
  }
}

// One chunk over two rows, with the flags doing their job: rows A (grain at the origin) and
// B (at x = 5), each with a touching and an apart neighbour. A's apart entry is flagged
// (its contact just broke): its spring is zeroed. B's apart entry is not flagged, so the
// check leaves its spring alone (here deliberately nonzero, to see that it is not written).
void check_two_rows(SimdLevel level) {
  World w;
  const std::uint32_t a1 = test::add_grain(w, 0.5, {0.9, 0.0, 0.0}, {1.0, 0.0, 0.0});
  const std::uint32_t a2 = test::add_grain(w, 0.5, {0.0, 1.5, 0.0});
  const std::uint32_t b1 = test::add_grain(w, 0.5, {5.0, 0.0, 0.8}, {0.0, 0.0, -2.0});
  const std::uint32_t b2 = test::add_grain(w, 0.5, {5.0, -1.2, 0.0});
  const std::uint32_t a = test::add_grain(w, 0.5, {});
  const std::uint32_t b = test::add_grain(w, 0.5, {5.0, 0.0, 0.0});
  std::vector<std::uint32_t> first{a, a, b, b};
  std::vector<std::uint32_t> neighbor{a1, a2, b1, b2};
  std::vector<std::uint8_t> touched{1, 1, 0, 0};
  std::vector<Vec3> shear(4, Vec3{0.5, 0.25, 0.125});
  std::vector<double> damping(4);
  for (std::size_t e = 0; e < damping.size(); ++e) damping[e] = 0.5 + static_cast<double>(e);
  PairBatch batch;
  check_chunk(level, batch, w.particles,
              ListColumns{first.data(), neighbor.data(), touched.data(), shear.data(), damping.data()},
              0, 4);
  ASSERT_EQ(batch.count, 2u);
  EXPECT_EQ(batch.i[0], a);
  EXPECT_EQ(batch.j[0], a1);
  EXPECT_EQ(batch.entry[0], 0u);
  EXPECT_EQ(batch.dx[0], -0.9);
  EXPECT_EQ(batch.dvx[0], -1.0);
  EXPECT_EQ(batch.i[1], b);
  EXPECT_EQ(batch.j[1], b1);
  EXPECT_EQ(batch.entry[1], 2u);
  EXPECT_EQ(batch.gamma_n[0], 0.5);
  EXPECT_EQ(batch.gamma_n[1], 2.5);
  EXPECT_EQ(batch.dz[1], -0.8);
  EXPECT_EQ(batch.dist2[1], 0.8 * 0.8);
  EXPECT_EQ(batch.dvz[1], 2.0);
  EXPECT_EQ(shear[1], Vec3{}) << "A's broken contact forgets its spring";
  EXPECT_EQ(shear[3], (Vec3{0.5, 0.25, 0.125})) << "an unflagged entry is not written";
  EXPECT_EQ(shear[0], (Vec3{0.5, 0.25, 0.125}));
  EXPECT_EQ(shear[2], (Vec3{0.5, 0.25, 0.125}));
  EXPECT_EQ(touched, (std::vector<std::uint8_t>{1, 0, 1, 0}));
}

TEST(OverlapCheck, OneChunkSpansTwoRows) {
  check_two_rows(SimdLevel::scalar);
  for (const SimdLevel level : kVectorLevels)
    if (cpu_runs(level)) check_two_rows(level);
}

}  // namespace
}  // namespace granflow
