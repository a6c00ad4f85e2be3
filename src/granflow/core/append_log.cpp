#include "granflow/core/append_log.hpp"

#include <cstdio>
#include <fstream>
#include <stdexcept>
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

bool AppendLog::resume(const fs::path& file, const fs::path& source, std::uint64_t length, std::string_view header) {
  std::error_code ec;
  const std::uintmax_t have = fs::exists(source, ec) ? fs::file_size(source, ec) : 0;
  if (ec || have < length) {
    // Keep what is there: in the same directory it is the only copy of the earlier rows.
    if (fs::exists(file)) fs::rename(file, fs::path(file) += ".orphan");
    start(file, "# the rows before this restart are not here: " + source.string() + " held " + std::to_string(have) +
                    " of the checkpoint's " + std::to_string(length) + " bytes\n" + std::string(header));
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
    log << name << ": the checkpoint's " << name << " is missing or short; the new one starts at the restart\n";
  }
}

}  // namespace granflow
