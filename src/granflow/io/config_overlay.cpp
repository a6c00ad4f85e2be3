#include "granflow/io/config_overlay.hpp"

#include <cstdint>
#include <cstdio>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "granflow/core/error.hpp"
#include "granflow/io/config.hpp"
#include "granflow/io/toml_location.hpp"

namespace granflow {

namespace {

toml::table parse_named(std::string_view text, const std::string& name) {
  try {
    return toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    const auto& at = e.source().begin;
    throw InputError(fmt::format("{}:{}:{}", name, at.line, at.column), std::string(e.description()));
  }
}

// Sets every key of `top` in `into`; sub-tables merge, everything else is replaced.
void merge_into(toml::table& into, const toml::table& top) {
  for (const auto& [key, value] : top) {
    const toml::table* sub = value.as_table();
    toml::table* existing = into.get_as<toml::table>(key);
    if (sub != nullptr && existing != nullptr) {
      merge_into(*existing, *sub);
    } else {
      into.insert_or_assign(key, value);
    }
  }
}

// What sits at a line and column of a document: the dotted path of a key, and whether the
// position is the key's own or its value's.
struct Spot {
  std::string path;
  bool is_key = false;
};

bool same_start(const toml::source_region& r, std::uint32_t line, std::uint32_t column) {
  return r.begin.line == line && r.begin.column == column;
}

std::optional<Spot> find_spot(const toml::table& t, const std::string& prefix, std::uint32_t line,
                              std::uint32_t column) {
  for (const auto& [key, node] : t) {
    const std::string path = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (same_start(key.source(), line, column)) return Spot{path, true};
    if (same_start(node.source(), line, column)) return Spot{path, false};
    if (const toml::table* sub = node.as_table())
      if (auto spot = find_spot(*sub, path, line, column)) return spot;
  }
  return std::nullopt;
}

// " (at file:line:col)" of that key (or its value) in `doc`, "" when doc does not hold it.
std::string position_in(const toml::table& doc, const Spot& spot) {
  const std::size_t dot = spot.path.rfind('.');
  const toml::table* parent = dot == std::string::npos ? &doc : doc.at_path(spot.path.substr(0, dot)).as_table();
  if (parent == nullptr) return "";
  const std::string name = dot == std::string::npos ? spot.path : spot.path.substr(dot + 1);
  for (const auto& [key, node] : *parent) {
    if (key.str() != name) continue;
    return toml_location(spot.is_key ? key.source() : node.source());
  }
  return "";
}

}  // namespace

std::string overlay_toml(std::string_view base, const std::string& base_name, std::string_view overlay,
                         const std::string& overlay_name) {
  toml::table merged = parse_named(base, base_name);
  merge_into(merged, parse_named(overlay, overlay_name));
  std::ostringstream out;
  out << merged << "\n";
  return out.str();
}

std::string checked_overlay_toml(std::string_view base, const std::string& base_name, std::string_view overlay,
                                 const std::string& overlay_name, const std::string& merged_name) {
  std::string merged = overlay_toml(base, base_name, overlay, overlay_name);
  try {
    parse_config(merged, merged_name);
    return merged;
  } catch (const InputError& e) {
    // The message points at " (at MERGED:line:col)": find what sits there in the merged
    // document, then where that key was written, in the overlay (which wins) or the base.
    const std::string message = e.what();
    const std::string merged_at = " (at " + merged_name + ":";
    const std::size_t at = message.rfind(merged_at);
    const std::size_t close = at == std::string::npos ? at : message.find(')', at + merged_at.size());
    if (close == std::string::npos) throw;
    unsigned line = 0, column = 0;
    if (std::sscanf(message.c_str() + at + merged_at.size(), "%u:%u", &line, &column) != 2) throw;
    const std::optional<Spot> spot = find_spot(toml::parse(merged, merged_name), "", line, column);
    if (!spot) throw;
    std::string where = position_in(parse_named(overlay, overlay_name), *spot);
    if (where.empty()) where = position_in(parse_named(base, base_name), *spot);
    if (where.empty()) throw;
    std::string fixed = message.substr(0, at) + where + message.substr(close + 1);
    const std::string& key = e.where();
    if (fixed.size() >= key.size() + 2) fixed.erase(0, key.size() + 2);  // InputError's "where: "
    throw InputError(key, fixed);
  }
}

}  // namespace granflow
