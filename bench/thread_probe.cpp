// bench/thread_probe: what a second thread can give on this machine, independent of magpile's code.
//
//   thread_probe [--seconds S]   (default 2 s per measurement; one JSON object on stdout)
//
// Two arithmetic kernels, each run on one thread and then on two threads at once (each thread its own
// copy of the same work), with the speed-up = 2 t(1 thread) / t(2 threads):
//   * fma_throughput: 32 independent multiply-add chains (8 packed 256-bit chains: enough to keep both
//     FMA pipes of a core busy, as magpile's dipole kernel does). Two threads on two physical cores
//     give 2x; two threads on the two hardware threads (SMT siblings) of one core share its FMA pipes
//     and give ~1x.
//   * fma_latency: one dependent scalar chain (the core idles 7 of 8 pipe slots). Two threads give ~2x
//     on either kind of pair, so it separates "the second vCPU is an SMT sibling" from "the second
//     vCPU does not run at all" (an over-committed host).
// A 2x/2x pair means two real cores (then a parallel kernel that gains less is the code's fault); a
// ~1x/~2x pair means one core's two hardware threads, where no compute-bound kernel can reach 1.7x.
//
// Then what sharing data between the two threads costs (core_to_core; needs two processors):
//   * ping_pong_ns: the round trip of one cache line, thread 0 -> thread 1 -> thread 0;
//   * per 8 KB array (the size of one per-grain array of a 1000-grain pile), in microseconds:
//     reading it after the other thread wrote it, and writing it after the other thread read it
//     (the writer must first take every line back from the other core's cache), each against the
//     same access to an array the thread itself touched last.
// A DEM step that hands its arrays from one core to the other pays these on every step; on a
// machine where they are large, splitting a small pile's step over two threads gains little.
//
// Where the build targets AVX-512, vector_ops: one thread's throughput, in ns per 8-lane
// instruction, of what the dipole and contact kernels are made of (multiply-add, square root,
// division, the 14-bit reciprocal square root, and a gather of 8 doubles from an L1-resident
// array at random indices), each from 8 independent streams. It says how far a kernel is from
// being bound by one of them (docs/benchmarks.md, "What bounds the dipole kernel").
#include <omp.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

