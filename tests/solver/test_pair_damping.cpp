// The dashpot coefficient the pair loop keeps per Verlet-list entry
// (solver/soft_sphere/pair_damping.hpp) against gamma_n = c sqrt(k_n m_eff) written out here
// with m_eff = m_i m_j / (m_i + m_j), or the moving grain's mass against a glued one; and it
// follows a change of the law, which a restart with another k_n or e_n makes.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/world_builder.hpp"
#include "granflow/solver/soft_sphere/force_stage.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow {
namespace {

double expected_gamma(const World& w, std::uint32_t i, std::uint32_t j) {
  const Particles& p = w.particles;
  const bool glued_i = p.glued[i] != 0, glued_j = p.glued[j] != 0;
  const double m_eff = glued_j ? p.mass[i] : glued_i ? p.mass[j] : p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
  return w.contact.normal.damping_factor * std::sqrt(w.contact.normal.kn * m_eff);
}

// Each entry's coefficient: near the formula above, and bit for bit what the contact law
// computed per contact before it was kept per entry, c sqrt((1/(1/m_i + 1/m_j)) k_n).
void expect_every_entry(const World& w) {
  const VerletList& list = w.list;
  const Particles& p = w.particles;
  const SpringDashpot& law = w.contact.normal;
  ASSERT_EQ(w.pair_damping.gamma_n.size(), list.num_entries());
  for (std::uint32_t i = 0; i < list.num_rows(); ++i)
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t j = list.neighbor[k];
      const double want = expected_gamma(w, i, j);
      EXPECT_NEAR(w.pair_damping.gamma_n[k], want, 1e-14 * want) << "row " << i << ", entry " << k;
      const double m_eff = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
      EXPECT_EQ(w.pair_damping.gamma_n[k], law.damping_factor * std::sqrt(m_eff * law.kn)) << "entry " << k;
    }
}

TEST(PairDamping, EveryEntryHasItsPairsCoefficient) {
  World w = test::make_world(1.0e4, 0.5, 0.5);
  w.gravity = {};
  test::add_grain(w, 0.5, {0.0, 0.0, 0.0});
  test::add_grain(w, 0.45, {0.96, 0.0, 0.0});
  test::add_grain(w, 0.55, {0.0, 1.04, 0.0});
  test::add_grain(w, 0.5, {0.0, 0.0, -1.0}, {}, {}, true);  // glued
  w.dt = 1e-4;
  prepare(w);
  ASSERT_EQ(w.list.num_entries(), 3u);  // grain 0 with each of the others (the rest are beyond the skin)
  expect_every_entry(w);

  // A stiffer, more dissipative law: every coefficient follows (kn × 4 doubles it at a fixed e_n).
  const double before = w.pair_damping.gamma_n[0];
  w.contact = ContactModel::make(4.0e4, 0.5, test::kKtOverKn, 0.5);
  compute_forces(w);
  EXPECT_NEAR(w.pair_damping.gamma_n[0], 2.0 * before, 1e-13 * before);
  w.contact = ContactModel::make(4.0e4, 0.2, test::kKtOverKn, 0.5);
  compute_forces(w);
  expect_every_entry(w);
}

}  // namespace
}  // namespace granflow
