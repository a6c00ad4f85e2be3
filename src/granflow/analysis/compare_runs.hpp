#pragma once
// Two finished runs side by side (`granflow compare A B`): whether a reduced run (fewer
// grains, softer grains, the other method…) measures what the reference run measures.
//
// - Run parameters: the scalar leaves of summary.json's "run" object (method, n_grains,
//   lx, …) whose values differ; not its outcomes (the SFD time, the averaging window, the
//   samples, the force sums), which the comparison prints per run.
// - Analysis results: every quantity with an uncertainty ({"value", "err", …}) present in
//   both summaries, with B − A and |B − A| / sqrt(err_A² + err_B²).
// - Profiles: the bins of profile_z.csv at the same z in both runs (same bin width,
//   z from the bottom), inside the packing (φ > min_phi in both); for ⟨v_x⟩ also
//   |v_x| > min_vx in both, since a relative difference of creep velocities near zero
//   says nothing. Per column: the bins compared, the median and the largest of
//   |B − A| / |A|, and χ² per bin, mean of (B − A)² / (σ_A² + σ_B²), the test of
//   "agree within their error bars" (≈ 1 when they do).
#include <cstddef>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace granflow {

struct CompareRules {
  double min_phi = 0.3;   // packing fraction: a bin counts only inside the packing of both runs
  double min_vx = 1e-3;   // sqrt(g<d>): ⟨v_x⟩ bins slower than this in either run are left out
};

struct DifferingParameter {
  std::string key;  // e.g. "method", "n_grains"
  std::string a, b;  // as printed in summary.json
};

struct ComparedValue {
  std::string key;  // the JSON path, e.g. "zones.F.fit.length"
  double a = 0, a_err = 0, b = 0, b_err = 0;  // NaN where the summary has null
};

struct ProfileAgreement {
  std::string column;  // "vx", "T" or "phi"
  std::size_t bins = 0;
  double median_rel = std::numeric_limits<double>::quiet_NaN();  // median of |B − A| / |A|
  double max_rel = std::numeric_limits<double>::quiet_NaN();     // largest of them …
  double max_rel_z = std::numeric_limits<double>::quiet_NaN();   // … and its z (<d>)
  double chi2_per_bin = std::numeric_limits<double>::quiet_NaN();
  std::size_t chi2_bins = 0;  // of them, those with σ_A² + σ_B² > 0 (the χ² average's)
};

// One column of two profiles, as the agreement above. z ascending in both; a bin of B
// pairs with the bin of A within 10⁻⁶ ⟨d⟩ of its z, and counts when keep_a and keep_b of
// those bins are true and both values are finite, A's nonzero.
struct ProfileColumn {
  const std::vector<double>& z;
  const std::vector<double>& value;
  const std::vector<double>& err;
  const std::vector<bool>& keep;
};
ProfileAgreement profile_agreement(const std::string& column, const ProfileColumn& a, const ProfileColumn& b);

std::vector<DifferingParameter> differing_parameters(const nlohmann::json& summary_a, const nlohmann::json& summary_b);
std::vector<ComparedValue> compared_values(const nlohmann::json& summary_a, const nlohmann::json& summary_b);

// What a run's summary says of its averaging (NaN where it says nothing).
struct RunOutcome {
  double sfd_time = std::numeric_limits<double>::quiet_NaN();
  double averaging_start = std::numeric_limits<double>::quiet_NaN();
  double averaging_end = std::numeric_limits<double>::quiet_NaN();
  double samples = std::numeric_limits<double>::quiet_NaN();
  bool unsteady = false;
};
RunOutcome run_outcome(const nlohmann::json& summary);

struct RunComparison {
  std::filesystem::path a, b;
  CompareRules rules;
  RunOutcome outcome_a, outcome_b;
  std::vector<DifferingParameter> parameters;
  std::vector<ProfileAgreement> profiles;  // vx, T, phi
  std::vector<ComparedValue> values;
};

// Reads <dir>/summary.json and <dir>/profiles/profile_z.csv of both runs. InputError
// naming the file for a missing or malformed one or a summary without bin_width, and
// naming both bin widths when they differ (bins of different widths are different
// averages).
RunComparison compare_result_dirs(const std::filesystem::path& a, const std::filesystem::path& b,
                                  const CompareRules& rules);

// Markdown: the two runs, the parameters that differ, the profile table, the value table.
std::string format_comparison(const RunComparison& c);

}  // namespace granflow
