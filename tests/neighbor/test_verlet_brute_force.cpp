// The Verlet list against an O(N^2) search with the periodic minimum image along x.
//
// At a build the list must hold exactly the unordered pairs {i, j} with
//   |x_i - x_j|_min-image < r_i + r_j + skin,
// each once, without glued–glued pairs (ghost entries count as their owner). Between
// builds every grain has moved by |D_i| <= skin/2 from its build position, so every pair
// with |x_i - x_j| < r_i + r_j + skin - |D_i| - |D_j| must still be listed; in particular
// every pair actually overlapping (no missed contact). The cell sort only renames array
// slots: the grains, keyed by their permanent id, keep their state.
//
// The near list (neighbor/near_list.hpp) is checked the same way after every detect stage:
// a sublist of the Verlet list in list order, holding every pair that can have closed in
// to contact since it was chosen (|x_i - x_j| < r_i + r_j + s - |D_i| - |D_j|, D the motion
// since the choice, s its near skin: the configured one or wider), with the springs of the
// entries left out at zero.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "../support/world_builder.hpp"
#include "granflow/core/rng.hpp"
#include "granflow/neighbor/ghosts.hpp"
#include "granflow/neighbor/near_list.hpp"
#include "granflow/solver/soft_sphere/neighbor_update.hpp"
#include "granflow/solver/soft_sphere/step.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"

