#include "granflow/io/checkpoint.hpp"

#include "granflow/core/checksum.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <unistd.h>

#include "granflow/core/error.hpp"
#include "granflow/core/rng.hpp"
#include "../support/small_shear_cell.hpp"
#include "granflow/scene/shear_cell.hpp"
#include "granflow/solver/soft_sphere/step.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"
#include "../support/random_index.hpp"
#include "../support/read_text.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

// Steps of the warm-up and of each half of the restart comparison. With speeds ~2 sqrt(g<d>)
// and dt ~ 1e-4 sqrt(<d>/g), a grain moves skin/2 = 0.1 <d> in a few hundred steps, so
// the restart spans several list rebuilds and (sort_every = 2) cell sorts.
constexpr int kWarmup = 300;
constexpr int kHalf = 600;

// ~200 grains on a jittered lattice in 0 <= x < 8, |y| < 3, 0 < z < 6, no initial overlap
// (spacing 1.05 <d> > largest diameter 0.96 <d> + jitter 0.08 <d>), random velocities,
// a few glued grains, a base and two sidewalls, gravity tilted 25 degrees downstream.
World make_world() {
  World w;
  w.domain.lx = 8.0;
  const double theta = 25.0 * std::numbers::pi / 180.0;
  w.gravity = {std::sin(theta), 0.0, -std::cos(theta)};
  w.contact = ContactModel::make(1e5, 0.7, 2.0 / 7.0, 0.5);
  w.skin = 0.2;
  w.sort_every = 2;
  w.walls = {PlaneWall{"base", {0.0, 0.0, 1.0}, 0.0, 0.6, {}},
             PlaneWall{"sidewall_low", {0.0, 1.0, 0.0}, -3.5, 0.4, {}},
             PlaneWall{"sidewall_high", {0.0, -1.0, 0.0}, -3.5, 0.4, {}}};
  Rng rng(20240601);
  std::uint32_t k = 0;
  for (int iz = 0; iz < 6; ++iz)
    for (int iy = 0; iy < 5; ++iy)
      for (int ix = 0; ix < 7 && k < 200; ++ix, ++k) {
        const Vec3 p{0.5 + 1.05 * ix + rng.uniform(-0.04, 0.04), -2.1 + 1.05 * iy + rng.uniform(-0.04, 0.04),
                     0.55 + 1.05 * iz + rng.uniform(-0.04, 0.04)};
        const bool glued = k % 17 == 5;
        // Ids are not indices: the checkpoint must carry them, not rebuild them.
        w.particles.add(1000 + 3 * k, p, rng.uniform(0.4, 0.48), reduced_density(), glued);
        if (glued) continue;
        w.particles.vel.back() = {2.0 * rng.normal(), 2.0 * rng.normal(), 2.0 * rng.normal()};
        w.particles.omega.back() = {rng.normal(), rng.normal(), rng.normal()};
      }
  w.dt = shortest_collision_time(w) / 50.0;
  return w;
}

void run(World& w, int steps) {
  for (int s = 0; s < steps; ++s) step(w, SafetyLimits{});
}

World warmed_world() {
  World w = make_world();
  prepare(w);
  run(w, kWarmup);
  return w;
}

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(&a, &b, sizeof(Vec3)) == 0; }
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

std::string show(const Vec3& v) {
  return fmt::format("({:.17g}, {:.17g}, {:.17g})", v.x, v.y, v.z);
}

