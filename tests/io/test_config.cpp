// The TOML config reader and writer (io/config) and the range checks it ends with
// (run/validate_spec): every malformed input must name the key (or file:line:col) at fault.
#include "granflow/io/config.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <ostream>
#include <string>

#include "granflow/core/error.hpp"
#include "granflow/run/validate_spec.hpp"

namespace granflow {
namespace {

// Every field, compared exactly: a round trip must not move a double by even one ulp.
void expect_same(const SimulationSpec& a, const SimulationSpec& b) {
  EXPECT_EQ(a.run.seed, b.run.seed);
  EXPECT_EQ(a.run.duration, b.run.duration);
  EXPECT_EQ(a.run.dt_divisor, b.run.dt_divisor);
  EXPECT_EQ(a.run.guard_interval, b.run.guard_interval);
  EXPECT_EQ(a.contact.kn, b.contact.kn);
  EXPECT_EQ(a.contact.en, b.contact.en);
  EXPECT_EQ(a.contact.kt_over_kn, b.contact.kt_over_kn);
  EXPECT_EQ(a.contact.mu_pp, b.contact.mu_pp);
  EXPECT_EQ(a.contact.mu_pw, b.contact.mu_pw);
  EXPECT_EQ(a.neighbor.skin, b.neighbor.skin);
  EXPECT_EQ(a.neighbor.sort_every, b.neighbor.sort_every);
  EXPECT_EQ(a.neighbor.skin_max, b.neighbor.skin_max);
  EXPECT_EQ(a.neighbor.rebuild_steps, b.neighbor.rebuild_steps);
  EXPECT_EQ(a.chute.n_grains, b.chute.n_grains);
  EXPECT_EQ(a.chute.theta_deg, b.chute.theta_deg);
  EXPECT_EQ(a.chute.lx, b.chute.lx);
  EXPECT_EQ(a.chute.width, b.chute.width);
  EXPECT_EQ(a.chute.d_min, b.chute.d_min);
  EXPECT_EQ(a.chute.d_max, b.chute.d_max);
  EXPECT_EQ(a.chute.initial_speed, b.chute.initial_speed);
  EXPECT_EQ(a.chute.base.pour_layers, b.chute.base.pour_layers);
  EXPECT_EQ(a.chute.base.pour_kn, b.chute.base.pour_kn);
  EXPECT_EQ(a.chute.base.pour_en, b.chute.base.pour_en);
  EXPECT_EQ(a.chute.base.pour_time, b.chute.base.pour_time);
  EXPECT_EQ(a.chute.base.glue_gap, b.chute.base.glue_gap);
  EXPECT_EQ(a.output.dir, b.output.dir);
  EXPECT_EQ(a.output.thermo_interval, b.output.thermo_interval);
  EXPECT_EQ(a.output.snapshot_interval, b.output.snapshot_interval);
  EXPECT_EQ(a.output.checkpoint_interval, b.output.checkpoint_interval);
  EXPECT_EQ(a.output.progress, b.output.progress);
  EXPECT_EQ(a.safety.max_overlap_fraction, b.safety.max_overlap_fraction);
  EXPECT_EQ(a.safety.max_speed, b.safety.max_speed);
  EXPECT_EQ(a.run.scene, b.run.scene);
  EXPECT_EQ(a.run.method, b.run.method);
  const ShearCellSpec &c = a.shear_cell, &d = b.shear_cell;
  EXPECT_EQ(c.n_grains, d.n_grains);
  EXPECT_EQ(c.lx, d.lx);
  EXPECT_EQ(c.width, d.width);
  EXPECT_EQ(c.d_min, d.d_min);
  EXPECT_EQ(c.d_max, d.d_max);
  EXPECT_EQ(c.en, d.en);
  EXPECT_EQ(c.wall_velocity, d.wall_velocity);
  EXPECT_EQ(c.top_mass, d.top_mass);
  EXPECT_EQ(c.initial_speed, d.initial_speed);
  EXPECT_EQ(c.top_gap, d.top_gap);
  EXPECT_EQ(c.walls.pour_layers, d.walls.pour_layers);
  EXPECT_EQ(c.walls.pour_kn, d.walls.pour_kn);
  EXPECT_EQ(c.walls.pour_en, d.walls.pour_en);
  EXPECT_EQ(c.walls.pour_time, d.walls.pour_time);
  EXPECT_EQ(c.walls.glue_gap, d.walls.glue_gap);
}

// A valid spec with every field away from its default, and doubles that need all 17
// significant digits (0.1 + 0.2, 1/3, ...) so a lossy writer would be caught.
SimulationSpec unusual_spec() {
  SimulationSpec s;
  s.run.seed = 9'007'199'254'740'993;  // 2^53 + 1: not representable as a double
  s.run.duration = 0.1 + 0.2;
  s.run.dt_divisor = 77;
  s.run.guard_interval = 1.0 / 3.0;
  s.contact.kn = 2.0e5 / 3.0;
  s.contact.en = 0.7 + 1e-16;
  s.contact.kt_over_kn = 2.0 / 7.0 + 1e-12;
  s.contact.mu_pp = 0.0;
  s.contact.mu_pw = 1.0 / 7.0;
  s.neighbor.skin = 0.123456789012345678;
  s.neighbor.sort_every = 0;
  s.neighbor.skin_max = 0.5;
  s.neighbor.rebuild_steps = 7;
  s.chute.n_grains = 123'457;
  s.chute.theta_deg = 89.999999999999986;
  s.chute.lx = 40.0;
  s.chute.width = 1e1 / 3.0 + 5;
  s.chute.d_min = 0.9;
  s.chute.d_max = 1.1000000000000001;
  s.chute.initial_speed = 0.0;
  s.chute.base.pour_layers = 3.5;
  s.chute.base.pour_kn = 1.0e-300 + 2e4;
  s.chute.base.pour_en = 1.0;
  s.chute.base.pour_time = 1e-7;
  s.chute.base.glue_gap = 5e-324;  // smallest subnormal: still > 0
  s.output.dir = "runs/\"quoted\" \\ back\tslash\nnew line é \x7f end";
  s.output.thermo_interval = 2.5e-3;
  s.output.snapshot_interval = 0.0;
  s.output.checkpoint_interval = 1e300;
  s.output.progress = ProgressMode::lines;
  s.safety.max_overlap_fraction = 1.0;
  s.safety.max_speed = 123.456;
  s.run.scene = SceneKind::shear_cell;
  s.shear_cell.n_grains = 4321;
  s.shear_cell.lx = 12.0 + 1.0 / 3.0;
  s.shear_cell.width = 7.5;
  s.shear_cell.d_min = 0.95;
  s.shear_cell.d_max = 1.05;
  s.shear_cell.en = 0.1 + 0.2;
  s.shear_cell.wall_velocity = -0.7;
  s.shear_cell.top_mass = 0.2;
  s.shear_cell.initial_speed = 3.25;
  s.shear_cell.top_gap = 0.0;
  s.shear_cell.walls.pour_layers = 2.25;
  s.shear_cell.walls.pour_kn = 3e4;
  s.shear_cell.walls.pour_en = 0.45;
  s.shear_cell.walls.pour_time = 6.5;
  s.shear_cell.walls.glue_gap = 0.07;
  return s;
}

TEST(Config, EmptyInputGivesAllDefaults) {
  expect_same(parse_config("", "empty.toml"), SimulationSpec{});
  expect_same(parse_config("# only a comment\n\n", "comment.toml"), SimulationSpec{});
  expect_same(parse_config("[run]\n[chute.base]\n", "empty_tables.toml"), SimulationSpec{});
}

TEST(Config, HandWrittenValuesAreRead) {
  const SimulationSpec s = parse_config(R"(
[run]
seed = 42
duration = 20          # an integer is accepted for a float key
[contact]
kn = 2e5
[chute]
n_grains = 500
theta_deg = 25.5
base = { pour_layers = 1.5 }
[output]
dir = "out/a"
progress = "none"
[safety]
max_overlap = 0.05
)",
                                        "hand.toml");
  EXPECT_EQ(s.run.seed, 42u);
  EXPECT_EQ(s.run.duration, 20.0);
  EXPECT_EQ(s.contact.kn, 2e5);
  EXPECT_EQ(s.chute.n_grains, 500u);
  EXPECT_EQ(s.chute.theta_deg, 25.5);
  EXPECT_EQ(s.chute.base.pour_layers, 1.5);
  EXPECT_EQ(s.output.dir, "out/a");
  EXPECT_EQ(s.output.progress, ProgressMode::none);
  EXPECT_EQ(s.safety.max_overlap_fraction, 0.05);
  EXPECT_EQ(s.chute.lx, ChuteSpec{}.lx);  // untouched keys keep their defaults
}

TEST(Config, SceneMethodAndShearCellAreRead) {
  const SimulationSpec s = parse_config(R"(
[run]
scene = "shear_cell"
method = "soft_sphere"
[shear_cell]
n_grains = 800
wall_velocity = 2
top_mass = 0.2
walls = { pour_time = 3.0 }
)",
                                        "shear.toml");
  EXPECT_EQ(s.run.scene, SceneKind::shear_cell);
  EXPECT_EQ(s.run.method, Method::soft_sphere);
  EXPECT_EQ(s.shear_cell.n_grains, 800u);
  EXPECT_EQ(s.shear_cell.wall_velocity, 2.0);
  EXPECT_EQ(s.shear_cell.top_mass, 0.2);
  EXPECT_EQ(s.shear_cell.walls.pour_time, 3.0);
  EXPECT_EQ(s.shear_cell.lx, 20.0);  // the paper's defaults
  EXPECT_EQ(s.shear_cell.width, 10.0);
  EXPECT_EQ(s.shear_cell.d_min, 0.9);
  EXPECT_EQ(s.shear_cell.d_max, 1.1);
  EXPECT_EQ(parse_config("", "empty.toml").run.scene, SceneKind::chute);
  EXPECT_EQ(parse_config("", "empty.toml").run.method, Method::soft_sphere);
}

