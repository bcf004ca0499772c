// One block of the dipole sum (DipoleSum::sum_blocks): the whole force (k = 1), or the near or far
// part of multiple time stepping, in 2D or 3D. One source (dipole_block.cpp), written against Google
// Highway and compiled for every SIMD target it reaches; the best one the CPU supports runs
// (core/simd.hpp says which, MAGPILE_SIMD restricts it).
//
// It computes dipole::pair_force (particles/dipole_kernel.hpp: F = K / r^5 [(1 - 5 (b.r)^2 / r^2) r
// + 2 (b.r) b]) weighted by dipole::near_weight, over each grain's partner ranges cut into chunks of
// up to DipoleSum::kLanes partners (DipoleSum::prepare):
//  * a chunk is loaded as whole vectors (lanes past a range's end get K = 0), so its loop ends once
//    per grain; ranges hold 1-2 chunks in the near sum and ending a loop per range costs a branch
//    misprediction each. A chunk may span two ranges (two-part: two loads and a blend per array),
//    which cuts the near chunks by a quarter;
//  * a vector narrower than kLanes (AVX2: 4 doubles, SSE4: 2) takes a chunk in kLanes / lanes steps;
//  * the i-side sums stay in registers and are reduced once per grain.
// What each of these buys and what bounds the kernel: docs/benchmarks.md, "What bounds the dipole
// kernel". The folded constants and the order of the i-side additions differ from
// dipole::pair_force, so the forces agree with it to rounding (tests/test_dem_perf_dipole.cpp,
// test_dem_mts.cpp, test_simd_targets.cpp: every target against the reference pair kernel, 1e-12);
// the blocks do not depend on the threads, so neither do the forces.
#pragma once
#include <cstddef>
#include <cstdint>

#include "particles/dipole_sum.hpp"

namespace magpile::dem {

// Block inputs: the sorted grains [k0, k1), their chunks (chunk c of grain k, cstart[k] <= c <
// cstart[k + 1]: lanes t < a are j = ja + t, lanes a <= t < n are j = jb + t), the padded sorted
// positions and moments (Z only in 3D), the unit field direction b, K_ij = kc m_i m_j, the cutoff
// rc2 = r_c^2 and the near/far switch (r_in, 1 / width). The forces on the partners add into
// (ox, oy, oz); minus their sum goes into (ox, oy, oz)[k]. All arrays are padded by kLanes past the
// last grain.
struct DipoleBlock {
  const double *X, *Y, *Z, *M;
  const std::uint32_t* cstart;
  const DipoleSum::Chunk* chunks;
  std::size_t k0, k1;
  double kc, bx, by, bz, rc2, r_in, inv_width;
  double *ox, *oy, *oz;
};

// d3: use Z, bz and oz; two: the chunks may have two parts.
void dipole_block(const DipoleBlock& blk, DipolePart part, bool two, bool d3);

}  // namespace magpile::dem