// The first difference between the grain states of a and b, matched by id ("" if none).
std::string grain_difference(const World& a, const World& b) {
  const Particles& pa = a.particles;
  const Particles& pb = b.particles;
  if (pa.n_real != pb.n_real) return "n_real differs";
  std::map<std::uint32_t, std::size_t> index_b;
  for (std::size_t i = 0; i < pb.n_real; ++i) index_b[pb.id[i]] = i;
  for (std::size_t i = 0; i < pa.n_real; ++i) {
    const auto it = index_b.find(pa.id[i]);
    if (it == index_b.end()) return "grain id " + std::to_string(pa.id[i]) + " missing";
    const std::size_t j = it->second;
    const std::string g = "grain id " + std::to_string(pa.id[i]) + ": ";
    if (!same_bits(pa.pos[i], pb.pos[j])) return g + "pos " + show(pa.pos[i]) + " vs " + show(pb.pos[j]);
    if (!same_bits(pa.vel[i], pb.vel[j])) return g + "vel " + show(pa.vel[i]) + " vs " + show(pb.vel[j]);
    if (!same_bits(pa.omega[i], pb.omega[j])) return g + "omega " + show(pa.omega[i]) + " vs " + show(pb.omega[j]);
    if (!same_bits(pa.force[i], pb.force[j])) return g + "force differs";
    if (!same_bits(pa.torque[i], pb.torque[j])) return g + "torque differs";
  }
  return "";
}

// The first difference in the order-dependent state (grain order, ref_pos, wall history).
std::string layout_difference(const World& a, const World& b) {
  if (a.particles.id != b.particles.id) return "grain order (ids by index) differs";
  for (std::size_t i = 0; i < a.ref_pos.size() && i < b.ref_pos.size(); ++i)
    if (!same_bits(a.ref_pos[i], b.ref_pos[i])) return "ref_pos[" + std::to_string(i) + "] differs";
  if (a.ref_pos.size() != b.ref_pos.size()) return "ref_pos size differs";
  if (a.wall_shear.size() != b.wall_shear.size()) return "wall_shear size differs";
  for (std::size_t i = 0; i < a.wall_shear.size(); ++i)
    if (!same_bits(a.wall_shear[i], b.wall_shear[i])) return "wall_shear[" + std::to_string(i) + "] differs";
  return "";
}

std::string history_difference(const World& a, const World& b) {
  const auto ha = collect_history(a.list, a.particles);
  const auto hb = collect_history(b.list, b.particles);
  if (ha.size() != hb.size())
    return "history sizes " + std::to_string(ha.size()) + " vs " + std::to_string(hb.size());
  for (std::size_t k = 0; k < ha.size(); ++k)
    if (ha[k].key != hb[k].key || !same_bits(ha[k].xi, hb[k].xi)) return "history record " + std::to_string(k);
  return "";
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}


void store_le64(std::string& bytes, std::size_t at, std::uint64_t v) {
  for (std::size_t k = 0; k < 8; ++k) bytes[at + k] = static_cast<char>((v >> (8 * k)) & 0xffU);
}

void reseal(std::string& bytes) { store_le64(bytes, bytes.size() - 8, fnv1a64({bytes.data(), bytes.size() - 8})); }

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("granflow_ckpt_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Expects read_checkpoint(path) to throw an InputError naming the file and saying `why`.
  static void expect_rejected(const fs::path& path, const std::string& why) {
    try {
      read_checkpoint(path);
      ADD_FAILURE() << path << " was accepted; expected: " << why;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), path.string());
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << "message: " << e.what();
    }
  }

  fs::path dir_;
};

