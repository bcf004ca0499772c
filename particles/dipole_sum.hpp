// The dipole force sum of the DEM over a half Verlet list (thesis §2.5.3), 2D
// or 3D: in 3D the windows below are the same x columns and y ranges, cut in z as well only where
// the box is wide enough for that to leave columns out of a window (the short near-part list of
// multiple time stepping in a wide box; the thesis's 3-10 d boxes hold every z in one column), and
// the kernel adds dz.
//
// Moments are induced and aligned with one field direction b, so a pair's force depends only on
// its separation, b and the product m_i m_j (dipole::pair_force_2d). The sum is organised for
// speed and for reproducibility:
//  * spatial sorting: at each list rebuild the grains are sorted (internally; the Grains order
//    is untouched) into columns half the list's reach (cutoff + skin) wide, by y within a
//    column. Every partner of sorted grain k that the half list can hold then lies in the rest
//    of k's column or in the next two columns, inside |dy| < reach at build time (narrower in a
//    column farther across, where the reach leaves less of a circle): a few contiguous index
//    ranges. Each grain's ranges are cut into one flat list of chunks of kLanes partners
//    (cstart_, chunks_), which the block kernel (dipole_block.hpp: one Highway source, run on the
//    best SIMD target the CPU has) loads with unit stride (no gathers or scatters), branch-free
//    (the cutoff is a mask on K; pairs of the window outside the cutoff give exactly 0); it adds
//    +F to j and sums -F into k (Newton's third law). The windows evaluate more pairs than the
//    list holds (computed_pairs()), but each costs far less than a gathered one;
//  * the sorted grains are cut into a FIXED number of contiguous blocks of equal work
//    (kBlocks, independent of the thread count); each block adds into its own force buffer, and
//    the buffers are summed per grain in block order. Which thread runs a block never changes a
//    bit of the result, so any thread count gives bit-identical forces (tested), and the
//    blocks spread over the threads with no data races.
// The windows and blocks are recomputed only when the list is rebuilt (prepare()): they are
// valid as long as the list is (no grain moved more than skin/2).
#pragma once
#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <vector>

#include "particles/neighbour_list.hpp"
#include "particles/threads.hpp"

namespace magpile::dem {

// Which part of the force a call adds (multiple time stepping): everything, the near
// part S(r) F or the far part (1 - S(r)) F, with S = dipole::near_weight.
enum class DipolePart { All, Near, Far };
struct DipoleSplit { DipolePart part = DipolePart::All; double r_in = 0, inv_width = 0; };

class DipoleSum {
 public:
  static constexpr std::size_t kBlocks = 16;
  static constexpr std::size_t kLanes = 8;  // partners per chunk: one AVX-512 vector of doubles, two AVX2 ones
  // kLanes partners of one grain: lanes t < a are j = ja + t, lanes a <= t < n are j = jb + t (the
  // start of its next range), lanes from n on are empty.
  struct Chunk { std::uint32_t ja, jb; std::uint8_t a, n; };

  // Call after each rebuild of `list` (n = number of grains it was built for): uses its
  // build-time positions, cutoff and skin, so add_forces covers every pair the list covers.
  void prepare(const HalfList& list, std::size_t n);

  // Adds the dipole forces to (fx, fy): K_ij = kc m_i m_j with kc = 3 mu0 / (4 pi), pairs
  // farther than sqrt(rc2) contribute exactly zero. (bx, by) are the in-plane components of the
  // unit field direction (b_z drops out of the in-plane force, see dipole::pair_force_2d).
  // `alongside` (if given) is other work of the same force evaluation that writes none of the
  // sum's inputs or buffers (the DEM's contact loop): one thread runs it while the others start on
  // the blocks, and it is finished before the sum is added to (fx, fy), so the forces add in the
  // same order as when it runs first. An exception it throws is rethrown after the sum.
  void add_forces(const double* x, const double* y, const double* m, double kc, double bx, double by, double rc2,
                  double* fx, double* fy, DipoleSplit split = {}, const std::function<void()>& alongside = {});
  // 3D: positions (x, y, z), the full unit field direction b, forces into (fx, fy, fz).
  void add_forces_3d(const double* x, const double* y, const double* z, const double* m, double kc, const double b[3],
                     double rc2, double* fx, double* fy, double* fz, DipoleSplit split = {},
                     const std::function<void()>& alongside = {});

 // Pairs the vector loop evaluates (the listed pairs plus the extra ones of the windows).
  std::size_t computed_pairs() const { return computed_; }
  // The block kernel's chunks of up to kLanes partners.
  std::size_t chunks() const { return chunks_.size(); }

 private:
  // Which thread computes which block, in one call (sum_blocks): claimed from both ends.
  struct Claims {
    SpinBarrier barrier;  // after the blocks and after the first gather pass; sized by the loader
    std::atomic<std::uint8_t> taken[kBlocks] = {};
    std::atomic<std::size_t> front{0};            // the next block for the non-master threads
    std::atomic<std::size_t> master_low{kBlocks};  // the master's lowest block (kBlocks: none)
  };
  // prepare()'s steps.
  struct Columns {
    double h, xlo, zlo;                    // column side, lowest x and z
    std::size_t ncz, ncol;                 // columns across z, columns in all
    std::vector<std::size_t> col, cstart;  // each grain's column; each column's first sorted grain
    std::vector<double> sy;                // y in sorted order
  };
  Columns sort_into_columns(const HalfList& list);
  void build_windows(const HalfList& list, const Columns& columns);
  void cut_chunks();
  void cut_blocks();
  template <DipolePart P, bool D3>
  // team: called by every thread of a parallel region (work-shared); else by one thread alone.
  void sum_blocks(bool team, Claims& claims, double kc, double bx, double by, double bz, double rc2, double r_in,
                  double inv_width);
  void gather(bool team, Claims& claims, double* const f[3], int dims);
  template <bool D3>
  void run(const double* const pos[3], const double* m, double kc, const double b[3], double rc2, double* const f[3],
           DipoleSplit split, const std::function<void()>& alongside);
  void load_sorted(const double* x, const double* y, const double* z, const double* m);  // z = nullptr: 2D
  static int loader(bool alongside);
  static void run_alongside(const std::function<void()>& alongside, std::exception_ptr& failed);

  std::size_t n_ = 0, computed_ = 0;
  std::vector<std::size_t> first_;           // block b covers sorted grains [first_[b], first_[b+1])
  std::vector<std::size_t> last_;            // and writes its buffer's slots [first_[b], last_[b])
  std::vector<double> sum_;                  // per sorted grain, the blocks' forces added in block order (gather)
  std::vector<std::uint32_t> perm_;          // sorted position k holds grain perm_[k]
  std::vector<std::uint32_t> rank_;          // grain i sits at sorted position rank_[i]
  std::vector<std::uint32_t> rstart_, lo_, hi_;  // per sorted grain: ranges [lo, hi) of partners
  std::vector<std::uint32_t> cstart_;  // sorted grain k's chunks: chunks_[cstart_[k] .. cstart_[k+1])
  std::vector<Chunk> chunks_;          // the block kernel's chunks of up to kLanes partners
  bool two_part_ = false;              // chunks_ may take two ranges (prepare says when)
  std::vector<double> px_, py_, pz_, pm_;    // positions and moments in sorted order (pz_ 3D only)
  std::vector<double> bx_, by_, bz_;         // kBlocks buffers of forces, sorted order (bz_ 3D only)
};

}  // namespace magpile::dem
