#pragma once
/// \file Executors: run a list of independent command lines (the evaluations of `gangue
/// calibrate`, the runs of `gangue sweep`) N at a time on this machine, or as one Slurm job
/// array (sbatch a generated array script, follow it with squeue and sacct/scontrol, read each
/// task's exit status, resubmit only the tasks that failed). docs/calibration.md.
///
/// A task succeeds when its command exits with 0. Each task's exit status is written by the
/// task itself to `<work>/rc/task_<i>.rc` (local: by the executor), so the result does not
/// depend on the scheduler keeping job records: a task with no status file (killed, timed out,
/// node lost) counts as failed.

#include <filesystem>
#include <string>
#include <vector>

namespace pipelines {

/// One command line. argv[0] is an executable path (absolute for Slurm: the job runs in
/// another process tree, possibly on another node that sees the same filesystem).
struct Task {
  std::vector<std::string> argv;
};

enum class ExecutorKind { kLocal, kSlurm };

/// How to run the tasks.
struct ExecutorOptions {
  ExecutorKind kind = ExecutorKind::kLocal;
  /// Local: tasks at a time (0 = one per core). Slurm: array throttle `%N` (0 = no limit).
  int jobs = 0;
  /// Attempts per task in all (1 = never retry); a retry runs only the tasks that failed.
  int max_attempts = 2;
  /// Slurm: `--cpus-per-task`, also exported to the task as OMP_NUM_THREADS.
  int cpus_per_task = 1;
  std::string partition;   ///< Slurm: `--partition` ("" = the cluster's default)
  std::string account;     ///< Slurm: `--account` ("" = the user's default)
  std::string time_limit;  ///< Slurm: `--time` per task, e.g. "00:30:00" ("" = partition default)
  std::string memory;      ///< Slurm: `--mem` per task, e.g. "2G" ("" = default)
  std::vector<std::string> sbatch_args;  ///< Slurm: further sbatch options, passed as they are
  std::string job_name = "gangue";       ///< Slurm: `--job-name`
  double poll_seconds = 2.0;             ///< Slurm: interval between squeue calls [s]
  bool quiet = false;                    ///< no progress lines on stderr
};

/// Outcome of one task.
struct TaskResult {
  int exit_code = -1;  ///< last attempt's exit status (-1: none recorded, e.g. killed)
  int attempts = 0;    ///< how many times it ran
  std::string state;   ///< last attempt: "COMPLETED", "FAILED", or the scheduler's state
  bool ok() const { return exit_code == 0; }
};

/// Parses "local" or "slurm". \throws std::invalid_argument naming `where` and the value.
ExecutorKind parse_executor_kind(const std::string& text, const std::string& where);

/// Runs every task and returns one result per task, in order. `work` is created and holds
/// the logs (`log/task_<i>.log`, stdout and stderr of every attempt, appended), the status
/// files and, for Slurm, `tasks.txt` (one shell-quoted command per line) and
/// `array_<attempt>.sh`. A task that fails is not an exception: see TaskResult.
/// \throws std::invalid_argument for bad options; std::runtime_error when a task cannot be
///   started or sbatch refuses the job (with sbatch's message).
std::vector<TaskResult> run_tasks(const std::vector<Task>& tasks, const ExecutorOptions& options,
                                  const std::filesystem::path& work);

/// The sbatch array script for the tasks with the given indices (attempt 1, 2, ...), as
/// run_tasks writes it. Exposed for tests and docs.
std::string slurm_array_script(const std::vector<std::size_t>& indices,
                               const ExecutorOptions& options, const std::filesystem::path& work,
                               int attempt);

/// Quotes one argument for a POSIX shell ('...' with embedded quotes escaped).
std::string shell_quote(const std::string& arg);

/// True if `sinfo` answers (a Slurm controller is reachable with the current SLURM_CONF).
bool slurm_available();

/// Absolute path of the running executable (/proc/self/exe resolved).
std::filesystem::path self_executable();

}  // namespace pipelines
