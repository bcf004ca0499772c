#include "particles/dipole_sum.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <numeric>
#include <stdexcept>

#include "particles/dipole_block.hpp"
#include "particles/threads.hpp"

namespace magpile::dem {
namespace {
// Columns half the list's reach wide: a pair closer than the reach is at most 2 columns apart
// (the fastest of 1-4 columns per reach, docs/benchmarks.md).
constexpr std::size_t kSpan = 2;
}  // namespace

void DipoleSum::prepare(const HalfList& list, std::size_t n) {
  n_ = n;
  perm_.resize(n);
  std::iota(perm_.begin(), perm_.end(), std::uint32_t(0));
  rstart_.assign(n + 1, 0);
  lo_.clear();
  hi_.clear();
  first_.assign(kBlocks + 1, n);
  first_[0] = 0;
  last_.assign(kBlocks, 0);
  const bool d3 = !list.z0.empty();
  bx_.assign(kBlocks * (n + kLanes), 0.0);
  by_.assign(kBlocks * (n + kLanes), 0.0);
  bz_.assign(d3 ? kBlocks * (n + kLanes) : 0, 0.0);
  // Padding grains 1 km away with no moment: outside any cutoff, and their force is an exact 0
  // (finite r, K = 0; at r = inf the kernel would give 0 * NaN).
  px_.assign(n + kLanes, 1e3); py_.assign(n + kLanes, 1e3); pm_.assign(n + kLanes, 0.0);
  pz_.assign(d3 ? n + kLanes : 0, 1e3);
  if (n == 0) return;
  const Columns columns = sort_into_columns(list);
  build_windows(list, columns);
  cut_chunks();
  cut_blocks();
}

// The grains sorted into columns of side h in x (and in 3D in z too, where that leaves some columns out of
// a grain's windows), by y inside a column: perm_ and rank_, and what the windows need of the columns.
DipoleSum::Columns DipoleSum::sort_into_columns(const HalfList& list) {
  const std::size_t n = n_;
  const bool d3 = !list.z0.empty();
  const std::vector<double>& x = list.x0;
  const std::vector<double>& y = list.y0;
  const double reach = list.cutoff + list.skin;
  const auto [xlo_it, xhi_it] = std::minmax_element(x.begin(), x.end());
  const double xlo = *xlo_it, xhi = *xhi_it;
  // Columns of side h in x (and in 3D in z too, so that the short near-part list of multiple time
  // stepping does not sweep the whole width of a wide box), sorted by y inside.
  double zlo = 0, zspan = 0;
  if (d3) {
    const auto [a, b] = std::minmax_element(list.z0.begin(), list.z0.end());
    zlo = *a;
    zspan = *b - *a;
  }
  const double h = std::max(reach / double(kSpan), (xhi - xlo + zspan) / double(4 * n + 64));  // caps the column count
  // Cut z only where that leaves some columns out of a grain's windows (more than 2 kSpan + 1 of
  // them); otherwise the cut only shortens the ranges, which costs more than it saves.
  const std::size_t ncz_cut = d3 ? std::size_t(zspan / h) + 1 : 1;
  const std::size_t ncz = ncz_cut > 2 * kSpan + 1 ? ncz_cut : 1;
  std::vector<std::size_t> col(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t cz = d3 ? std::min(ncz - 1, std::size_t((list.z0[i] - zlo) / h)) : 0;
    col[i] = std::size_t((x[i] - xlo) / h) * ncz + cz;
  }
  std::sort(perm_.begin(), perm_.end(), [&](std::uint32_t a, std::uint32_t b) {
    return col[a] != col[b] ? col[a] < col[b] : y[a] != y[b] ? y[a] < y[b] : a < b;
  });
  rank_.resize(n);
  for (std::size_t k = 0; k < n; ++k) rank_[perm_[k]] = std::uint32_t(k);
  const std::size_t ncol = col[perm_[n - 1]] + 1;
  std::vector<std::size_t> cstart(ncol + 1, 0);
  std::vector<double> sy(n);
  for (std::size_t k = 0; k < n; ++k) {
    ++cstart[col[perm_[k]] + 1];
    sy[k] = y[perm_[k]];
  }
  for (std::size_t c = 0; c < ncol; ++c) cstart[c + 1] += cstart[c];
  return Columns{h, xlo, zlo, ncz, ncol, std::move(col), std::move(cstart), std::move(sy)};
}

// Per sorted grain, the index ranges of its partners in the columns' order (rstart_, lo_, hi_).
void DipoleSum::build_windows(const HalfList& list, const Columns& columns) {
  const std::size_t n = n_;
  const std::vector<double>& x = list.x0;
  const double reach = list.cutoff + list.skin;
  const double h = columns.h, xlo = columns.xlo, zlo = columns.zlo;
  const std::size_t ncz = columns.ncz, ncol = columns.ncol;
  const std::vector<std::size_t>& col = columns.col;
  const std::vector<std::size_t>& cstart = columns.cstart;
  const std::vector<double>& sy = columns.sy;
  // Per sorted grain k in column (cx, cz): the rest of its own column, the next kSpan columns in z,
  // and the next kSpan columns in x at z offsets -kSpan .. kSpan (2D: only the x ones), each
  // within |dy| < e at build time (sorted by y within a column, so each is one index range). In its
  // own column e = reach; in another, e = sqrt(reach^2 - p^2) with p the distance across, in x and
  // z, from grain k to the column's nearest edge: every grain of the column is at least p away
  // across, so one closer than the reach has dy^2 < reach^2 - p^2. This leaves out 17 % of the
  // near windows' pairs and 9 % of the whole list's (docs/benchmarks.md).
  auto across = [&](double from, double lo_edge, double hi_edge) {  // distance to [lo_edge, hi_edge), 0 inside
    const double margin = 1e-9 * h;  // the column index came from a floor of a rounded quotient
    return std::max(0.0, std::max(lo_edge - from, from - hi_edge) - margin);
  };
  auto add_range = [&](std::size_t k, std::size_t cc, bool own) {
    if (cc >= ncol) return;
    const auto b0 = sy.begin() + std::ptrdiff_t(own ? k + 1 : cstart[cc]);
    const auto b1 = sy.begin() + std::ptrdiff_t(cstart[cc + 1]);
    if (b0 >= b1) return;
    double e = reach;
    if (!own) {
      const std::size_t g = perm_[k];
      const double xc = xlo + double(cc / ncz) * h, px = across(x[g], xc, xc + h);
      double pz = 0;
      if (ncz > 1) {
        const double zc = zlo + double(cc % ncz) * h;
        pz = across(list.z0[g], zc, zc + h);
      }
      const double e2 = reach * reach - px * px - pz * pz;
      if (!(e2 > 0)) return;
      e = std::sqrt(e2);
    }
    const auto l = std::lower_bound(b0, b1, sy[k] - e), u = std::lower_bound(l, b1, sy[k] + e);
    if (u > l) {
      lo_.push_back(std::uint32_t(l - sy.begin()));
      hi_.push_back(std::uint32_t(u - sy.begin()));
    }
  };
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t c = col[perm_[k]], cx = c / ncz, cz = c % ncz;
    add_range(k, c, true);
    for (std::size_t zz = cz + 1; zz <= std::min(ncz - 1, cz + kSpan); ++zz) add_range(k, cx * ncz + zz, false);
    for (std::size_t xx = cx + 1; xx <= cx + kSpan; ++xx)
      for (std::size_t zz = cz >= kSpan ? cz - kSpan : 0; zz <= std::min(ncz - 1, cz + kSpan); ++zz)
        add_range(k, xx * ncz + zz, false);
    rstart_[k + 1] = std::uint32_t(lo_.size());
  }
}

