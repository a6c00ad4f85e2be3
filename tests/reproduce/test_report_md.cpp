// The report's runs table and claims section on hand-made results: whether each run stayed
// steady over its averaging, as summary.json's averaging_stationarity says, and the runs
// named as drifting are those the analysis judged so (not those it could not judge).
#include <gtest/gtest.h>

#include <string>

#include "granflow/reproduce/report_md.hpp"
#include "granflow/reproduce/sweep_spec.hpp"

namespace granflow {
namespace {

RunResults shear(const std::string& name, const nlohmann::json& stationarity) {
  RunResults r;
  r.name = name;
  r.geometry = "shear_cell";
  r.mass_tilde = 2;
  r.velocity_tilde = 1;
  r.mu_pw = 0.5;
  r.sfd_reached = true;
  r.sfd_time = 50;
  r.samples = 1200;
  r.summary["averaging_stationarity"] = stationarity;
  return r;
}

TEST(ReportMd, RunsTableSaysWhetherEachRunStayedSteady) {
  const nlohmann::json drifting = {
      {"stationary", false},
      {"signals",
       {{"kinetic_translational", {{"change", 0.87}, {"spread", 0.51}, {"stationary", false}}},
        {"flow_rate", {{"change", nullptr}, {"spread", nullptr}, {"stationary", true}}}}}};
  const SweepSpec sweep;  // no figures
  ReportInput in;
  in.mode = "quick";
  in.sweep = &sweep;
  in.results = {shear("drifts", drifting), shear("steady", {{"stationary", true}}),
                shear("unknown", {{"stationary", nullptr}, {"reason", "no thermo.csv beside profiles/"}})};
  for (const RunResults& r : in.results) {
    JobResult job;
    job.name = r.name;
    in.jobs.push_back(job);
  }
  const std::string md = render_report(in, ".");
  EXPECT_NE(md.find("| steady over the averaging |"), std::string::npos) << md;
  EXPECT_NE(md.find("| no (kinetic_translational: a quarter 51 % from the mean, change 87 %) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1200 | yes |"), std::string::npos) << md;
  EXPECT_NE(md.find("| no thermo.csv beside profiles/ |"), std::string::npos) << md;
  EXPECT_NE(md.find("did not stay steady over the averaging (its signals varied beyond the SFD tolerance; the "
                    "profiles average over states; the runs table says how): drifts.\n"),
            std::string::npos)
      << md;
}

}  // namespace
}  // namespace granflow
