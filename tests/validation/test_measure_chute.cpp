// Validation (label "validation", ~15 s in Release): the full measurement of a small
// flowing chute (lx 8, width 5, 300 grains, k_n = 1e4, theta = 38 deg, released at rest).
// SFD detection (window 4) must fire, averaging then runs 20 time units, and
//  - the momentum balance base_x + sidewalls_x + gravity_x = 0 holds within 3 standard
//    errors (errors of the two forces added in quadrature);
//  - the sidewall friction mu_tau stays below mu_pw = 0.5 (Coulomb: |F_t| <= mu_pw F_n for
//    every contact, so for their sums) in every bin with at least 100 contact samples.
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "granflow/io/config.hpp"
#include "granflow/run/simulation.hpp"
#include "../support/read_text.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

double json_number(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) throw std::runtime_error("no key " + key);
  return std::stod(json.substr(at + key.size() + 3));
}

TEST(MeasureChute, SteadyFlowBalancesMomentumAndRespectsCoulomb) {
  const fs::path dir = fs::temp_directory_path() / "granflow_validation_measure_chute";
  fs::remove_all(dir);
  const std::string toml = "[run]\nduration = 60.0\n[contact]\nkn = 1.0e4\n[chute]\nn_grains = 300\n"
                           "theta_deg = 38.0\nlx = 8.0\nwidth = 5.0\ninitial_speed = 0.0\n[output]\ndir = \"" +
                           dir.string() +
                           "\"\nsnapshot_interval = 0.0\ncheckpoint_interval = 0.0\nprogress = \"none\"\n"
                           "[measure]\nenabled = true\nsfd_window = 4.0\naveraging_duration = 20.0\n";
  std::ostringstream log;
  ASSERT_FALSE(run_simulation(parse_config(toml, "validation"), std::nullopt, log).blew_up);
  const std::string json = test::read_text(dir / "profiles" / "measure.json");
  ASSERT_NE(json.find("\"sfd_reached\":true"), std::string::npos) << json << log.str();
  const double base = json_number(json, "base_x"), side = json_number(json, "sidewalls_x");
  const double gravity = json_number(json, "gravity_x");
  const double err = std::hypot(json_number(json, "base_x_err"), json_number(json, "sidewalls_x_err"));
  EXPECT_LT(std::abs(base + side + gravity), 3.0 * err) << json;
  EXPECT_GT(json_number(json, "samples"), 350.0);
  RecordProperty("sfd_time", std::to_string(json_number(json, "sfd_time")));
  RecordProperty("net_x", std::to_string(base + side + gravity));
  RecordProperty("net_x_err", std::to_string(err));

  std::istringstream wall(test::read_text(dir / "profiles" / "wall_z.csv"));
  std::string line;
  int rows = 0;
  while (std::getline(wall, line)) {
    if (line.starts_with('#') || line.starts_with('z')) continue;
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (std::stoi(f[18]) < 100) continue;
    ++rows;
    EXPECT_LT(std::stod(f[8]), 0.5 + 3.0 * std::stod(f[9])) << line;  // mu_tau <= mu_pw
  }
  EXPECT_GT(rows, 6);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace granflow