TEST_F(CheckpointTest, RestartIsBitIdentical) {
  World a = warmed_world();
  World b = a;
  const std::uint64_t rebuilds_at_start = a.rebuilds;
  run(a, 2 * kHalf);
  run(b, kHalf);
  ASSERT_GT(b.rebuilds, rebuilds_at_start) << "no list rebuild before the checkpoint";
  ASSERT_GT(a.rebuilds, b.rebuilds) << "no list rebuild after the checkpoint";
  ASSERT_FALSE(collect_history(b.list, b.particles).empty()) << "no contact history to carry over";

  const fs::path file = dir_ / "restart.gfckpt";
  write_checkpoint(file, b, "run bookkeeping");
  LoadedCheckpoint c = read_checkpoint(file);

  // Right after loading: the same list, ghosts and history as the run that wrote the file.
  EXPECT_EQ(c.world.list.row_start, b.list.row_start);
  EXPECT_EQ(c.world.list.neighbor, b.list.neighbor);
  EXPECT_EQ(c.world.particles.ghost_owner, b.particles.ghost_owner);
  EXPECT_EQ(c.world.particles.size(), b.particles.size());
  for (std::size_t g = b.particles.n_real; g < b.particles.size() && g < c.world.particles.size(); ++g)
    EXPECT_TRUE(same_bits(c.world.particles.pos[g], b.particles.pos[g])) << "ghost " << g;
  EXPECT_EQ(history_difference(b, c.world), "");
  EXPECT_EQ(grain_difference(b, c.world), "");
  EXPECT_EQ(layout_difference(b, c.world), "");
  EXPECT_EQ(c.world.rebuilds, b.rebuilds);

  run(c.world, kHalf);
  EXPECT_EQ(c.world.step, a.step);
  EXPECT_TRUE(same_bits(c.world.time, a.time));
  EXPECT_EQ(c.world.rebuilds, a.rebuilds);
  EXPECT_EQ(grain_difference(a, c.world), "");
  EXPECT_EQ(layout_difference(a, c.world), "");
  EXPECT_EQ(history_difference(a, c.world), "");
  EXPECT_EQ(c.world.stats.contacts, a.stats.contacts);
  EXPECT_TRUE(same_bits(c.world.stats.max_overlap, a.stats.max_overlap));
}

// A small shear cell (bottom moving at V, loaded top body) warmed up for a while.
World warmed_shear_cell() {
  SimulationSpec s = test::small_shear_cell();
  s.neighbor.sort_every = 2;
  s.shear_cell.n_grains = 60;
  s.shear_cell.top_gap = 0.0;
  s.shear_cell.walls.pour_time = 2.0;
  World w = build_shear_cell(s);
  prepare(w);
  run(w, 6000);
  return w;
}

bool same_body(const LoadedBody& a, const LoadedBody& b) {
  return a.name == b.name && same_bits(a.axis, b.axis) && same_bits(a.mass, b.mass) &&
         same_bits(a.applied_force, b.applied_force) && same_bits(a.velocity, b.velocity) &&
         same_bits(a.displacement, b.displacement) && same_bits(a.contact_force, b.contact_force);
}

// World-level run(2T) against run(T) + checkpoint + run(T) for the shear cell: the top
// body's state, its wall and the drifting, wrapping bottom come back bit for bit.
TEST_F(CheckpointTest, ShearCellRestartIsBitIdentical) {
  World a = warmed_shear_cell();
  ASSERT_EQ(a.bodies.size(), 1u);
  World b = a;
  const std::uint64_t rebuilds_at_start = a.rebuilds;
  run(a, 2 * kHalf);
  bool top_touched = false;  // the body's motion before the checkpoint involves contacts
  for (int s = 0; s < kHalf; ++s) {
    step(b, SafetyLimits{});
    top_touched = top_touched || b.bodies[0].contact_force != 0.0;
  }
  ASSERT_GT(b.rebuilds, rebuilds_at_start);
  ASSERT_GT(a.rebuilds, b.rebuilds);
  ASSERT_TRUE(top_touched) << "the top rests on the grains around the checkpoint";

  const fs::path file = dir_ / "shear.gfckpt";
  write_checkpoint(file, b, "");
  LoadedCheckpoint c = read_checkpoint(file);
  ASSERT_EQ(c.world.bodies.size(), 1u);
  EXPECT_TRUE(same_body(c.world.bodies[0], b.bodies[0]));
  EXPECT_EQ(c.world.particles.glued, b.particles.glued);

  run(c.world, kHalf);
  EXPECT_EQ(c.world.step, a.step);
  EXPECT_EQ(grain_difference(a, c.world), "");
  EXPECT_EQ(layout_difference(a, c.world), "");
  EXPECT_EQ(history_difference(a, c.world), "");
  EXPECT_TRUE(same_body(c.world.bodies[0], a.bodies[0]))
      << "velocity " << c.world.bodies[0].velocity << " vs " << a.bodies[0].velocity;
  ASSERT_EQ(c.world.walls.size(), a.walls.size());
  for (std::size_t q = 0; q < a.walls.size(); ++q) {
    EXPECT_TRUE(same_bits(c.world.walls[q].offset, a.walls[q].offset)) << a.walls[q].name;
    EXPECT_TRUE(same_bits(c.world.walls[q].velocity, a.walls[q].velocity)) << a.walls[q].name;
  }
}