namespace {

// The chains' coefficients come from the command line's absence of them: volatile so the compiler
// cannot fold the loop, values chosen so the chains stay bounded (|a| < 1).
volatile double g_a = 0.999999, g_b = 1e-7;

double fma_throughput(long iters) {
  const double a = g_a, b = g_b;
  double acc[64];
  for (int j = 0; j < 64; ++j) acc[j] = 1.0 + j;
  for (long i = 0; i < iters; ++i) {
#pragma omp simd
    for (int j = 0; j < 64; ++j) acc[j] = acc[j] * a + b;
  }
  double s = 0;
  for (double v : acc) s += v;
  return s;
}

double fma_latency(long iters) {
  const double a = g_a, b = g_b;
  double x = 1.0;
  for (long i = 0; i < iters; ++i) x = x * a + b;
  return x;
}

// Seconds for `threads` threads to each run kernel(iters) at once.
template <class K>
double timed(K kernel, long iters, int threads, double& sink) {
  const auto t0 = std::chrono::steady_clock::now();
  double s = 0;
#pragma omp parallel num_threads(threads) reduction(+ : s)
  s += kernel(iters);
  sink += s;
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <class K>
nlohmann::json probe(const char* name, K kernel, double seconds, double flops_per_iter, double& sink) {
  long iters = 1 << 16;
  while (timed(kernel, iters, 1, sink) < 0.05 * seconds) iters *= 2;  // calibrate to ~seconds
  iters = static_cast<long>(static_cast<double>(iters) * (seconds / std::max(timed(kernel, iters, 1, sink), 1e-9)));
  const double t1 = timed(kernel, iters, 1, sink);
  const double t2 = timed(kernel, iters, 2, sink);
  return {{"kernel", name}, {"iterations", iters}, {"t_one_thread_s", t1}, {"t_two_threads_s", t2},
          {"gflops_one_thread", flops_per_iter * static_cast<double>(iters) / t1 * 1e-9}, {"speedup_two_threads", 2 * t1 / t2}};
}

// Waits until `flag` holds `value` (spinning; yields after a while, so an oversubscribed machine
// still progresses).
void await(const std::atomic<long>& flag, long value) {
  for (unsigned spins = 0; flag.load(std::memory_order_acquire) != value;)
    if (++spins > (1u << 16)) std::this_thread::yield();
}

__attribute__((noinline)) double read_array(const double* v, std::size_t n) {
  double s[8] = {};
  for (std::size_t i = 0; i < n; i += 8)
#pragma omp simd
    for (std::size_t k = 0; k < 8; ++k) s[k] += v[i + k];
  return s[0] + s[1] + s[2] + s[3] + s[4] + s[5] + s[6] + s[7];
}

__attribute__((noinline)) void write_array(double* v, std::size_t n) {
#pragma omp simd
  for (std::size_t i = 0; i < n; ++i) v[i] += 1.0;
}

nlohmann::json core_to_core(double seconds, double& sink) {
  if (omp_get_num_procs() < 2) return nullptr;
  using clock = std::chrono::steady_clock;
  alignas(64) std::atomic<long> ping{0};
  alignas(64) std::atomic<long> pong{0};
  const long trips = std::max(1000L, static_cast<long>(seconds * 2e5));
  double t_trip = 0;
  // Array hand-overs: thread 1 touches the array, thread 0 then times its own access.
  constexpr std::size_t n = 1024;
  std::vector<double> v(n, 1.0);
  const long reps = std::max(100L, static_cast<long>(seconds * 2e4));
  double t_read_other = 0, t_write_other = 0;
#pragma omp parallel num_threads(2)
  {
    const bool master = omp_get_thread_num() == 0;
    if (omp_get_num_threads() == 2) {
      const auto t0 = clock::now();
      for (long i = 1; i <= trips; ++i) {
        if (master) {
          ping.store(i, std::memory_order_release);
          await(pong, i);
        } else {
          await(ping, i);
          pong.store(i, std::memory_order_release);
        }
      }
      if (master) t_trip = std::chrono::duration<double, std::nano>(clock::now() - t0).count() / double(trips);
#pragma omp barrier
      ping = 0;
      pong = 0;
#pragma omp barrier
      double local = 0;
      for (long r = 1; r <= 2 * reps; ++r) {
        const bool write_test = r > reps;  // first reps: thread 1 writes, 0 reads; then 1 reads, 0 writes
        if (master) {
          await(pong, r);
          const auto ta = clock::now();
          if (write_test) write_array(v.data(), n);
          else local += read_array(v.data(), n);
          (write_test ? t_write_other : t_read_other) += std::chrono::duration<double, std::micro>(clock::now() - ta).count();
          ping.store(r, std::memory_order_release);
        } else {
          if (write_test) local += read_array(v.data(), n);
          else write_array(v.data(), n);
          pong.store(r, std::memory_order_release);
          await(ping, r);
        }
      }
#pragma omp atomic
      sink += local;
    }
  }
  if (t_trip == 0) return nullptr;
  // The same accesses after the thread's own: read after its write, write after its read.
  double t_read_self = 0, t_write_self = 0;
  for (long r = 0; r < reps; ++r) {
    write_array(v.data(), n);
    const auto t_r = clock::now();
    sink += read_array(v.data(), n);
    const auto t_w = clock::now();
    t_read_self += std::chrono::duration<double, std::micro>(t_w - t_r).count();
    write_array(v.data(), n);
    t_write_self += std::chrono::duration<double, std::micro>(clock::now() - t_w).count();
  }
  const double rr = double(reps);
  return {{"ping_pong_ns", t_trip},
          {"read_8KB_after_other_core_wrote_us", t_read_other / rr}, {"read_8KB_after_own_write_us", t_read_self / rr},
          {"write_8KB_after_other_core_read_us", t_write_other / rr}, {"write_8KB_after_own_read_us", t_write_self / rr}};
}

#if defined(__AVX512F__)
// ns per instruction of `op` (8 independent streams per iteration); the inputs pass an empty asm
// so that the compiler can neither hoist nor fold them.
// `iters` rounds of 8 instructions, one per stream; the accumulators stay in registers (no call
// inside the loop).
template <class Op>
void rounds(Op op, const __m512d (&in)[8], __m512d (&acc)[8], long iters) {
  __m512d a0 = acc[0], a1 = acc[1], a2 = acc[2], a3 = acc[3], a4 = acc[4], a5 = acc[5], a6 = acc[6], a7 = acc[7];
  for (long i = 0; i < iters; ++i) {
    __m512d x0 = in[0], x1 = in[1], x2 = in[2], x3 = in[3], x4 = in[4], x5 = in[5], x6 = in[6], x7 = in[7];
    asm volatile("" : "+v"(x0), "+v"(x1), "+v"(x2), "+v"(x3), "+v"(x4), "+v"(x5), "+v"(x6), "+v"(x7));
    a0 = _mm512_add_pd(a0, op(x0, 0)); a1 = _mm512_add_pd(a1, op(x1, 1));
    a2 = _mm512_add_pd(a2, op(x2, 2)); a3 = _mm512_add_pd(a3, op(x3, 3));
    a4 = _mm512_add_pd(a4, op(x4, 4)); a5 = _mm512_add_pd(a5, op(x5, 5));
    a6 = _mm512_add_pd(a6, op(x6, 6)); a7 = _mm512_add_pd(a7, op(x7, 7));
  }
  acc[0] = a0; acc[1] = a1; acc[2] = a2; acc[3] = a3; acc[4] = a4; acc[5] = a5; acc[6] = a6; acc[7] = a7;
}

// ns per instruction of `op` from 8 independent streams; the inputs pass an empty asm so that the
// compiler can neither hoist nor fold them.
template <class Op>
double ns_per_op(Op op, double seconds, double& sink) {
  __m512d in[8], acc[8];
  for (int k = 0; k < 8; ++k) {
    in[k] = _mm512_set1_pd(1.0 + 0.37 * k);
    acc[k] = _mm512_setzero_pd();
  }
  const long iters = 1 << 14;
  long done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double t = 0;
  while (t < 0.2 * seconds) {
    rounds(op, in, acc, iters);
    done += iters;
    t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  for (int k = 0; k < 8; ++k) sink += _mm512_reduce_add_pd(acc[k]);
  return t / double(8 * done) * 1e9;
}

nlohmann::json vector_ops(double seconds, double& sink) {
  static double table[1024];
  static std::int32_t idx[8 * 64];
  for (int i = 0; i < 1024; ++i) table[i] = 0.5 * i;
  unsigned r = 12345;
  for (auto& v : idx) v = std::int32_t((r = r * 1103515245u + 12345u) >> 22);  // 0 .. 1023
  const __m512d m = _mm512_set1_pd(g_a), c = _mm512_set1_pd(g_b), one = _mm512_set1_pd(1.0);
  nlohmann::json j;
  j["fma_ns"] = ns_per_op([&](__m512d a, int) { return _mm512_fmadd_pd(a, m, c); }, seconds, sink);
  j["sqrt_ns"] = ns_per_op([](__m512d a, int) { return _mm512_sqrt_pd(a); }, seconds, sink);
  j["div_ns"] = ns_per_op([&](__m512d a, int) { return _mm512_div_pd(one, a); }, seconds, sink);
  j["rsqrt14_ns"] = ns_per_op([](__m512d a, int) { return _mm512_rsqrt14_pd(a); }, seconds, sink);
  j["gather8_ns"] = ns_per_op(
      [&](__m512d a, int k) {  // index sets depend on the stream and on a (folded to 0 .. 7 by the asm barrier)
        const int off = (k + int(_mm512_cvtsd_f64(a))) & 63;
        return _mm512_i32gather_pd(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(idx + 8 * off)), table, 8);
      },
      seconds, sink);
  return j;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  double seconds = 2.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      char* end = nullptr;
      seconds = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(seconds > 0 && seconds <= 600)) {
        std::cerr << "thread_probe: --seconds must be a number in (0, 600], got '" << argv[i] << "'\n";
        return 2;
      }
    } else {
      std::cerr << "thread_probe: unknown argument '" << a << "'; usage: thread_probe [--seconds S]\n";
      return 2;
    }
  }
  double sink = 0;
  nlohmann::json out{{"omp_max_threads", omp_get_max_threads()}, {"omp_num_procs", omp_get_num_procs()}};
  out["fma_throughput"] = probe("fma_throughput", fma_throughput, seconds, 128.0, sink);
  out["fma_latency"] = probe("fma_latency", fma_latency, seconds, 2.0, sink);
  out["core_to_core"] = core_to_core(seconds, sink);
#if defined(__AVX512F__)
  out["vector_ops"] = vector_ops(seconds, sink);
#else
  out["vector_ops"] = nullptr;
#endif
  out["checksum"] = sink;  // keeps the kernels' results alive
  std::cout << out.dump(2) << "\n";
  return 0;
}