TEST(Config, EveryProgressModeIsRead) {
  EXPECT_EQ(parse_config("output.progress = \"auto\"", "p").output.progress, ProgressMode::automatic);
  EXPECT_EQ(parse_config("output.progress = \"bar\"", "p").output.progress, ProgressMode::bar);
  EXPECT_EQ(parse_config("output.progress = \"lines\"", "p").output.progress, ProgressMode::lines);
  EXPECT_EQ(parse_config("output.progress = \"none\"", "p").output.progress, ProgressMode::none);
}

TEST(Config, FullConfigRoundTripsExactly) {
  const SimulationSpec original = unusual_spec();
  ASSERT_NO_THROW(validate_spec(original));
  const std::string text = to_toml(original);
  SimulationSpec parsed;
  ASSERT_NO_THROW(parsed = parse_config(text, "roundtrip.toml")) << text;
  expect_same(parsed, original);
  EXPECT_EQ(to_toml(parsed), text);
}

TEST(Config, DefaultsRoundTripAndEveryTableIsWritten) {
  const std::string text = to_toml(SimulationSpec{});
  for (const char* table : {"[run]", "[contact]", "[neighbor]", "[chute]", "[chute.base]", "[shear_cell]",
                            "[shear_cell.walls]", "[output]", "[safety]"}) {
    EXPECT_NE(text.find(table), std::string::npos) << table;
  }
  // An integral double stays a TOML float; 17 digits are written.
  EXPECT_NE(text.find("duration = 10.0"), std::string::npos) << text;
  EXPECT_NE(text.find("skin = 0.20000000000000001"), std::string::npos) << text;
  expect_same(parse_config(text, "defaults.toml"), SimulationSpec{});
}

