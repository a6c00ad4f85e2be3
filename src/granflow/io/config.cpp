#include "granflow/io/config.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "granflow/core/error.hpp"
#include "granflow/io/read_file.hpp"
#include "granflow/io/toml_location.hpp"
#include "granflow/run/validate_spec.hpp"

namespace granflow {
namespace {

// ---- The schema: every table and key, read and written by the same list ----------------

// One key: how to fill it from a TOML value and how to write it back as TOML.
struct Field {
  std::string_view key;
  std::string_view note;  // unit or meaning, written as a comment by to_toml
  std::function<void(SimulationSpec&, const toml::node&, const std::string& path)> read;
  std::function<std::string(const SimulationSpec&)> write;
};

struct Section {
  std::string_view path;  // dotted table path, e.g. "chute.base"
  std::vector<Field> fields;
};

std::string_view type_name(toml::node_type t) {
  switch (t) {
    case toml::node_type::table: return "table";
    case toml::node_type::array: return "array";
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

[[noreturn]] void wrong_type(const std::string& path, std::string_view expected, const toml::node& n) {
  std::string hint;
  if (expected == "integer" && n.is_floating_point()) hint = "; write it without a decimal point or exponent";
  throw InputError(path, fmt::format("wrong type: expected {}, found {}{}{}", expected, type_name(n.type()), hint,
                                     toml_location(n.source())));
}

// Floats accept TOML integers too ("kn = 5600000"); booleans and strings are rejected.
void read_value(const toml::node& n, const std::string& path, double& out) {
  if (const auto* f = n.as_floating_point()) {
    out = f->get();
  } else if (const auto* i = n.as_integer()) {
    out = static_cast<double>(i->get());
  } else {
    wrong_type(path, "float", n);
  }
}

// TOML integers are signed 64-bit; each field's own type bounds the value further.
template <class Int>
  requires std::is_integral_v<Int>
void read_value(const toml::node& n, const std::string& path, Int& out) {
  const auto* i = n.as_integer();
  if (i == nullptr) wrong_type(path, "integer", n);
  const std::int64_t v = i->get();
  if constexpr (std::is_unsigned_v<Int>) {
    if (v < 0) {
      throw InputError(path, fmt::format("must be a non-negative integer, got {}{}", v, toml_location(n.source())));
    }
    if (static_cast<std::uint64_t>(v) > std::numeric_limits<Int>::max()) {
      throw InputError(path, fmt::format("{} is too large (at most {}){}", v, std::numeric_limits<Int>::max(),
                                         toml_location(n.source())));
    }
  } else {
    // The type's own bounds are wider than any key's allowed values (validate_spec checks
    // those on the value read), so the message sends the user to them instead of naming
    // the type's range as if it were allowed.
    if (v < std::numeric_limits<Int>::min() || v > std::numeric_limits<Int>::max()) {
      throw InputError(path, fmt::format("{} is far outside the allowed values (docs/config.md lists them){}", v,
                                         toml_location(n.source())));
    }
  }
  out = static_cast<Int>(v);
}

void read_value(const toml::node& n, const std::string& path, std::string& out) {
  const auto* s = n.as_string();
  if (s == nullptr) wrong_type(path, "string", n);
  out = s->get();
}

// Booleans are only TOML's true and false (a non-template overload: bool is no integer key).
void read_value(const toml::node& n, const std::string& path, bool& out) {
  const auto* b = n.as_boolean();
  if (b == nullptr) wrong_type(path, "boolean", n);
  out = b->get();
}

std::string toml_value(bool v) { return v ? "true" : "false"; }

constexpr std::pair<ProgressMode, std::string_view> progress_names[] = {
    {ProgressMode::automatic, "auto"}, {ProgressMode::bar, "bar"}, {ProgressMode::lines, "lines"},
    {ProgressMode::none, "none"}};

void read_value(const toml::node& n, const std::string& path, ProgressMode& out) {
  const auto* s = n.as_string();
  if (s == nullptr) wrong_type(path, "string", n);
  for (const auto& [mode, name] : progress_names) {
    if (s->get() == name) {
      out = mode;
      return;
    }
  }
  throw InputError(path, fmt::format("must be one of \"auto\", \"bar\", \"lines\", \"none\", got \"{}\"{}", s->get(),
                                     toml_location(n.source())));
}

// 17 significant digits identify every binary64 value; ".0" keeps an integral value a
// TOML float. nan and inf print as TOML's own nan, inf and -inf.
std::string toml_value(double x) {
  std::string s = fmt::format("{:.17g}", x);
  if (s.find_first_of(".eni") == std::string::npos) s += ".0";
  return s;
}

template <class Int>
  requires std::is_integral_v<Int>
std::string toml_value(Int v) {
  return fmt::format("{}", v);
}

// A TOML basic string: quote, backslash and control characters escaped, UTF-8 kept as is.
std::string toml_value(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\t': out += "\\t"; break;
      case '\n': out += "\\n"; break;
      case '\f': out += "\\f"; break;
      case '\r': out += "\\r"; break;
      default: {
        const auto byte = static_cast<unsigned char>(c);
        if (byte < 0x20 || byte == 0x7F) {
          out += fmt::format("\\u{:04X}", static_cast<unsigned>(byte));
        } else {
          out += c;
        }
      }
    }
  }
  out += '"';
  return out;
}

std::string toml_value(ProgressMode mode) {
  for (const auto& [m, name] : progress_names) {
    if (m == mode) return toml_value(std::string(name));
  }
  // Only a value cast from an out-of-range integer gets here; validate_spec rejects it, and
  // writing the default keeps the output valid TOML.
  return toml_value(std::string("auto"));
}

// The string values of the enum keys of the LAMMPS interoperability (docs/lammps.md).
constexpr std::pair<LeverArm, std::string_view> lever_arm_names[] = {{LeverArm::mid_overlap, "mid_overlap"},
                                                                     {LeverArm::full_radius, "full_radius"}};
constexpr std::pair<DumpFormat, std::string_view> dump_format_names[] = {
    {DumpFormat::vtu, "vtu"}, {DumpFormat::lammps, "lammps"}, {DumpFormat::both, "both"}};
constexpr std::pair<DumpColumns, std::string_view> dump_columns_names[] = {{DumpColumns::state, "state"},
                                                                           {DumpColumns::forces, "forces"}};

constexpr std::pair<SceneKind, std::string_view> scene_names[] = {{SceneKind::chute, "chute"},
                                                                  {SceneKind::shear_cell, "shear_cell"}};
constexpr std::pair<Method, std::string_view> method_names[] = {{Method::soft_sphere, "soft_sphere"},
                                                                {Method::contact_dynamics, "contact_dynamics"}};

template <class Enum, std::size_t N>
void read_enum(const toml::node& n, const std::string& path, Enum& out, const std::pair<Enum, std::string_view> (&names)[N]) {
  const auto* s = n.as_string();
  if (s == nullptr) wrong_type(path, "string", n);
  std::vector<std::string> quoted;
  for (const auto& [value, name] : names) {
    if (s->get() == name) {
      out = value;
      return;
    }
    quoted.push_back(fmt::format("\"{}\"", name));
  }
  throw InputError(path, fmt::format("must be one of {}, got \"{}\"{}", fmt::join(quoted, ", "), s->get(),
                                     toml_location(n.source())));
}

// An out-of-range value (cast from an integer) writes the first name; validate_spec rejects it.
template <class Enum, std::size_t N>
std::string write_enum(Enum v, const std::pair<Enum, std::string_view> (&names)[N]) {
  for (const auto& [value, name] : names) {
    if (value == v) return toml_value(std::string(name));
  }
  return toml_value(std::string(names[0].second));
}

void read_value(const toml::node& n, const std::string& path, LeverArm& out) { read_enum(n, path, out, lever_arm_names); }
void read_value(const toml::node& n, const std::string& path, DumpFormat& out) {
  read_enum(n, path, out, dump_format_names);
}
void read_value(const toml::node& n, const std::string& path, DumpColumns& out) {
  read_enum(n, path, out, dump_columns_names);
}
void read_value(const toml::node& n, const std::string& path, SceneKind& out) { read_enum(n, path, out, scene_names); }
void read_value(const toml::node& n, const std::string& path, Method& out) { read_enum(n, path, out, method_names); }
constexpr std::pair<CdNorm, std::string_view> cd_norm_names[] = {{CdNorm::Quad, "Quad"}, {CdNorm::Maxm, "Maxm"}};
void read_value(const toml::node& n, const std::string& path, CdNorm& out) { read_enum(n, path, out, cd_norm_names); }
std::string toml_value(CdNorm v) { return write_enum(v, cd_norm_names); }
constexpr std::pair<CdOrder, std::string_view> cd_order_names[] = {
    {CdOrder::RandomColours, "random_colours"}, {CdOrder::Colours, "colours"}, {CdOrder::Slabs, "slabs"}};
void read_value(const toml::node& n, const std::string& path, CdOrder& out) { read_enum(n, path, out, cd_order_names); }
std::string toml_value(CdOrder v) { return write_enum(v, cd_order_names); }
std::string toml_value(SceneKind v) { return write_enum(v, scene_names); }
std::string toml_value(Method v) { return write_enum(v, method_names); }
std::string toml_value(LeverArm v) { return write_enum(v, lever_arm_names); }
std::string toml_value(DumpFormat v) { return write_enum(v, dump_format_names); }
std::string toml_value(DumpColumns v) { return write_enum(v, dump_columns_names); }

// A list of atom types: a TOML array of integers, each checked as an int.
void read_value(const toml::node& n, const std::string& path, std::vector<int>& out) {
  const auto* a = n.as_array();
  if (a == nullptr) wrong_type(path, "array", n);
  std::vector<int> values;
  for (std::size_t k = 0; k < a->size(); ++k) {
    int v = 0;
    read_value(*a->get(k), fmt::format("{}[{}]", path, k), v);
    values.push_back(v);
  }
  out = std::move(values);
}
std::string toml_value(const std::vector<int>& v) { return fmt::format("[{}]", fmt::join(v, ", ")); }

// access is a generic lambda returning a reference to the field, for a const spec when
// writing and a mutable one when reading.
template <class Access>
Field field(std::string_view key, std::string_view note, Access access) {
  return Field{key, note,
               [access](SimulationSpec& s, const toml::node& n, const std::string& path) {
                 read_value(n, path, access(s));
               },
               [access](const SimulationSpec& s) { return toml_value(access(s)); }};
}

// The notes of the loop settings' keys (CdLoopSettings), in loop_fields' order.
using LoopNotes = std::array<std::string_view, 8>;
constexpr LoopNotes kRunLoopNotes = {
    "NLGS convergence tolerance (LMGC90 norms)",
    "convergence norm: \"Quad\" or \"Maxm\"",
    "sweeps between convergence checks",
    "sweep cap per step (a capped step is counted)",
    "omega of the projected SOR step, (0, 2); backs off while it overshoots",
    "fraction of the contacts, those of largest error, solved again after each sweep (0: none)",
    "extra solves of the focus contacts per sweep",
    "omega of the focus solves, (0, 2)"};
constexpr LoopNotes kShadowLoopNotes = {
    "the shadow's tolerance",      "the shadow's norm",           "the shadow's sweeps between checks",
    "the shadow's sweep cap",      "the shadow's omega",          "the shadow's focus fraction",
    "the shadow's focus sweeps",   "the shadow's focus omega"};

// The keys of the loop settings of the CdLoopSettings that `loop` (a generic lambda, as
// `access` of field()) returns: written once for [contact_dynamics] and its shadow.
template <class Loop>
std::vector<Field> loop_fields(Loop loop, const LoopNotes& note) {
  return {field("tolerance", note[0], [loop](auto& s) -> auto& { return loop(s).tolerance; }),
          field("norm", note[1], [loop](auto& s) -> auto& { return loop(s).norm; }),
          field("check_every", note[2], [loop](auto& s) -> auto& { return loop(s).check_every; }),
          field("max_iterations", note[3], [loop](auto& s) -> auto& { return loop(s).max_iterations; }),
          field("relaxation", note[4], [loop](auto& s) -> auto& { return loop(s).relaxation; }),
          field("focus_fraction", note[5], [loop](auto& s) -> auto& { return loop(s).focus_fraction; }),
          field("focus_sweeps", note[6], [loop](auto& s) -> auto& { return loop(s).focus_sweeps; }),
          field("focus_relaxation", note[7], [loop](auto& s) -> auto& { return loop(s).focus_relaxation; })};
}

// The fields of `parts`, in order.
std::vector<Field> joined(std::initializer_list<std::vector<Field>> parts) {
  std::vector<Field> out;
  for (const std::vector<Field>& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

const std::vector<Section>& schema() {
  static const std::vector<Section> sections = {
      {"run",
       {field("scene", "geometry: \"chute\" ([chute]) or \"shear_cell\" ([shear_cell])",
              [](auto& s) -> auto& { return s.run.scene; }),
        field("method", "solver: \"soft_sphere\" or \"contact_dynamics\" ([contact_dynamics])",
              [](auto& s) -> auto& { return s.run.method; }),
        field("seed", "seeds every random choice", [](auto& s) -> auto& { return s.run.seed; }),
        field("duration", "simulated time, sqrt(<d>/g)", [](auto& s) -> auto& { return s.run.duration; }),
        field("dt_divisor", "dt = t_c / dt_divisor", [](auto& s) -> auto& { return s.run.dt_divisor; }),
        field("guard_interval", "last-good-state copy interval, sqrt(<d>/g)",
              [](auto& s) -> auto& { return s.run.guard_interval; })}},
      {"contact",
       {field("kn", "normal stiffness, m g/<d>", [](auto& s) -> auto& { return s.contact.kn; }),
        field("en", "normal restitution", [](auto& s) -> auto& { return s.contact.en; }),
        field("kt_over_kn", "tangential / normal stiffness", [](auto& s) -> auto& { return s.contact.kt_over_kn; }),
        field("mu_pp", "grain-grain friction", [](auto& s) -> auto& { return s.contact.mu_pp; }),
        field("mu_pw", "grain-sidewall friction", [](auto& s) -> auto& { return s.contact.mu_pw; }),
        field("lever_arm", "contact point: \"mid_overlap\" (r - delta/2) or \"full_radius\" (r)",
              [](auto& s) -> auto& { return s.lever_arm; })}},
      {"neighbor",
       {field("skin", "Verlet skin, <d>", [](auto& s) -> auto& { return s.neighbor.skin; }),
        field("sort_every", "reorder grains every this many rebuilds (0: never)",
              [](auto& s) -> auto& { return s.neighbor.sort_every; }),
        field("skin_max", "largest skin a fast flow's lists may take, <d> (0: the skin stays neighbor.skin)",
              [](auto& s) -> auto& { return s.neighbor.skin_max; }),
        field("rebuild_steps", "steps a list should last when neighbor.skin_max is set",
              [](auto& s) -> auto& { return s.neighbor.rebuild_steps; })}},
      {"chute",
       {field("n_grains", "flowing grains", [](auto& s) -> auto& { return s.chute.n_grains; }),
        field("theta_deg", "inclination, degrees", [](auto& s) -> auto& { return s.chute.theta_deg; }),
        field("lx", "periodic length along x, <d>", [](auto& s) -> auto& { return s.chute.lx; }),
        field("width", "gap between the sidewalls, <d>", [](auto& s) -> auto& { return s.chute.width; }),
        field("d_min", "smallest diameter, <d>", [](auto& s) -> auto& { return s.chute.d_min; }),
        field("d_max", "largest diameter, <d>", [](auto& s) -> auto& { return s.chute.d_max; }),
        field("initial_speed", "rms initial speed, sqrt(g<d>)", [](auto& s) -> auto& { return s.chute.initial_speed; })}},
      {"chute.base",
       {field("pour_layers", "grains poured = pour_layers * lx * width",
              [](auto& s) -> auto& { return s.chute.base.pour_layers; }),
        field("pour_kn", "stiffness during the pour, m g/<d>", [](auto& s) -> auto& { return s.chute.base.pour_kn; }),
        field("pour_en", "restitution during the pour", [](auto& s) -> auto& { return s.chute.base.pour_en; }),
        field("pour_time", "duration of the pour, sqrt(<d>/g)", [](auto& s) -> auto& { return s.chute.base.pour_time; }),
        field("glue_gap", "glue grains closer than this to z = 0, <d>",
              [](auto& s) -> auto& { return s.chute.base.glue_gap; })}},
      {"shear_cell",
       {field("n_grains", "flowing grains N", [](auto& s) -> auto& { return s.shear_cell.n_grains; }),
        field("lx", "periodic length along x, <d>", [](auto& s) -> auto& { return s.shear_cell.lx; }),
        field("width", "gap between the sidewalls, <d>", [](auto& s) -> auto& { return s.shear_cell.width; }),
        field("d_min", "smallest diameter, <d>", [](auto& s) -> auto& { return s.shear_cell.d_min; }),
        field("d_max", "largest diameter, <d>", [](auto& s) -> auto& { return s.shear_cell.d_max; }),
        field("en", "normal restitution of every contact (replaces contact.en)",
              [](auto& s) -> auto& { return s.shear_cell.en; }),
        field("wall_velocity", "V~ = V / sqrt(g<d>), bottom wall velocity along x",
              [](auto& s) -> auto& { return s.shear_cell.wall_velocity; }),
        field("top_mass", "M~ = M / (N m), top wall mass over the flowing grains' mass",
              [](auto& s) -> auto& { return s.shear_cell.top_mass; }),
        field("initial_speed", "rms initial speed, sqrt(g<d>)",
              [](auto& s) -> auto& { return s.shear_cell.initial_speed; }),
        field("top_gap", "clearance between the insertion lattice and the top wall, <d>",
              [](auto& s) -> auto& { return s.shear_cell.top_gap; })}},
      {"shear_cell.walls",
       {field("pour_layers", "grains poured per bumpy wall = pour_layers * lx * width",
              [](auto& s) -> auto& { return s.shear_cell.walls.pour_layers; }),
        field("pour_kn", "stiffness during the pours, m g/<d>",
              [](auto& s) -> auto& { return s.shear_cell.walls.pour_kn; }),
        field("pour_en", "restitution during the pours", [](auto& s) -> auto& { return s.shear_cell.walls.pour_en; }),
        field("pour_time", "duration of each pour, sqrt(<d>/g)",
              [](auto& s) -> auto& { return s.shear_cell.walls.pour_time; }),
        field("glue_gap", "glue grains closer than this to their plane, <d>",
              [](auto& s) -> auto& { return s.shear_cell.walls.glue_gap; })}},
      {"output",
       {field("dir", "all outputs go here", [](auto& s) -> auto& { return s.output.dir; }),
        field("thermo_interval", "thermo row interval, sqrt(<d>/g)",
              [](auto& s) -> auto& { return s.output.thermo_interval; }),
        field("snapshot_interval", "VTU snapshot interval, sqrt(<d>/g) (0: none)",
              [](auto& s) -> auto& { return s.output.snapshot_interval; }),
        field("checkpoint_interval", "checkpoint interval, sqrt(<d>/g) (0: only at the end)",
              [](auto& s) -> auto& { return s.output.checkpoint_interval; }),
        field("progress", "\"auto\", \"bar\", \"lines\" or \"none\"",
              [](auto& s) -> auto& { return s.output.progress; }),
        field("progress_interval", "progress lines at least this often, wall-clock seconds (0: at tenths only)",
              [](auto& s) -> auto& { return s.output.progress_interval; }),
        field("dump_format", "snapshots: \"vtu\", \"lammps\" (text dump) or \"both\"",
              [](auto& s) -> auto& { return s.output.dump_format; }),
        field("dump_columns", "LAMMPS dump columns: \"state\" or \"forces\" (state + forces, torques)",
              [](auto& s) -> auto& { return s.output.dump_columns; })}},
      {"input",
       {field("lammps_data", "start from this LAMMPS data file (\"\": build the chute)",
              [](auto& s) -> auto& { return s.input.lammps_data; }),
        field("glued_types", "atom types of the data file that are glued grains",
              [](auto& s) -> auto& { return s.input.glued_types; })}},
      {"measure",
       {field("enabled", "profiles, wall stresses and SFD detection", [](auto& s) -> auto& { return s.measure.enabled; }),
        field("sample_interval", "observer sample interval, sqrt(<d>/g)",
              [](auto& s) -> auto& { return s.measure.sample_interval; }),
        field("bin_width", "z bins of profile_z.csv, <d>", [](auto& s) -> auto& { return s.measure.bin_width; }),
        field("yz_bin_height", "z bins of profile_yz.csv, <d>", [](auto& s) -> auto& { return s.measure.yz_bin_height; }),
        field("yz_bins_y", "y bins of profile_yz.csv", [](auto& s) -> auto& { return s.measure.yz_bins_y; }),
        field("wall_bin_height", "z bins of wall_z.csv, <d>", [](auto& s) -> auto& { return s.measure.wall_bin_height; }),
        field("gamma_half_width", "gamma_dot central difference over +- this, <d>",
              [](auto& s) -> auto& { return s.measure.gamma_half_width; }),
        field("sfd_window", "SFD test window, sqrt(<d>/g)", [](auto& s) -> auto& { return s.measure.sfd_window; }),
        field("sfd_tolerance", "relative change allowed over the window",
              [](auto& s) -> auto& { return s.measure.sfd_tolerance; }),
        field("sfd_sigmas", "slope significance, standard errors", [](auto& s) -> auto& { return s.measure.sfd_sigmas; }),
        field("sfd_change_sigmas", "the change's upper bound |b| + this SE_b within the tolerance (0: |b|)",
              [](auto& s) -> auto& { return s.measure.sfd_change_sigmas; }),
        field("averaging_duration", "averaging time after the SFD time, sqrt(<d>/g)",
              [](auto& s) -> auto& { return s.measure.averaging_duration; }),
        field("unsteady_averaging_start", "average anyway from this time if no SFD state by then (0: never), sqrt(<d>/g)",
              [](auto& s) -> auto& { return s.measure.unsteady_averaging_start; })}},
      {"safety",
       {field("max_overlap", "largest overlap, fraction of the smallest diameter",
              [](auto& s) -> auto& { return s.safety.max_overlap_fraction; }),
        field("max_speed", "largest grain speed, sqrt(g<d>)", [](auto& s) -> auto& { return s.safety.max_speed; })}},
      {"contact_dynamics",
       joined({{field("theta", "theta of the Moreau-Jean scheme, (0, 1]",
                      [](auto& s) -> auto& { return s.contact_dynamics.theta; }),
                field("dt", "time step, sqrt(<d>/g)", [](auto& s) -> auto& { return s.contact_dynamics.dt; })},
               loop_fields([](auto& s) -> auto& { return s.contact_dynamics; }, kRunLoopNotes),
               {field("order", "sweep order: \"random_colours\", \"colours\" or \"slabs\"",
                      [](auto& s) -> auto& { return s.contact_dynamics.order; }),
                field("seed", "seed of the random_colours shuffle", [](auto& s) -> auto& { return s.contact_dynamics.seed; }),
                field("alert_distance", "candidate contacts: gap below this, <d>",
                      [](auto& s) -> auto& { return s.contact_dynamics.alert_distance; }),
                field("max_penetration", "blow-up guard on interpenetration, <d>",
                      [](auto& s) -> auto& { return s.contact_dynamics.max_penetration; })}})},
      {"contact_dynamics.shadow",
       joined({{field("enabled", "solve each step again with these loop settings, record its sweeps (on when the table is given)",
                      [](auto& s) -> auto& { return s.contact_dynamics.shadow.enabled; })},
               loop_fields([](auto& s) -> auto& { return s.contact_dynamics.shadow; }, kShadowLoopNotes)})},
  };
  return sections;
}

const Section* find_section(std::string_view path) {
  for (const Section& s : schema()) {
    if (s.path == path) return &s;
  }
  return nullptr;
}

// The names of the tables directly inside `path` ("" is the document root).
std::vector<std::string_view> child_tables(std::string_view path) {
  std::vector<std::string_view> names;
  for (const Section& s : schema()) {
    std::string_view p = s.path;
    if (!path.empty()) {
      if (p.size() <= path.size() + 1 || p.substr(0, path.size()) != path || p[path.size()] != '.') continue;
      p.remove_prefix(path.size() + 1);
    }
    if (p.find('.') == std::string_view::npos) names.push_back(p);
  }
  return names;
}

// Edit distance, to suggest the key a typo was meant to be.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

[[noreturn]] void unknown_key(std::string_view table, std::string_view key, const std::string& path,
                              const toml::source_region& src) {
  std::vector<std::string> valid;
  if (const Section* s = find_section(table)) {
    for (const Field& f : s->fields) valid.emplace_back(f.key);
  }
  for (std::string_view t : child_tables(table)) {
    valid.push_back(fmt::format("{} (table [{}{}{}])", t, table, table.empty() ? "" : ".", t));
  }

  std::string_view best;
  std::size_t best_distance = 3;  // suggest only near misses: at most two edits
  for (const std::string& v : valid) {
    const std::string_view name = std::string_view(v).substr(0, v.find(' '));
    const std::size_t d = edit_distance(key, name);
    if (d < best_distance) {
      best_distance = d;
      best = name;
    }
  }
  const std::string suggestion = best.empty() ? std::string() : fmt::format("; did you mean '{}'?", best);
  const std::string where_in = table.empty() ? std::string("at the top level") : fmt::format("in [{}]", table);
  throw InputError(path, fmt::format("unknown key '{}' {}{}; valid keys: {}{}", key, where_in, toml_location(src),
                                     fmt::join(valid, ", "), suggestion));
}

void read_table(const toml::table& table, const std::string& path, SimulationSpec& spec) {
  // toml::table is ordered by key; report problems in the order they appear in the file.
  std::vector<std::pair<const toml::key*, const toml::node*>> entries;
  for (const auto& [key, node] : table) entries.emplace_back(&key, &node);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    const toml::source_position pa = a.first->source().begin;
    const toml::source_position pb = b.first->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });

  const Section* section = find_section(path);
  for (const auto& [key, node] : entries) {
    const std::string name(key->str());
    const std::string child = path.empty() ? name : path + "." + name;
    if (find_section(child) != nullptr) {
      const toml::table* sub = node->as_table();
      if (sub == nullptr) wrong_type(child, "table", *node);
      read_table(*sub, child, spec);
      continue;
    }
    const Field* f = nullptr;
    if (section != nullptr) {
      for (const Field& candidate : section->fields) {
        if (candidate.key == name) f = &candidate;
      }
    }
    if (f == nullptr) unknown_key(path, name, child, key->source());
    f->read(spec, *node, child);
  }
}

// [contact_dynamics.shadow]: given, it is on unless it says enabled = false, and every loop
// setting it leaves out is [contact_dynamics]'s, so that it differs only where it says so;
// not given, it is off and like [contact_dynamics]. Its table is read once more for that,
// onto a shadow like the run's, once [contact_dynamics] is known whatever the order of the
// tables in the file (its keys were checked by the first reading).
void resolve_shadow(const toml::table& doc, SimulationSpec& spec) {
  const toml::table* table = doc.at_path("contact_dynamics.shadow").as_table();
  spec.contact_dynamics.shadow = shadow_like(spec.contact_dynamics);
  spec.contact_dynamics.shadow.enabled = table != nullptr;
  if (table != nullptr) read_table(*table, "contact_dynamics.shadow", spec);
}

}  // namespace

SimulationSpec parse_config(std::string_view toml_text, const std::string& source_name) {
  toml::table doc;
  try {
    doc = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    const toml::source_position pos = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}", source_name, pos.line, pos.column),
                     fmt::format("TOML syntax error: {}", e.description()));
  }

  SimulationSpec spec;
  read_table(doc, "", spec);
  resolve_shadow(doc, spec);

  try {
    validate_spec(spec);
  } catch (const InputError& e) {
    // validate_spec knows no files; add where the offending value was written, or say it
    // is a default that another key made invalid (e.g. chute.lx after raising d_max).
    const std::string& key = e.where();
    std::string message = e.what();
    if (message.size() >= key.size() + 2) message.erase(0, key.size() + 2);  // drop InputError's "where: "
    const toml::node_view<const toml::node> node = std::as_const(doc).at_path(key);
    if (node) {
      message += toml_location(node.node()->source());
    } else {
      message += fmt::format(" (the default: {} does not set it)", source_name);
    }
    throw InputError(key, message);
  }
  return spec;
}

SimulationSpec load_config(const std::filesystem::path& file) {
  return parse_config(read_input_file(file, "config file"), file.string());
}

std::string to_toml(const SimulationSpec& spec) {
  std::string out =
      "# granflow configuration, fully resolved (every key). Units and ranges: docs/config.md.\n"
      "# Reduced units: length <d>, mass m, time sqrt(<d>/g), velocity sqrt(g<d>), stiffness m g/<d>.\n";
  for (const Section& s : schema()) {
    out += fmt::format("\n[{}]\n", s.path);
    for (const Field& f : s.fields) {
      out += fmt::format("{:<44}  # {}\n", fmt::format("{} = {}", f.key, f.write(spec)), f.note);
    }
  }
  return out;
}

}  // namespace granflow
