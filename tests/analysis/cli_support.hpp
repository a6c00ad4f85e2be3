#pragma once
// Running the granflow binary on a scratch copy of a tests/data fixture.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../support/read_text.hpp"

namespace granflow::test {

namespace fs = std::filesystem;

// A fresh copy of tests/data/<fixture> under the temp directory (analyze writes into it).
inline fs::path fixture_copy(const std::string& fixture, const std::string& tag) {
  const fs::path dst = fs::temp_directory_path() / ("granflow_analysis_" + tag) / fixture;
  fs::remove_all(dst);
  fs::create_directories(dst.parent_path());
  fs::copy(fs::path(GRANFLOW_TEST_DATA_DIR) / fixture, dst, fs::copy_options::recursive);
  return dst;
}

// Replaces the first occurrence of `from` in `file` by `to` (a fixture's value changed).
inline void replace_in(const fs::path& file, const std::string& from, const std::string& to) {
  std::string text = read_text(file);
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << file;
  text.replace(at, from.size(), to);
  std::ofstream(file) << text;
}

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr
};

inline Result run_granflow(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string(GRANFLOW_BINARY) + " " + args + " > '" + log.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(log)};
}

}  // namespace granflow::test
