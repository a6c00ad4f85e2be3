#include "granflow/run/output_dir.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include "granflow/core/error.hpp"

namespace granflow {

namespace fs = std::filesystem;

namespace {

// `existing` is `dir` itself, or its nearest ancestor that exists: it must be a directory
// this process may write into.
void require_writable(const fs::path& existing, const fs::path& dir, bool is_dir_itself) {
  std::error_code ec;
  if (!fs::is_directory(existing, ec))
    throw InputError("output.dir", is_dir_itself ? fmt::format("'{}' exists and is not a directory", dir.string())
                                                 : fmt::format("cannot make '{}': '{}' is not a directory",
                                                               dir.string(), existing.string()));
  if (::faccessat(AT_FDCWD, existing.c_str(), W_OK | X_OK, AT_EACCESS) != 0) {
    const std::string why = std::strerror(errno);  // before the message's allocations
    throw InputError("output.dir", is_dir_itself ? fmt::format("cannot write into '{}': {}", dir.string(), why)
                                                 : fmt::format("cannot make '{}' inside '{}': {}", dir.string(),
                                                               existing.string(), why));
  }
}

}  // namespace

void check_output_dir(const fs::path& dir) {
  std::error_code ec;
  const fs::path whole = fs::absolute(dir, ec);
  if (ec) throw InputError("output.dir", fmt::format("cannot resolve '{}': {}", dir.string(), ec.message()));
  fs::path p = whole;
  while (!fs::exists(p, ec) && p.has_parent_path() && p.parent_path() != p) p = p.parent_path();
  require_writable(p, dir, p == whole);
}

void make_output_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError("output.dir", fmt::format("cannot make '{}': {}", dir.string(), ec.message()));
}

void clear_earlier_outputs(const fs::path& dir, bool fresh) {
  std::error_code ec;
  const auto remove = [&](const fs::path& p) {
    fs::remove_all(dir / p, ec);
    if (ec) throw InputError("output.dir", fmt::format("cannot remove the earlier run's {}: {}", (dir / p).string(),
                                                       ec.message()));
  };
  remove("profiles");
  remove("summary.json");
  if (!fresh) return;
  for (const char* p : {"grains.pvd", "checkpoint.gfc", "blowup_last_good.gfc", "solver.csv", "thermo.csv.orphan",
                        "solver.csv.orphan"})
    remove(p);
  if (!fs::is_directory(dir / "snapshots", ec)) return;
  for (const fs::directory_entry& e : fs::directory_iterator(dir / "snapshots", ec)) {
    const std::string name = e.path().filename().string();
    const bool ours =
        name.rfind("grains_", 0) == 0 && (e.path().extension() == ".vtu" || e.path().extension() == ".lammpstrj");
    if (ours) remove(fs::path("snapshots") / name);
  }
}

}  // namespace granflow
