#include "util/process_supervisor.h"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace skyshield::util {

ProcessSupervisor::~ProcessSupervisor() { StopAll(std::chrono::seconds(2)); }

pid_t ProcessSupervisor::Start(const Spec& spec) {
  if (access(spec.executable.c_str(), X_OK) != 0) {
    throw std::runtime_error("cannot start " + spec.name + ": '" + spec.executable + "' is not executable");
  }
  std::vector<std::string> argv_storage;
  argv_storage.push_back(spec.executable);
  argv_storage.insert(argv_storage.end(), spec.args.begin(), spec.args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_storage) argv.push_back(arg.data());
  argv.push_back(nullptr);
  int log_fd = -1;
  if (!spec.log_path.empty()) {
    log_fd = open(spec.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log_fd < 0) throw std::runtime_error("cannot open log '" + spec.log_path + "': " + std::strerror(errno));
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    if (log_fd >= 0) close(log_fd);
    throw std::runtime_error("fork failed for " + spec.name + ": " + std::strerror(errno));
  }
  if (pid == 0) {
    // Child: default signal dispositions and an empty mask (the parent may block SIGINT/SIGTERM for sigwait).
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGHUP, SIG_DFL);
    signal(SIGUSR1, SIG_DFL);
    // A process group of its own: a terminal's Ctrl-C reaches the supervisor alone, which stops its children in
    // order; were it to reach them too, the supervisor's own SIGTERM to a landing gateway would be its second
    // stop request, an emergency stop.
    setpgid(0, 0);
    // A stop request (SIGHUP) when the supervisor dies; if it died before this line, the child was already
    // reparented and stops at once.
    prctl(PR_SET_PDEATHSIG, SIGHUP);
    if (getppid() != parent) _exit(128 + SIGHUP);
    if (log_fd >= 0) {
      dup2(log_fd, STDOUT_FILENO);
      dup2(log_fd, STDERR_FILENO);
    }
    execv(spec.executable.c_str(), argv.data());
    _exit(127);
  }
  if (log_fd >= 0) close(log_fd);
  children_.push_back(Child{spec.name, pid});
  return pid;
}

std::optional<ProcessSupervisor::Exit> ProcessSupervisor::Reap(pid_t pid, int status) {
  const auto it = std::find_if(children_.begin(), children_.end(), [pid](const Child& c) { return c.pid == pid; });
  if (it == children_.end()) return std::nullopt;
  Exit exit;
  exit.name = it->name;
  if (WIFSIGNALED(status)) {
    exit.signaled = true;
    exit.status = 128 + WTERMSIG(status);
  } else {
    exit.status = WEXITSTATUS(status);
  }
  children_.erase(it);
  return exit;
}

std::optional<ProcessSupervisor::Exit> ProcessSupervisor::WaitAny(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!children_.empty()) {
    for (const Child& child : std::vector<Child>(children_)) {
      int status = 0;
      const pid_t pid = waitpid(child.pid, &status, WNOHANG);
      if (pid == child.pid) return Reap(pid, status);
    }
    if (std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return std::nullopt;
}

std::optional<ProcessSupervisor::Exit> ProcessSupervisor::Stop(const std::string& name, std::chrono::milliseconds grace) {
  const auto it = std::find_if(children_.begin(), children_.end(), [&](const Child& c) { return c.name == name; });
  if (it == children_.end()) return std::nullopt;
  const pid_t pid = it->pid;
  kill(pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + grace;
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) return Reap(pid, status);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return Reap(pid, status);
}

std::vector<ProcessSupervisor::Exit> ProcessSupervisor::StopAll(std::chrono::milliseconds grace) {
  std::vector<Exit> exits;
  while (!children_.empty()) {
    if (auto exit = Stop(children_.back().name, grace)) exits.push_back(*exit);
  }
  return exits;
}

bool ProcessSupervisor::Kill(const std::string& name) {
  const auto it = std::find_if(children_.begin(), children_.end(), [&](const Child& c) { return c.name == name; });
  if (it == children_.end()) return false;
  const pid_t pid = it->pid;
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  Reap(pid, status);
  return true;
}

bool ProcessSupervisor::running(const std::string& name) const {
  return std::any_of(children_.begin(), children_.end(), [&](const Child& c) { return c.name == name; });
}

pid_t ProcessSupervisor::pid(const std::string& name) const {
  const auto it = std::find_if(children_.begin(), children_.end(), [&](const Child& c) { return c.name == name; });
  return it == children_.end() ? 0 : it->pid;
}

std::vector<std::string> ProcessSupervisor::running_names() const {
  std::vector<std::string> names;
  for (const Child& c : children_) names.push_back(c.name);
  return names;
}

}  // namespace skyshield::util
