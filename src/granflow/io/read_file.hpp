#pragma once
// The whole of an input file, read once for every reader of io/ (configs, LAMMPS data files,
// checkpoints, sweep manifests and overlays), so that each kind of failure has one message.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace granflow {

// The bytes of `file`. `what` names the kind of file in the message ("config file"); each
// failure throws InputError(file, ...) with the system's reason:
//   "cannot read <what>: it is a directory", "cannot open <what>: <reason>",
//   "cannot read <what>: <reason>" (a read error after a successful open).
std::string read_input_file(const std::filesystem::path& file, std::string_view what);

// The same for a file that may be missing: nothing if it cannot be opened (a directory or a
// read error still throws, since neither means "not there").
std::optional<std::string> read_file_if_present(const std::filesystem::path& file, std::string_view what);

}  // namespace granflow
