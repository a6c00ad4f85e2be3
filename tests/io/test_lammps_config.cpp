// The config keys of the LAMMPS interoperability: [input] lammps_data / glued_types,
// contact.lever_arm, output.dump_format / dump_columns; and a run started from a data file
// that writes LAMMPS-style dumps.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "granflow/core/error.hpp"
#include "granflow/io/config.hpp"
#include "granflow/io/lammps_dump.hpp"
#include "granflow/run/simulation.hpp"
#include "../support/read_text.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

TEST(LammpsConfig, KeysParseAndRoundTrip) {
  const SimulationSpec spec = parse_config(
      "[input]\nlammps_data = \"packing.data\"\nglued_types = [2, 3]\n[contact]\nlever_arm = \"full_radius\"\n"
      "[output]\ndump_format = \"both\"\ndump_columns = \"forces\"\n",
      "t.toml");
  EXPECT_EQ(spec.input.lammps_data, "packing.data");
  EXPECT_EQ(spec.input.glued_types, (std::vector<int>{2, 3}));
  EXPECT_EQ(spec.lever_arm, LeverArm::full_radius);
  EXPECT_EQ(spec.output.dump_format, DumpFormat::both);
  EXPECT_EQ(spec.output.dump_columns, DumpColumns::forces);
  const SimulationSpec back = parse_config(to_toml(spec), "resolved.toml");
  EXPECT_EQ(back.input.glued_types, spec.input.glued_types);
  EXPECT_EQ(back.input.lammps_data, spec.input.lammps_data);
  EXPECT_EQ(back.lever_arm, spec.lever_arm);
  EXPECT_EQ(back.output.dump_format, spec.output.dump_format);
  EXPECT_EQ(back.output.dump_columns, spec.output.dump_columns);
}

TEST(LammpsConfig, BadValuesNameTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"[input]\nglued_types = [0]\n", "input.glued_types"},
      {"[input]\nglued_types = 2\n", "input.glued_types"},
      {"[input]\nglued_types = [2.5]\n", "input.glued_types[0]"},
      {"[contact]\nlever_arm = \"middle\"\n", "contact.lever_arm"},
      {"[output]\ndump_format = \"xyz\"\n", "output.dump_format"},
      {"[output]\ndump_columns = 1\n", "output.dump_columns"},
  };
  for (const auto& [text, key] : cases) {
    SCOPED_TRACE(text);
    try {
      parse_config(text, "bad.toml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), key);
    }
  }
}

TEST(LammpsConfig, RunFromADataFileWritesLammpsDumps) {
  const fs::path dir = fs::temp_directory_path() / "granflow_test_lammps_run";
  fs::remove_all(dir);
  SimulationSpec spec;
  spec.input.lammps_data = GRANFLOW_TEST_DATA_DIR "/lammps/external_sphere.data";
  spec.input.glued_types = {3};
  spec.chute.width = 6.0;
  spec.run.duration = 2e-4;
  spec.output.dir = dir.string();
  spec.output.snapshot_interval = 1e-4;
  spec.output.dump_format = DumpFormat::lammps;
  spec.output.dump_columns = DumpColumns::forces;
  spec.output.progress = ProgressMode::none;
  std::ostringstream log;
  const RunOutcome r = run_simulation(spec, std::nullopt, log);
  ASSERT_FALSE(r.blew_up) << r.message;
  EXPECT_EQ(r.grains, 5u);
  EXPECT_FALSE(fs::exists(dir / "grains.pvd"));
  std::size_t dumps = 0;
  for (const auto& entry : fs::directory_iterator(dir / "snapshots")) {
    ASSERT_EQ(entry.path().extension(), ".lammpstrj");
    const std::string text = test::read_text(entry.path());
    const auto frames = parse_lammps_dump(text, entry.path().string());
    ASSERT_EQ(frames.size(), 1u);
    EXPECT_EQ(frames[0].rows.size(), 5u);
    EXPECT_EQ(frames[0].columns.size(), 18u);
    ++dumps;
  }
  EXPECT_GE(dumps, 2u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace granflow
