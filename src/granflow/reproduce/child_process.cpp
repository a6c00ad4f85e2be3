#include "granflow/reproduce/child_process.hpp"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <spawn.h>
#include <stdexcept>
#include <sys/wait.h>

extern char** environ;

namespace granflow {

namespace {

int exit_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

// posix_spawn's file actions, released on every path out.
struct FileActions {
  posix_spawn_file_actions_t actions{};
  FileActions() { posix_spawn_file_actions_init(&actions); }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
};

}  // namespace

pid_t spawn_process(const std::vector<std::string>& argv, const std::optional<std::filesystem::path>& log) {
  std::vector<char*> c_argv;
  for (const auto& a : argv) c_argv.push_back(const_cast<char*>(a.c_str()));
  c_argv.push_back(nullptr);
  FileActions fa;
  const std::string log_path = log ? log->string() : std::string();
  if (log) {
    if (!std::filesystem::is_directory(log->parent_path()))
      throw std::runtime_error("cannot start " + argv[0] + ": no directory for its log " + log_path);
    posix_spawn_file_actions_addopen(&fa.actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa.actions, 1, 2);
  }
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, c_argv[0], log ? &fa.actions : nullptr, nullptr, c_argv.data(), environ);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

int wait_process(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw std::runtime_error("lost child process " + std::to_string(pid));
  }
  return exit_status(status);
}

std::optional<std::pair<pid_t, int>> ended_process() {
  int status = 0;
  pid_t pid = -1;
  while ((pid = waitpid(-1, &status, WNOHANG)) < 0) {
    if (errno != EINTR) throw std::runtime_error("no child process to wait for");
  }
  if (pid == 0) return std::nullopt;
  return std::pair{pid, exit_status(status)};
}

// A rebuilt binary leaves the running one's link pointing at "<path> (deleted)"; the
// /proc/self/exe link itself still opens the running image, so children use that then.
std::filesystem::path self_executable() {
  const std::filesystem::path target = std::filesystem::read_symlink("/proc/self/exe");
  return std::filesystem::exists(target) ? target : std::filesystem::path("/proc/self/exe");
}

}  // namespace granflow