TEST_F(CheckpointTest, GluedFlagsMustNameAnExistingBody) {
  const fs::path file = dir_ / "flags.gfckpt";
  World w = warmed_world();
  std::size_t member = 0;
  while (w.particles.glued[member] != kGluedGrain) ++member;
  w.particles.glued[member] = body_flag(0);
  write_checkpoint(file, w, "");
  expect_rejected(file, "glued flag 2, but the checkpoint has 0 bodies");

  LoadedBody body;
  body.mass = 3.0;
  body.applied_force = -3.0;
  body.velocity = -0.125;
  body.displacement = -1.5;
  body.contact_force = 2.75;
  w.bodies.push_back(body);
  write_checkpoint(file, w, "");
  const World r = read_checkpoint(file).world;
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_TRUE(same_body(r.bodies[0], body));
  EXPECT_EQ(r.particles.glued, w.particles.glued);

  w.bodies[0].mass = 0.0;
  write_checkpoint(file, w, "");
  expect_rejected(file, "body 'top' has mass 0");
}

TEST_F(CheckpointTest, SettingsAndWallsRoundTrip) {
  World w = warmed_world();
  w.walls[0].velocity = {0.25, 0.0, 0.0};
  const fs::path file = dir_ / "settings.gfckpt";
  write_checkpoint(file, w, "");
  const World r = read_checkpoint(file).world;
  EXPECT_TRUE(same_bits(r.domain.lx, w.domain.lx));
  EXPECT_TRUE(same_bits(r.gravity, w.gravity));
  EXPECT_TRUE(same_bits(r.contact.normal.kn, w.contact.normal.kn));
  EXPECT_TRUE(same_bits(r.contact.normal.damping_factor, w.contact.normal.damping_factor));
  EXPECT_TRUE(same_bits(r.contact.tangential.kt, w.contact.tangential.kt));
  EXPECT_TRUE(same_bits(r.contact.mu_pp, w.contact.mu_pp));
  EXPECT_TRUE(same_bits(r.contact.en, w.contact.en));
  EXPECT_TRUE(same_bits(r.skin, w.skin));
  EXPECT_EQ(r.sort_every, w.sort_every);
  EXPECT_TRUE(same_bits(r.dt, w.dt));
  ASSERT_EQ(r.walls.size(), w.walls.size());
  for (std::size_t q = 0; q < w.walls.size(); ++q) {
    EXPECT_EQ(r.walls[q].name, w.walls[q].name);
    EXPECT_TRUE(same_bits(r.walls[q].normal, w.walls[q].normal));
    EXPECT_TRUE(same_bits(r.walls[q].offset, w.walls[q].offset));
    EXPECT_TRUE(same_bits(r.walls[q].mu, w.walls[q].mu));
    EXPECT_TRUE(same_bits(r.walls[q].velocity, w.walls[q].velocity));
    EXPECT_TRUE(same_bits(r.wall_force[q], w.wall_force[q]));
  }
  EXPECT_EQ(r.particles.mass, w.particles.mass);
  EXPECT_EQ(r.particles.inv_mass, w.particles.inv_mass);
  EXPECT_EQ(r.particles.inv_inertia, w.particles.inv_inertia);
  EXPECT_EQ(r.particles.radius, w.particles.radius);
  EXPECT_EQ(r.particles.glued, w.particles.glued);
}

