#include "granflow/io/config_overlay.hpp"

#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "granflow/core/error.hpp"
#include "granflow/io/config.hpp"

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

// The key's position in `doc` as " (at file:line:col)", or "" when doc does not hold it.
std::string position_in(const toml::table& doc, const std::string& key) {
  const toml::node_view<const toml::node> node = doc.at_path(key);
  if (!node || !node.node()->source().begin) return "";
  const toml::source_region& src = node.node()->source();
  return fmt::format(" (at {}:{}:{})", src.path ? *src.path : std::string("<input>"), src.begin.line,
                     src.begin.column);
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

void check_overlaid_config(std::string_view base, const std::string& base_name, std::string_view overlay,
                           const std::string& overlay_name, const std::string& merged_name) {
  const std::string merged = overlay_toml(base, base_name, overlay, overlay_name);
  try {
    parse_config(merged, merged_name);
  } catch (const InputError& e) {
    const std::string& key = e.where();
    std::string message = e.what();
    if (message.size() >= key.size() + 2) message.erase(0, key.size() + 2);  // InputError's "where: "
    const std::string merged_at = " (at " + merged_name + ":";
    const std::size_t at = message.rfind(merged_at);
    if (at == std::string::npos) throw;  // no line of the merged text in it
    std::string where = position_in(parse_named(overlay, overlay_name), key);
    if (where.empty()) where = position_in(parse_named(base, base_name), key);
    if (where.empty()) throw;
    throw InputError(key, message.substr(0, at) + where);
  }
}

}  // namespace granflow
