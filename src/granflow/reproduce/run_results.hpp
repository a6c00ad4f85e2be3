#pragma once
// One finished run's results as the report reads them: its parameters (from measure.json),
// its analysis (summary.json) and its profiles (profiles/*.csv).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "granflow/analysis/profiles.hpp"

namespace granflow {

struct RunResults {
  std::string name;
  std::filesystem::path dir;
  std::string geometry;          // "chute" or "shear_cell"
  double theta_deg = 0;          // chute inclination
  double mu_pw = 0;
  double mass_tilde = 0;         // shear cell M~ = M / (N m) (measure.json "M_tilde")
  double velocity_tilde = 0;     // shear cell V~ = V / sqrt(g<d>) (measure.json "wall_velocity")
  bool sfd_reached = false;
  double sfd_time = 0;
  bool unsteady = false;         // averaged without an SFD state ([measure] unsteady_averaging_start)
  double averaging_start = 0;
  double samples = 0;
  nlohmann::json summary;
  ProfileZ z;
  ProfileYZ yz;
  WallProfile wall;
};

// Reads <dir>/summary.json and <dir>/profiles/{measure.json, profile_z.csv, profile_yz.csv,
// wall_z.csv}; nullopt (with the reason in `why`) when the run left no complete results.
std::optional<RunResults> load_run_results(const std::string& name, const std::filesystem::path& dir, std::string& why);

}  // namespace granflow
