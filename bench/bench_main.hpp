// The entry point the benchmark programs share: run(argc, argv), with bad input (InputError) reported
// as "<name>: <message>" and exit code 2, any other failure with exit code 3. MAGPILE_SIMD applies as
// in magpile itself (core/simd.hpp).
#pragma once
#include <exception>
#include <iostream>

#include "core/errors.hpp"
#include "core/simd.hpp"

namespace magpile::bench {

template <class Run>
int guarded_main(const char* name, int argc, char** argv, Run run) {
  try {
    simd::apply_environment();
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