namespace granflow {
namespace {

Vec3 min_image(Vec3 d, double lx) {
  d.x -= lx * std::round(d.x / lx);
  return d;
}

std::uint32_t owner(const Particles& p, std::uint32_t j) { return j < p.n_real ? j : p.ghost_owner[j - p.n_real]; }

// The list's pairs as sorted pair keys of permanent ids (duplicates kept, to be detected).
std::vector<std::uint64_t> listed_pairs(const World& w) {
  const Particles& p = w.particles;
  std::vector<std::uint64_t> keys;
  for (std::uint32_t i = 0; i < p.n_real; ++i)
    for (std::uint32_t k = w.list.row_start[i]; k < w.list.row_start[i + 1]; ++k)
      keys.push_back(pair_key(p.id[i], p.id[owner(p, w.list.neighbor[k])]));
  std::sort(keys.begin(), keys.end());
  return keys;
}

// Brute force: pairs of real grains closer than r_i + r_j + margin_ij (minimum image), and
// among them (margin >= 0) the pairs actually overlapping, |x_i - x_j| < r_i + r_j.
struct BrutePairs {
  std::vector<std::uint64_t> within;
  std::vector<std::uint64_t> overlapping;
};

template <class Margin>
BrutePairs brute_pairs(const World& w, Margin margin) {
  const Particles& p = w.particles;
  BrutePairs out;
  for (std::size_t i = 0; i < p.n_real; ++i)
    for (std::size_t j = i + 1; j < p.n_real; ++j) {
      if (p.glued[i] && p.glued[j]) continue;
      const double rsum = p.radius[i] + p.radius[j];
      const double reach = rsum + margin(i, j);
      const double d2 = norm2(min_image(p.pos[i] - p.pos[j], w.domain.lx));
      if (d2 < reach * reach) out.within.push_back(pair_key(p.id[i], p.id[j]));
      if (d2 < rsum * rsum) out.overlapping.push_back(pair_key(p.id[i], p.id[j]));
    }
  std::sort(out.within.begin(), out.within.end());
  std::sort(out.overlapping.begin(), out.overlapping.end());
  return out;
}

// "ids a, b" of the first pair key, for failure messages.
std::string describe(const std::vector<std::uint64_t>& keys) {
  if (keys.empty()) return "none";
  return "ids " + std::to_string(keys[0] >> 32) + ", " + std::to_string(keys[0] & 0xffffffffu);
}

// Checks a freshly built list: exact equality with the brute-force set, and ghost images.
void expect_list_exact(const World& w, const char* where) {
  const Particles& p = w.particles;
  const std::vector<std::uint64_t> listed = listed_pairs(w);
  const std::vector<std::uint64_t> brute = brute_pairs(w, [&](std::size_t, std::size_t) { return w.skin; }).within;
  EXPECT_EQ(std::adjacent_find(listed.begin(), listed.end()), listed.end()) << where << ": a pair is listed twice";
  std::vector<std::uint64_t> missing, extra;
  std::set_difference(brute.begin(), brute.end(), listed.begin(), listed.end(), std::back_inserter(missing));
  std::set_difference(listed.begin(), listed.end(), brute.begin(), brute.end(), std::back_inserter(extra));
  EXPECT_TRUE(missing.empty() && extra.empty())
      << where << ": " << listed.size() << " listed vs " << brute.size() << " brute force; " << missing.size()
      << " missing (first " << describe(missing) << "), " << extra.size() << " extra (first " << describe(extra)
      << ")";
  for (std::uint32_t i = 0; i < p.n_real; ++i)
    for (std::uint32_t k = w.list.row_start[i]; k < w.list.row_start[i + 1]; ++k)
      ASSERT_NE(owner(p, w.list.neighbor[k]), i) << where << ": grain paired with its own image";
  // Every ghost is its owner shifted by exactly one period.
  const Vec3 period{w.domain.lx, 0, 0};
  for (std::size_t g = p.n_real; g < p.size(); ++g) {
    const std::uint32_t o = p.ghost_owner[g - p.n_real];
    ASSERT_EQ(p.pos[g], p.pos[o] - period) << where;
    ASSERT_EQ(p.id[g], p.id[o]) << where;
  }
  // The grid stays small even with grains thrown far up (cell_grid.hpp: the open top must
  // not make memory grow with height).
  EXPECT_LE(w.grid.num_cells(), 2 * p.size() + 64) << where;
}

// `keys` (sorted pair keys of a list) holds every pair that can have closed in to contact
// since the grains were at `ref`, i.e. |x_i - x_j| < r_i + r_j + reach - |D_i| - |D_j| with
// D the motion since, and so every overlapping pair. `what` names the list in messages.
void expect_no_pair_missing(const World& w, const std::vector<std::uint64_t>& keys, const std::vector<Vec3>& ref,
                            double reach, const char* what, const char* where) {
  const Particles& p = w.particles;
  std::vector<double> moved(p.n_real);
  for (std::size_t i = 0; i < p.n_real; ++i) {
    moved[i] = norm(p.pos[i] - ref[i]);
    ASSERT_LE(moved[i], 0.5 * reach + 1e-12) << where << ": the " << what << " should have been made again";
  }
  const BrutePairs must = brute_pairs(w, [&](std::size_t i, std::size_t j) { return reach - moved[i] - moved[j]; });
  std::vector<std::uint64_t> missing;
  std::set_difference(must.within.begin(), must.within.end(), keys.begin(), keys.end(), std::back_inserter(missing));
  EXPECT_TRUE(missing.empty()) << where << ": " << missing.size() << " pairs within reach are not in the " << what
                               << ", first " << describe(missing);
  EXPECT_TRUE(std::includes(keys.begin(), keys.end(), must.overlapping.begin(), must.overlapping.end()))
      << where << ": an overlapping pair is missing from the " << what;
}

// Checks the list between builds: no pair that can have closed in to contact is missing.
void expect_no_missed_pair(const World& w, const char* where) {
  const Particles& p = w.particles;
  expect_no_pair_missing(w, listed_pairs(w), w.ref_pos, w.skin, "list", where);
  const Vec3 period{w.domain.lx, 0, 0};
  for (std::size_t g = p.n_real; g < p.size(); ++g)
    ASSERT_EQ(p.pos[g], p.pos[p.ghost_owner[g - p.n_real]] - period) << where;
}

// Checks the near list after a detect stage (see the top of the file).
void expect_near_complete(const World& w, const char* where) {
  const Particles& p = w.particles;
  const NearList& near = w.near;
  ASSERT_EQ(near.row_start.size(), w.list.row_start.size()) << where;
  ASSERT_EQ(near.list_build, w.list.builds) << where << ": chosen from an older list";
  std::vector<char> is_near(w.list.num_entries(), 0);
  std::vector<std::uint64_t> keys;
  for (std::uint32_t i = 0; i < p.n_real; ++i)
    for (std::uint32_t q = near.row_start[i]; q < near.row_start[i + 1]; ++q) {
      const std::uint32_t e = near.entry[q];
      ASSERT_GE(e, w.list.row_start[i]) << where << ": near entry outside its row";
      ASSERT_LT(e, w.list.row_start[i + 1]) << where << ": near entry outside its row";
      if (q > near.row_start[i]) {
        ASSERT_LT(near.entry[q - 1], e) << where << ": not in list order";
      }
      ASSERT_EQ(near.neighbor[q], w.list.neighbor[e]) << where;
      ASSERT_EQ(near.first[q], i) << where;
      if (near.touched[q] == 0) {
        ASSERT_EQ(w.list.shear[e], Vec3{}) << where << ": near entry " << q << " has a spring but no flag";
      }
      is_near[e] = 1;
      keys.push_back(pair_key(p.id[i], p.id[owner(p, near.neighbor[q])]));
    }
  std::sort(keys.begin(), keys.end());
  for (std::size_t e = 0; e < is_near.size(); ++e) {
    if (!is_near[e]) {
      ASSERT_EQ(w.list.shear[e], Vec3{}) << where << ": entry " << e << " left out with a spring";
    }
  }
  // A fast flow widens the near skin (neighbor_update.cpp), never below the configured one.
  EXPECT_GE(near.skin, w.near_skin) << where;
  if (near_keeps_all(near.skin, w.skin)) {
    EXPECT_EQ(near.num_entries(), w.list.num_entries()) << where;
    return;
  }
  expect_no_pair_missing(w, keys, near.ref_pos, near.skin, "near list", where);
}

// A grain's state keyed by id, to see that a cell sort only renames array slots.
struct GrainState {
  Vec3 pos, vel, omega, force, torque;
  double radius = 0, mass = 0, inv_mass = 0;
  std::uint8_t glued = 0;
};

std::map<std::uint32_t, GrainState> by_id(const World& w) {
  const Particles& p = w.particles;
  std::map<std::uint32_t, GrainState> m;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    Vec3 x = p.pos[i];
    x.x = w.domain.wrap_x(x.x);  // a rebuild wraps x into [0, lx); nothing else moves
    m[p.id[i]] = {x, p.vel[i], p.omega[i], p.force[i], p.torque[i], p.radius[i], p.mass[i], p.inv_mass[i], p.glued[i]};
  }
  return m;
}

// forces = false when forces were recomputed in between (prepare).
void expect_same_grains(const std::map<std::uint32_t, GrainState>& before, const World& w, bool forces = true) {
  const auto after = by_id(w);
  ASSERT_EQ(after.size(), before.size()) << "the set of ids changed";
  ASSERT_EQ(w.particles.n_real, before.size());
  for (const auto& [id, s] : before) {
    const auto it = after.find(id);
    ASSERT_NE(it, after.end()) << "id " << id << " lost";
    const GrainState& t = it->second;
    EXPECT_EQ(t.pos, s.pos) << "id " << id;
    EXPECT_EQ(t.vel, s.vel) << "id " << id;
    EXPECT_EQ(t.omega, s.omega) << "id " << id;
    if (forces) {
      EXPECT_EQ(t.force, s.force) << "id " << id;
      EXPECT_EQ(t.torque, s.torque) << "id " << id;
    }
    EXPECT_EQ(t.radius, s.radius) << "id " << id;
    EXPECT_EQ(t.mass, s.mass) << "id " << id;
    EXPECT_EQ(t.inv_mass, s.inv_mass) << "id " << id;
    EXPECT_EQ(t.glued, s.glued) << "id " << id;
  }
}

bool is_identity_order(const Particles& p) {
  for (std::size_t i = 0; i < p.n_real; ++i)
    if (p.id[i] != i) return false;
  return true;
}

// Random grains in a 10 x 6 x 6 box, overlaps allowed (the list does not care), with
// grains piled up against both periodic faces (and a few just outside [0, lx), which the
// build must wrap), 10% glued, and three grains thrown up to z ~ 1e6: two within reach of
// each other, one alone.
World random_world(std::uint64_t seed) {
  World w = test::make_world(1.0e5, 0.5, 0.5);
  w.domain.lx = 10.0;
  w.sort_every = 1;
  Rng rng(seed);
  const double lx = w.domain.lx;
  auto glued = [&] { return rng.uniform() < 0.1; };
  auto random_vel = [&] { return Vec3{rng.normal(), rng.normal(), rng.normal()}; };
  for (int k = 0; k < 240; ++k) {
    const Vec3 c{rng.uniform(0.0, lx), rng.uniform(0.0, 6.0), rng.uniform(0.0, 6.0)};
    test::add_grain(w, rng.uniform(0.4, 0.6), c, random_vel(), {}, glued());
  }
  for (int k = 0; k < 30; ++k) {
    const Vec3 low{rng.uniform(0.0, 0.3), rng.uniform(0.0, 6.0), rng.uniform(0.0, 6.0)};
    const Vec3 high{rng.uniform(lx - 0.3, lx), rng.uniform(0.0, 6.0), rng.uniform(0.0, 6.0)};
    test::add_grain(w, rng.uniform(0.4, 0.6), low, random_vel(), {}, glued());
    test::add_grain(w, rng.uniform(0.4, 0.6), high, random_vel(), {}, glued());
  }
  test::add_grain(w, 0.5, {0.0, 3.0, 3.0});
  test::add_grain(w, 0.5, {-0.05, 1.0, 1.0});
  test::add_grain(w, 0.5, {lx + 0.05, 1.5, 1.5});
  test::add_grain(w, 0.5, {std::nextafter(lx, 0.0), 4.0, 4.0});
  test::add_grain(w, 0.5, {5.0, 3.0, 1.0e6});
  test::add_grain(w, 0.45, {5.3, 3.5, 1.0e6 + 0.5});
  test::add_grain(w, 0.55, {2.0, 1.0, 1.0e6 + 40.0});
  w.dt = 1e-4;
  return w;
}

// The SIMD levels this CPU runs, scalar first (the row finder's vector versions, row_finder.hpp).
std::vector<SimdLevel> levels_run() {
  std::vector<SimdLevel> out{SimdLevel::scalar};
  for (const SimdLevel l : kVectorLevels)
    if (cpu_runs(l)) out.push_back(l);
  return out;
}

TEST(VerletList, MatchesBruteForceOnRandomPeriodicConfigurations) {
  for (const std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    for (const SimdLevel level : levels_run()) {
      World w = random_world(seed);
      w.simd = level;
      const auto before = by_id(w);
      prepare(w);
      SCOPED_TRACE(::testing::Message() << "seed " << seed << ", " << simd_name(level));
      expect_list_exact(w, "after prepare");
      expect_same_grains(before, w, false);
      // The high pair is found although both sit in the clamped top cell.
      const std::vector<std::uint64_t> listed = listed_pairs(w);
      const auto n = static_cast<std::uint32_t>(w.particles.n_real);
      EXPECT_TRUE(std::binary_search(listed.begin(), listed.end(), pair_key(n - 3, n - 2)));
      EXPECT_FALSE(is_identity_order(w.particles)) << "sort_every = 1: the first build sorts by cell";
      EXPECT_GT(w.particles.size(), w.particles.n_real) << "grains near x = lx must have ghosts";
    }
  }
}

// Small grains beside a few large ones (the cell edge follows the largest): a cell holds
// tens of grains, so the vector row finders read runs of many 8- or 4-lane chunks, and a
// chunk's j > i boundary falls inside runs. The same list at every level, and the brute-force one.
TEST(VerletList, SameListAtEverySimdLevelWithFullCells) {
  World w = test::make_world(1.0e5, 0.5, 0.5);
  w.domain.lx = 8.0;
  w.sort_every = 0;  // cells unsorted: members of every index in every cell
  Rng rng(17);
  for (int k = 0; k < 1500; ++k) {
    const Vec3 c{rng.uniform(0.0, w.domain.lx), rng.uniform(0.0, 4.0), rng.uniform(0.0, 4.0)};
    test::add_grain(w, k % 300 == 0 ? 0.6 : rng.uniform(0.05, 0.12), c, {}, {}, rng.uniform() < 0.2);
  }
  w.dt = 1e-4;
  // On a CPU with AVX2 or AVX-512 the vector row finders are what this compares with the
  // scalar one.
  for (const SimdLevel l : kVectorLevels) {
    if (cpu_runs(l)) {
      ASSERT_TRUE(row_finder_vectorised(l)) << simd_name(l);
    }
  }
  ASSERT_FALSE(row_finder_vectorised(SimdLevel::scalar));
  VerletList first;
  for (const SimdLevel level : levels_run()) {
    SCOPED_TRACE(simd_name(level));
    World v = w;
    v.simd = level;
    prepare(v);
    expect_list_exact(v, "after prepare");
    std::uint32_t fullest = 0;
    for (std::size_t c = 0; c < v.grid.num_cells(); ++c) fullest = std::max(fullest, v.grid.start(c + 1) - v.grid.start(c));
    EXPECT_GT(fullest, 2 * 8u) << "a cell's run spans several chunks of 8 (and of 4) lanes";
    if (level == SimdLevel::scalar) {
      first = v.list;
      continue;
    }
    EXPECT_EQ(v.list.row_start, first.row_start);
    EXPECT_EQ(v.list.neighbor, first.neighbor);
  }
}

// The build, the collection and the restore of the springs split rows between threads,
// evenly or by a given split (neighbor/row_share.hpp): the same list, records and springs
// on 1, 2 and 3 threads, odd and lopsided splits included, at every SIMD level of the row
// finder against the scalar one on one thread, into storage that held a longer list with
// other springs (each thread zeroes its own rows').
TEST(VerletList, SameListAndSpringsOnAnyThreadCountAndSplit) {
  World w = random_world(3);
  prepare(w);
  const Particles& p = w.particles;
  Rng rng(5);
  for (Vec3& xi : w.list.shear) xi = rng.uniform(0, 1) < 0.5 ? Vec3{} : Vec3{rng.uniform(-1, 1), 0.25, -0.5};
  const std::vector<HistoryRecord> records = collect_history(w.list, p, HistoryOrder::list, 1);
  ASSERT_GT(records.size(), 16u) << "enough records to grow the lookup table";
  VerletList one;
  CellGrid grid;
  one.build(p, w.skin, grid, 1);
  restore_history(one, p, records, 1);
  const auto n = static_cast<std::uint32_t>(p.n_real);
  struct Case {
    int threads;
    std::vector<std::uint32_t> split;
  };
  const std::vector<Case> cases = {{2, {}}, {3, {}}, {2, {0, n / 7, n}}, {3, {0, n / 2, n / 2 + 3, n}},
                                   {2, {0, 0, n}}, {2, {0, n / 3, n + 1}} /* covers other rows: even shares */};
  for (const SimdLevel level : levels_run()) {
    for (const Case& c : cases) {
      SCOPED_TRACE(::testing::Message() << c.threads << " threads, split of " << c.split.size() << " bounds, "
                                        << simd_name(level));
      const std::vector<HistoryRecord> again = collect_history(w.list, p, HistoryOrder::list, c.threads, c.split);
      ASSERT_EQ(again.size(), records.size());
      for (std::size_t r = 0; r < records.size(); ++r) {
        EXPECT_EQ(again[r].key, records[r].key);
        EXPECT_EQ(again[r].xi, records[r].xi);
      }
      VerletList many;
      many.shear.assign(one.shear.size() + 100, Vec3{7.0, 7.0, 7.0});
      many.neighbor.assign(one.neighbor.size() + 100, 3u);
      many.build(p, w.skin, grid, c.threads, c.split, level);
      restore_history(many, p, records, c.threads, c.split);
      EXPECT_EQ(many.row_start, one.row_start);
      EXPECT_EQ(many.neighbor, one.neighbor);
      ASSERT_EQ(many.shear.size(), one.shear.size());
      for (std::size_t k = 0; k < one.shear.size(); ++k) EXPECT_EQ(many.shear[k], one.shear[k]) << "entry " << k;
    }
  }
  // The rebuilt list holds the pairs of w.list, so every record found its entry again.
  EXPECT_EQ(collect_history(one, p, HistoryOrder::by_key).size(), records.size());
}

// A rebuild without a sort restores each entry's spring from the records of its two grains'
// rows (restore_row_history): the same springs as the key table gives, on any split, also
// for pairs that moved to the other grain's row (a grain wrapped across the period, so the
// pair's ghost changed sides).
TEST(VerletList, RowHistoryRestoresWhatTheKeyTableRestores) {
  World w = random_world(6);
  prepare(w);
  Rng rng(11);
  for (Vec3& xi : w.list.shear) xi = rng.uniform(0, 1) < 0.7 ? Vec3{rng.uniform(-1, 1), 0.5, -0.25} : Vec3{};
  Particles p = w.particles;
  const auto n = static_cast<std::uint32_t>(p.n_real);
  const RowHistory rows = collect_row_history(w.list, p, 2, std::vector<std::uint32_t>{0, n / 4, n});
  const std::vector<HistoryRecord> flat = collect_history(w.list, p, HistoryOrder::list, 1);
  ASSERT_EQ(rows.records.size(), flat.size());
  for (std::size_t r = 0; r < flat.size(); ++r) {
    EXPECT_EQ(rows.records[r].key, flat[r].key);
    EXPECT_EQ(rows.records[r].xi, flat[r].xi);
  }
  ASSERT_EQ(rows.row_start.size(), n + 1u);
  EXPECT_EQ(rows.row_start.back(), flat.size());
  // every grain moved along x by up to 0.3, across the period near its ends, indices kept
  p.clear_ghosts();
  for (std::uint32_t i = 0; i < n; ++i) p.pos[i].x = w.domain.wrap_x(p.pos[i].x + rng.uniform(-0.3, 0.3));
  const std::vector<Vec3> ref(p.pos.begin(), p.pos.begin() + n);
  create_ghosts(p, ref, w.domain, neighbor_cutoff(p, w.skin));
  CellGrid grid;
  VerletList by_table;
  by_table.build(p, w.skin, grid, 1);
  restore_history(by_table, p, flat, 1);
  std::size_t restored = 0, from_partner_row = 0;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t k = by_table.row_start[i]; k < by_table.row_start[i + 1]; ++k) {
      if (by_table.shear[k] == Vec3{}) continue;
      ++restored;
      const std::uint64_t key = pair_key(p.id[i], p.id[by_table.neighbor[k]]);
      bool in_own_row = false;
      for (std::uint32_t r = rows.row_start[i]; r < rows.row_start[i + 1]; ++r)
        in_own_row |= rows.records[r].key == key;
      from_partner_row += in_own_row ? 0 : 1;
    }
  ASSERT_GT(restored, 50u);
  ASSERT_GT(from_partner_row, 0u) << "no pair changed rows: the test would not see the partner's row searched";
  for (const auto& [threads, split] : std::vector<std::pair<int, std::vector<std::uint32_t>>>{
           {1, {}}, {2, {}}, {2, {0, n / 3, n}}, {3, {0, 1, n - 1, n}}}) {
    SCOPED_TRACE(::testing::Message() << threads << " threads, split of " << split.size() << " bounds");
    VerletList by_rows;
    by_rows.build(p, w.skin, grid, 1);
    restore_row_history(by_rows, p, rows, threads, split);
    ASSERT_EQ(by_rows.shear.size(), by_table.shear.size());
    for (std::size_t k = 0; k < by_table.shear.size(); ++k)
      EXPECT_EQ(by_rows.shear[k], by_table.shear[k]) << "entry " << k;
  }
  // A history of another number of rows (grains added since) goes through the key table;
  // one of an empty list (the first build) restores nothing.
  RowHistory other = rows;
  other.row_start.push_back(other.row_start.back());
  VerletList by_fallback;
  by_fallback.build(p, w.skin, grid, 1);
  restore_row_history(by_fallback, p, other, 2);
  for (std::size_t k = 0; k < by_table.shear.size(); ++k) EXPECT_EQ(by_fallback.shear[k], by_table.shear[k]);
  const RowHistory none = collect_row_history(VerletList{}, p, 2);
  EXPECT_EQ(none.row_start.size(), 1u);
  VerletList fresh;
  fresh.build(p, w.skin, grid, 1);
  restore_row_history(fresh, p, none, 2);
  for (const Vec3& xi : fresh.shear) EXPECT_EQ(xi, Vec3{});
}

