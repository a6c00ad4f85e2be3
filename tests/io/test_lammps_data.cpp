// LAMMPS data files: export -> import gives back the same grains bit for bit, files from
// elsewhere (image flags, no velocities, other glued types) are read, and every kind of
// malformed file is rejected with an InputError naming file:line.
#include "granflow/io/lammps_data.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "granflow/core/error.hpp"
#include "granflow/core/rng.hpp"
#include "granflow/scene/chute_walls.hpp"
#include "granflow/scene/from_lammps_data.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool same_bits(const Vec3& a, const Vec3& b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z); }

// A chute-like world of `n` grains with arbitrary (non-round) doubles everywhere: sizes
// U[0.8, 1.2], positions in the box (some just outside [0, L_x), as between rebuilds),
// velocities and spins of order 1, every tenth grain glued.
World random_world(std::size_t n, std::uint64_t seed) {
  SimulationSpec spec;
  spec.chute.lx = 12.0;
  spec.chute.width = 6.0;
  World w;
  w.domain.lx = spec.chute.lx;
  w.walls = chute_walls(spec.chute, spec.contact);
  Rng rng(seed);
  for (std::size_t k = 0; k < n; ++k) {
    const double r = 0.5 * rng.uniform(0.8, 1.2);
    const Vec3 pos{rng.uniform(-0.05, 12.05), rng.uniform(-2.4, 2.4), rng.uniform(0.4, 9.0)};
    w.particles.add(static_cast<std::uint32_t>(k), pos, r, reduced_density(), k % 10 == 0);
    w.particles.vel.back() = {rng.uniform(-2, 2), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    w.particles.omega.back() = {rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
  }
  return w;
}

TEST(LammpsData, ExportThenImportIsBitIdentical) {
  const World original = random_world(500, 7);
  const std::string doc = lammps_data_document(original);
  const LammpsData data = parse_lammps_data(doc, "roundtrip.data");
  ASSERT_TRUE(data.has_velocities);
  ASSERT_EQ(data.atoms.size(), 500u);

  SimulationSpec spec;
  spec.chute.width = 6.0;
  spec.input.glued_types = {2};
  const World back = build_from_lammps_data(spec, data, "roundtrip.data");
  EXPECT_TRUE(same_bits(back.domain.lx, original.domain.lx));
  const Particles& a = original.particles;
  const Particles& b = back.particles;
  ASSERT_EQ(b.n_real, a.n_real);
  for (std::size_t i = 0; i < a.n_real; ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(b.id[i], a.id[i]);
    EXPECT_EQ(b.glued[i], a.glued[i]);
    EXPECT_TRUE(same_bits(b.pos[i], a.pos[i]));
    EXPECT_TRUE(same_bits(b.vel[i], a.vel[i]));
    EXPECT_TRUE(same_bits(b.omega[i], a.omega[i]));
    EXPECT_TRUE(same_bits(b.radius[i], a.radius[i]));
    EXPECT_TRUE(same_bits(b.mass[i], a.mass[i]));
    EXPECT_TRUE(same_bits(b.inv_mass[i], a.inv_mass[i]));
    EXPECT_TRUE(same_bits(b.inv_inertia[i], a.inv_inertia[i]));
  }
  // Written again, the imported world gives the same file: nothing drifts over round trips.
  EXPECT_EQ(lammps_data_document(back), doc);
}

TEST(LammpsData, ExactDensityReproducesAnyMass) {
  Rng rng(3);
  for (int k = 0; k < 2000; ++k) {
    const double r = rng.uniform(0.3, 0.7);
    const double m = sphere_mass(r, rng.uniform(0.5, 5.0));
    EXPECT_EQ(sphere_mass(r, exact_density(r, m)), m) << "r = " << r;
  }
}

TEST(LammpsData, ReadsAFileFromElsewhere) {
  const LammpsData data = read_lammps_data(GRANFLOW_TEST_DATA_DIR "/lammps/external_sphere.data");
  EXPECT_FALSE(data.has_velocities);
  EXPECT_EQ(data.atom_types, 3u);
  SimulationSpec spec;
  spec.chute.width = 6.0;
  spec.input.glued_types = {3};
  const World w = build_from_lammps_data(spec, data, "external_sphere.data");
  EXPECT_EQ(w.domain.lx, 12.0);
  ASSERT_EQ(w.particles.n_real, 5u);
  EXPECT_EQ(w.particles.id[0], 0u);
  EXPECT_EQ(w.particles.id[4], 4u);
  EXPECT_EQ(w.particles.glued[2], 1);
  EXPECT_EQ(w.particles.glued[4], 1);
  EXPECT_EQ(w.particles.glued[3], 0);
  EXPECT_EQ(w.particles.inv_mass[2], 0.0);
  EXPECT_EQ(w.particles.radius[3], 0.6);
  EXPECT_EQ(w.particles.mass[3], sphere_mass(0.6, 2.5));
  EXPECT_EQ(w.particles.vel[0], Vec3{});
  EXPECT_GT(w.dt, 0.0);
}

TEST(LammpsData, GrainOutsideTheSidewallsNamesItsLine) {
  const LammpsData data = read_lammps_data(GRANFLOW_TEST_DATA_DIR "/lammps/external_sphere.data");
  SimulationSpec spec;
  spec.chute.width = 1.5;  // grain 2 at y = 1 and grain 3 at y = -1 lie outside |y| < 0.75
  try {
    build_from_lammps_data(spec, data, "f.data");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "f.data:13");
  }
}

// The start of a chute from a data file is checked against the config and the blow-up
// guard before the first step: a glued type the file does not declare, an atom faster
// than safety.max_speed, and two atoms at one place are refused naming the key or line.
TEST(LammpsData, StartsTheGuardWouldStopAreRefused) {
  const std::string head = "title\n\n3 atoms\n2 atom types\n0 10 xlo xhi\n-2 2 ylo yhi\n0 5 zlo zhi\n\nAtoms # sphere\n\n";
  SimulationSpec spec;
  spec.chute.width = 4.0;
  const auto refusal = [&](const std::string& atoms, const std::string& velocities) -> std::pair<std::string, std::string> {
    const LammpsData data = parse_lammps_data(head + atoms + velocities, "s.data");
    try {
      World w = build_from_lammps_data(spec, data, "s.data");
      prepare(w);
      check_lammps_start(w, data, spec.safety, "s.data");
    } catch (const InputError& e) {
      return {e.where(), e.what()};
    }
    return {"", "accepted"};
  };
  const std::string apart = "1 1 1.0 1.9 1.0 0.0 1.0\n2 2 1.0 1.9 3.0 0.0 1.0\n3 1 1.0 1.9 5.0 0.0 1.0\n";
  EXPECT_EQ(refusal(apart, "").first, "");
  spec.input.glued_types = {3};
  EXPECT_EQ(refusal(apart, "").first, "input.glued_types");
  spec.input.glued_types = {2};
  const std::string one_type = "title\n\n2 atoms\n1 atom types\n0 10 xlo xhi\n-2 2 ylo yhi\n0 5 zlo zhi\n\nAtoms # sphere\n\n"
                               "1 1 1.0 1.9 1.0 0.0 1.0\n2 1 1.0 1.9 3.0 0.0 1.0\n";
  EXPECT_NO_THROW(build_from_lammps_data(spec, parse_lammps_data(one_type, "o.data"), "o.data"));  // the default [2]
  const auto fast = refusal(apart, "\nVelocities\n\n1 0 0 0 0 0 0\n2 0 0 0 0 0 0\n3 2e3 0 0 0 0 0\n");
  EXPECT_EQ(fast.first, "s.data:19");  // its Velocities row
  EXPECT_NE(fast.second.find("beyond safety.max_speed"), std::string::npos) << fast.second;
  const auto same = refusal("1 1 1.0 1.9 1.0 0.0 1.0\n2 2 1.0 1.9 3.0 0.0 1.0\n3 1 1.0 1.9 1.0 0.0 1.0\n", "");
  EXPECT_EQ(same.first, "s.data:11") << same.first;  // atom 1, the row of the pair it shares a place with
  EXPECT_NE(same.second.find("overlaps another grain or a wall by 1 <d>"), std::string::npos) << same.second;
}

const char* const kHeader = "title\n\n3 atoms\n2 atom types\n0 10 xlo xhi\n-2 2 ylo yhi\n0 5 zlo zhi\n\n";
const char* const kAtoms =
    "Atoms # sphere\n\n"
    "1 1 1.0 1.9 1.0 0.0 1.0\n"
    "2 1 1.0 1.9 3.0 0.0 1.0\n"
    "3 2 1.0 1.9 5.0 0.0 1.0\n";

struct Malformed {
  const char* name;
  std::string text;
  int line;              // expected line in the error's where()
  const char* fragment;  // expected in the message
};

TEST(LammpsData, MalformedFilesNameTheirLine) {
  const std::string header = kHeader;
  const std::string atoms = kAtoms;
  const std::vector<Malformed> cases = {
      {"missing atoms count", "title\n\n2 atom types\n0 10 xlo xhi\n\n" + atoms, 6, "number of atoms"},
      {"missing types count", "title\n\n3 atoms\n0 10 xlo xhi\n\n" + atoms, 6, "number of atom types"},
      {"missing x box", "title\n\n3 atoms\n2 atom types\n\n" + atoms, 6, "box along x"},
      {"unknown header line", "title\n\n3 atoms\n4 bonds\n2 atom types\n0 10 xlo xhi\n\n" + atoms, 4,
       "unsupported header"},
      {"bad atom line", header + "Atoms # sphere\n\n1 1 1.0 1.9 1.0 0.0 1.0\n2 1 1.0 1.9 3.0 0.0 1.O\n3 2 1.0 1.9 5.0 0.0 1.0\n",
       12, "not a number: '1.O'"},
      {"wrong column count", header + "Atoms # sphere\n\n1 1 1.0 1.9 1.0 0.0 1.0\n2 1 1.0 1.9 3.0 0.0\n3 2 1.0 1.9 5.0 0.0 1.0\n",
       12, "found 6"},
      {"unknown section", header + atoms + "\nBonds\n\n1 1 1 2\n", 15, "unknown or unsupported section 'Bonds'"},
      {"duplicate id", header + "Atoms # sphere\n\n1 1 1.0 1.9 1.0 0.0 1.0\n2 1 1.0 1.9 3.0 0.0 1.0\n2 2 1.0 1.9 5.0 0.0 1.0\n",
       13, "duplicate atom id 2 (first on line 12)"},
      {"non-numeric value", header + "Atoms # sphere\n\n1 1 1.0 abc 1.0 0.0 1.0\n2 1 1.0 1.9 3.0 0.0 1.0\n3 2 1.0 1.9 5.0 0.0 1.0\n",
       11, "density (column 4) is not a number"},
      {"truncated Atoms section", header + "Atoms # sphere\n\n1 1 1.0 1.9 1.0 0.0 1.0\n2 1 1.0 1.9 3.0 0.0 1.0\n", 12,
       "truncated: 2 of 3"},
      {"truncated by the next section", header + "Atoms # sphere\n\n1 1 1.0 1.9 1.0 0.0 1.0\nVelocities\n\n", 12,
       "truncated: 1 of 3"},
      {"negative diameter", header + "Atoms # sphere\n\n1 1 1.0 1.9 1.0 0.0 1.0\n2 1 -1.0 1.9 3.0 0.0 1.0\n3 2 1.0 1.9 5.0 0.0 1.0\n",
       12, "diameter must be > 0"},
      {"type beyond the header", header + "Atoms # sphere\n\n1 1 1.0 1.9 1.0 0.0 1.0\n2 3 1.0 1.9 3.0 0.0 1.0\n3 2 1.0 1.9 5.0 0.0 1.0\n",
       12, "atom type must be in [1, 2]"},
      {"other atom style", header + "Atoms # atomic\n\n1 1 1.0 1.0 1.0\n", 9, "atom_style atomic"},
      {"velocity of an unknown atom", header + atoms + "\nVelocities\n\n1 0 0 0 0 0 0\n9 0 0 0 0 0 0\n3 0 0 0 0 0 0\n", 18,
       "atom id 9"},
      {"no Atoms section", header, 8, "no Atoms section"},
      {"more atoms than the count", header + atoms + "4 1 1.0 1.9 7.0 0.0 1.0\n", 14,
       "a data row after the section that ended at line 13: the header declares 3 atoms"},
      {"more atoms than the count, after a blank line", header + atoms + "\n4 1 1.0 1.9 7.0 0.0 1.0\n", 15,
       "a data row after the section that ended at line 13"},
      {"a second atoms count", "title\n\n3 atoms\n2 atom types\n5 atoms\n0 10 xlo xhi\n\n" + atoms, 5,
       "a second 'N atoms' line (the first is line 3)"},
      {"an x box too long to resolve overlaps", "title\n\n3 atoms\n2 atom types\n-1e308 1e308 xlo xhi\n\n" + atoms, 5,
       "long along x"},
      {"an x box beyond 1e8", "title\n\n3 atoms\n2 atom types\n0 1e9 xlo xhi\n\n" + atoms, 5, "at most 1e+08"},
      {"no atoms", "title\n\n0 atoms\n2 atom types\n0 10 xlo xhi\n\nAtoms # sphere\n\n", 3, "no atoms"},
      {"a second box line", "title\n\n3 atoms\n2 atom types\n0 10 xlo xhi\n0 12 xlo xhi\n\n" + atoms, 6,
       "a second 'xlo xhi' line (the first is line 5)"},
  };
  ASSERT_GE(cases.size(), 8u);
  for (const Malformed& c : cases) {
    SCOPED_TRACE(c.name);
    try {
      parse_lammps_data(c.text, "bad.data");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), "bad.data:" + std::to_string(c.line));
      EXPECT_NE(std::string(e.what()).find(c.fragment), std::string::npos) << e.what();
    }
  }
}

TEST(LammpsData, UnreadableFileIsAnInputErrorNamingIt) {
  EXPECT_THROW(read_lammps_data("/nonexistent/x.data"), InputError);
}

}  // namespace
}  // namespace granflow
