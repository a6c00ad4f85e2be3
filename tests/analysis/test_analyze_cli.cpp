// `granflow analyze` on the synthetic fixtures of tests/data (make_analysis_fixtures.py
// states their known zones): summary.json holds the expected numbers; bad input exits 2
// naming the file and line.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "granflow/io/profile_csv.hpp"

namespace granflow {
namespace {

using nlohmann::json;
using test::fixture_copy;
using test::replace_in;
using test::run_granflow;

json summary_of(const test::fs::path& dir) { return json::parse(std::ifstream(dir / "summary.json")); }
double val(const json& q) { return q.at("value").get<double>(); }
double err(const json& q) { return q.at("err").get<double>(); }

TEST(AnalyzeCli, ChuteSummaryHasTheKnownZones) {
  const auto dir = fixture_copy("analysis_chute", "chute");
  const auto r = run_granflow("analyze " + dir.string(), dir / "log.txt");
  ASSERT_EQ(r.code, 0) << r.output;
  const json s = summary_of(dir);
  EXPECT_EQ(s["geometry"], "chute");
  EXPECT_DOUBLE_EQ(s["sfd_time"].get<double>(), 120.5);
  EXPECT_DOUBLE_EQ(s["averaging_end"].get<double>(), 320.5);
  EXPECT_EQ(s["samples"].get<int>(), 2000);
  const json& z = s["zones"];
  ASSERT_TRUE(z["flow_found"].get<bool>() && z["creep_found"].get<bool>());
  constexpr double h = 0.5;
  EXPECT_NEAR(val(z["B"]["bottom"]), 18.0, std::max(3.0 * err(z["B"]["bottom"]), h / 2));
  EXPECT_NEAR(val(z["B"]["top"]), 30.0, 2 * h);
  EXPECT_NEAR(val(z["D"]["top"]), 15.0, 2 * h);
  const json& ell = z["D"]["fit"]["length"];
  EXPECT_NEAR(val(ell), 2.0, 3.0 * err(ell));
  const json& kc = s["kappa"]["creep"]["kappa"];
  EXPECT_NEAR(val(kc), 1.0, 3.0 * err(kc));
  const json& dagger = s["wall"]["mu_dagger"];
  EXPECT_NEAR(val(dagger), 0.17, 3.0 * err(dagger));
  EXPECT_TRUE(dagger["threshold_reached"].get<bool>());
  // The fixture has no thermo.csv: stationarity unknown, and why.
  EXPECT_TRUE(s["averaging_stationarity"]["stationary"].is_null());
  EXPECT_EQ(s["averaging_stationarity"]["reason"], "no thermo.csv beside profiles/");
  // The per-bin tables it writes.
  const CsvTable k = read_csv_table(dir / "profiles" / "kappa_z.csv");
  EXPECT_EQ(k.rows.size(), 80u);
  const CsvTable psi = read_csv_table(dir / "profiles" / "psi_z.csv");
  ASSERT_EQ(psi.rows.size(), 80u);
  EXPECT_NEAR(psi.numbers("psi").back(), 1.0, 3.0 * psi.numbers("psi_err").back());
  EXPECT_FALSE(test::fs::exists(dir / "summary.json.tmp"));
}

TEST(AnalyzeCli, ShearCellBreakBetweenTheTwoExponentials) {
  const auto dir = fixture_copy("analysis_shear", "shear");
  const auto r = run_granflow("analyze " + dir.string(), dir / "log.txt");
  ASSERT_EQ(r.code, 0) << r.output;
  const json z = summary_of(dir)["zones"];
  EXPECT_EQ(z["regime"], "bottom_localised");
  EXPECT_NEAR(val(z["E"]["top"]), 8.0, 2 * 0.5);
  EXPECT_NEAR(val(z["E"]["fit"]["length"]), -2.0, 3.0 * err(z["E"]["fit"]["length"]));
  EXPECT_NEAR(val(z["F"]["fit"]["length"]), -20.0, 3.0 * err(z["F"]["fit"]["length"]));
  EXPECT_NEAR(val(summary_of(dir)["wall"]["mu_dagger"]), 0.0, 0.005);
}

TEST(AnalyzeCli, MalformedCsvIsRejectedNamingTheLine) {
  const auto dir = fixture_copy("analysis_malformed", "malformed");
  const auto r = run_granflow("analyze " + dir.string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("profile_z.csv:9: column 'vx': '0.1x3' is not a number"), std::string::npos) << r.output;
  EXPECT_FALSE(test::fs::exists(dir / "summary.json"));
}

TEST(AnalyzeCli, RaggedRowAndMissingFileAreRejected) {
  const auto dir = fixture_copy("analysis_chute", "ragged");
  {
    std::ofstream(dir / "profiles" / "wall_z.csv", std::ios::app) << "1.0,both,2.0\n";
  }
  auto r = run_granflow("analyze " + dir.string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("wall_z.csv:244: 3 fields, the header has 19"), std::string::npos) << r.output;
  test::fs::remove(dir / "profiles" / "profile_z.csv");
  r = run_granflow("analyze " + dir.string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("profile_z.csv: cannot open the file"), std::string::npos) << r.output;
}

TEST(AnalyzeCli, BadGeometryInMeasureJson) {
  const auto dir = fixture_copy("analysis_chute", "geometry");
  std::ofstream(dir / "profiles" / "measure.json") << R"({"geometry": "drum"})";
  const auto r = run_granflow("analyze " + dir.string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("measure.json: geometry"), std::string::npos) << r.output;
}

TEST(AnalyzeCli, NonFiniteProfileCellIsRejectedNamingTheLine) {
  const auto dir = fixture_copy("analysis_chute", "nan_cell");
  replace_in(dir / "profiles" / "profile_z.csv", "0.00015989661", "nan");  // vx of the bin at z = 0.75, line 5
  const auto r = run_granflow("analyze " + dir.string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("profile_z.csv:5: column 'vx': 'nan' is not a finite number"), std::string::npos) << r.output;
  EXPECT_FALSE(test::fs::exists(dir / "summary.json"));
}

TEST(AnalyzeCli, RunThatAveragedNothingIsNotAnalysed) {
  const auto dir = fixture_copy("analysis_chute", "no_samples");
  replace_in(dir / "profiles" / "measure.json", "\"samples\": 2000", "\"samples\": 0");
  const auto r = run_granflow("analyze " + dir.string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("measure.json: samples: no profiles were averaged"), std::string::npos) << r.output;
  EXPECT_FALSE(test::fs::exists(dir / "summary.json"));
}

TEST(AnalyzeCli, MissingOrNegativeWallFrictionIsRejected) {
  const auto dir = fixture_copy("analysis_chute", "mu_pw");
  replace_in(dir / "profiles" / "measure.json", "\"mu_pw\": 0.5", "\"mu_pw\": -3");
  auto r = run_granflow("analyze " + dir.string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("measure.json: mu_pw: must be finite and >= 0, got -3"), std::string::npos) << r.output;
  replace_in(dir / "profiles" / "measure.json", ",\n  \"mu_pw\": -3", "");
  r = run_granflow("analyze " + dir.string(), dir / "log.txt");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("measure.json: mu_pw: missing"), std::string::npos) << r.output;
}

// Damaged profiles that would read as a physical result (no bins: no zones found) are
// refused, naming the file and, where there is one, the line.
TEST(AnalyzeCli, ProfilesWithoutBinsOrWithARepeatedBinAreRejected) {
  struct Case {
    const char* name;
    std::function<void(const test::fs::path&)> damage;
    const char* message;
  };
  const auto header_only = [](const test::fs::path& file) {
    std::string text = test::read_text(file), kept;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      kept += line + "\n";
      if (line.rfind('#', 0) != 0) break;  // the header row
    }
    std::ofstream(file) << kept;
  };
  const std::vector<Case> cases = {
      {"no_bins", [&](const auto& d) { header_only(d / "profiles" / "profile_z.csv"); },
       "profile_z.csv: no data rows"},
      {"repeated_bin", [](const auto& d) { replace_in(d / "profiles" / "profile_z.csv", "\n0.75,", "\n0.25,"); },
       "profile_z.csv:5: z does not rise strictly"},
      {"bin_width", [](const auto& d) { replace_in(d / "profiles" / "measure.json", "\"bin_width\": 0.5", "\"bin_width\": -3"); },
       "measure.json: bin_width: must be finite and > 0, got -3"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const auto dir = fixture_copy("analysis_chute", std::string("damaged_") + c.name);
    c.damage(dir);
    const auto r = run_granflow("analyze " + dir.string(), dir / "log.txt");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    EXPECT_FALSE(test::fs::exists(dir / "summary.json"));
  }
}

// The stationarity check reads the run's thermo.csv and, for a run older than the SFD keys
// of measure.json, the SFD window of its config.toml; a thermo.csv it cannot read leaves it
// undetermined with the reason, and the summary is written all the same.
TEST(AnalyzeCli, AveragingStationarityFromThermoAndConfig) {
  const auto dir = fixture_copy("analysis_chute", "stationarity");
  {
    std::ofstream thermo(dir / "thermo.csv");
    thermo << "# units\nstep,time,kinetic_translational,flow_rate\n";
    for (int k = 0; k <= 4000; ++k) thermo << k << ',' << 0.1 * k << ',' << 100.0 + (k % 7) << ',' << 10.0 << '\n';
  }
  std::ofstream(dir / "config.toml") << "[measure]\nsfd_window = 40.0\nsfd_tolerance = 0.1\n";
  ASSERT_EQ(run_granflow("analyze " + dir.string(), dir / "log.txt").code, 0);
  const json s = summary_of(dir)["averaging_stationarity"];
  EXPECT_TRUE(s["stationary"].get<bool>()) << s;
  EXPECT_DOUBLE_EQ(s["sfd_window"].get<double>(), 40.0);
  EXPECT_DOUBLE_EQ(s["tolerance"].get<double>(), 0.1);
  std::ofstream(dir / "thermo.csv") << "step,time,kinetic_translational\n0,0,1\n";
  const auto r = run_granflow("analyze " + dir.string(), dir / "log2.txt");
  ASSERT_EQ(r.code, 0) << r.output;
  const json bad = summary_of(dir)["averaging_stationarity"];
  EXPECT_TRUE(bad["stationary"].is_null());
  EXPECT_NE(bad["reason"].get<std::string>().find("thermo.csv"), std::string::npos) << bad;
}

}  // namespace
}  // namespace granflow
