// A polite stop for long runs: while a StopSignals guard lives, SIGTERM, SIGINT and SIGHUP do not
// kill the process but are recorded, and the run polls stop_signal() between steps so that it can
// save its state (a checkpoint) and exit. The handler is one-shot: a second signal of the same kind
// takes its default action, so a user who presses Ctrl-C twice is not kept waiting. A signal the
// process inherited as ignored (nohup, a background job of a non-interactive shell) stays ignored.
#pragma once
#include <string>

namespace magpile {

class StopSignals {
 public:
  StopSignals();   // installs the handlers and clears any earlier request
  ~StopSignals();  // restores the dispositions found and forgets the request
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};

// The number of the first stop signal received while a guard is installed; 0 if none.
int stop_signal();

// "SIGTERM", "SIGINT", "SIGHUP", else "signal N".
std::string signal_name(int signo);

}  // namespace magpile
