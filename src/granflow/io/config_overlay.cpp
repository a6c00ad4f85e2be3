#include "granflow/io/config_overlay.hpp"

#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "granflow/core/error.hpp"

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

}  // namespace

std::string overlay_toml(std::string_view base, const std::string& base_name, std::string_view overlay,
                         const std::string& overlay_name) {
  toml::table merged = parse_named(base, base_name);
  merge_into(merged, parse_named(overlay, overlay_name));
  std::ostringstream out;
  out << merged << "\n";
  return out.str();
}

}  // namespace granflow
