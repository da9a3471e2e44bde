#include "pipelines/exec/executor.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace pipelines {
namespace fs = std::filesystem;

namespace {

fs::path log_path(const fs::path& work, std::size_t i) {
  return work / "log" / ("task_" + std::to_string(i) + ".log");
}
fs::path rc_path(const fs::path& work, std::size_t i) {
  return work / "rc" / ("task_" + std::to_string(i) + ".rc");
}

/// Exit status from a task's status file, or -1 if there is none (the task never finished).
int read_rc(const fs::path& work, std::size_t i) {
  std::ifstream in(rc_path(work, i));
  int rc = -1;
  if (!(in >> rc)) return -1;
  return rc;
}

void write_rc(const fs::path& work, std::size_t i, int rc) {
  const fs::path p = rc_path(work, i), tmp = p.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << rc << "\n";
  }
  fs::rename(tmp, p);
}

std::vector<char*> c_argv(std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());
  argv.push_back(nullptr);
  return argv;
}

/// Output (stdout and stderr) and exit status of a short command found on PATH.
struct Captured {
  int rc = -1;
  std::string out;
};

Captured capture(std::vector<std::string> args) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("cannot create a pipe to run " + args[0]);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, fd[1], 1);
  posix_spawn_file_actions_adddup2(&fa, fd[1], 2);
  posix_spawn_file_actions_addclose(&fa, fd[0]);
  std::vector<char*> argv = c_argv(args);
  pid_t pid = -1;
  const int err = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fd[1]);
  Captured c;
  if (err != 0) {
    close(fd[0]);
    c.out = args[0] + ": cannot be started (not installed or not on PATH)";
    return c;
  }
  char buf[4096];
  ssize_t n = 0;
  while ((n = read(fd[0], buf, sizeof buf)) > 0) c.out.append(buf, static_cast<std::size_t>(n));
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  c.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return c;
}

std::string join_indices(const std::vector<std::size_t>& indices) {
  std::string s;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (k) s += ',';
    s += std::to_string(indices[k]);
  }
  return s;
}

// ---- local -------------------------------------------------------------------------------

void run_local(const std::vector<Task>& tasks, const std::vector<std::size_t>& indices,
               const ExecutorOptions& o, const fs::path& work, int attempt,
               std::vector<TaskResult>& results) {
  const long cores = std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
  const std::size_t jobs = static_cast<std::size_t>(o.jobs > 0 ? o.jobs : cores);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  auto start = [&](std::size_t i) {
    std::vector<std::string> args = tasks[i].argv;
    std::vector<char*> argv = c_argv(args);
    const std::string log = log_path(work, i).string();
    {
      std::ofstream header(log, std::ios::app);
      header << "== attempt " << attempt << " of task " << i << "\n";
    }
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    pid_t pid = -1;
    const int err = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (err != 0)
      throw std::runtime_error("task " + std::to_string(i) + ": cannot start '" + args[0] + "'");
    running[pid] = i;
  };
  while (next < indices.size() || !running.empty()) {
    while (next < indices.size() && running.size() < jobs) start(indices[next++]);
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) break;
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    write_rc(work, i, rc);
    results[i].exit_code = rc;
    results[i].attempts = attempt;
    results[i].state = rc == 0 ? "COMPLETED" : "FAILED";
    if (!o.quiet)
      std::cerr << "executor: task " << i
                << (rc == 0 ? " done" : " FAILED (exit " + std::to_string(rc) + ")") << "\n";
  }
}

// ---- Slurm -------------------------------------------------------------------------------

