// Threads of the DEM force loops. OpenMP's default (one thread per core) oversubscribes the
// machine when several runs share it (a study with --jobs 2: two 2-thread runs on 2 cores run
// 2.2x slower per step than two 1-thread runs, docs/benchmarks.md), so the DEM uses one thread unless
// OMP_NUM_THREADS is set explicitly or set_threads() says otherwise.
#pragma once
#include <atomic>
#include <cstddef>
#include <thread>

namespace magpile::dem {

// The per-grain loops (contacts, kicks) go parallel only above this many grains: at ~1000 grains
// waking a second thread costs more than the loop (on the 2-vCPU development machine the threaded
// contact loop takes as long on two threads as on one, and the kicks gain nothing; docs/benchmarks.md,
// "Two threads"). Below it, with R > 0, the serial contact loop runs on one thread alongside the
// dipole sum on the others (force_field.cpp). The threshold is this machine's; a many-core node may want another.
inline constexpr std::size_t kParallelGrains = 20000;

// Spins until done() holds; after a long spin it yields its core each time, so that an
// oversubscribed machine still runs the thread it waits for.
template <class Done>
inline void spin_until(Done done) {
  for (unsigned spins = 0; !done();)
    if (++spins > (1u << 16)) std::this_thread::yield();
}

// A barrier for the threads of one parallel region that spin on a shared word: its release costs
// one cache-line transfer between the cores, less than an `omp barrier` (the dipole sum waits at
// two per call).
class SpinBarrier {
 public:
  // The number of threads that wait: set before any of them can reach wait().
  void set_size(int n) { n_ = n; }
  void wait() {
    const unsigned g = generation_.load(std::memory_order_acquire);
    if (arrived_.fetch_add(1, std::memory_order_acq_rel) == n_ - 1) {
      arrived_.store(0, std::memory_order_relaxed);  // before the release: nobody re-enters earlier
      generation_.store(g + 1, std::memory_order_release);
      return;
    }
    spin_until([&] { return generation_.load(std::memory_order_acquire) != g; });
  }

 private:
  int n_ = 1;
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<unsigned> generation_{0};
};

// n >= 1: use n threads; n = 0: back to the default (OMP_NUM_THREADS if set, else 1).
void set_threads(int n);
int threads();

}  // namespace magpile::dem
