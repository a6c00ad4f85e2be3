// The observers on a shear cell, whose wall list differs from the chute's: walls are found
// by name (force balance roles, sidewall stresses), the thermo log carries the top wall's
// height and force balance, and a measured run writes the shear-cell files and analysis.
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "../support/world_builder.hpp"
#include "granflow/io/config.hpp"
#include "granflow/measure/force_balance.hpp"
#include "granflow/measure/thermo.hpp"
#include "granflow/run/simulation.hpp"
#include "../support/read_text.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

// Walls in an order unlike the chute's; one mobile grain per wall with a hand-set contact
// force, plus a bottom grain (flag 1) and a top member (body 0) with contact forces on them.
TEST(ShearCellObservers, ForceBalanceFindsWallsByName) {
  World w = test::make_world(1e4, 0.5, 0.5);
  w.gravity = {0.0, 0.0, -1.0};
  test::add_wall(w, "top", {0, 0, -1}, -10.0, 0.5);
  test::add_wall(w, "sidewall_high", {0, -1, 0}, -2.0, 0.5);
  test::add_wall(w, "base", {0, 0, 1}, 0.0, 0.5);
  test::add_wall(w, "sidewall_low", {0, 1, 0}, -2.0, 0.5);
  for (int k = 0; k < 4; ++k) test::add_grain(w, 0.5, {1.0 + k, 0.0, 5.0});
  test::add_grain(w, 0.5, {1.0, 0.0, 0.5}, {}, {}, true);
  test::add_grain(w, 0.5, {1.0, 0.0, 9.5}, {}, {}, true);
  w.particles.glued.back() = body_flag(0);
  LoadedBody top;
  top.mass = 50.0;
  top.applied_force = -50.0;
  top.contact_force = 48.5;
  w.bodies.push_back(top);
  const std::size_t nw = w.walls.size();
  w.wall_contact_force.assign(w.particles.n_real * nw, Vec3{});
  const double fx[4] = {-3.0, -5.0, 11.0, -7.0};  // on grain k from wall k
  for (std::size_t k = 0; k < 4; ++k) w.wall_contact_force[k * nw + k] = {fx[k], 0.0, 0.0};
  w.particles.force[4] = w.particles.mass[4] * w.gravity + Vec3{-2.0, 0.0, 0.0};  // bottom grain: the grains push it back
  w.particles.force[5] = w.particles.mass[5] * w.gravity + Vec3{1.5, 0.0, 0.0};   // top member: dragged along
  const ForceSample s = sample_forces(w);
  EXPECT_DOUBLE_EQ(s.base_x, 11.0 + 2.0);
  EXPECT_DOUBLE_EQ(s.sidewalls_x, -5.0 - 7.0);
  EXPECT_DOUBLE_EQ(s.top_x, -3.0 - 1.5);
  EXPECT_DOUBLE_EQ(s.gravity_x, 0.0);
  EXPECT_DOUBLE_EQ(s.top_contact, 48.5);
}

TEST(ShearCellObservers, ThermoLogsTheTopWall) {
  World w = test::make_world(1e4, 0.5, 0.5);
  test::add_grain(w, 0.5, {1.0, 0.0, 1.0}, {2.0, 0.0, 0.0});
  test::add_grain(w, 0.45, {2.0, 0.0, 6.3}, {}, {}, true);
  w.particles.glued.back() = body_flag(0);
  test::add_grain(w, 0.55, {3.0, 0.0, 6.2}, {}, {}, true);
  w.particles.glued.back() = body_flag(0);
  LoadedBody top;
  top.mass = 20.0;
  top.applied_force = -20.0;
  top.velocity = -0.25;
  top.contact_force = 19.0;
  w.bodies.push_back(top);
  const ThermoRow r = sample_thermo(w);
  ASSERT_TRUE(r.has_top);
  EXPECT_DOUBLE_EQ(r.top_height, 6.2 - 0.55);
  EXPECT_DOUBLE_EQ(r.top_velocity, -0.25);
  EXPECT_DOUBLE_EQ(r.top_contact_force, 19.0);
  EXPECT_DOUBLE_EQ(r.top_load, 20.0);
  EXPECT_DOUBLE_EQ(r.kinetic_translational, 0.5 * w.particles.mass[0] * 4.0);  // members are not flowing grains
  const std::string header = thermo_csv_header(true);
  const std::string line = thermo_csv_line(r);
  const auto columns = [](const std::string& s) { return std::count(s.begin(), s.end(), ','); };
  EXPECT_EQ(columns(header.substr(header.rfind("step,"))), columns(line));
  EXPECT_NE(header.find("top_height,top_velocity,top_contact_force,top_load"), std::string::npos);
  EXPECT_EQ(thermo_csv_header().find("top_height"), std::string::npos);
}

// A tiny shear cell measured with loose SFD settings: the files say "shear_cell", the
// sidewalls (walls 1 and 2 of four) give stress rows on both sides, the summary holds the
// shear-cell zones, and thermo.csv the top wall's columns.
TEST(ShearCellObservers, MeasuredRunWritesShearCellProfiles) {
  const fs::path dir = fs::temp_directory_path() / "granflow_test_shear_cell_observers";
  fs::remove_all(dir);
  const std::string toml =
      "[run]\nscene = \"shear_cell\"\nduration = 12.0\n[contact]\nkn = 1.0e4\nmu_pw = 0.4\n"
      "[shear_cell]\nn_grains = 120\nlx = 6.0\nwidth = 4.0\ntop_mass = 0.5\ninitial_speed = 1.0\ntop_gap = 0.0\n"
      "[shear_cell.walls]\npour_layers = 1.5\npour_time = 3.0\n"
      "[output]\ndir = \"" +
      dir.string() +
      "\"\nsnapshot_interval = 0.0\ncheckpoint_interval = 0.0\nprogress = \"none\"\n"
      "[measure]\nenabled = true\nsfd_window = 1.0\nsfd_tolerance = 10.0\nsfd_sigmas = 100.0\n"
      "averaging_duration = 2.0\nsample_interval = 0.02\nbin_width = 0.5\n";
  std::ostringstream log;
  const RunOutcome out = run_simulation(parse_config(toml, "shear.toml"), std::nullopt, log);
  ASSERT_FALSE(out.blew_up) << out.message;
  const std::string json = test::read_text(dir / "profiles" / "measure.json");
  EXPECT_NE(json.find("\"geometry\":\"shear_cell\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"M_tilde\":0.5"), std::string::npos) << json;
  EXPECT_NE(json.find("\"top_contact_z\":"), std::string::npos) << json;
  EXPECT_NE(log.str().find("top_height"), std::string::npos) << "the SFD detector watches the top: " << log.str();
  const std::string wall = test::read_text(dir / "profiles" / "wall_z.csv");
  EXPECT_NE(wall.find(",low,"), std::string::npos);
  EXPECT_NE(wall.find(",high,"), std::string::npos);
  EXPECT_NE(test::read_text(dir / "summary.json").find("\"geometry\": \"shear_cell\""), std::string::npos);
  EXPECT_NE(test::read_text(dir / "thermo.csv").find(",top_height,top_velocity,top_contact_force,top_load"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace granflow