// The near list's choice, its springs written back and its damping gathered split rows
// between threads the same way: the same near list, springs and coefficients as one thread.
TEST(NearList, SameChoiceOnAnyThreadCountAndSplit) {
  World w = random_world(4);
  prepare(w);
  Rng rng(9);
  Particles p = w.particles;  // moved a little since the list's build: a drift to find
  for (std::size_t i = 0; i < p.n_real; ++i) p.pos[i] += Vec3{rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), 0.0};
  for (Vec3& xi : w.list.shear) xi = rng.uniform(0, 1) < 0.5 ? Vec3{} : Vec3{rng.uniform(-1, 1), 0.5, 0.25};
  std::vector<double> gamma(w.list.num_entries());
  for (double& g : gamma) g = rng.uniform(0, 1);
  const auto choose = [&](int threads, const std::vector<std::uint32_t>& split) {
    VerletList list = w.list;
    NearList near;  // first chosen wider, so the second choice reuses longer storage
    choose_near(near, list, p, w.ref_pos, 0.15, w.skin, 0.15, threads, split);
    choose_near(near, list, p, w.ref_pos, 0.05, w.skin, 0.05, threads, split);
    gather_damping(near, gamma, threads, split);
    for (std::size_t q = 0; q < near.num_entries(); ++q) near.shear[q] = near.shear[q] + Vec3{1.0, 0.0, 0.0};
    near.springs_ahead = true;
    store_springs(near, list, threads, split);
    return std::make_pair(near, list.shear);
  };
  const auto [near1, shear1] = choose(1, {});
  ASSERT_GT(near1.num_entries(), 16u);
  ASSERT_LT(near1.num_entries(), w.list.num_entries()) << "a near skin that leaves entries out";
  const auto n = static_cast<std::uint32_t>(p.n_real);
  for (const auto& [threads, split] : std::vector<std::pair<int, std::vector<std::uint32_t>>>{
           {2, {}}, {3, {}}, {2, {0, n / 5, n}}, {3, {0, 1, n - 1, n}}}) {
    SCOPED_TRACE(::testing::Message() << threads << " threads, split of " << split.size() << " bounds");
    const auto [near, shear] = choose(threads, split);
    EXPECT_EQ(near.row_start, near1.row_start);
    EXPECT_EQ(near.first, near1.first);
    EXPECT_EQ(near.neighbor, near1.neighbor);
    EXPECT_EQ(near.entry, near1.entry);
    EXPECT_EQ(near.touched, near1.touched);
    EXPECT_EQ(near.gamma_n, near1.gamma_n);
    EXPECT_EQ(near.drift, near1.drift);
    EXPECT_GT(near.drift, 0.0);
    ASSERT_EQ(near.ref_pos.size(), near1.ref_pos.size());
    for (std::size_t i = 0; i < near.ref_pos.size(); ++i) EXPECT_EQ(near.ref_pos[i], near1.ref_pos[i]);
    ASSERT_EQ(shear.size(), shear1.size());
    for (std::size_t k = 0; k < shear.size(); ++k) EXPECT_EQ(shear[k], shear1[k]) << "entry " << k;
  }
}

