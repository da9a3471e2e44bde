#pragma once
/// \file The one launcher of child `gangue` processes (`gangue run` runs its stages, `gangue
/// sweep` its compression tests, each as this same executable with a subcommand).

#include <sys/types.h>

#include <string>
#include <utility>
#include <vector>

namespace pipelines {

/// Starts this executable (/proc/self/exe) with `args` (a subcommand and its options) and
/// returns at once. With `own_process_group` the child gets its own process group, so a
/// Ctrl-C in the terminal reaches it only through us. \throws std::runtime_error if it
/// cannot be started.
pid_t spawn_self(const std::vector<std::string>& args, bool own_process_group = false);

/// Exit code of a child from its wait status: the exit status, or 128 + the signal.
int child_exit_code(int wait_status);

/// Waits for any child; returns (pid, exit code), pid < 0 when there is none left.
std::pair<pid_t, int> wait_any_child();

/// Runs this executable with `args` in its own process group and waits. SIGINT / SIGTERM
/// reaching us meanwhile are passed on to it once, so the child (e.g. `gangue compress`)
/// gets exactly one request to checkpoint and stop. Returns its exit code.
/// \throws std::runtime_error if it cannot be started.
int run_self(const std::vector<std::string>& args);

}  // namespace pipelines
