// Error kinds that every magpile layer throws, and the exit codes the CLI maps them to.
//  InputError: the user's input is wrong (unknown key, value out of range, unreadable file).
//              Exit code 2, nothing written.
//  RunError:   a run that was set up correctly failed (blow-up, solver failure). Exit code 3.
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

}  // namespace magpile
