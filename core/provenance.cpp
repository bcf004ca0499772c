#include "core/provenance.hpp"

#include <sys/resource.h>

#include <fstream>

#include "core/simd.hpp"
#include "magpile_git.hpp"

namespace magpile {

namespace {
Provenance& mutable_provenance() {
  static Provenance p = [] {
    Provenance q;
    q.git_commit = MAGPILE_GIT_COMMIT;
    q.git_dirty = MAGPILE_GIT_DIRTY != 0;
    q.build_type = MAGPILE_BUILD_TYPE;
    q.build_flags = MAGPILE_BUILD_FLAGS;
    q.compiler = MAGPILE_COMPILER;
#if defined(__AVX512F__)
    q.vector_isa = "avx512";
#elif defined(__AVX2__)
    q.vector_isa = "avx2";
#elif defined(__SSE2__)
    q.vector_isa = "sse2";
#elif defined(__aarch64__)
    q.vector_isa = "neon";
#else
    q.vector_isa = "scalar";
#endif
    q.cpu_model = "unknown";
    std::ifstream info("/proc/cpuinfo");
    for (std::string line; std::getline(info, line);)
      if (line.rfind("model name", 0) == 0) {
        const auto c = line.find(':');
        if (c != std::string::npos && c + 2 <= line.size()) q.cpu_model = line.substr(c + 2);
        break;
      }
    return q;
  }();
  return p;
}

double seconds(const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); }
}  // namespace

const Provenance& provenance() {
  Provenance& p = mutable_provenance();
  p.simd_target = simd::target();  // MAGPILE_SIMD may have restricted it since the first call
  return p;
}

void set_command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    if (i) s += ' ';
    s += argv[i];
  }
  mutable_provenance().command_line = s;
}

nlohmann::json provenance_json() {
  const auto& p = provenance();
  return {{"git_commit", p.git_commit}, {"git_dirty", p.git_dirty}, {"build_type", p.build_type},
          {"build_flags", p.build_flags}, {"compiler", p.compiler}, {"vector_isa", p.vector_isa},
          {"simd_target", p.simd_target},
          {"command_line", p.command_line}, {"cpu_model", p.cpu_model}};
}

double process_cpu_seconds() {
  rusage self{}, kids{};
  getrusage(RUSAGE_SELF, &self);
  getrusage(RUSAGE_CHILDREN, &kids);
  return seconds(self.ru_utime) + seconds(self.ru_stime) + seconds(kids.ru_utime) + seconds(kids.ru_stime);
}

}  // namespace magpile
