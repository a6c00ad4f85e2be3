#include "granflow/core/append_log.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include <unistd.h>

#include "granflow/core/atomic_file.hpp"

namespace granflow {

namespace fs = std::filesystem;

void AppendLog::start(const fs::path& file, std::string_view header) {
  file_ = file;
  pending_.clear();
  write_file_atomic(file_, header);
  flushed_ = header.size();
}

namespace {

// The first line of `text` that is not a comment: a log's column names.
std::string_view column_line(std::string_view text) {
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view line = text.substr(0, end);
    if (line.empty() || line[0] != '#') return line;
    if (end == std::string_view::npos) break;
    text.remove_prefix(end + 1);
  }
  return {};
}

// The column line of the log at `source` (empty if it has none in its first 64 KiB).
std::string source_columns(const fs::path& source) {
  std::ifstream in(source, std::ios::binary);
  std::string head(64 * 1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  return std::string(column_line(head));
}

}  // namespace

bool AppendLog::resume(const fs::path& file, const fs::path& source, std::uint64_t length, std::string_view header) {
  std::error_code ec;
  const std::uintmax_t have = fs::exists(source, ec) ? fs::file_size(source, ec) : 0;
  std::string why;
  if (ec || have < length) {
    why = source.string() + " held " + std::to_string(have) + " of the checkpoint's " + std::to_string(length) + " bytes";
  } else if (source_columns(source) != column_line(header)) {
    why = source.string() + " has other columns than this run writes";
  }
  if (!why.empty()) {
    // Keep what is there: in the same directory it is the only copy of the earlier rows.
    if (fs::exists(file)) fs::rename(file, fs::path(file) += ".orphan");
    start(file, "# the rows before this restart are not here: " + why + "\n" + std::string(header));
    return false;
  }
  if (fs::exists(file) && fs::equivalent(file, source)) {
    fs::resize_file(file, length);
  } else {
    std::ifstream in(source, std::ios::binary);
    std::string prefix(length, '\0');
    if (!in.read(prefix.data(), static_cast<std::streamsize>(length)))
      throw std::runtime_error("cannot read " + source.string());
    write_file_atomic(file, prefix);
  }
  file_ = file;
  flushed_ = length;
  pending_.clear();
  return true;
}

void AppendLog::flush() {
  if (pending_.empty()) return;
  std::FILE* f = std::fopen(file_.c_str(), "ab");
  if (f == nullptr) throw std::runtime_error("cannot open " + file_.string() + " to append");
  const bool written = std::fwrite(pending_.data(), 1, pending_.size(), f) == pending_.size();
  const bool synced = std::fflush(f) == 0 && ::fsync(fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!(written && synced && closed)) throw std::runtime_error("cannot append to " + file_.string());
  flushed_ += pending_.size();
  pending_.clear();
}

void AppendLog::open(const std::filesystem::path& dir, std::string_view name,
                     const std::optional<std::filesystem::path>& restart_dir, std::uint64_t length,
                     std::string_view header, std::ostream& log) {
  if (!restart_dir) {
    start(dir / name, header);
  } else if (!resume(dir / name, *restart_dir / name, length, header)) {
    log << name << ": the checkpoint's " << name
        << " is missing, short or has other columns; the new one starts at the restart\n";
  }
}

}  // namespace granflow
