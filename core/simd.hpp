// Which SIMD target the hot kernels run on. They are written once against Google Highway
// (particles/dipole_block.cpp) and compiled for every x86-64 target Highway can reach (SSSE3, SSE4,
// AVX2, AVX-512, and a portable emulation; NEON/SVE on aarch64); at start-up Highway picks the best the
// CPU supports. The environment variable MAGPILE_SIMD restricts that choice to a named target or
// worse ones (MAGPILE_SIMD=avx2 on an AVX-512 machine measures what an AVX2 machine runs), and the
// target in use is recorded in every output file and --json (core/provenance.hpp: simd_target).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace magpile::simd {

// The target the dispatched kernels run on now, in lower case ("avx3" is AVX-512, "avx2", "sse4", ...).
std::string target();
// Every target compiled into this binary that this CPU can run, best first.
std::vector<std::string> available_targets();
// Applies MAGPILE_SIMD if set (once; later calls return at once). Throws InputError naming the
// variable, its value and the targets this CPU can run when the value is not one of them.
void apply_environment();
// Restricts dispatch to `name` or worse targets (as MAGPILE_SIMD does); "" lifts the restriction.
void restrict_to(const std::string& name);

}  // namespace magpile::simd
