#pragma once
// Child processes without a shell (no quoting of paths): `granflow plot` starts the
// plotting script with it, `granflow reproduce` its runs, several at a time.
#include <filesystem>
#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace granflow {

// Starts argv[0] (searched on PATH) with the given arguments, in the caller's process
// group (a Ctrl-C at the terminal reaches both). With `log`, the child's stdout and stderr
// go to that file (created or truncated). Throws std::runtime_error when the program
// cannot be started.
pid_t spawn_process(const std::vector<std::string>& argv, const std::optional<std::filesystem::path>& log = {});

// Waits for that child; returns its exit status (128 + signal number when killed).
int wait_process(pid_t pid);

// A child that has ended, with its exit status, if there is one; does not wait.
std::optional<std::pair<pid_t, int>> ended_process();

// The path of the running executable (/proc/self/exe), to start more of itself.
std::filesystem::path self_executable();

}  // namespace granflow