// The block kernel's chunks (cstart_, chunks_), one-part or two-part (two_part_).
void DipoleSum::cut_chunks() {
  const std::size_t n = n_;
  // The flat chunk list of the block kernel (dipole_block.hpp): a grain's ranges one after the
  // other, cut into chunks of kLanes partners, one-part (each chunk within one range) or two-part:
  // a chunk may take the end of one range and the start of the next (lanes t < a: j = ja + t;
  // a <= t < n: j = jb + t), so that only a grain's last chunk runs partly empty, at the cost of two
  // loads per array and two updates per force component. The near windows' ranges hold ~5 grains
  // each, and one chunk per range leaves ~40 % of their lanes empty; the whole list's ranges are
  // long, and there the two-part updates cost more than the few chunks they save. So two-part
  // chunks are used where they save at least a fifth of the chunks.
  auto cut_two_part = [&](bool keep) {  // keep = false: only count them
    cstart_.assign(n + 1, 0);
    chunks_.clear();
    std::size_t count = 0;
    for (std::size_t k = 0; k < n; ++k) {
      std::uint32_t r = rstart_[k], at = r < rstart_[k + 1] ? lo_[r] : 0;
      auto take = [&](std::uint32_t want, std::uint32_t& from) {  // up to `want` partners from the current range
        const std::uint32_t got = std::min(want, hi_[r] - at);
        from = at;
        at += got;
        if (at == hi_[r] && ++r < rstart_[k + 1]) at = lo_[r];
        return got;
      };
      while (r < rstart_[k + 1]) {
        Chunk c{};
        const std::uint32_t a = take(std::uint32_t(kLanes), c.ja);
        c.a = c.n = std::uint8_t(a);
        c.jb = c.ja;  // no second part: its mask is empty
        // A second part from the next range; its base jb = start - a must not fall below the arrays.
        if (a < kLanes && r < rstart_[k + 1] && at >= a) {
          std::uint32_t from = 0;
          const std::uint32_t b = take(std::uint32_t(kLanes) - a, from);
          c.jb = from - a;
          c.n = std::uint8_t(a + b);
        }
        ++count;
        if (keep) chunks_.push_back(c);
      }
      cstart_[k + 1] = std::uint32_t(count);
    }
    return count;
  };
  // One-part chunks: one per started kLanes of each range. Two-part chunks need at least one per
  // started kLanes of a grain's partners; only where that bound leaves them a chance are they
  // counted (cutting the whole list's ~26 000 chunks only to count them dominates its rebuild).
  std::size_t one_part = 0, bound = 0;
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t partners = 0;
    for (std::uint32_t r = rstart_[k]; r < rstart_[k + 1]; ++r) {
      one_part += (hi_[r] - lo_[r] + kLanes - 1) / kLanes;
      partners += hi_[r] - lo_[r];
    }
    bound += (partners + kLanes - 1) / kLanes;
  }
  two_part_ = 5 * bound <= 4 * one_part && 5 * cut_two_part(false) <= 4 * one_part;
  if (two_part_) {
    cut_two_part(true);
  } else {
    cstart_.assign(n + 1, 0);
    chunks_.clear();
    for (std::size_t k = 0; k < n; ++k) {
      for (std::uint32_t r = rstart_[k]; r < rstart_[k + 1]; ++r)
        for (std::uint32_t j0 = lo_[r]; j0 < hi_[r]; j0 += std::uint32_t(kLanes)) {
          const auto a = std::uint8_t(std::min<std::uint32_t>(std::uint32_t(kLanes), hi_[r] - j0));
          chunks_.push_back({j0, j0, a, a});
        }
      cstart_[k + 1] = std::uint32_t(chunks_.size());
    }
  }
}