// Contact dynamics has no dashpot and takes a loaded body's mass into its local solve: a
// tiny e_n and a lid lighter than a grain are soft-sphere limits only.
TEST(Config, ContactDynamicsAcceptsWhatTheSoftSphereStepCannotResolve) {
  const SimulationSpec s = parse_config(
      "[run]\nmethod = \"contact_dynamics\"\nscene = \"shear_cell\"\n[contact]\nen = 1e-20\n[shear_cell]\n"
      "en = 1e-20\ntop_mass = 1e-6\n",
      "cd.toml");
  EXPECT_EQ(s.shear_cell.top_mass, 1e-6);
  EXPECT_EQ(s.contact.en, 1e-20);
}

// [contact_dynamics.shadow] differs from [contact_dynamics] only where it says so: given, it
// is on, and each loop setting it leaves out is the run's own, not the library default.
TEST(Config, ShadowTakesTheRunsLoopSettingsItDoesNotSet) {
  const SimulationSpec s = parse_config(
      "[run]\nmethod = \"contact_dynamics\"\n[contact_dynamics]\nrelaxation = 1.8\nmax_iterations = 500\n"
      "check_every = 4\nfocus_sweeps = 3\n[contact_dynamics.shadow]\nfocus_fraction = 0.08\nrelaxation = 1.5\n",
      "shadow.toml");
  const ShadowSolve& h = s.contact_dynamics.shadow;
  EXPECT_TRUE(h.enabled);
  EXPECT_EQ(h.relaxation, 1.5);
  EXPECT_EQ(h.focus_fraction, 0.08);
  EXPECT_EQ(h.max_iterations, 500);
  EXPECT_EQ(h.check_every, 4);
  EXPECT_EQ(h.focus_sweeps, 3);
  EXPECT_EQ(h.tolerance, s.contact_dynamics.tolerance);
  const ContactDynamicsSettings merged = shadow_settings(s.contact_dynamics);
  EXPECT_EQ(merged.relaxation, 1.5);
  EXPECT_EQ(merged.focus_fraction, 0.08);
  EXPECT_EQ(merged.order, s.contact_dynamics.order) << "the order is the step's";
  EXPECT_FALSE(merged.shadow.enabled) << "a shadow has no shadow";
  // every key of the shadow apart from the run's, so that a key read into the wrong field shows
  const SimulationSpec all = parse_config(
      "[run]\nmethod = \"contact_dynamics\"\n[contact_dynamics.shadow]\ntolerance = 1e-5\nnorm = \"Maxm\"\n"
      "check_every = 7\nmax_iterations = 777\nrelaxation = 1.25\nfocus_fraction = 0.3\nfocus_sweeps = 5\n"
      "focus_relaxation = 1.1\n",
      "all.toml");
  const ShadowSolve& a = all.contact_dynamics.shadow;
  EXPECT_EQ(a.tolerance, 1e-5);
  EXPECT_EQ(a.norm, CdNorm::Maxm);
  EXPECT_EQ(a.check_every, 7);
  EXPECT_EQ(a.max_iterations, 777);
  EXPECT_EQ(a.relaxation, 1.25);
  EXPECT_EQ(a.focus_fraction, 0.3);
  EXPECT_EQ(a.focus_sweeps, 5);
  EXPECT_EQ(a.focus_relaxation, 1.1);
  const std::string text = to_toml(all);
  const SimulationSpec back = parse_config(text, "again.toml");
  EXPECT_EQ(to_toml(back), text) << "every shadow key round-trips";
  EXPECT_EQ(back.contact_dynamics.shadow.max_iterations, 777);
  EXPECT_EQ(back.contact_dynamics.shadow.focus_relaxation, 1.1);
  EXPECT_NE(text.find("[contact_dynamics.shadow]\nenabled = true"), std::string::npos) << text;
  EXPECT_EQ(to_toml(parse_config(to_toml(s), "again2.toml")), to_toml(s));

  // Without the table the written config holds a shadow like the run, switched off, so
  // that switching it on in a copy of that file compares nothing but what one then edits.
  const SimulationSpec none = parse_config("[contact_dynamics]\nrelaxation = 1.8\nmax_iterations = 500\n", "none.toml");
  EXPECT_FALSE(none.contact_dynamics.shadow.enabled);
  EXPECT_EQ(none.contact_dynamics.shadow.relaxation, 1.8);
  EXPECT_EQ(none.contact_dynamics.shadow.max_iterations, 500);

  // the shadow's table written before [contact_dynamics]: it still inherits the run's values
  const SimulationSpec first = parse_config(
      "[contact_dynamics.shadow]\nfocus_fraction = 0.08\n[contact_dynamics]\nrelaxation = 1.8\nmax_iterations = 500\n",
      "first.toml");
  EXPECT_TRUE(first.contact_dynamics.shadow.enabled);
  EXPECT_EQ(first.contact_dynamics.shadow.relaxation, 1.8);
  EXPECT_EQ(first.contact_dynamics.shadow.max_iterations, 500);
  EXPECT_EQ(first.contact_dynamics.shadow.focus_fraction, 0.08);

  const SimulationSpec off =
      parse_config("[contact_dynamics.shadow]\nenabled = false\nrelaxation = 1.2\n", "off.toml");
  EXPECT_FALSE(off.contact_dynamics.shadow.enabled);
  EXPECT_FALSE(parse_config("", "none.toml").contact_dynamics.shadow.enabled);
}

