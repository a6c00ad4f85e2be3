// The batched contact loop (solver/soft_sphere/pair_batch.hpp) must give, lane by lane,
// exactly what the contact law gives one contact at a time (contact/contact_model.hpp):
// same forces, torques and tangential history, bit for bit. The contacts below mix
// sticking and sliding springs, fresh contacts (ξ = 0), glued partners (1/m_j = 0) and
// both lever conventions, in batches of every length from 1 to full, so a lane that
// rounds differently (FMA contraction, reassociation) or a tail handled apart fails.
// The loop is checked as dispatched (apply_contact_law) and compiled here for each
// instruction set it is cloned for, so a CPU with AVX-512 still tests the AVX2 and SSE2
// code that other CPUs run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "../support/one_pair.hpp"
#include "granflow/solver/soft_sphere/pair_batch.hpp"

namespace granflow {
namespace {

// A pair in contact and its spring.
struct OneContact {
  test::GrainPair pair;
  Vec3 xi;
};

OneContact random_contact(std::mt19937_64& rng, double kt_scale) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_real_distribution<double> radius(0.4, 0.6);
  OneContact o;
  test::GrainPair& c = o.pair;
  c.ri = radius(rng);
  c.rj = radius(rng);
  const Vec3 dir{u(rng), u(rng), u(rng)};
  const double overlap = 0.02 * (0.5 + 0.5 * u(rng));
  c.d = dir * ((c.ri + c.rj - overlap) / norm(dir));
  c.dv = Vec3{u(rng), u(rng), u(rng)} * 0.5;
  c.wi = Vec3{u(rng), u(rng), u(rng)};
  c.wj = Vec3{u(rng), u(rng), u(rng)};
  // Histories from none (a new contact) to far beyond the Coulomb bound (sliding).
  const int kind = static_cast<int>(rng() % 3);
  o.xi = kind == 0 ? Vec3{} : Vec3{u(rng), u(rng), u(rng)} * (kind == 1 ? 1e-4 : kt_scale);
  c.im_i = 1.0 / (c.ri * c.ri * c.ri * 8.0);
  c.im_j = rng() % 4 == 0 ? 0.0 : 1.0 / (c.rj * c.rj * c.rj * 8.0);
  return o;
}

void put(PairBatch& b, const OneContact& o, const ContactModel& law) {
  const test::GrainPair& c = o.pair;
  const std::size_t m = b.count++;
  b.dx[m] = c.d.x; b.dy[m] = c.d.y; b.dz[m] = c.d.z;
  b.dist2[m] = norm2(c.d);
  b.ri[m] = c.ri; b.rj[m] = c.rj;
  b.dvx[m] = c.dv.x; b.dvy[m] = c.dv.y; b.dvz[m] = c.dv.z;
  b.wix[m] = c.wi.x; b.wiy[m] = c.wi.y; b.wiz[m] = c.wi.z;
  b.wjx[m] = c.wj.x; b.wjy[m] = c.wj.y; b.wjz[m] = c.wj.z;
  b.gamma_n[m] = law.normal.damping(1.0 / (c.im_i + c.im_j));
  b.xix[m] = o.xi.x; b.xiy[m] = o.xi.y; b.xiz[m] = o.xi.z;
}

void expect_bitwise(const Vec3& got, const Vec3& want, std::size_t slot, const char* what) {
  EXPECT_EQ(got.x, want.x) << what << " x, slot " << slot;
  EXPECT_EQ(got.y, want.y) << what << " y, slot " << slot;
  EXPECT_EQ(got.z, want.z) << what << " z, slot " << slot;
}

using LawLoop = void (*)(PairBatch&, const ContactModel&, double);

void baseline_lanes(PairBatch& b, const ContactModel& law, double dt) { contact_law_lanes(b, law, dt); }
[[gnu::target("avx2")]] void avx2_lanes(PairBatch& b, const ContactModel& law, double dt) {
  contact_law_lanes(b, law, dt);
}
[[gnu::target("avx512f")]] void avx512_lanes(PairBatch& b, const ContactModel& law, double dt) {
  contact_law_lanes(b, law, dt);
}

void check_batches(const ContactModel& law, LawLoop apply = apply_contact_law) {
  const double dt = 1.0e-4;
  std::mt19937_64 rng(17);
  int sliding = 0, sticking = 0;
  for (std::size_t length = 1; length <= PairBatch::kSlots; ++length) {
    PairBatch b;
    std::vector<OneContact> cs;
    for (std::size_t m = 0; m < length; ++m) {
      cs.push_back(random_contact(rng, 0.05));
      put(b, cs.back(), law);
    }
    apply(b, law, dt);
    ASSERT_EQ(b.count, length);
    for (std::size_t m = 0; m < length; ++m) {
      Vec3 xi = cs[m].xi;
      const test::PairForce e = test::one_pair(law, cs[m].pair, dt, xi);
      expect_bitwise({b.fx[m], b.fy[m], b.fz[m]}, e.f, m, "force");
      expect_bitwise({b.tix[m], b.tiy[m], b.tiz[m]}, e.ti, m, "torque arm i");
      expect_bitwise({b.tjx[m], b.tjy[m], b.tjz[m]}, e.tj, m, "torque arm j");
      expect_bitwise({b.xix[m], b.xiy[m], b.xiz[m]}, xi, m, "history");
      EXPECT_EQ(b.delta[m], e.delta) << "slot " << m;
      const double ft = law.tangential.kt * norm(xi);
      const double fn = std::abs(dot(e.f, cs[m].pair.d)) / norm(cs[m].pair.d);
      (ft >= law.mu_pp * fn * (1 - 1e-12) ? sliding : sticking) += 1;
    }
  }
  // Both branches of the Coulomb spring are exercised.
  EXPECT_GT(sliding, 100);
  EXPECT_GT(sticking, 100);
}

TEST(PairBatch, EveryLaneEqualsTheContactLawBitForBit) {
  check_batches(ContactModel::make(1.0e5, 0.88, 2.0 / 7.0, 0.5));
}

TEST(PairBatch, EveryCloneEqualsTheContactLawBitForBit) {
  const ContactModel law = ContactModel::make(1.0e5, 0.88, 2.0 / 7.0, 0.5);
  check_batches(law, baseline_lanes);
  if (__builtin_cpu_supports("avx2")) check_batches(law, avx2_lanes);
  if (__builtin_cpu_supports("avx512f")) check_batches(law, avx512_lanes);
}

TEST(PairBatch, FullRadiusLeverArmsToo) {
  ContactModel law = ContactModel::make(5.6e6, 0.3, 2.0 / 7.0, 0.3);
  law.lever_overlap_fraction = 0.0;
  check_batches(law);
}

}  // namespace
}  // namespace granflow