/// Scheduler states of the array's tasks (index -> state), from sacct when accounting is on,
/// else from scontrol (which keeps finished jobs for MinJobAge). Empty if neither answers.
std::map<std::size_t, std::string> slurm_task_states(const std::string& job) {
  std::map<std::size_t, std::string> states;
  const Captured acct = capture({"sacct", "-n", "-P", "-X", "-j", job, "-o", "JobID,State"});
  if (acct.rc == 0) {
    std::istringstream in(acct.out);
    std::string line;
    while (std::getline(in, line)) {
      const auto us = line.find('_'), bar = line.find('|');
      if (us == std::string::npos || bar == std::string::npos || bar < us) continue;
      const std::string idx = line.substr(us + 1, bar - us - 1);
      if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos) continue;
      std::string state = line.substr(bar + 1);
      state = state.substr(0, state.find(' '));  // "CANCELLED by 0"
      states[std::stoul(idx)] = state;
    }
    if (!states.empty()) return states;
  }
  const Captured ctl = capture({"scontrol", "-o", "show", "job", job});
  if (ctl.rc != 0) return states;
  std::istringstream in(ctl.out);
  std::string line;
  while (std::getline(in, line)) {
    auto field = [&](const std::string& key) {
      const auto p = line.find(" " + key + "=");
      const auto q = p == std::string::npos ? line.find(key + "=") : p + 1;
      if (q == std::string::npos) return std::string();
      const auto v = q + key.size() + 1;
      return line.substr(v, line.find(' ', v) - v);
    };
    const std::string idx = field("ArrayTaskId"), state = field("JobState");
    if (idx.empty() || idx.find_first_not_of("0123456789") != std::string::npos) continue;
    states[std::stoul(idx)] = state;
  }
  return states;
}

void run_slurm(const std::vector<std::size_t>& indices, const ExecutorOptions& o,
               const fs::path& work, int attempt, std::vector<TaskResult>& results) {
  for (std::size_t i : indices) fs::remove(rc_path(work, i));
  const fs::path script = work / ("array_" + std::to_string(attempt) + ".sh");
  {
    std::ofstream out(script);
    out << slurm_array_script(indices, o, work, attempt);
    if (!out) throw std::runtime_error("cannot write " + script.string());
  }
  const Captured sub = capture({"sbatch", "--parsable", script.string()});
  if (sub.rc != 0)
    throw std::runtime_error("sbatch refused " + script.string() + ": " + sub.out +
                             (sub.rc == -1 ? ""
                                           : " (is SLURM_CONF set? a local cluster: "
                                             "bash scripts/slurm/start.sh)"));
  std::string job = sub.out.substr(0, sub.out.find_first_of(";\n"));
  if (job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
    throw std::runtime_error("sbatch printed no job id: '" + sub.out + "'");
  if (!o.quiet)
    std::cerr << "executor: submitted Slurm array job " << job << " (attempt " << attempt
              << ", tasks " << join_indices(indices) << ") -> " << script.string() << "\n";
  // Follow: the array is finished when squeue lists none of its tasks.
  int squeue_errors = 0;
  std::string last;
  for (;;) {
    const Captured q = capture({"squeue", "-h", "-j", job, "-o", "%i %T"});
    if (q.rc != 0) {
      if (q.out.find("Invalid job id") != std::string::npos) break;  // purged: all done
      if (++squeue_errors > 10)
        throw std::runtime_error("squeue keeps failing for job " + job + ": " + q.out);
    } else {
      squeue_errors = 0;
      if (q.out.find_first_not_of(" \n") == std::string::npos) break;
      const long n = std::count(q.out.begin(), q.out.end(), '\n');
      const std::string now = std::to_string(n) + " task(s) queued or running";
      if (!o.quiet && now != last) std::cerr << "executor: job " << job << ": " << now << "\n";
      last = now;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(o.poll_seconds));
  }
  const std::map<std::size_t, std::string> states = slurm_task_states(job);
  for (std::size_t i : indices) {
    const int rc = read_rc(work, i);
    results[i].exit_code = rc;
    results[i].attempts = attempt;
    const auto s = states.find(i);
    results[i].state = s != states.end() ? s->second : (rc == 0 ? "COMPLETED" : "FAILED");
    if (!o.quiet && rc != 0)
      std::cerr << "executor: task " << i << " FAILED (" << results[i].state
                << (rc >= 0 ? ", exit " + std::to_string(rc) : ", no exit status") << "; log "
                << log_path(work, i).string() << ")\n";
  }
}

}  // namespace

ExecutorKind parse_executor_kind(const std::string& text, const std::string& where) {
  if (text == "local") return ExecutorKind::kLocal;
  if (text == "slurm") return ExecutorKind::kSlurm;
  throw std::invalid_argument(where + ": executor '" + text + "' is not 'local' or 'slurm'");
}

