#pragma once
// The granflow binary started in the background from a test, to be signalled while it runs:
// its stdout and stderr go to a log file that the test watches for a line.
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include "../analysis/cli_support.hpp"  // read_text

extern char** environ;

namespace granflow::test {

// Waits until `text` is in `file`, at most `seconds`; false if it never came.
inline bool wait_for_text(const std::filesystem::path& file, const std::string& text, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    if (read_text(file).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// Processes whose command line mentions `text` (read from /proc).
inline int processes_mentioning(const std::string& text) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator("/proc")) {
    std::string cmdline = read_text(e.path() / "cmdline");
    for (char& c : cmdline) c = c == '\0' ? ' ' : c;
    n += cmdline.find(text) != std::string::npos;
  }
  return n;
}

class BackgroundGranflow {
 public:
  BackgroundGranflow(const std::vector<std::string>& args, const std::filesystem::path& log) : log_(log) {
    std::vector<std::string> argv{GRANFLOW_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> c_argv;
    for (auto& a : argv) c_argv.push_back(a.data());
    c_argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    if (posix_spawn(&pid_, c_argv[0], &actions, nullptr, c_argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  BackgroundGranflow(const BackgroundGranflow&) = delete;
  BackgroundGranflow& operator=(const BackgroundGranflow&) = delete;
  // A test that fails before its signal leaves no process behind.
  ~BackgroundGranflow() {
    if (pid_ > 0 && !ended_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }

  bool started() const { return pid_ > 0; }
  std::string log() const { return read_text(log_); }
  // Waits until `text` is in the log, at most `seconds`; false if it never came.
  bool wait_for(const std::string& text, double seconds) const { return wait_for_text(log_, text, seconds); }
  void signal(int sig) const { kill(pid_, sig); }
  // Its exit code (128 + N when killed by signal N), once it has ended.
  int exit_code() {
    int status = 0;
    waitpid(pid_, &status, 0);
    ended_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  std::filesystem::path log_;
  pid_t pid_ = -1;
  bool ended_ = false;
};

}  // namespace granflow::test
