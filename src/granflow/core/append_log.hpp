#pragma once
// A log file that grows by whole lines (thermo.csv, solver.csv). Lines wait in memory until
// flush(), which appends them to the file and syncs it. A checkpoint records only the log's
// length in bytes (length(): flushed and waiting), never its lines, so neither a run's
// memory nor its checkpoints grow with the number of rows.
//
// A restart calls resume(): the file becomes the first `length` bytes of the log beside the
// checkpoint (the same file when the run goes on in its own directory, else a copy), so a
// resumed run's log is byte-identical to that of a run never stopped (save for measured
// columns, such as the times of a shadow solve in solver.csv). A partial line that a
// crash left after the last flush is cut off by the same truncation.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>

namespace granflow {

class AppendLog {
 public:
  // A new log at `file` holding `header` (written atomically).
  void start(const std::filesystem::path& file, std::string_view header);
  // Continues `file` from the first `length` bytes of `source`. If `source` holds fewer, or
  // its column line (its first line that is not a comment) is not `header`'s (the run
  // writes other columns, e.g. a shadow solve was switched on), the log starts anew with a
  // comment line saying why, then `header`, and resume() returns false; a `file` already
  // there is kept as "<file>.orphan".
  bool resume(const std::filesystem::path& file, const std::filesystem::path& source, std::uint64_t length,
              std::string_view header);
  // The run loop's way in: start() the log `name` in `dir` for a fresh run (no
  // restart_dir), else resume() it from the log of that name in restart_dir, saying on
  // `log` when that one was missing or short.
  void open(const std::filesystem::path& dir, std::string_view name,
            const std::optional<std::filesystem::path>& restart_dir, std::uint64_t length, std::string_view header,
            std::ostream& log);
  void add(std::string_view line) { pending_ += line; }
  // Appends the waiting lines to the file and syncs it (nothing to do: no write).
  void flush();
  std::uint64_t length() const { return flushed_ + pending_.size(); }

 private:
  std::filesystem::path file_;
  std::uint64_t flushed_ = 0;
  std::string pending_;
};

}  // namespace granflow