// The fixed blocks of equal work (first_, last_) and the pairs the windows compute.
void DipoleSum::cut_blocks() {
  const std::size_t n = n_;
  // Blocks of equal work (pairs computed plus one per grain): depends on the list only, never on the threads.
  std::vector<std::size_t> work(n + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    work[k + 1] = work[k] + 1;
    for (std::uint32_t r = rstart_[k]; r < rstart_[k + 1]; ++r) work[k + 1] += hi_[r] - lo_[r];
  }
  std::size_t b = 1;
  for (std::size_t k = 0; k < n && b < kBlocks; ++k)
    while (b < kBlocks && work[k + 1] * kBlocks >= b * work[n]) first_[b++] = k + 1;
  computed_ = work[n] - n;
  // The slots a block writes: from its first grain to past its partners' last one (+ the lanes a
  // near chunk may run over). Only these are zeroed each call and read by the gather.
  for (std::size_t bl = 0; bl < kBlocks; ++bl) {
    std::size_t top = first_[bl + 1];
    for (std::size_t k = first_[bl]; k < first_[bl + 1]; ++k)
      for (std::uint32_t r = rstart_[k]; r < rstart_[k + 1]; ++r) top = std::max<std::size_t>(top, hi_[r]);
    last_[bl] = std::min(n + kLanes, top + kLanes);
  }
  sum_.assign(3 * (n + kLanes), 0.0);
}