TEST_F(CheckpointTest, TruncatedOrFlippedFilesAreRejected) {
  const World w = warmed_world();
  const fs::path good = dir_ / "good.gfckpt";
  write_checkpoint(good, w, "blob");
  const std::string bytes = test::read_text(good);
  ASSERT_GT(bytes.size(), 1000u);

  const fs::path bad = dir_ / "bad.gfckpt";
  for (const std::size_t len : {std::size_t{0}, std::size_t{5}, std::size_t{12}, bytes.size() / 2,
                                bytes.size() - 8, bytes.size() - 1}) {
    SCOPED_TRACE("truncated to " + std::to_string(len) + " bytes");
    write_bytes(bad, bytes.substr(0, len));
    expect_rejected(bad, "truncated");
  }

  std::string flipped = bytes;
  flipped[flipped.size() / 2] = static_cast<char>(flipped[flipped.size() / 2] ^ 0x10);
  write_bytes(bad, flipped);
  expect_rejected(bad, "checksum mismatch: file is corrupted");

  write_bytes(bad, bytes + "extra");
  expect_rejected(bad, "unexpected bytes");

  std::string future = bytes;
  future[6] = 99;  // the u32 version follows the 6-byte magic
  write_bytes(bad, future);
  expect_rejected(bad, "unsupported checkpoint format version 99");
}

TEST_F(CheckpointTest, NonCheckpointFilesAreRejected) {
  const fs::path text = dir_ / "notes.txt";
  write_bytes(text, "this is a text file, long enough to hold a header and a checksum\n");
  expect_rejected(text, "not a granflow checkpoint");
  expect_rejected(dir_ / "missing.gfckpt", "cannot open");
  expect_rejected(dir_, "is a directory");
}

TEST_F(CheckpointTest, CorruptCountsWithValidChecksumAreRejectedWithoutHugeAllocation) {
  const World w = warmed_world();
  const fs::path file = dir_ / "forged.gfckpt";
  const std::string blob = "abc";
  write_checkpoint(file, w, blob);
  std::string bytes = test::read_text(file);
  // The blob is the last field: its u64 length sits before its bytes and the checksum.
  store_le64(bytes, bytes.size() - 8 - blob.size() - 8, std::uint64_t{1} << 62);
  reseal(bytes);
  write_bytes(file, bytes);
  expect_rejected(file, "truncated: expected 4611686018427387904 bytes for run blob");
}

// Random corruptions behind a valid checksum (resealed, so the parser itself meets them):
// bytes set to any value, a word set to a huge or small count, the payload cut short. Each
// file is read or refused with an InputError naming it; nothing else escapes (no bad_alloc
// from a forged count, and under the sanitizer build no read past the buffer).
TEST_F(CheckpointTest, ResealedRandomCorruptionsAreReadOrRefusedByName) {
  const World w = warmed_world();
  const fs::path good = dir_ / "good.gfckpt";
  write_checkpoint(good, w, "blob");
  const std::string bytes = test::read_text(good);
  const std::size_t payload = bytes.size() - 8;  // the checksum is the last 8 bytes
  const fs::path file = dir_ / "fuzzed.gfckpt";
  Rng rng(77);
  const auto below = [&rng](std::size_t n) { return test::random_index(rng, n); };
  int read = 0, refused = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::string b = bytes;
    const double op = rng.uniform();
    if (op < 0.4) {
      for (std::size_t k = 1 + below(4); k > 0; --k) b[below(payload)] = static_cast<char>(below(256));
    } else if (op < 0.8) {
      const std::uint64_t values[] = {0, 1, 2, 0xffffffffULL, std::uint64_t{1} << 40, ~std::uint64_t{0}, below(1000)};
      const std::size_t at = below(payload - 8);  // drawn one by one: argument order is unspecified
      const std::uint64_t value = values[below(std::size(values))];
      store_le64(b, at, value);
    } else {
      b = b.substr(0, below(payload)) + std::string(8, '\0');
    }
    reseal(b);
    write_bytes(file, b);
    SCOPED_TRACE(::testing::Message() << "trial " << trial << " (op " << op << ")");
    try {
      read_checkpoint(file);
      ++read;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), file.string()) << e.what();
      ++refused;
    }
  }
  EXPECT_GT(refused, 50) << "the corruptions reach the parser's checks";
  EXPECT_GT(read, 5) << "some corruptions only change a value";
}

