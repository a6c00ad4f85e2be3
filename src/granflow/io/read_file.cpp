#include "granflow/io/read_file.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <iterator>

#include "granflow/core/error.hpp"

namespace granflow {
namespace {

// nullopt when the file cannot be opened (errno says why); throws for a directory or a read error.
std::optional<std::string> read_opened(const std::filesystem::path& file, std::string_view what, int& open_errno) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    throw InputError(file.string(), fmt::format("cannot read {}: it is a directory", what));
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    open_errno = errno;
    return std::nullopt;
  }
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (in.bad()) {
    const int err = errno;
    throw InputError(file.string(), fmt::format("cannot read {}: {}", what, std::strerror(err)));
  }
  return text;
}

}  // namespace

std::string read_input_file(const std::filesystem::path& file, std::string_view what) {
  int err = 0;
  std::optional<std::string> text = read_opened(file, what, err);
  if (!text) throw InputError(file.string(), fmt::format("cannot open {}: {}", what, std::strerror(err)));
  return std::move(*text);
}

std::optional<std::string> read_file_if_present(const std::filesystem::path& file, std::string_view what) {
  int err = 0;
  return read_opened(file, what, err);
}

}  // namespace granflow
