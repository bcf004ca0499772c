// Child processes for the study runner: start a magpile run with its output redirected, wait for any.
#pragma once
#include <string>
#include <sys/types.h>
#include <vector>

namespace magpile::studies {

// Starts argv[0] with arguments argv, stdout to out_path, stderr to err_path. MPI launcher variables
// are removed from the child's environment so that a rank's child does not think it is that rank. The
// child gets SIGTERM when the runner dies, however it dies (it then writes a checkpoint and stops): no
// run is left orphaned, writing on its own.
pid_t spawn(const std::vector<std::string>& argv, const std::string& out_path, const std::string& err_path);
// Waits for any child; returns its pid and sets exit_code (128 + signal if killed); -1 if a signal
// interrupted the wait (the caller looks at stop_signal()).
pid_t wait_any(int& exit_code);

// As wait_any, waiting at most `seconds`: 0 if no child ended by then.
pid_t wait_any_for(int& exit_code, double seconds);

// The last progress line of a run's log ("dem: step a/b  t = ... ETA ..."): its completed fraction and its
// own estimate of the time left, for the runner's status line; false if the log has none yet.
bool run_progress(const std::string& log_path, double& fraction, std::string& eta);

// While alive, SIGTERM, SIGINT and SIGHUP do not kill the runner: they are recorded (stop_signal()) and
// interrupt wait_any, so the runner can pass them on to its runs and wait for their checkpoints.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};
int stop_signal();  // 0: none received

// An exclusive lock on a folder (flock on <dir>/.magpile.lock), held while alive: InputError naming the
// folder if another process holds it. The kernel drops it when the holder dies, so it never goes stale.
class FolderLock {
 public:
  explicit FolderLock(const std::string& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};
// This executable's path (/proc/self/exe).
std::string self_exe();

}  // namespace magpile::studies