TEST_F(CheckpointTest, InvalidGrainsAreRejected) {
  const fs::path file = dir_ / "grains.gfckpt";
  {
    World w = warmed_world();
    w.particles.id[7] = w.particles.id[3];
    write_checkpoint(file, w, "");
    expect_rejected(file, "duplicate grain id " + std::to_string(w.particles.id[3]));
  }
  {
    World w = warmed_world();
    w.particles.radius[4] = 0.0;
    write_checkpoint(file, w, "");
    expect_rejected(file, "has radius 0, expected positive and finite");
  }
  {
    World w = warmed_world();
    w.particles.mass[2] = std::nan("");
    write_checkpoint(file, w, "");
    expect_rejected(file, "has mass nan");
  }
}

// A checkpoint written from a world with one impossible value (a valid file otherwise,
// checksum included) is refused naming what is wrong, rather than run.
TEST_F(CheckpointTest, NonFiniteOrImpossibleStateIsRejected) {
  const fs::path file = dir_ / "state.gfckpt";
  const double nan = std::nan("");
  const auto rejected_after = [&](const auto& spoil, const std::string& why) {
    World w = warmed_world();
    spoil(w);
    write_checkpoint(file, w, "");
    expect_rejected(file, why);
  };
  rejected_after([&](World& w) { w.particles.pos[5].y = nan; }, "has a non-finite position, velocity, spin");
  rejected_after([&](World& w) { w.particles.omega[9].z = INFINITY; }, "has a non-finite position, velocity, spin");
  rejected_after([&](World& w) { w.contact.mu_pp = nan; }, "contact mu_pp = nan");
  rejected_after([&](World& w) { w.contact.normal.kn = -1.0; }, "contact kn = -1");
  rejected_after([&](World& w) { w.walls[0].mu = nan; }, "has mu = nan");
  rejected_after([&](World& w) { w.time = -1e300; }, "time = -1e+300 is not finite and >= 0");
  rejected_after([&](World& w) { w.step = std::uint64_t{1} << 63; }, "is beyond 2^53");
  rejected_after([&](World& w) { w.ref_pos[3].x = nan; }, "reference positions: entry 3 is not finite");
  rejected_after([&](World& w) { std::fill(w.particles.glued.begin(), w.particles.glued.end(), 1); }, "no free grain");
}

TEST_F(CheckpointTest, RunBlobRoundTrips) {
  const World w = warmed_world();
  const fs::path file = dir_ / "blob.gfckpt";
  const std::string binary("\0\x01\xff run record\n\0", 17);
  write_checkpoint(file, w, binary);
  EXPECT_EQ(read_checkpoint(file).run_blob, binary);
  write_checkpoint(file, w, "");
  EXPECT_EQ(read_checkpoint(file).run_blob, "");
}

TEST_F(CheckpointTest, OverwritingLeavesNoTemporaryFile) {
  World w = warmed_world();
  const fs::path file = dir_ / "latest.gfckpt";
  write_checkpoint(file, w, "first");
  run(w, 10);
  write_checkpoint(file, w, "second");
  EXPECT_FALSE(fs::exists(dir_ / "latest.gfckpt.tmp"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
  const LoadedCheckpoint c = read_checkpoint(file);
  EXPECT_EQ(c.run_blob, "second");
  EXPECT_EQ(c.world.step, w.step);
}

}  // namespace
}  // namespace granflow