std::string shell_quote(const std::string& arg) {
  std::string q = "'";
  for (char c : arg) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurm_array_script(const std::vector<std::size_t>& indices, const ExecutorOptions& o,
                               const fs::path& work, int attempt) {
  const fs::path w = fs::absolute(work);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by gangue (pipelines/exec/executor.cpp): attempt " << attempt << " of tasks "
    << join_indices(indices) << ".\n"
    << "# Task i runs line i+1 of tasks.txt and writes its exit status to rc/task_i.rc.\n"
    << "#SBATCH --job-name=" << o.job_name << "\n"
    << "#SBATCH --array=" << join_indices(indices);
  if (o.jobs > 0) s << '%' << o.jobs;
  s << "\n#SBATCH --output=" << (w / "log" / "task_%a.log").string() << "\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --chdir=" << fs::current_path().string() << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << o.cpus_per_task << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.account.empty()) s << "#SBATCH --account=" << o.account << "\n";
  if (!o.time_limit.empty()) s << "#SBATCH --time=" << o.time_limit << "\n";
  if (!o.memory.empty()) s << "#SBATCH --mem=" << o.memory << "\n";
  for (const std::string& a : o.sbatch_args) s << "#SBATCH " << a << "\n";
  s << "set -u\n"
    << "export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}\n"
    << "i=$SLURM_ARRAY_TASK_ID\n"
    << "cmd=$(sed -n \"$((i + 1))p\" " << shell_quote((w / "tasks.txt").string()) << ")\n"
    << "echo \"== attempt " << attempt
    << " of task $i (job ${SLURM_ARRAY_JOB_ID}_$i on $(hostname))\"\n"
    << "eval \"$cmd\"\n"
    << "rc=$?\n"
    << "echo $rc > " << shell_quote((w / "rc").string()) << "/task_$i.rc.tmp && mv -f "
    << shell_quote((w / "rc").string()) << "/task_$i.rc.tmp " << shell_quote((w / "rc").string())
    << "/task_$i.rc\n"
    << "exit $rc\n";
  return s.str();
}

bool slurm_available() {
  const Captured c = capture({"sinfo", "-h", "-o", "%T"});
  return c.rc == 0 && c.out.find_first_not_of(" \n") != std::string::npos;
}

fs::path self_executable() { return fs::read_symlink("/proc/self/exe"); }

std::vector<TaskResult> run_tasks(const std::vector<Task>& tasks, const ExecutorOptions& o,
                                  const fs::path& work) {
  if (o.max_attempts < 1)
    throw std::invalid_argument("executor: max_attempts = " + std::to_string(o.max_attempts) +
                                " must be >= 1");
  if (o.cpus_per_task < 1)
    throw std::invalid_argument("executor: cpus_per_task = " + std::to_string(o.cpus_per_task) +
                                " must be >= 1");
  if (o.jobs < 0)
    throw std::invalid_argument("executor: jobs = " + std::to_string(o.jobs) + " must be >= 0");
  for (std::size_t i = 0; i < tasks.size(); ++i)
    if (tasks[i].argv.empty())
      throw std::invalid_argument("executor: task " + std::to_string(i) +
                                  " has an empty command line");
  std::vector<TaskResult> results(tasks.size());
  if (tasks.empty()) return results;
  fs::create_directories(work / "log");
  fs::create_directories(work / "rc");
  if (o.kind == ExecutorKind::kSlurm) {
    std::ofstream list(work / "tasks.txt");
    for (const Task& t : tasks) {
      for (std::size_t k = 0; k < t.argv.size(); ++k)
        list << (k ? " " : "") << shell_quote(t.argv[k]);
      list << "\n";
    }
    if (!list) throw std::runtime_error("cannot write " + (work / "tasks.txt").string());
  }
  std::vector<std::size_t> pending(tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) pending[i] = i;
  for (int attempt = 1; attempt <= o.max_attempts && !pending.empty(); ++attempt) {
    if (attempt > 1 && !o.quiet)
      std::cerr << "executor: resubmitting the " << pending.size() << " failed task(s) "
                << join_indices(pending) << "\n";
    if (o.kind == ExecutorKind::kSlurm)
      run_slurm(pending, o, work, attempt, results);
    else
      run_local(tasks, pending, o, work, attempt, results);
    std::vector<std::size_t> failed;
    for (std::size_t i : pending)
      if (!results[i].ok()) failed.push_back(i);
    pending = failed;
  }
  return results;
}

}  // namespace pipelines