// Random walks by hand (glued grains stay), with update_neighbors after every move, as the
// detect stage does: exact set after each rebuild (each one sorts, sort_every = 1), no
// missed pair in between.
TEST(VerletList, StaysCompleteUnderRandomDisplacementsAndCellSorts) {
  World w = random_world(11);
  prepare(w);
  expect_list_exact(w, "after prepare");
  Rng rng(99);
  const std::uint64_t rebuilds0 = w.rebuilds;
  for (int it = 0; it < 200; ++it) {
    Particles& p = w.particles;
    const std::uint64_t rebuilds = w.rebuilds;
    for (std::size_t i = 0; i < p.n_real; ++i) {
      if (p.glued[i]) continue;
      p.pos[i] += 0.03 * Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    }
    const auto moved = by_id(w);
    update_neighbors(w);
    if (w.rebuilds != rebuilds) {
      expect_list_exact(w, "after a rebuild");
      expect_same_grains(moved, w);
    } else {
      expect_no_missed_pair(w, "between rebuilds");
    }
    expect_near_complete(w, "random walk");
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "stopping at iteration " << it;
      return;
    }
  }
  std::cout << "random walk: " << w.rebuilds - rebuilds0 << " rebuilds in 200 moves, " << w.list.num_entries()
            << " entries, " << w.particles.size() - w.particles.n_real << " ghosts, " << w.grid.num_cells()
            << " cells\n";
  EXPECT_GT(w.rebuilds - rebuilds0, 10u);
}

