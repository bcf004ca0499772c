#include "studies/process.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/errors.hpp"

extern char** environ;

namespace magpile::studies {

pid_t spawn(const std::vector<std::string>& argv, const std::string& out_path, const std::string& err_path) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string v(*e);
    if (v.rfind("OMPI_", 0) == 0 || v.rfind("PMIX_", 0) == 0 || v.rfind("PMI_", 0) == 0) continue;
    env.push_back(v);
  }
  // The log's first line is the command, so a run can be repeated (or inspected) by hand. Built
  // before fork: the child only calls async-signal-safe functions.
  std::string command = "# ";
  for (const auto& w : argv) command += (w.find_first_of(" \t'\"") == std::string::npos ? w : "'" + w + "'") + " ";
  command.back() = '\n';
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw RunError(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(128 + SIGTERM);  // the runner died before prctl took effect
    // The runner's handlers are not the run's: the run installs its own (checkpoint on a signal).
    for (int sig : {SIGTERM, SIGINT, SIGHUP}) std::signal(sig, SIG_DFL);
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out >= 0) dup2(out, 1);
    if (err >= 0) dup2(err, 2);
    if (err >= 0) {
      const ssize_t written = write(2, command.data(), command.size());
      (void)written;  // a log without its first line still runs
    }
    std::vector<char*> a, e;
    for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    for (const auto& s : env) e.push_back(const_cast<char*>(s.c_str()));
    e.push_back(nullptr);
    execve(a[0], a.data(), e.data());
    _exit(127);
  }
  return pid;
}

namespace {
volatile std::sig_atomic_t g_stop_signal = 0;
void record_signal(int sig) { g_stop_signal = sig; }
}  // namespace

int stop_signal() { return g_stop_signal; }

StopSignals::StopSignals() {
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = record_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a signal interrupts waitpid
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) sigaction(sig, &sa, nullptr);
}

StopSignals::~StopSignals() {
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) std::signal(sig, SIG_DFL);
}

FolderLock::FolderLock(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / ".magpile.lock").string();
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError("cannot create the lock file '" + path + "': " + std::strerror(errno));
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    std::ifstream in(path);
    std::string holder;
    std::getline(in, holder);
    close(fd_);
    fd_ = -1;
    throw InputError("the study folder '" + dir + "' is in use by another study run (pid " + (holder.empty() ? "?" : holder) +
                     "); wait for it to finish, or give this one another --out");
  }
  const std::string me = std::to_string(getpid()) + "\n";
  if (ftruncate(fd_, 0) == 0 && write(fd_, me.data(), me.size()) < 0) {
    // The pid is only a courtesy for the message above; the lock itself holds.
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) close(fd_);  // releases the lock
}

pid_t wait_any_for(int& exit_code, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
      return pid;
    }
    if (pid < 0 && errno != EINTR) throw RunError(std::string("waitpid failed: ") + std::strerror(errno));
    if (stop_signal()) return -1;
    if (std::chrono::steady_clock::now() >= until) return 0;
    usleep(100000);  // a signal cuts it short
  }
}

bool run_progress(const std::string& log_path, double& fraction, std::string& eta) {
  std::ifstream in(log_path, std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  in.seekg(std::max<std::streamoff>(0, size - 600));
  std::string tail((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = tail.rfind("dem: step ");
  if (at == std::string::npos) return false;
  long long a = 0, b = 0;
  char e[32] = {0};
  const char* line = tail.c_str() + at;
  if (std::sscanf(line, "dem: step %lld/%lld", &a, &b) != 2 || b <= 0) return false;
  fraction = double(a) / double(b);
  const char* p = std::strstr(line, "ETA ");
  eta = p && std::sscanf(p, "ETA %31s", e) == 1 ? e : "?";
  return true;
}

pid_t wait_any(int& exit_code) {
  int status = 0;
  const pid_t pid = waitpid(-1, &status, 0);
  if (pid < 0 && errno == EINTR) return -1;
  if (pid < 0) throw RunError(std::string("waitpid failed: ") + std::strerror(errno));
  exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return pid;
}

std::string self_exe() { return std::filesystem::read_symlink("/proc/self/exe").string(); }

}  // namespace magpile::studies
