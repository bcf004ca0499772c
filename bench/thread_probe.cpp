// bench/thread_probe: what a second thread can give on this machine, independent of magpile's code
// (issue 4's two-thread target).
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
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include <nlohmann/json.hpp>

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
  out["checksum"] = sink;  // keeps the kernels' results alive
  std::cout << out.dump(2) << "\n";
  return 0;
}
