#include "studies/launch_helpers.hpp"

#include <algorithm>
#include <tuple>
#include <cstdlib>
#include <filesystem>

#include "core/errors.hpp"

namespace fs = std::filesystem;

namespace magpile::studies::detail {

void link_run(const std::string& src, const std::string& dst) {
  auto one = [](const fs::path& a, const fs::path& b) {
    if (!fs::exists(a)) return;
    std::error_code ec;
    fs::create_hard_link(a, b, ec);
    if (ec) fs::copy_file(a, b, fs::copy_options::overwrite_existing);
  };
  const fs::path s(src), d(dst);
  for (const char* ext : {".json", ".log"}) one(fs::path(s).replace_extension(ext), fs::path(d).replace_extension(ext));
  one(s, d);  // last: the .h5 marks the run complete
}

void require_command(const StudySpec& spec, const std::string& exe) {
  std::string cmd = "'" + exe + "'";
  for (const auto& w : spec.command) cmd += " '" + w + "'";
  if (std::system((cmd + " --help >/dev/null 2>&1").c_str()) == 0) return;
  std::string words;
  for (const auto& w : spec.command) words += (words.empty() ? "" : " ") + w;
  throw InputError("study file '" + spec.path + "': [study] command = '" + words + "' is not a magpile command (see magpile --help)");
}

bool selected(const RunnerOptions& opts, const RunPoint& r) {
  if (r.is_base) return true;
  for (const auto& [key, values] : opts.only) {
    // One setting per key (expand: a swept key replaces the study's [set] value in place).
    const auto it = std::find_if(r.overrides.begin(), r.overrides.end(), [&](const auto& kv) { return kv.first == key; });
    if (it == r.overrides.end()) return false;
    if (std::none_of(values.begin(), values.end(), [&](const std::string& v) { return same_value(v, it->second); })) return false;
  }
  return true;
}

std::vector<std::size_t> realisation_order(const std::vector<RunPoint>& runs, std::vector<std::size_t> planned,
                                           const std::string& initial_run_id) {
  // Sort key: the initial pile, then the realisation, then base piles before points; ties keep the study's order.
  auto key = [&](std::size_t i) {
    const RunPoint& r = runs.at(i);
    const bool initial = !initial_run_id.empty() && r.id == initial_run_id;
    return std::make_tuple(initial ? 0 : 1, r.realisation, r.is_base ? 0 : 1);
  };
  std::stable_sort(planned.begin(), planned.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  return planned;
}

}  // namespace magpile::studies::detail
