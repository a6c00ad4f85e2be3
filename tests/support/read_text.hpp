#pragma once
// The whole of a file as the tests read it back: text, binary or a checkpoint's bytes ("" when
// it cannot be read, so a missing output fails the comparison that follows).
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace granflow::test {

inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace granflow::test
