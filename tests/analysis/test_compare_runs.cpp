// compare_runs: two runs' profiles and summaries written here, every number worked out in
// the test from the values it wrote.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "granflow/analysis/compare_runs.hpp"
#include "granflow/core/error.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

TEST(ProfileAgreement, MatchesBinsByZAndMeasuresTheDifference) {
  // A: z = 0.125 … 2.375 (10 bins of 0.25); B: z = 0.625 … 3.125, v = 1.1 v_A + one outlier.
  std::vector<double> za, va, ea, zb, vb, eb;
  for (int k = 0; k < 10; ++k) {
    za.push_back(0.125 + 0.25 * k);
    va.push_back(std::exp(-za.back()));
    ea.push_back(0.01);
  }
  for (int k = 0; k < 11; ++k) {
    zb.push_back(0.625 + 0.25 * k + 1e-9);  // round-off apart from A's grid
    vb.push_back(1.1 * std::exp(-zb.back()));
    eb.push_back(0.02);
  }
  vb[3] = 1.5 * std::exp(-zb[3]);  // z = 1.375: 50 % off
  const std::vector<bool> keep_a(za.size(), true), keep_b(zb.size(), true);
  const ProfileAgreement r = profile_agreement("vx", {za, va, ea, keep_a}, {zb, vb, eb, keep_b});
  // the common bins: z = 0.625 … 2.375, 8 of them
  ASSERT_EQ(r.bins, 8u);
  EXPECT_NEAR(r.median_rel, 0.1, 1e-6);  // seven at 10 %, one at 50 %
  EXPECT_NEAR(r.max_rel, 0.5, 1e-6);
  EXPECT_NEAR(r.max_rel_z, 1.375, 1e-6);
  double chi2 = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double z = 0.625 + 0.25 * k;
    const double d = (k == 3 ? 0.5 : 0.1) * std::exp(-z);
    chi2 += d * d / (0.01 * 0.01 + 0.02 * 0.02);
  }
  EXPECT_NEAR(r.chi2_per_bin, chi2 / 8.0, 1e-6 * chi2);
}

