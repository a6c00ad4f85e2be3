// AppendLog (core/append_log.hpp): rows reach the file only at flush(); length() counts the
// waiting rows too; a resume truncates the file to a checkpoint's length (cutting what was
// written after it, a partial line included) or copies that prefix from another directory,
// and says so when the rows are not there.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "granflow/core/append_log.hpp"
#include "../support/read_text.hpp"

namespace granflow {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const char* name) {
  const fs::path d = fs::temp_directory_path() / "granflow_append_log" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(AppendLog, RowsReachTheFileAtFlush) {
  const fs::path d = scratch("flush");
  AppendLog log;
  log.start(d / "a.csv", "x,y\n");
  EXPECT_EQ(test::read_text(d / "a.csv"), "x,y\n");
  log.add("1,2\n");
  log.add("3,4\n");
  EXPECT_EQ(log.length(), 12u);  // the header and both rows, though not yet written
  EXPECT_EQ(test::read_text(d / "a.csv"), "x,y\n");
  log.flush();
  EXPECT_EQ(test::read_text(d / "a.csv"), "x,y\n1,2\n3,4\n");
  log.flush();  // nothing waiting: the file stays as it is
  EXPECT_EQ(test::read_text(d / "a.csv"), "x,y\n1,2\n3,4\n");
}

TEST(AppendLog, ResumeInPlaceCutsWhatFollowsTheCheckpoint) {
  const fs::path d = scratch("in_place");
  AppendLog log;
  log.start(d / "a.csv", "x\n");
  log.add("1\n");
  const std::uint64_t at_checkpoint = log.length();
  log.add("2\n");
  log.flush();
  std::ofstream(d / "a.csv", std::ios::app) << "3";  // a crash left a partial line
  AppendLog again;
  ASSERT_TRUE(again.resume(d / "a.csv", d / "a.csv", at_checkpoint, "x\n"));
  EXPECT_EQ(test::read_text(d / "a.csv"), "x\n1\n");
  again.add("2\n");
  again.flush();
  EXPECT_EQ(test::read_text(d / "a.csv"), "x\n1\n2\n");
  EXPECT_EQ(again.length(), 6u);
}

TEST(AppendLog, ResumeElsewhereCopiesThePrefix) {
  const fs::path d = scratch("elsewhere");
  fs::create_directories(d / "new");
  AppendLog log;
  log.start(d / "a.csv", "x\n");
  log.add("1\n2\n");
  log.flush();
  AppendLog moved;
  ASSERT_TRUE(moved.resume(d / "new" / "a.csv", d / "a.csv", 4, "x\n"));
  EXPECT_EQ(test::read_text(d / "new" / "a.csv"), "x\n1\n");
  EXPECT_EQ(test::read_text(d / "a.csv"), "x\n1\n2\n");  // the source is left alone
}

TEST(AppendLog, AShortSourceStartsANewLogThatSaysSo) {
  const fs::path d = scratch("short");
  std::ofstream(d / "a.csv") << "x\n1\n";
  AppendLog log;
  EXPECT_FALSE(log.resume(d / "b.csv", d / "a.csv", 100, "x\n"));
  const std::string text = test::read_text(d / "b.csv");
  EXPECT_EQ(text.rfind("# the rows before this restart are not here", 0), 0u) << text;
  EXPECT_NE(text.find("held 4 of the checkpoint's 100 bytes"), std::string::npos) << text;
  EXPECT_TRUE(text.ends_with("\nx\n")) << text;
  EXPECT_FALSE(log.resume(d / "c.csv", d / "missing.csv", 10, "x\n"));
  EXPECT_TRUE(fs::exists(d / "c.csv"));
  // short in place: the only copy of the earlier rows is kept aside
  EXPECT_FALSE(log.resume(d / "a.csv", d / "a.csv", 100, "x\n"));
  EXPECT_EQ(test::read_text(d / "a.csv.orphan"), "x\n1\n");
}

TEST(AppendLog, OpenStartsAFreshRunAndResumesARestartSayingWhenRowsAreMissing) {
  const fs::path run = scratch("open_run");
  const fs::path other = scratch("open_other");
  std::ostringstream said;
  AppendLog fresh;
  fresh.open(run, "t.csv", std::nullopt, 0, "h\n", said);
  fresh.add("1\n");
  fresh.add("2\n");
  fresh.flush();
  EXPECT_EQ(said.str(), "");

  AppendLog resumed;  // from the first row only, in the run's own directory
  resumed.open(run, "t.csv", run, 4, "h\n", said);
  EXPECT_EQ(test::read_text(run / "t.csv"), "h\n1\n");
  EXPECT_EQ(said.str(), "");

  AppendLog elsewhere;  // a restart directory without the log
  elsewhere.open(other, "t.csv", other / "missing", 4, "h\n", said);
  EXPECT_NE(said.str().find("t.csv: the checkpoint's t.csv is missing, short or has other columns"),
            std::string::npos)
      << said.str();
  EXPECT_NE(test::read_text(other / "t.csv").find("h\n"), std::string::npos);
}

// A run that writes other columns than the checkpoint's log (a shadow solve switched on)
// starts a new log rather than appending rows of another width; comments do not count.
TEST(AppendLog, ResumeWithOtherColumnsStartsANewLog) {
  const fs::path from = scratch("columns_from");
  const fs::path to = scratch("columns_to");
  AppendLog log;
  log.start(from / "a.csv", "# rows\nx,y\n");
  log.add("1,2\n");
  log.flush();
  AppendLog same;  // the same columns under another comment: continued
  ASSERT_TRUE(same.resume(to / "a.csv", from / "a.csv", log.length(), "# other words\nx,y\n"));
  EXPECT_EQ(test::read_text(to / "a.csv"), "# rows\nx,y\n1,2\n");
  AppendLog wider;
  EXPECT_FALSE(wider.resume(to / "a.csv", from / "a.csv", log.length(), "# rows\nx,y,z\n"));
  const std::string text = test::read_text(to / "a.csv");
  EXPECT_NE(text.find("has other columns"), std::string::npos) << text;
  EXPECT_EQ(text.substr(text.size() - 13), "# rows\nx,y,z\n") << text;
  EXPECT_EQ(test::read_text(fs::path(to / "a.csv") += ".orphan"), "# rows\nx,y\n1,2\n") << "the old copy is kept";
}

}  // namespace
}  // namespace granflow
