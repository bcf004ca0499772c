// Threads of the DEM force loops. OpenMP's default (one thread per core) oversubscribes the
// machine when several runs share it (a study with --jobs 2: two 2-thread runs on 2 cores ran
// 2.2x slower per step than two 1-thread runs, measured), so the DEM uses one thread unless
// OMP_NUM_THREADS is set explicitly or set_threads() says otherwise.
#pragma once
#include <cstddef>

namespace magpile::dem {

// The per-grain loops (contacts, kicks) go parallel only above this many grains. On the 2-vCPU
// development VM, 1038 grains: the threaded contact loop took as long on two threads as on one
// (0.030 ms; measured again on a quiet machine), the kicks gained nothing. Below it, with R > 0,
// the serial contact loop runs on one thread alongside the dipole sum on the others (dem.cpp).
// Measure again on a many-core node.
inline constexpr std::size_t kParallelGrains = 20000;

// n >= 1: use n threads; n = 0: back to the default (OMP_NUM_THREADS if set, else 1).
void set_threads(int n);
int threads();

}  // namespace magpile::dem
