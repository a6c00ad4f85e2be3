#include "granflow/io/sweep_manifest.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <string_view>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "granflow/core/error.hpp"
#include "granflow/io/config.hpp"
#include "granflow/io/config_overlay.hpp"
#include "granflow/io/read_file.hpp"

namespace granflow {

namespace {

namespace fs = std::filesystem;

// Rejects any key of `t` outside `allowed`, naming it as "<prefix><key>".
void only_keys(const toml::table& t, const std::string& prefix, std::initializer_list<std::string_view> allowed) {
  for (const auto& [key, value] : t) {
    bool known = false;
    for (std::string_view a : allowed) known = known || key.str() == a;
    if (!known) throw InputError(prefix + std::string(key.str()), "unknown key");
  }
}

std::string required_string(const toml::table& t, const std::string& where, std::string_view key) {
  const toml::node* n = t.get(key);
  const std::string path = where + "." + std::string(key);
  if (n == nullptr) throw InputError(path, "missing");
  const auto* s = n->as_string();
  if (s == nullptr || s->get().empty()) throw InputError(path, "must be a non-empty string");
  return s->get();
}

fs::path existing_file(const fs::path& dir, const std::string& name, const std::string& where) {
  const fs::path p = fs::absolute(dir / name).lexically_normal();
  if (!fs::is_regular_file(p)) throw InputError(where, fmt::format("file not found: {}", p.string()));
  return p;
}

const toml::array& array_of_tables(const toml::table& doc, std::string_view key, const std::string& file) {
  const std::string where = file + ": " + std::string(key);
  const std::string tables = "[[" + std::string(key) + "]]";
  const toml::node* n = doc.get(key);
  const toml::array* a = n == nullptr ? nullptr : n->as_array();
  if (n != nullptr && a == nullptr) throw InputError(where, "must be an array of tables (" + tables + ")");
  if (a == nullptr || a->empty()) throw InputError(where, "needs at least one " + tables);
  return *a;
}

// A run's or a figure's name becomes a directory or file name under the sweep's output:
// letters, digits, '_', '-' and '.', not starting with '.', so that it stays there.
std::string plain_name(const toml::table& t, const std::string& where) {
  const std::string name = required_string(t, where, "name");
  const bool plain = name.front() != '.' && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
  });
  if (!plain)
    throw InputError(where + ".name", fmt::format("\"{}\" must be letters, digits, '_', '-' and '.', not starting "
                                                  "with '.' (it names a directory of the sweep's output)",
                                                  name));
  return name;
}

SweepRun read_run(const toml::node& n, const std::string& where, const fs::path& dir) {
  const toml::table* t = n.as_table();
  if (t == nullptr) throw InputError(where, "must be a table");
  only_keys(*t, where + ".", {"name", "config", "geometry", "quick"});
  SweepRun r;
  r.name = plain_name(*t, where);
  r.config = existing_file(dir, required_string(*t, where, "config"), where + ".config");
  r.geometry = required_string(*t, where, "geometry");
  if (r.geometry != "chute" && r.geometry != "shear_cell")
    throw InputError(where + ".geometry", "must be \"chute\" or \"shear_cell\", got \"" + r.geometry + "\"");
  if (t->contains("quick")) r.quick = existing_file(dir, required_string(*t, where, "quick"), where + ".quick");
  return r;
}

SweepFigure read_figure(const toml::node& n, const std::string& where, const SweepSpec& spec) {
  const toml::table* t = n.as_table();
  if (t == nullptr) throw InputError(where, "must be a table");
  only_keys(*t, where + ".", {"name", "caption", "runs"});
  SweepFigure f;
  f.name = plain_name(*t, where);
  f.caption = required_string(*t, where, "caption");
  const toml::array* runs = t->get_as<toml::array>("runs");
  if (runs == nullptr || runs->empty()) throw InputError(where + ".runs", "must be a non-empty array of run names");
  for (const toml::node& r : *runs) {
    const auto* s = r.as_string();
    if (s == nullptr) throw InputError(where + ".runs", "must hold strings");
    if (spec.find(s->get()) == nullptr) throw InputError(where + ".runs", "unknown run \"" + s->get() + "\"");
    f.runs.push_back(s->get());
  }
  return f;
}

toml::table parse_file(const fs::path& file) {
  const std::string text = read_input_file(file, "sweep manifest");
  try {
    return toml::parse(text, file.string());
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}", file.string(), e.source().begin.line, e.source().begin.column),
                     std::string(e.description()));
  }
}

}  // namespace

SweepSpec load_sweep_manifest(const fs::path& file) {
  const toml::table doc = parse_file(file);
  const std::string name = file.string();
  only_keys(doc, name + ": ", {"quick", "run", "figure"});
  const fs::path dir = fs::absolute(file).parent_path();
  SweepSpec spec;
  spec.source = fs::absolute(file);
  const toml::node* quick_node = doc.get("quick");
  if (quick_node == nullptr) throw InputError(name + ": quick", "missing [quick] table");
  const toml::table* quick = quick_node->as_table();
  if (quick == nullptr) throw InputError(name + ": quick", "must be a table ([quick])");
  only_keys(*quick, "quick.", {"chute", "shear_cell"});
  spec.quick_chute = existing_file(dir, required_string(*quick, "quick", "chute"), "quick.chute");
  spec.quick_shear_cell = existing_file(dir, required_string(*quick, "quick", "shear_cell"), "quick.shear_cell");

  std::set<std::string> names;
  const toml::array& runs = array_of_tables(doc, "run", name);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    SweepRun r = read_run(runs[k], fmt::format("run[{}]", k), dir);
    if (!names.insert(r.name).second) throw InputError(fmt::format("run[{}].name", k), "duplicate run \"" + r.name + "\"");
    spec.runs.push_back(std::move(r));
  }
  const toml::array& figures = array_of_tables(doc, "figure", name);
  std::set<std::string> figure_names;
  for (std::size_t k = 0; k < figures.size(); ++k) {
    SweepFigure f = read_figure(figures[k], fmt::format("figure[{}]", k), spec);
    if (!figure_names.insert(f.name).second)
      throw InputError(fmt::format("figure[{}].name", k), "duplicate figure \"" + f.name + "\"");
    spec.figures.push_back(std::move(f));
  }
  return spec;
}

std::string sweep_run_config(const SweepSpec& sweep, const SweepRun& run, bool quick) {
  std::string text = read_input_file(run.config, "run's config");
  // The declared geometry picks the quick overlay: it must be the config's scene.
  const SimulationSpec own = parse_config(text, run.config.string());
  const char* scene = own.run.scene == SceneKind::shear_cell ? "shear_cell" : "chute";
  if (run.geometry != scene)
    throw InputError(sweep.source.string(), fmt::format("run '{}' is declared geometry = \"{}\" but its config {} is a "
                                                        "{} (run.scene)",
                                                        run.name, run.geometry, run.config.string(), scene));
  if (!quick) return text;
  const fs::path& overlay = run.geometry == "chute" ? sweep.quick_chute : sweep.quick_shear_cell;
  text = checked_overlay_toml(text, run.config.string(), read_input_file(overlay, "quick overlay"), overlay.string(),
                              run.config.string() + " (with the quick overlay)");
  if (run.quick.empty()) return text;
  return checked_overlay_toml(text, run.config.string() + " (with the quick overlay)",
                              read_input_file(run.quick, "run's quick overlay"), run.quick.string(),
                              run.config.string() + " (with both quick overlays)");
}

}  // namespace granflow
