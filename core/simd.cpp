#include "core/simd.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <mutex>

#include "core/errors.hpp"

// Compiled for the same targets as the kernels (HWY_COMPILE_ALL_ATTAINABLE, CMakeLists.txt), so the
// target this file's dispatch picks is the one theirs picks.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "core/simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace magpile::simd::HWY_NAMESPACE {
std::int64_t CompiledTarget() { return HWY_TARGET; }
}  // namespace magpile::simd::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace magpile::simd {
HWY_EXPORT(CompiledTarget);

namespace {
std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}
std::string name_of(std::int64_t t) { return lower(hwy::TargetName(t)); }
// What the CPU runs, read once before any restriction (SupportedTargets() reports the restricted set).
std::int64_t compiled_and_supported() {
  static const std::int64_t have = hwy::SupportedTargets() & HWY_TARGETS;
  return have;
}
}  // namespace

std::string target() { return name_of(HWY_DYNAMIC_DISPATCH(CompiledTarget)()); }

std::vector<std::string> available_targets() {
  std::vector<std::string> out;
  const std::int64_t have = compiled_and_supported();
  for (std::int64_t bit = 1; bit > 0 && bit <= HWY_SCALAR; bit <<= 1)  // lower bits are better targets
    if (have & bit) out.push_back(name_of(bit));
  return out;
}

void restrict_to(const std::string& name) {
  if (name.empty()) {
    hwy::SetSupportedTargetsForTest(0);  // 0: back to what the CPU supports
    return;
  }
  const std::string want = lower(name) == "avx512" ? "avx3" : lower(name);
  const std::int64_t have = compiled_and_supported();
  for (std::int64_t bit = 1; bit > 0 && bit <= HWY_SCALAR; bit <<= 1)
    if ((have & bit) && name_of(bit) == want) {
      // This target and every worse one (higher bits) stay eligible; the dispatch takes the best.
      hwy::SetSupportedTargetsForTest(have & ~(bit - 1));
      return;
    }
  std::string list;
  for (const auto& t : available_targets()) list += (list.empty() ? "" : ", ") + t;
  throw InputError("MAGPILE_SIMD = '" + name + "': not a SIMD target this binary can run on this CPU (" + list + ")");
}

void apply_environment() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (const char* v = std::getenv("MAGPILE_SIMD"); v && *v) restrict_to(v);
  });
}

}  // namespace magpile::simd
#endif
