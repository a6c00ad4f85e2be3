// The sweep manifest of `granflow reproduce`: the shipped one reads, and each malformed
// manifest is rejected naming its key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "granflow/core/error.hpp"
#include "granflow/io/config.hpp"
#include "granflow/io/sweep_manifest.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

const fs::path kPaper = fs::path(GRANFLOW_TEST_DATA_DIR).parent_path().parent_path() / "examples" / "paper";

TEST(SweepManifest, ThePaperSweepReadsAndEveryConfigParses) {
  const SweepSpec s = load_sweep_manifest(kPaper / "sweep.toml");
  EXPECT_GE(s.runs.size(), 6u);
  EXPECT_GE(s.figures.size(), 3u);
  for (const SweepRun& r : s.runs) EXPECT_NO_THROW(load_config(r.config)) << r.name;
  for (const SweepFigure& f : s.figures)
    for (const std::string& name : f.runs) EXPECT_NE(s.find(name), nullptr) << f.name;
}

// Each geometry runs with the paper's own method under --full (the chute soft-sphere MD,
// the shear cell contact dynamics, as in LMGC90), and under --quick every run is stiff MD
// (quick_shear_cell.toml says why), through the configs `reproduce` executes.
TEST(SweepManifest, FullRunsUseThePapersMethodAndQuickShearCellsMd) {
  const SweepSpec s = load_sweep_manifest(kPaper / "sweep.toml");
  for (const SweepRun& r : s.runs) {
    const Method full = parse_config(sweep_run_config(s, r, false), r.name).run.method;
    EXPECT_EQ(full, r.geometry == "shear_cell" ? Method::contact_dynamics : Method::soft_sphere) << r.name;
    EXPECT_EQ(parse_config(sweep_run_config(s, r, true), r.name).run.method, Method::soft_sphere) << r.name;
  }
}

// Writes a manifest next to a valid config and overlay; returns its path.
fs::path manifest(const std::string& name, const std::string& body) {
  // one directory per test: ctest runs the tests side by side, and each rewrites run.toml
  const fs::path dir = fs::temp_directory_path() / "granflow_sweep_manifest" /
                       ::testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::create_directories(dir);
  std::ofstream(dir / "run.toml") << "[chute]\nn_grains = 10\n";
  std::ofstream(dir / "quick.toml") << "[contact]\nkn = 1e4\n";
  const fs::path file = dir / (name + ".toml");
  std::ofstream(file) << body;
  return file;
}

// The error the manifest raises ("<where>: <message>"), or "accepted".
std::string error_of(const fs::path& file) {
  try {
    load_sweep_manifest(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

constexpr const char* kQuick = "[quick]\nchute = \"quick.toml\"\nshear_cell = \"quick.toml\"\n";
constexpr const char* kRun = "[[run]]\nname = \"a\"\nconfig = \"run.toml\"\ngeometry = \"chute\"\n";
constexpr const char* kFigure = "[[figure]]\nname = \"f\"\ncaption = \"c\"\nruns = [\"a\"]\n";

TEST(SweepManifest, AValidOneReads) {
  const SweepSpec s = load_sweep_manifest(manifest("valid", std::string(kQuick) + kRun + kFigure));
  ASSERT_EQ(s.runs.size(), 1u);
  EXPECT_TRUE(s.runs[0].config.is_absolute());
  EXPECT_TRUE(s.runs[0].quick.empty());
  const SweepSpec own = load_sweep_manifest(manifest("own_quick", std::string(kQuick) + kRun + "quick = \"quick.toml\"\n" + kFigure));
  EXPECT_EQ(own.runs[0].quick.filename(), "quick.toml");
  EXPECT_TRUE(own.runs[0].quick.is_absolute());
}

TEST(SweepManifest, EachMalformedOneNamesItsKey) {
  const std::string q = kQuick, r = kRun, f = kFigure;
  const struct {
    const char* name;
    std::string body;
    std::string where;
  } cases[] = {
      {"no_quick", r + f, "granflow_sweep_manifest"},
      {"unknown_top", q + r + f + "[extra]\n", "unknown_top.toml: extra: unknown key"},
      {"quick_not_a_table", "quick = 5\n" + r + f, "quick: must be a table ([quick])"},
      {"run_not_tables", "run = 5\n" + q + f, "run: must be an array of tables ([[run]])"},
      {"no_run", q + f, "run: needs at least one [[run]]"},
      {"unknown_run_key", q + r + "seed = 3\n" + f, "run[0].seed"},
      {"missing_config", q + "[[run]]\nname = \"a\"\ngeometry = \"chute\"\n" + f, "run[0].config"},
      {"absent_file", q + "[[run]]\nname = \"a\"\nconfig = \"nope.toml\"\ngeometry = \"chute\"\n" + f, "run[0].config"},
      {"absent_run_quick", q + r + "quick = \"nope.toml\"\n" + f, "run[0].quick"},
      {"run_quick_not_a_string", q + r + "quick = 3\n" + f, "run[0].quick"},
      {"bad_geometry", q + "[[run]]\nname = \"a\"\nconfig = \"run.toml\"\ngeometry = \"silo\"\n" + f, "run[0].geometry"},
      {"duplicate", q + r + r + f, "run[1].name"},
      {"unknown_figure_run", q + r + "[[figure]]\nname = \"f\"\ncaption = \"c\"\nruns = [\"b\"]\n", "figure[0].runs"},
      {"no_figure", q + r, "figure"},
      {"name_leaves_the_output", q + "[[run]]\nname = \"../../a\"\nconfig = \"run.toml\"\ngeometry = \"chute\"\n" + f,
       "run[0].name"},
      {"hidden_name", q + "[[run]]\nname = \".a\"\nconfig = \"run.toml\"\ngeometry = \"chute\"\n" + f, "run[0].name"},
      {"figure_name_with_a_slash", q + r + "[[figure]]\nname = \"x/f\"\ncaption = \"c\"\nruns = [\"a\"]\n",
       "figure[0].name"},
  };
  for (const auto& c : cases) {
    const std::string got = error_of(manifest(c.name, c.body));
    EXPECT_NE(got.find(c.where), std::string::npos) << c.name << ": " << got;
  }
}

}  // namespace
}  // namespace granflow