TEST(Config, UnknownKeyListsValidKeysAndSuggestsTheNearest) {
  try {
    parse_config("[chute]\nthetadeg = 30\n", "typo.toml");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "chute.thetadeg");
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown key"), std::string::npos) << what;
    EXPECT_NE(what.find("did you mean 'theta_deg'"), std::string::npos) << what;
    for (const char* key : {"n_grains", "lx", "width", "d_min", "d_max", "initial_speed", "base"}) {
      EXPECT_NE(what.find(key), std::string::npos) << key << " not listed in: " << what;
    }
    EXPECT_NE(what.find("typo.toml:2:"), std::string::npos) << what;
  }
}

TEST(Config, RangeErrorNamesValueRangeAndPlace) {
  try {
    parse_config("[chute]\n\ntheta_deg = 95\n", "steep.toml");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "chute.theta_deg");
    const std::string what = e.what();
    EXPECT_NE(what.find("95"), std::string::npos) << what;
    EXPECT_NE(what.find("[0, 90)"), std::string::npos) << what;
    EXPECT_NE(what.find("steep.toml:3:"), std::string::npos) << what;
  }
}

TEST(Config, ValidateSpecRejectsWhatTomlCannotExpress) {
  SimulationSpec s;
  s.run.seed = std::numeric_limits<std::uint64_t>::max();  // beyond TOML's signed 64-bit integers
  try {
    validate_spec(s);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "run.seed");
  }
  s = SimulationSpec{};
  s.output.progress = static_cast<ProgressMode>(17);
  try {
    validate_spec(s);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "output.progress");
  }
}