template <DipolePart P, bool D3>
void DipoleSum::sum_blocks(bool team, Claims& claims, double kc, double bx, double by, double bz, double rc2,
                           double r_in, double inv_width) {
  const std::size_t stride = n_ + kLanes;
  auto one_block = [&](std::size_t b) {
    double* ox = bx_.data() + b * stride;
    double* oy = by_.data() + b * stride;
    double* oz = D3 ? bz_.data() + b * stride : nullptr;
    // A block writes only to the slots [first_[b], last_[b]) (every range lies above k).
    std::fill(ox + first_[b], ox + last_[b], 0.0);
    std::fill(oy + first_[b], oy + last_[b], 0.0);
    if constexpr (D3) std::fill(oz + first_[b], oz + last_[b], 0.0);
    const DipoleBlock blk{px_.data(), py_.data(), D3 ? pz_.data() : nullptr, pm_.data(), cstart_.data(), chunks_.data(),
                          first_[b], first_[b + 1], kc, bx, by, bz, rc2, r_in, inv_width, ox, oy, oz};
    dipole_block(blk, P, two_part_, D3);
  };
  if (!team) {
    for (std::size_t b = 0; b < kBlocks; ++b) one_block(b);
    return;
  }
  // Claimed from both ends: the master (which ran the caller's `alongside` work first) from the
  // last block down, the other threads from the first up, until they meet. Each thread then
  // computes nearly the same blocks at every call, so a block's buffer stays in one core's cache;
  // under a dynamic schedule a buffer written by the other core the call before must be fetched
  // back before each write (docs/benchmarks.md, "Threads and determinism").
  if (omp_get_thread_num() == 0) {
    for (std::size_t b = kBlocks; b-- > 0;) {
      if (claims.taken[b].exchange(1, std::memory_order_acq_rel)) break;  // the rest went to the others
      claims.master_low.store(b, std::memory_order_relaxed);
      one_block(b);
    }
  } else {
    for (;;) {
      const std::size_t b = claims.front.fetch_add(1, std::memory_order_relaxed);
      if (b >= kBlocks || claims.taken[b].exchange(1, std::memory_order_acq_rel)) break;  // the master's from here
      one_block(b);
    }
  }
  claims.barrier.wait();
}

int DipoleSum::loader(bool alongside) {
  return alongside && omp_get_num_threads() > 1 ? 1 : 0;
}

void DipoleSum::run_alongside(const std::function<void()>& alongside, std::exception_ptr& failed) {
  if (!alongside) return;
  // The master thread, whose cache holds the grains (it ran the integration); the others start
  // on the blocks from the first, and it claims those left from the last when it is done. An
  // exception must not leave the parallel region: it is kept and rethrown after it.
  if (omp_get_thread_num() != 0) return;
  try {
    alongside();
  } catch (...) {
    failed = std::current_exception();
  }
}

void DipoleSum::gather(bool team, Claims& claims, double* const f[3], int dims) {
  // Per sorted grain, the blocks' slots in the fixed block order, then onto f in the grains' own
  // order. The first pass runs block by block over contiguous slots (vectorised, no branch per
  // grain: a per-grain loop over blocks mispredicts its exit for each grain); each grain's sum
  // still adds its blocks in order, from 0: the same bits at any thread count. The second pass
  // writes f in the grains' order, so each thread writes its own stretch of f (in the sorted order
  // the threads' writes would share cache lines).
  const std::size_t n = n_, stride = n + kLanes;
  const double* buf[3] = {bx_.data(), by_.data(), bz_.data()};
  // One stretch of sorted grains per thread, where its own blocks wrote: the master's from the
  // first grain of its lowest block on, the others' the slots below, shared evenly. Which thread
  // adds a grain's sum changes none of its bits.
  std::size_t k0 = 0, k1 = n;
  if (team) {
    const std::size_t low = claims.master_low.load(std::memory_order_relaxed);
    const std::size_t split = low < kBlocks ? first_[low] : n;
    const std::size_t nt = std::size_t(omp_get_num_threads()), t = std::size_t(omp_get_thread_num());
    if (t == 0) {
      k0 = split;
    } else {
      k0 = (t - 1) * split / (nt - 1);
      k1 = t * split / (nt - 1);
    }
  }
  for (int a = 0; a < dims; ++a) {
    double* s = sum_.data() + std::size_t(a) * stride;
    std::fill(s + k0, s + k1, 0.0);
    for (std::size_t b = 0; b < kBlocks; ++b) {
      const std::size_t lo = std::max(k0, first_[b]), hi = std::min(k1, last_[b]);
      const double* o = buf[a] + b * stride;
#pragma omp simd
      for (std::size_t k = lo; k < hi; ++k) s[k] += o[k];
    }
  }
  if (team) claims.barrier.wait();
  // The master alone adds the sums onto f: it wrote f (gravity, contacts) and the integrator reads
  // it next, so f's cache lines stay with it.
  if (!team || omp_get_thread_num() == 0)
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = rank_[i];
      for (int a = 0; a < dims; ++a) f[a][i] += sum_[std::size_t(a) * stride + k];
    }
}

