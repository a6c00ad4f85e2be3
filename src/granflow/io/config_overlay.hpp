#pragma once
// A config overlay: a second TOML document whose keys replace the base's, table by table.
// `granflow reproduce --quick` uses it to apply one documented reduction (fewer grains, a
// softer k_n, …) to every paper-parameter config of a sweep, so the reduced and the full
// runs differ exactly by the keys the overlay names.
#include <string>
#include <string_view>

namespace granflow {

// The base document with every key of the overlay set in it: tables are merged key by
// key, recursively; any other value (arrays included) replaces the base's. Returns the
// merged document as TOML text. A syntax error in either document is an InputError naming
// its source_name and line.
std::string overlay_toml(std::string_view base, const std::string& base_name, std::string_view overlay,
                         const std::string& overlay_name);

// overlay_toml, parsed as a config (parse_config) named `merged_name`; returns the merged
// text. An InputError about a key names the file and line the key was written at, the
// overlay's or the base's (the merged text's own lines are no one's), or "the default" as
// parse_config does.
std::string checked_overlay_toml(std::string_view base, const std::string& base_name, std::string_view overlay,
                                 const std::string& overlay_name, const std::string& merged_name);

}  // namespace granflow
