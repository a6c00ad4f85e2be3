#pragma once
// Where a TOML node sits, for the messages of the config readers (io/config.cpp,
// io/config_overlay.cpp): " (at FILE:LINE:COLUMN)", or "" when toml++ kept no source.
// Only io/ includes it: nothing else sees toml++.
#include <string>

#include <fmt/format.h>
#include <toml++/toml.h>

namespace granflow {

inline std::string toml_location(const toml::source_region& src) {
  if (!src.begin) return {};
  return fmt::format(" (at {}:{}:{})", src.path ? *src.path : std::string("<input>"), src.begin.line,
                     src.begin.column);
}

}  // namespace granflow
