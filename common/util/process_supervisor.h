#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace skyshield::util {

/// Starts child processes, watches them and stops them cleanly: the local stack of `skyshield up` and the
/// integration tests' real processes.
class ProcessSupervisor {
 public:
  struct Spec {
    std::string name;                 ///< for messages, e.g. "safety_verifier"
    std::string executable;           ///< path
    std::vector<std::string> args;    ///< without argv[0]
    std::string log_path;             ///< stdout and stderr go here; empty: inherit
  };
  struct Exit {
    std::string name;
    int status = 0;          ///< exit code, or 128 + signal number if killed by a signal
    bool signaled = false;
  };

  ProcessSupervisor() = default;
  ~ProcessSupervisor();  ///< stops whatever is still running
  ProcessSupervisor(const ProcessSupervisor&) = delete;
  ProcessSupervisor& operator=(const ProcessSupervisor&) = delete;

  /// Starts `spec` in a process group of its own (a terminal's signals reach the supervisor, not the child). The
  /// child gets SIGHUP when the thread that started it ends (prctl PR_SET_PDEATHSIG; once more for each further
  /// thread of the dying supervisor), so that a supervisor killed outright (SIGKILL, a crash) does not leave its
  /// services flying: every Skyshield process takes SIGHUP as one stop request, the gateway lands. So call Start
  /// from a thread that outlives the child (main's). The child's pid is also `pid(name)`.
  /// @throws std::runtime_error if the process cannot be started (missing executable, fork failure).
  pid_t Start(const Spec& spec);
  /// Waits up to `timeout` for any child to exit; returns it, or nullopt on timeout.
  std::optional<Exit> WaitAny(std::chrono::milliseconds timeout);
  /// Sends SIGTERM to one child (by name); then SIGKILL if it has not exited after `grace`. Returns its exit.
  std::optional<Exit> Stop(const std::string& name, std::chrono::milliseconds grace = std::chrono::seconds(5));
  /// Stops every running child (SIGTERM, then SIGKILL after `grace`), in reverse start order.
  std::vector<Exit> StopAll(std::chrono::milliseconds grace = std::chrono::seconds(5));
  /// SIGKILL, no grace (for fault-injection tests).
  bool Kill(const std::string& name);
  bool running(const std::string& name) const;
  /// The pid of a running child, or 0.
  pid_t pid(const std::string& name) const;
  std::vector<std::string> running_names() const;

 private:
  struct Child {
    std::string name;
    pid_t pid;
  };
  std::optional<Exit> Reap(pid_t pid, int status);
  std::vector<Child> children_;
};

}  // namespace skyshield::util
