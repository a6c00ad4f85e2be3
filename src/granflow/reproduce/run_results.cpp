#include "granflow/reproduce/run_results.hpp"

#include "granflow/core/error.hpp"
#include "granflow/io/profile_csv.hpp"

namespace granflow {

namespace {

namespace fs = std::filesystem;

double number_or(const nlohmann::json& j, const char* key, double fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

}  // namespace

std::optional<RunResults> load_run_results(const std::string& name, const fs::path& dir, std::string& why) {
  const fs::path prof = dir / "profiles";
  for (const char* f : {"measure.json", "profile_z.csv", "profile_yz.csv", "wall_z.csv"}) {
    if (!fs::exists(prof / f)) {
      why = "no profiles/" + std::string(f);
      return std::nullopt;
    }
  }
  if (!fs::exists(dir / "summary.json")) {
    why = "no summary.json";
    return std::nullopt;
  }
  try {
    RunResults r;
    r.name = name;
    r.dir = dir;
    const nlohmann::json m = read_measure_json(prof / "measure.json");
    r.geometry = m.value("geometry", std::string());
    r.theta_deg = number_or(m, "theta_deg", 0.0);
    r.mu_pw = number_or(m, "mu_pw", 0.0);
    r.mass_tilde = number_or(m, "M_tilde", 0.0);
    r.velocity_tilde = number_or(m, "wall_velocity", 0.0);
    r.sfd_reached = m.value("sfd_reached", false);
    r.sfd_time = number_or(m, "sfd_time", 0.0);
    r.unsteady = m.value("unsteady", false);
    r.averaging_start = number_or(m, "averaging_start", 0.0);
    r.samples = number_or(m, "samples", 0.0);
    r.summary = read_measure_json(dir / "summary.json");
    r.z = read_profile_z(prof / "profile_z.csv");
    r.yz = read_profile_yz(prof / "profile_yz.csv");
    r.wall = read_wall_z(prof / "wall_z.csv");
    return r;
  } catch (const InputError& e) {
    why = e.what();
    return std::nullopt;
  }
}

}  // namespace granflow