void DipoleSum::load_sorted(const double* x, const double* y, const double* z, const double* m) {
  for (std::size_t k = 0; k < n_; ++k) {
    px_[k] = x[perm_[k]];
    py_[k] = y[perm_[k]];
    pm_[k] = m[perm_[k]];
  }
  if (z)
    for (std::size_t k = 0; k < n_; ++k) pz_[k] = z[perm_[k]];
}

template <bool D3>
void DipoleSum::run(const double* const pos[3], const double* m, double kc, const double b[3], double rc2,
                    double* const f[3], DipoleSplit split, const std::function<void()>& alongside) {
  Claims claims;
  auto sum = [&](bool team) {
    switch (split.part) {
      case DipolePart::All: sum_blocks<DipolePart::All, D3>(team, claims, kc, b[0], b[1], b[2], rc2, 0, 0); break;
      case DipolePart::Near:
        sum_blocks<DipolePart::Near, D3>(team, claims, kc, b[0], b[1], b[2], rc2, split.r_in, split.inv_width);
        break;
      case DipolePart::Far:
        sum_blocks<DipolePart::Far, D3>(team, claims, kc, b[0], b[1], b[2], rc2, split.r_in, split.inv_width);
        break;
    }
    gather(team, claims, f, D3 ? 3 : 2);
  };
  if (threads() == 1) {
    // One thread: no parallel region and no work-sharing calls into the OpenMP runtime, whose
    // overhead is a visible share of a small MTS step. The same operations in the same order.
    if (alongside) alongside();
    load_sorted(pos[0], pos[1], D3 ? pos[2] : nullptr, m);
    sum(false);
    return;
  }
  std::exception_ptr failed;
  std::atomic<bool> loaded{false};
#pragma omp parallel num_threads(threads())
  {
    // The positions in sorted order: loaded by a thread other than the master when the master has
    // `alongside` work (the contacts), so that the copy overlaps it; everyone waits for it before
    // the blocks.
    if (omp_get_thread_num() == loader(bool(alongside))) {
      load_sorted(pos[0], pos[1], D3 ? pos[2] : nullptr, m);
      claims.barrier.set_size(omp_get_num_threads());  // everyone waits for `loaded` before it
      loaded.store(true, std::memory_order_release);
    }
    run_alongside(alongside, failed);
    spin_until([&] { return loaded.load(std::memory_order_acquire); });
    sum(true);
  }
  if (failed) std::rethrow_exception(failed);
}

void DipoleSum::add_forces(const double* x, const double* y, const double* m, double kc, double bx, double by,
                           double rc2, double* fx, double* fy, DipoleSplit split,
                           const std::function<void()>& alongside) {
  const double* const pos[3] = {x, y, nullptr};
  const double b[3] = {bx, by, 0.0};
  double* const f[3] = {fx, fy, nullptr};
  run<false>(pos, m, kc, b, rc2, f, split, alongside);
}

void DipoleSum::add_forces_3d(const double* x, const double* y, const double* z, const double* m, double kc,
                              const double b[3], double rc2, double* fx, double* fy, double* fz, DipoleSplit split,
                              const std::function<void()>& alongside) {
  if (pz_.size() != n_ + kLanes) throw std::logic_error("DipoleSum::add_forces_3d: prepared from a 2D list");
  const double* const pos[3] = {x, y, z};
  double* const f[3] = {fx, fy, fz};
  run<true>(pos, m, kc, b, rc2, f, split, alongside);
}

}  // namespace magpile::dem
