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

}  // namespace granflow