TEST(ProfileAgreement, LeavesOutBinsEitherRunDoesNotKeep) {
  // z = 2.5 is kept by both but holds a NaN, z = 3.0 a zero in A: no ratio, left out
  const std::vector<double> z{0.5, 1.0, 1.5, 2.0, 2.5, 3.0}, a{1.0, 2.0, 4.0, 8.0, std::nan(""), 0.0},
      b{1.0, 2.2, 4.0, 4.0, 1.0, 1.0}, e{0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  const std::vector<bool> keep_a{true, true, true, false, true, true}, keep_b{false, true, true, true, true, true};
  const ProfileAgreement r = profile_agreement("T", {z, a, e, keep_a}, {z, b, e, keep_b});
  ASSERT_EQ(r.bins, 2u);  // z = 1.0 and 1.5
  EXPECT_NEAR(r.median_rel, 0.05, 1e-12);  // the mean of 0.1 and 0
  EXPECT_NEAR(r.max_rel, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(r.max_rel_z, 1.0);
  EXPECT_NEAR(r.chi2_per_bin, (0.2 * 0.2 / 0.02 + 0.0) / 2.0, 1e-12);
}

TEST(ProfileAgreement, NoCommonBinIsNoNumber) {
  const std::vector<double> za{0.5, 1.0}, zb{3.0, 3.5}, v{1.0, 1.0}, e{0.1, 0.1};
  const std::vector<bool> keep{true, true};
  const ProfileAgreement r = profile_agreement("phi", {za, v, e, keep}, {zb, v, e, keep});
  EXPECT_EQ(r.bins, 0u);
  EXPECT_TRUE(std::isnan(r.median_rel));
  EXPECT_TRUE(std::isnan(r.chi2_per_bin));
}

// A shear-cell summary; the soft-sphere run reached its SFD state at t = 90.5, the other at 120.
nlohmann::json summary(const std::string& method, double length, double length_err, bool with_kappa) {
  const double sfd = method == "soft_sphere" ? 90.5 : 120.0;
  nlohmann::json s = {{"geometry", "shear_cell"},
                      {"bin_width", 0.25},
                      {"sfd_time", sfd},
                      {"averaging_start", sfd},
                      {"averaging_end", sfd + 60.0},
                      {"samples", 1200},
                      {"run", {{"method", method}, {"n_grains", method == "soft_sphere" ? 3000 : 10000}, {"width", 10},
                               {"sfd_time", sfd}, {"forces", {{"base_x", 1.0}}}}},
                      {"zones", {{"F", {{"fit", {{"length", {{"value", length}, {"err", length_err}}}, {"bins", 54}}},
                                        {"top", {{"value", 29.0}, {"err", 0.0}}}}}}}};
  if (with_kappa) s["kappa"] = {{"creep", {{"kappa", {{"value", 0.66}, {"err", nullptr}, {"bins", 12}}}}}};
  return s;
}

TEST(ComparedValues, PairsTheQuantitiesOfBothSummaries) {
  const std::vector<ComparedValue> v = compared_values(summary("soft_sphere", -2.88, 0.06, true),
                                                       summary("contact_dynamics", -4.0, 0.08, false));
  ASSERT_EQ(v.size(), 2u);  // kappa.creep.kappa is in A only
  EXPECT_EQ(v[0].key, "zones.F.fit.length");
  EXPECT_DOUBLE_EQ(v[0].a, -2.88);
  EXPECT_DOUBLE_EQ(v[0].a_err, 0.06);
  EXPECT_DOUBLE_EQ(v[0].b, -4.0);
  EXPECT_DOUBLE_EQ(v[0].b_err, 0.08);
  EXPECT_EQ(v[1].key, "zones.F.top");
  const std::vector<ComparedValue> self = compared_values(summary("a", 1, 1, true), summary("a", 1, 1, true));
  ASSERT_EQ(self.size(), 3u);
  EXPECT_EQ(self[0].key, "kappa.creep.kappa");
  EXPECT_TRUE(std::isnan(self[0].a_err));  // null: not determined
}

TEST(DifferingParameters, ListsTheRunKeysThatDiffer) {
  const std::vector<DifferingParameter> p =
      differing_parameters(summary("soft_sphere", 1, 1, false), summary("contact_dynamics", 1, 1, false));
  ASSERT_EQ(p.size(), 2u);  // method and n_grains; width agrees, sfd_time and forces are outcomes
  EXPECT_EQ(p[0].key, "method");
  EXPECT_EQ(p[0].a, "soft_sphere");
  EXPECT_EQ(p[0].b, "contact_dynamics");
  EXPECT_EQ(p[1].key, "n_grains");
  EXPECT_EQ(p[1].a, "3000");
  EXPECT_EQ(p[1].b, "10000");
}

// Removes the directories the test wrote, however the test ends.
struct TempDirs {
  std::vector<fs::path> dirs;
  ~TempDirs() {
    for (const fs::path& d : dirs) fs::remove_all(d);
  }
};

// A result directory with a summary and a profile_z.csv of the given rows (z, phi, vx, T).
fs::path write_run(const std::string& name, const nlohmann::json& s, const std::vector<std::vector<double>>& rows) {
  const fs::path dir = fs::temp_directory_path() / ("granflow_compare_" + std::to_string(::getpid()) + "_" + name);
  fs::create_directories(dir / "profiles");
  std::ofstream(dir / "summary.json") << s.dump(1);
  std::ofstream csv(dir / "profiles" / "profile_z.csv");
  csv << "# profile_z: written by the test\n"
         "z,phi,phi_err,vx,vx_err,T,T_err,gamma_dot,gamma_dot_err\n";
  for (const auto& r : rows) csv << r[0] << "," << r[1] << ",0.01," << r[2] << ",0.01," << r[3] << ",0.001,0,0\n";
  return dir;
}

TEST(CompareResultDirs, ComparesOnlyInsideThePackingAndAboveTheVelocityFloor) {
  // Rows z, phi, vx, T. A dilute bin (phi 0.1), one creeping in both (vx 1e-4) and one
  // creeping in B only (z = 1.125) are left out of the v_x row; the dense ones count for
  // T and phi. B's phi is 10 % higher at z = 0.375, its T 50 % higher at 0.625.
  const std::vector<std::vector<double>> a{{0.125, 0.1, 1.0, 0.01}, {0.375, 0.6, 0.5, 0.004},
                                           {0.625, 0.6, 0.25, 0.002}, {0.875, 0.6, 1e-4, 0.001},
                                           {1.125, 0.6, 0.1, 0.001}};
  const std::vector<std::vector<double>> b{{0.125, 0.1, 0.9, 0.01}, {0.375, 0.66, 0.55, 0.004},
                                           {0.625, 0.6, 0.25, 0.003}, {0.875, 0.6, 2e-4, 0.001},
                                           {1.125, 0.6, 5e-4, 0.001}};
  TempDirs tmp;
  const fs::path da = tmp.dirs.emplace_back(write_run("a", summary("soft_sphere", -2.88, 0.06, true), a));
  const fs::path db = tmp.dirs.emplace_back(write_run("b", summary("contact_dynamics", -4.0, 0.08, true), b));
  const RunComparison c = compare_result_dirs(da, db, {});
  ASSERT_EQ(c.profiles.size(), 3u);
  EXPECT_EQ(c.profiles[0].column, "vx");
  EXPECT_EQ(c.profiles[0].bins, 2u);  // z = 0.375, 0.625
  EXPECT_NEAR(c.profiles[0].max_rel, 0.1, 1e-12);
  EXPECT_EQ(c.profiles[1].column, "T");
  EXPECT_EQ(c.profiles[1].bins, 4u);  // the dense bins
  EXPECT_NEAR(c.profiles[1].max_rel, 0.5, 1e-12);
  EXPECT_NEAR(c.profiles[1].max_rel_z, 0.625, 1e-12);
  EXPECT_EQ(c.profiles[2].column, "phi");
  EXPECT_EQ(c.profiles[2].bins, 4u);
  EXPECT_NEAR(c.profiles[2].max_rel, 0.1, 1e-12);
  EXPECT_NEAR(c.profiles[2].max_rel_z, 0.375, 1e-12);
  EXPECT_DOUBLE_EQ(c.outcome_a.sfd_time, 90.5);
  EXPECT_DOUBLE_EQ(c.outcome_b.averaging_end, 180.0);
  const std::string text = format_comparison(c);
  EXPECT_NE(text.find("SFD at t = 90.5, averaged over t = 90.5 to 150.5 (1200 samples)"), std::string::npos) << text;
  EXPECT_NE(text.find("| method | soft_sphere | contact_dynamics |"), std::string::npos) << text;
  EXPECT_EQ(text.find("| sfd_time |"), std::string::npos) << text;  // an outcome, not a parameter
  EXPECT_NE(text.find("| zones.F.fit.length | -2.88 ± 0.06 | -4 ± 0.08 | -1.12 | 11.2 |"), std::string::npos) << text;
  EXPECT_NE(text.find("| kappa.creep.kappa | 0.66 ± — | 0.66 ± — | 0 | — |"), std::string::npos) << text;
}

TEST(CompareResultDirs, RefusesDifferentBinsAndMissingFiles) {
  const std::vector<std::vector<double>> rows{{0.125, 0.6, 1.0, 0.01}};
  nlohmann::json coarse = summary("soft_sphere", 1, 1, false);
  coarse["bin_width"] = 0.5;
  nlohmann::json unbinned = summary("soft_sphere", 1, 1, false);
  unbinned.erase("bin_width");
  TempDirs tmp;
  const fs::path da = tmp.dirs.emplace_back(write_run("fine", summary("soft_sphere", 1, 1, false), rows));
  const fs::path db = tmp.dirs.emplace_back(write_run("coarse", coarse, rows));
  const fs::path dc = tmp.dirs.emplace_back(write_run("unbinned", unbinned, rows));
  const auto refused = [](const fs::path& a, const fs::path& b) -> std::string {
    try {
      compare_result_dirs(a, b, {});
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string widths = refused(da, db);
  EXPECT_NE(widths.find((db / "summary.json").string() + ": bin_width: 0.5 here against 0.25 in " +
                        (da / "summary.json").string()),
            std::string::npos)
      << widths;
  const std::string none = refused(da, dc);
  EXPECT_NE(none.find((dc / "summary.json").string() + ": bin_width: missing"), std::string::npos) << none;
  const std::string missing = refused(da, da / "missing");
  EXPECT_NE(missing.find((da / "missing" / "summary.json").string()), std::string::npos) << missing;
}

}  // namespace
}  // namespace granflow
