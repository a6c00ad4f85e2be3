#pragma once
// report.md of `granflow reproduce`: what was run (mode, reductions, runs, wall times), each
// figure of the paper drawn from the runs, and the table of the paper's claims with what
// granflow measured and the verdict.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "granflow/reproduce/paper_claims.hpp"
#include "granflow/reproduce/sweep_runner.hpp"
#include "granflow/reproduce/sweep_spec.hpp"

namespace granflow {

struct ReportInput {
  std::string mode;                 // "quick" or "full"
  std::string command;              // the command line that made the report
  std::string date;                 // UTC date and time of the report
  std::string quick_chute_overlay;  // text of the overlays applied (quick mode only)
  std::string quick_shear_overlay;
  std::vector<std::pair<std::string, std::string>> quick_run_overlays;  // run name, its own overlay's text
  const SweepSpec* sweep = nullptr;
  std::vector<JobResult> jobs;
  double sweep_seconds = 0;          // wall time of the invocation that ran the jobs (0: none ran)
  std::vector<RunResults> results;
  std::vector<std::string> missing;  // "name: why" for runs without results
  std::vector<Claim> claims;
  std::vector<std::string> figure_files;  // file names each figure directory may hold (PNG)
  std::vector<std::string> failed_figures;  // figures whose plot failed this time (their files are not linked)
};

// The report as Markdown; figure links are relative to `report_dir`.
std::string render_report(const ReportInput& in, const std::filesystem::path& report_dir);

}  // namespace granflow