TEST(Config, LoadConfigReadsAFile) {
  const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) / "granflow_test_config_ok.toml";
  {
    std::ofstream out(file);
    out << "[run]\nseed = 7\n\n[chute]\nn_grains = 12\n";
  }
  const SimulationSpec s = load_config(file);
  EXPECT_EQ(s.run.seed, 7u);
  EXPECT_EQ(s.chute.n_grains, 12u);
  std::filesystem::remove(file);
}

TEST(Config, LoadConfigOfAMissingFileNamesThePath) {
  const std::filesystem::path file =
      std::filesystem::path(::testing::TempDir()) / "granflow_no_such_dir" / "missing_config.toml";
  try {
    load_config(file);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), file.string());
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(Config, LoadConfigSyntaxErrorNamesFileAndLine) {
  const std::filesystem::path file = std::filesystem::path(::testing::TempDir()) / "granflow_test_config_bad.toml";
  {
    std::ofstream out(file);
    out << "[run]\nseed = 7\nduration = = 3\n";
  }
  try {
    load_config(file);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().rfind(file.string() + ":3:", 0), 0u) << e.where();
  }
  std::filesystem::remove(file);
}

// ---- Malformed inputs, table-driven ------------------------------------------------------

struct BadCase {
  const char* name;        // test name suffix
  const char* toml;        // the whole config
  const char* where;       // expected where(), or its "file:line:" start when syntax is true
  const char* message;     // a piece the message must contain
  bool syntax = false;     // a TOML syntax error: where() is "bad.toml:line:col"
};

// Names the case in failure output instead of dumping the struct's bytes.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class MalformedConfig : public ::testing::TestWithParam<BadCase> {};

TEST_P(MalformedConfig, ThrowsInputErrorNamingTheKey) {
  const BadCase& c = GetParam();
  try {
    parse_config(c.toml, "bad.toml");
    FAIL() << "accepted:\n" << c.toml;
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (c.syntax) {
      EXPECT_EQ(e.where().rfind(c.where, 0), 0u) << "where() = " << e.where() << ", expected to start with " << c.where;
      EXPECT_NE(what.find(c.where), std::string::npos) << "line number missing from: " << what;
    } else {
      EXPECT_EQ(e.where(), c.where) << what;
    }
    EXPECT_NE(what.find(c.message), std::string::npos) << "'" << c.message << "' missing from: " << what;
  }
}