// A dense-ish granular system stepped by the solver (phi ~ 0.33, gravity, walls, friction,
// a glued floor layer, one grain high up): no contact is ever missed, each rebuild gives the
// exact set, and an extra sorting rebuild between steps keeps every grain's state,
// including forces, wall history and pair history, attached to the same id.
TEST(VerletList, NeverMissesAContactInADenseSimulation) {
  World w = test::make_world(1.0e4, 0.5, 0.5);
  const double a = 1.1;  // lattice spacing: neighbours start at most ~0.04 apart or overlapping
  w.domain.lx = 8 * a;
  w.sort_every = 1;
  Rng rng(7);
  for (int iz = 0; iz < 6; ++iz)
    for (int iy = 0; iy < 5; ++iy)
      for (int ix = 0; ix < 8; ++ix) {
        const Vec3 c{(ix + 0.5) * a + rng.uniform(-0.01, 0.01), (iy + 0.5) * a + rng.uniform(-0.01, 0.01),
                     (iz + 0.5) * a + rng.uniform(-0.01, 0.01)};
        const bool floor = iz == 0 && (ix + iy) % 2 == 0;
        const Vec3 v = floor ? Vec3{} : 0.7 * Vec3{rng.normal(), rng.normal(), rng.normal()};
        test::add_grain(w, rng.uniform(0.4, 0.55), c, v, {}, floor);
      }
  test::add_grain(w, 0.5, {3.0, 3.0, 1.0e6}, {0.3, 0.0, 5.0});
  test::add_wall(w, "sidewall_low", {0, 1, 0}, 0.0, 0.5);
  test::add_wall(w, "sidewall_high", {0, -1, 0}, -5 * a, 0.5);
  test::add_wall(w, "base", {0, 0, 1}, 0.0, 0.5);
  w.dt = shortest_collision_time(w) / 50.0;
  prepare(w);
  expect_list_exact(w, "after prepare");

  int rebuild_steps = 0;
  int sorts_checked = 0;
  std::size_t max_contacts = 0;
  double widest_near = 0;
  for (int s = 1; s <= 3000; ++s) {
    const std::uint64_t rebuilds = w.rebuilds;
    step(w, SafetyLimits{});
    max_contacts = std::max(max_contacts, w.stats.contacts);
    if (w.rebuilds != rebuilds) {
      ++rebuild_steps;
      expect_list_exact(w, "after a rebuild in step");
    } else {
      expect_no_missed_pair(w, "step");
    }
    expect_near_complete(w, "step");
    widest_near = std::max(widest_near, w.near.skin);
    if (s % 500 == 0) {
      // A forced sorting rebuild between two steps must not change the physics state.
      const auto before = by_id(w);
      const std::vector<HistoryRecord> pair_history = collect_history(w.list, w.particles);
      const std::size_t nw = w.walls.size();
      std::map<std::uint32_t, std::vector<Vec3>> wall_history;
      for (std::size_t i = 0; i < w.particles.n_real; ++i)
        wall_history[w.particles.id[i]].assign(w.wall_shear.begin() + static_cast<std::ptrdiff_t>(i * nw),
                                               w.wall_shear.begin() + static_cast<std::ptrdiff_t>((i + 1) * nw));
      rebuild_neighbors(w);
      ++sorts_checked;
      expect_list_exact(w, "after a forced rebuild");
      expect_same_grains(before, w);
      const std::vector<HistoryRecord> after = collect_history(w.list, w.particles);
      ASSERT_EQ(after.size(), pair_history.size());
      for (std::size_t k = 0; k < after.size(); ++k) {
        EXPECT_EQ(after[k].key, pair_history[k].key);
        EXPECT_EQ(after[k].xi, pair_history[k].xi);
      }
      for (std::size_t i = 0; i < w.particles.n_real; ++i)
        for (std::size_t q = 0; q < nw; ++q)
          EXPECT_EQ(w.wall_shear[i * nw + q], wall_history[w.particles.id[i]][q]) << "wall history of id "
                                                                                  << w.particles.id[i];
      EXPECT_FALSE(pair_history.empty()) << "the check needs contacts with history";
    }
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "stopping at step " << s;
      return;
    }
  }
  std::cout << "dense run: " << w.near.choices << " near choices, " << rebuild_steps << " rebuilding steps, " << sorts_checked
            << " forced sorts checked, up to " << max_contacts << " contacts, " << w.grid.num_cells() << " cells for "
            << w.particles.size() << " grains and ghosts, near skin up to " << widest_near << "\n";
  EXPECT_GT(rebuild_steps, 5);
  // The fastest grains widen the near skin at times (near_lifetime 8, the default), so the
  // check above covers widened lists.
  EXPECT_GT(widest_near, w.near_skin);
  EXPECT_GT(w.near.choices, 2u * static_cast<std::uint64_t>(rebuild_steps + sorts_checked)) << "choices between rebuilds";
}

}  // namespace
}  // namespace granflow
