// The entry point the benchmark programs share: run(argc, argv), with bad input (InputError) reported
// as "<name>: <message>" and exit code 2, any other failure with exit code 3.
#pragma once
#include <exception>
#include <iostream>

#include "core/errors.hpp"

namespace magpile::bench {

template <class Run>
int guarded_main(const char* name, int argc, char** argv, Run run) {
  try {
    return run(argc, argv);
  } catch (const InputError& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << name << ": " << e.what() << "\n";
    return 3;
  }
}

}  // namespace magpile::bench
