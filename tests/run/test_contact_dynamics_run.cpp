// `granflow run` with run.method = "contact_dynamics": a chute and a shear cell run under
// the rigid-grain solver, log every step to solver.csv, restart bit for bit (warm start and
// counters travel in the checkpoint), and refuse a restart under the other method.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "../analysis/cli_support.hpp"
#include "granflow/io/checkpoint.hpp"
#include "granflow/io/profile_csv.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("granflow_cd_run_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string chute(const fs::path& out, double duration, const char* method = "contact_dynamics") {
  return fmt::format(R"([run]
method = "{}"
seed = 5
duration = {}
[contact]
kn = 1.0e4
[chute]
n_grains = 80
lx = 6.0
width = 4.0
theta_deg = 30.0
initial_speed = 0.5
[chute.base]
pour_layers = 1.5
pour_time = 2.0
[contact_dynamics]
dt = 2.0e-3
max_iterations = 400
[output]
dir = "{}"
progress = "none"
thermo_interval = 0.02
snapshot_interval = 0
checkpoint_interval = 0
)",
                     method, duration, out.string());
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

test::Result granflow(const std::string& args, const fs::path& dir) { return test::run_granflow(args, dir / "log.txt"); }

TEST(ContactDynamicsRun, ChuteRunsLogsEveryStepAndRestartsBitForBit) {
  const fs::path dir = scratch("restart");
  write(dir / "long.toml", chute(dir / "long", 0.2));
  write(dir / "half.toml", chute(dir / "half", 0.1));
  write(dir / "resumed.toml", chute(dir / "resumed", 0.2));
  const test::Result first = granflow("run " + (dir / "long.toml").string(), dir);
  ASSERT_EQ(first.code, 0) << first.output;
  EXPECT_NE(first.output.find("contact dynamics (rigid grains): dt = 0.002, 100 steps"), std::string::npos) << first.output;
  EXPECT_NE(first.output.find("contact dynamics: 100 steps"), std::string::npos) << first.output;
  ASSERT_EQ(granflow("run " + (dir / "half.toml").string(), dir).code, 0);
  const test::Result r = granflow(
      fmt::format("run {} --restart {}", (dir / "resumed.toml").string(), (dir / "half" / "checkpoint.gfc").string()), dir);
  ASSERT_EQ(r.code, 0) << r.output;

  // One solver.csv row per step, identical for the uninterrupted and the resumed run.
  const CsvTable log = read_csv_table(dir / "long" / "solver.csv");
  ASSERT_EQ(log.rows.size(), 100u);
  for (const double it : log.numbers("iterations")) EXPECT_GE(it, 0.0);
  EXPECT_EQ(test::read_text(dir / "long" / "solver.csv"), test::read_text(dir / "resumed" / "solver.csv"));
  EXPECT_EQ(test::read_text(dir / "long" / "thermo.csv"), test::read_text(dir / "resumed" / "thermo.csv"));

  const World a = read_checkpoint(dir / "long" / "checkpoint.gfc").world;
  const World b = read_checkpoint(dir / "resumed" / "checkpoint.gfc").world;
  ASSERT_EQ(a.step, b.step);
  const std::size_t n = a.particles.n_real;
  EXPECT_EQ(std::memcmp(a.particles.pos.data(), b.particles.pos.data(), n * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.particles.vel.data(), b.particles.vel.data(), n * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.particles.omega.data(), b.particles.omega.data(), n * sizeof(Vec3)), 0);
  EXPECT_DOUBLE_EQ(a.dt, 2.0e-3);
  // The checkpoint holds the logs' lengths, not their rows: its run record stays small.
  const std::string blob = read_checkpoint(dir / "long" / "checkpoint.gfc").run_blob;
  EXPECT_EQ(blob.find("\n1,0.002"), std::string::npos) << "a solver.csv row in the checkpoint";
  EXPECT_NE(blob.find(fmt::format("logs {} {}\n", test::read_text(dir / "long" / "thermo.csv").size(),
                                  test::read_text(dir / "long" / "solver.csv").size())),
            std::string::npos)
      << blob.substr(0, 200);
}

TEST(ContactDynamicsRun, ARestartUnderTheOtherMethodIsRefused) {
  const fs::path dir = scratch("method");
  write(dir / "cd.toml", chute(dir / "cd", 0.02));
  ASSERT_EQ(granflow("run " + (dir / "cd.toml").string(), dir).code, 0);
  write(dir / "md.toml", chute(dir / "md", 0.04, "soft_sphere"));
  const test::Result r = granflow(fmt::format("run {} --restart {}", (dir / "md.toml").string(), (dir / "cd" / "checkpoint.gfc").string()), dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("run.method"), std::string::npos) << r.output;
}

TEST(ContactDynamicsRun, BadSettingsNameTheirKey) {
  const fs::path dir = scratch("bad");
  std::string text = chute(dir / "x", 0.02);
  text.replace(text.find("max_iterations = 400"), 20, "max_iterations = 0");
  write(dir / "bad.toml", text);
  const test::Result r = granflow("run " + (dir / "bad.toml").string(), dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("contact_dynamics.max_iterations"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace granflow
