#include "studies/run_command.hpp"

namespace magpile::studies {

namespace fs = std::filesystem;

std::optional<fs::path> resumable_checkpoint(const StudySpec& spec, const RunPoint& r, const fs::path& dir) {
  const fs::path ckpt = dir / (r.id + ".h5.ckpt.h5");
  if (spec.command == std::vector<std::string>{"dem", "run"} && fs::exists(ckpt) && records_run(ckpt.string(), r, "dem.checkpoint"))
    return ckpt;
  return std::nullopt;
}

std::vector<std::string> run_command_line(const std::string& exe, const StudySpec& spec, const RunPoint& r, const fs::path& dir,
                                          const std::optional<InitialPile>& initial, const std::optional<fs::path>& resume) {
  std::vector<std::string> argv{exe};
  for (const auto& w : spec.command) argv.push_back(w);
  if (resume) {
    // A checkpoint carries the run's whole parameter set: resuming it continues bit-identically.
    argv.insert(argv.end(), {"--resume", resume->string()});
  } else {
    argv.insert(argv.end(), {"--preset", spec.preset});
    for (const auto& [k, v] : r.overrides) argv.insert(argv.end(), {"--set", k + "=" + v});
    if (!r.base_id.empty()) argv.insert(argv.end(), {"--initial", (dir / (r.base_id + ".h5")).string()});
    else if (!r.initial_file.empty()) argv.insert(argv.end(), {"--initial", r.initial_file});
    else if (initial && r.id != initial->run_id) argv.insert(argv.end(), {"--initial", initial->path});
  }
  argv.insert(argv.end(), {"--output", (dir / (r.id + ".h5")).string(), "--json"});
  return argv;
}

}  // namespace magpile::studies
