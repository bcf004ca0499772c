// The pool of a study's runs (studies/study_launch.cpp): child processes, at most `jobs` at a time, taken in
// the order given, each launched once the pile it continues (a base pile, the study's initial pile) has been
// grown; a run whose pile was not made is reported, not started. A stop signal is passed on to the running
// runs once: a run takes a second signal for "stop at once, without a checkpoint" (core/stop_signals.hpp).
// The processes and the study's bookkeeping come in through Hooks, so the pool holds only the order.
#pragma once
#include <sys/types.h>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <vector>

namespace magpile::studies::detail {

class RunPool {
 public:
  struct Pile {
    std::size_t run;             // the run that grows it
    std::filesystem::path file;  // its file once grown
  };
  struct Hooks {
    std::function<pid_t(std::size_t)> launch;                          // start run i
    std::function<void(std::size_t, int)> finished;                    // run i exited with this code
    std::function<std::optional<Pile>(std::size_t)> pile_of;           // the pile run i continues, if a run grows it
    std::function<bool(std::size_t)> resumable;                        // run i resumes a checkpoint (needs no pile)
    std::function<void(std::size_t, std::size_t)> not_started;         // run i not started: run j's pile is missing
    std::function<void(const std::map<pid_t, std::size_t>&)> status;   // every 30 s: the runs running
  };
  RunPool(int jobs, Hooks hooks) : jobs_(jobs), hooks_(std::move(hooks)) {}

  // Runs `list` (indices the hooks know) and returns when each has finished or was not started, or, after a
  // stop signal, when the running ones have stopped.
  void run(const std::vector<std::size_t>& list);

 private:
  void launch_ready(std::vector<std::size_t>& waiting, std::map<pid_t, std::size_t>& running);
  void pass_on_stop(const std::map<pid_t, std::size_t>& running);

  int jobs_;
  Hooks hooks_;
  std::vector<bool> unfinished_;  // by run index: in the list and not yet finished
  bool forwarded_stop_ = false;   // the stop signal has been passed on to the running runs
};

}  // namespace magpile::studies::detail
