// The one reader of whole input files: its bytes as they are, and a message naming the file
// and its kind for each way of failing.
#include "granflow/io/read_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "granflow/core/error.hpp"

namespace fs = std::filesystem;
using granflow::InputError;

namespace {

class ReadFile : public ::testing::Test {
 protected:
  void SetUp() override {
    // one directory per test: ctest runs this fixture's tests side by side, and one's
    // TearDown removed the directory another was reading (a CI failure, 2026-12-25)
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / (std::string("granflow_read_file_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string message_of(const fs::path& file) {
    try {
      granflow::read_input_file(file, "config file");
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }

  fs::path dir_;
};

TEST_F(ReadFile, GivesTheBytesAsTheyAre) {
  // A NUL, a CR LF and no final newline: read in binary, nothing translated or cut.
  const std::string bytes = std::string("a = 1\r\n") + '\0' + "\xff tail";
  std::ofstream(dir_ / "f.bin", std::ios::binary) << bytes;
  EXPECT_EQ(granflow::read_input_file(dir_ / "f.bin", "config file"), bytes);
  EXPECT_EQ(granflow::read_file_if_present(dir_ / "f.bin", "sweep file").value_or("absent"), bytes);
  std::ofstream(dir_ / "empty.toml", std::ios::binary);
  EXPECT_EQ(granflow::read_input_file(dir_ / "empty.toml", "config file"), "");
}

TEST_F(ReadFile, NamesTheFileTheKindAndTheReason) {
  const fs::path missing = dir_ / "missing.toml";
  EXPECT_EQ(message_of(missing), missing.string() + ": cannot open config file: No such file or directory");
  EXPECT_EQ(message_of(dir_), dir_.string() + ": cannot read config file: it is a directory");
}

TEST_F(ReadFile, AMissingFileIsNothingOnlyWhereAllowed) {
  EXPECT_FALSE(granflow::read_file_if_present(dir_ / "missing", "sweep file").has_value());
  EXPECT_THROW(granflow::read_file_if_present(dir_, "sweep file"), InputError);
}

}  // namespace
