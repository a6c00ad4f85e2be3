// Every example config under examples/ (the paper's sweep is checked by test_sweep_manifest)
// reads and validates, and the one the performance figures name is still the case they
// describe.
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "granflow/io/config.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

const fs::path kExamples = fs::path(GRANFLOW_TEST_DATA_DIR).parent_path().parent_path() / "examples";

TEST(Examples, EveryConfigReadsAndValidates) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(kExamples))
    if (e.path().extension() == ".toml") files.push_back(e.path());
  ASSERT_GE(files.size(), 6u);
  for (const fs::path& f : files) EXPECT_NO_THROW(load_config(f)) << f;
}

// Issue 5's LMGC90 reference case (docs/performance.md, "The reference case with
// granflow's scene"): ~2 000 grains, bumpy bottom at V~ = 1, top under the grains' weight,
// mu = 0.5, theta = 0.5, dt = 1e-3, the LMGC90 tolerance.
TEST(Examples, TheContactDynamicsReferenceCaseIsIssue5s) {
  const SimulationSpec s = load_config(kExamples / "shear_cell_reference_cd.toml");
  EXPECT_EQ(s.run.scene, SceneKind::shear_cell);
  EXPECT_EQ(s.run.method, Method::contact_dynamics);
  EXPECT_EQ(s.shear_cell.n_grains, 2000u);
  EXPECT_EQ(s.shear_cell.lx, 10.0);
  EXPECT_EQ(s.shear_cell.width, 10.0);
  EXPECT_EQ(s.shear_cell.wall_velocity, 1.0);
  EXPECT_EQ(s.shear_cell.top_mass, 1.0);
  EXPECT_EQ(s.contact.mu_pp, 0.5);
  EXPECT_EQ(s.contact.mu_pw, 0.5);
  EXPECT_EQ(s.contact_dynamics.theta, 0.5);
  EXPECT_EQ(s.contact_dynamics.dt, 1e-3);
  EXPECT_EQ(s.contact_dynamics.tolerance, 1.666e-4);
  EXPECT_EQ(s.contact_dynamics.norm, CdNorm::Quad);
  // the fastest loop measured on it (docs/performance.md, "Focus sweeps vectorised, ...")
  EXPECT_EQ(s.contact_dynamics.order, CdOrder::Slabs);
  EXPECT_EQ(s.contact_dynamics.relaxation, 1.8);
  EXPECT_EQ(s.contact_dynamics.focus_fraction, 0.08);
}

}  // namespace
}  // namespace granflow