const BadCase bad_cases[] = {
    // Names that do not exist.
    {"UnknownKey", "[chute]\nthetadeg = 30\n", "chute.thetadeg", "unknown key"},
    {"UnknownTable", "[physics]\ng = 9.81\n", "physics", "unknown key"},
    {"MisspelledTable", "[chutes]\nn_grains = 10\n", "chutes", "did you mean 'chute'"},
    {"MisspelledSubTable", "[chute.bse]\npour_kn = 1e4\n", "chute.bse", "did you mean 'base'"},
    {"UnknownKeyInSubTable", "[chute.base]\npour_k = 1e4\n", "chute.base.pour_k", "valid keys: pour_layers"},
    {"UnknownKeyInInlineTable", "chute = { base = { layers = 2.0 } }\n", "chute.base.layers", "unknown key"},
    {"UnknownDottedKey", "run.sed = 4\n", "run.sed", "did you mean 'seed'"},
    {"TopLevelValue", "seed = 3\n[run]\nduration = 1.0\n", "seed", "at the top level"},
    {"SafetyFieldNameIsShort", "[safety]\nmax_overlap_fraction = 0.1\n", "safety.max_overlap_fraction",
     "unknown key"},
    // Wrong types.
    {"TableGivenAsValue", "run = 5\n", "run", "expected table, found integer"},
    {"ArrayOfTables", "[[run]]\nseed = 1\n", "run", "expected table, found array"},
    {"StringForFloat", "[contact]\nkn = \"stiff\"\n", "contact.kn", "expected float, found string"},
    {"BoolForFloat", "[contact]\nen = true\n", "contact.en", "expected float, found boolean"},
    {"BoolForInteger", "[run]\ndt_divisor = false\n", "run.dt_divisor", "expected integer, found boolean"},
    {"FloatForInteger", "[chute]\nn_grains = 1.5e4\n", "chute.n_grains", "expected integer, found float"},
    {"IntegralFloatForInteger", "[run]\nseed = 3.0\n", "run.seed", "expected integer, found float"},
    {"ArrayForFloat", "[chute]\ntheta_deg = [30.0]\n", "chute.theta_deg", "found array"},
    {"DateForFloat", "[run]\nduration = 1979-05-27\n", "run.duration", "found date"},
    {"IntegerForString", "[output]\ndir = 3\n", "output.dir", "expected string, found integer"},
    {"IntegerForProgress", "[output]\nprogress = 1\n", "output.progress", "expected string"},
    {"UnknownProgress", "[output]\nprogress = \"fancy\"\n", "output.progress", "\"lines\""},
    {"TableForFloat", "[safety]\nmax_speed = { value = 3.0 }\n", "safety.max_speed", "found table"},
    // Integers out of their field's type.
    {"NegativeSeed", "[run]\nseed = -1\n", "run.seed", "non-negative"},
    {"NegativeGrainCount", "[chute]\nn_grains = -5\n", "chute.n_grains", "non-negative"},
    {"IntegerOverflowsInt", "[run]\ndt_divisor = 3000000000\n", "run.dt_divisor", "3000000000 is far outside the allowed values"},
    // Non-finite values.
    {"NanStiffness", "[contact]\nkn = nan\n", "contact.kn", "nan"},
    {"InfLength", "[chute]\nlx = inf\n", "chute.lx", "inf"},
    {"MinusInfAngle", "[chute]\ntheta_deg = -inf\n", "chute.theta_deg", "-inf"},
    {"NanPourStiffness", "[chute.base]\npour_kn = nan\n", "chute.base.pour_kn", "> 0"},
    {"InfCheckpoint", "[output]\ncheckpoint_interval = +inf\n", "output.checkpoint_interval", ">= 0"},
    // Out of range: [run].
    {"ZeroDuration", "[run]\nduration = 0\n", "run.duration", "> 0"},
    {"DtDivisorTooSmall", "[run]\ndt_divisor = 4\n", "run.dt_divisor", "[5, 100000]"},
    {"DtDivisorTooLarge", "[run]\ndt_divisor = 100001\n", "run.dt_divisor", "100001"},
    {"NegativeGuardInterval", "[run]\nguard_interval = -1\n", "run.guard_interval", "> 0"},
    // [contact].
    {"ZeroStiffness", "[contact]\nkn = 0\n", "contact.kn", "> 0"},
    {"RestitutionAboveOne", "[contact]\nen = 1.5\n", "contact.en", "(0, 1]"},
    {"ZeroRestitution", "[contact]\nen = 0.0\n", "contact.en", "(0, 1]"},
    {"ZeroTangentialRatio", "[contact]\nkt_over_kn = 0.0\n", "contact.kt_over_kn", "(0, 1]"},
    {"NegativeFriction", "[contact]\nmu_pw = -0.1\n", "contact.mu_pw", ">= 0"},
    {"NegativeGrainFriction", "[contact]\nmu_pp = -1e-9\n", "contact.mu_pp", ">= 0"},
    // [neighbor].
    {"SkinOfOneDiameter", "[neighbor]\nskin = 1.0\n", "neighbor.skin", "(0, 1)"},
    {"NegativeSortEvery", "[neighbor]\nsort_every = -1\n", "neighbor.sort_every", ">= 0"},
    {"SkinMaxBelowSkin", "[neighbor]\nskin_max = 0.1\n", "neighbor.skin_max", "[neighbor.skin, 1)"},
    {"SkinMaxOfOneDiameter", "[neighbor]\nskin_max = 1.0\n", "neighbor.skin_max", "[neighbor.skin, 1)"},
    {"ZeroRebuildSteps", "[neighbor]\nskin_max = 0.5\nrebuild_steps = 0\n", "neighbor.rebuild_steps", ">= 1"},
    {"SkinMaxWithContactDynamics", "[run]\nmethod = \"contact_dynamics\"\n[neighbor]\nskin_max = 0.5\n",
     "neighbor.skin_max", "contact_dynamics"},
    {"LxSeesOwnImageAtSkinMax", "[neighbor]\nskin_max = 0.9\n[chute]\nlx = 6.2\n", "chute.lx", "periodic"},
    // [chute].
    {"NoGrains", "[chute]\nn_grains = 0\n", "chute.n_grains", "[1, 50000000]"},
    {"TooManyGrains", "[chute]\nn_grains = 50000001\n", "chute.n_grains", "50000001"},
    {"VerticalChute", "[chute]\ntheta_deg = 90\n", "chute.theta_deg", "[0, 90)"},
    {"NegativeAngle", "[chute]\ntheta_deg = -1\n", "chute.theta_deg", "[0, 90)"},
    {"DminAboveDmax", "[chute]\nd_min = 1.3\n", "chute.d_min", "chute.d_max = 1.2"},
    {"ZeroDmin", "[chute]\nd_min = 0\n", "chute.d_min", "(0, "},
    {"WidthNotAboveDmax", "[chute]\nwidth = 1.2\n", "chute.width", "sidewalls"},
    {"LxSeesOwnImage", "[chute]\nlx = 4.0\n", "chute.lx", "periodic"},
    {"LxBeyondDoublePositions", "[chute]\nlx = 1e300\n", "chute.lx", "<= 1e+08"},
    {"WidthBeyondDoublePositions", "[chute]\nwidth = 2e8\n", "chute.width", "<= 1e+08"},
    {"ShearCellLxBeyondDoublePositions", "[shear_cell]\nlx = 1e9\n", "shear_cell.lx", "<= 1e+08"},
    // The soft-sphere step's resolution (a physics review): a dashpot near critical, and a
    // lid lighter than a grain, are not resolved by dt = t_c / dt_divisor.
    {"EnTooSmallForTheStep", "[contact]\nen = 1e-20\n", "contact.en", "exp(-run.dt_divisor / 2) = 1.39e-11"},
    {"EnTooSmallForACoarseStep", "[run]\ndt_divisor = 5\n[contact]\nen = 0.05\n", "contact.en", "= 0.0821"},
    {"PourEnTooSmall", "[chute.base]\npour_en = 1e-30\n", "chute.base.pour_en", "collisions are not resolved"},
    {"ShearCellEnTooSmall", "[run]\nscene = \"shear_cell\"\n[shear_cell]\nen = 1e-20\n", "shear_cell.en",
     "exp(-run.dt_divisor / 2)"},
    {"LidLighterThanAGrain", "[run]\nscene = \"shear_cell\"\n[shear_cell]\ntop_mass = 1e-6\n", "shear_cell.top_mass",
     "lighter than the lightest grain"},
    {"LxDefaultTooShortForBigGrains", "[chute]\nd_max = 9.0\nwidth = 20.0\n", "chute.lx", "the default"},
    {"NegativeInitialSpeed", "[chute]\ninitial_speed = -0.5\n", "chute.initial_speed", ">= 0"},
    // [chute.base].
    {"ZeroPourLayers", "[chute.base]\npour_layers = 0\n", "chute.base.pour_layers", "> 0"},
    {"ZeroPourRestitution", "[chute.base]\npour_en = 0\n", "chute.base.pour_en", "(0, 1]"},
    {"ZeroPourTime", "[chute.base]\npour_time = 0.0\n", "chute.base.pour_time", "> 0"},
    {"NegativeGlueGap", "[chute.base]\nglue_gap = -0.01\n", "chute.base.glue_gap", "> 0"},
    // [run] scene and method, [shear_cell].
    {"UnknownScene", "[run]\nscene = \"silo\"\n", "run.scene", "\"chute\", \"shear_cell\""},
    {"UnknownMethod", "[run]\nmethod = \"dem\"\n", "run.method", "\"soft_sphere\", \"contact_dynamics\""},
    {"ContactDynamicsTheta", "[run]\nmethod = \"contact_dynamics\"\n[contact_dynamics]\ntheta = 0.0\n",
     "contact_dynamics.theta", "(0, 1]"},
    {"ShadowRelaxation", "[run]\nmethod = \"contact_dynamics\"\n[contact_dynamics.shadow]\nrelaxation = 2.0\n",
     "contact_dynamics.shadow.relaxation", "(0, 2)"},
    {"ShadowCheckBeyondCap",
     "[run]\nmethod = \"contact_dynamics\"\n[contact_dynamics]\nmax_iterations = 100\n[contact_dynamics.shadow]\n"
     "check_every = 200\n",
     "contact_dynamics.shadow.check_every", "max_iterations"},
    {"ContactDynamicsKeysUnderSoftSphere", "[contact_dynamics]\ndt = -1.0\n", "contact_dynamics.dt", "positive"},
    {"ContactDynamicsNanUnderSoftSphere", "[contact_dynamics]\ntolerance = nan\n", "contact_dynamics.tolerance",
     "nan"},
    {"DisabledShadowRelaxation", "[contact_dynamics.shadow]\nenabled = false\nrelaxation = 2.5\n",
     "contact_dynamics.shadow.relaxation", "(0, 2)"},
    {"ShadowSweepOrder", "[contact_dynamics.shadow]\norder = \"slabs\"\n", "contact_dynamics.shadow.order",
     "unknown key"},
    {"ContactDynamicsAlertBeyondSkin", "[run]\nmethod = \"contact_dynamics\"\n[contact_dynamics]\nalert_distance = 0.3\n",
     "contact_dynamics.alert_distance", "neighbor.skin"},
    {"ContactDynamicsNorm", "[contact_dynamics]\nnorm = \"L2\"\n", "contact_dynamics.norm", "\"Quad\", \"Maxm\""},
    {"ShearCellFromLammpsData", "[run]\nscene = \"shear_cell\"\n[input]\nlammps_data = \"a.data\"\n",
     "input.lammps_data", "shear_cell"},
    {"ShearCellNoGrains", "[shear_cell]\nn_grains = 0\n", "shear_cell.n_grains", "[1, 50000000]"},
    {"ShearCellDminAboveDmax", "[shear_cell]\nd_min = 1.2\n", "shear_cell.d_min", "shear_cell.d_max = 1.1"},
    {"ShearCellNarrow", "[shear_cell]\nwidth = 1.0\n", "shear_cell.width", "sidewalls"},
    {"ShearCellShort", "[shear_cell]\nlx = 3.0\n", "shear_cell.lx", "periodic"},
    {"ShearCellZeroRestitution", "[shear_cell]\nen = 0\n", "shear_cell.en", "(0, 1]"},
    {"ShearCellInfVelocity", "[shear_cell]\nwall_velocity = inf\n", "shear_cell.wall_velocity", "finite"},
    {"ShearCellMasslessTop", "[shear_cell]\ntop_mass = 0.0\n", "shear_cell.top_mass", "> 0"},
    {"ShearCellNegativeGap", "[shear_cell]\ntop_gap = -1\n", "shear_cell.top_gap", ">= 0"},
    {"ShearCellZeroPourTime", "[shear_cell.walls]\npour_time = 0\n", "shear_cell.walls.pour_time", "> 0"},
    {"ShearCellUnknownKey", "[shear_cell]\nM_tilde = 2\n", "shear_cell.M_tilde", "unknown key"},
    // [output] and [safety].
    {"EmptyOutputDir", "[output]\ndir = \"\"\n", "output.dir", "non-empty"},
    {"ZeroThermoInterval", "[output]\nthermo_interval = 0\n", "output.thermo_interval", "> 0"},
    {"NegativeSnapshotInterval", "[output]\nsnapshot_interval = -1.0\n", "output.snapshot_interval", ">= 0"},
    {"OverlapAboveOne", "[safety]\nmax_overlap = 1.5\n", "safety.max_overlap", "(0, 1]"},
    {"ZeroMaxSpeed", "[safety]\nmax_speed = 0\n", "safety.max_speed", "> 0"},
    // TOML syntax errors: where() is file:line:col, and the line is in the message.
    {"MissingValue", "[run]\nseed = 1\nduration = \n", "bad.toml:3:", "syntax error", true},
    {"UnterminatedString", "[output]\n\ndir = \"abc\n", "bad.toml:3:", "syntax error", true},
    {"DuplicateKey", "[run]\nseed = 1\nseed = 2\n", "bad.toml:3:", "syntax error", true},
    {"IntegerTooLargeForToml", "[run]\nseed = 99999999999999999999\n", "bad.toml:2:", "syntax error", true},
    {"UnclosedTableHeader", "[contact]\nkn = 1e6\n[chute\n", "bad.toml:3:", "syntax error", true},
    {"DuplicateTable", "[run]\n[run]\n", "bad.toml:2:", "syntax error", true},
};

INSTANTIATE_TEST_SUITE_P(Config, MalformedConfig, ::testing::ValuesIn(bad_cases),
                         [](const ::testing::TestParamInfo<BadCase>& case_info) { return std::string(case_info.param.name); });

}  // namespace
}  // namespace granflow
