// Provenance of a result: which code made it, built how, run how. Written into every HDF5 file (root
// attributes, docs/hdf5-schema.md) and every results-ledger record (docs/results.md), so a number can be
// traced to the commit, the build and the command line that produced it.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace magpile {

struct Provenance {
  std::string git_commit;    // the source tree's HEAD at build time ("unknown" outside a git checkout)
  bool git_dirty = false;    // the tree had uncommitted changes to tracked files when built
  std::string build_type;    // CMAKE_BUILD_TYPE
  std::string build_flags;   // the C++ compiler flags of that build type
  std::string compiler;      // compiler id and version
  std::string vector_isa;    // the widest x86 vector extension the baseline build allows: avx512, avx2, sse2, ...
  std::string simd_target;   // the SIMD target the dispatched kernels run on (core/simd.hpp): avx3, avx2, sse4, ...
  std::string command_line;  // argv of this process, space-joined ("" for a library caller)
  std::string cpu_model;     // the machine's processor (/proc/cpuinfo "model name"; "unknown" elsewhere)
};

const Provenance& provenance();
void set_command_line(int argc, char** argv);  // main() calls it once, before any output is written
nlohmann::json provenance_json();

// CPU time (user + system) this process and its waited-for children have used, in seconds.
double process_cpu_seconds();

}  // namespace magpile
