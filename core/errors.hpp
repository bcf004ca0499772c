// Error kinds that every magpile layer throws, and the exit codes the CLI maps them to.
//  InputError: the user's input is wrong (unknown key, value out of range, unreadable file).
//              Exit code 2, nothing written.
//  RunError:   a run that was set up correctly failed (blow-up, solver failure, a write the disk
//              refused). Exit code 3.
//  Interrupted: a run stopped by a signal after saving what it could (a checkpoint). Exit code
//              128 + the signal's number, as a shell reports a process killed by it.
#pragma once
#include <stdexcept>
#include <string>

namespace magpile {

inline constexpr int kExitInputError = 2;
inline constexpr int kExitRunError = 3;

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

class RunError : public std::runtime_error {
 public:
  explicit RunError(const std::string& what) : std::runtime_error(what) {}
};

// A command that ran correctly and answers with an exit code of its own (a check that failed: 1), having
// printed its report. Not an error: main() exits with the code and prints nothing more.
struct ExitCode {
  int code;
};

class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signo, const std::string& what) : std::runtime_error(what), signo_(signo) {}
  int signo() const { return signo_; }
  int exit_code() const { return 128 + signo_; }

 private:
  int signo_;
};

}  // namespace magpile
