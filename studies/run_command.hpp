// The process interface between the study runner and the runs it starts (docs/process-interface.md):
// each run of a study is one `magpile <command>` process, told what to run through the same
// options a user types, and answering through files, its exit code and its stderr progress lines.
// This is the one place that writes such a command line.
//
// Why processes rather than library calls: a run that blows up, runs out of memory or is killed
// takes only itself down; `--jobs N` runs N of them with no shared state; each checkpoints itself,
// so a stopped study resumes run by run; and a run is reproducible by hand from its .log's first
// line, with nothing but the installed binary.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "studies/study_spec.hpp"

namespace magpile::studies {

// The argv of run r of study `spec` in folder `dir`: `exe <spec.command...>`, then either
// `--resume <checkpoint>` (`resume`: a checkpoint of this run exists) or `--preset <preset>`, one
// `--set key=value` per override and `--initial <pile>` for a run that continues a pile (its base,
// its [base] file, or the study's initial pile); always `--output <dir>/<id>.h5 --json`.
std::vector<std::string> run_command_line(const std::string& exe, const StudySpec& spec, const RunPoint& r,
                                          const std::filesystem::path& dir, const std::optional<InitialPile>& initial,
                                          const std::optional<std::filesystem::path>& resume);

// The checkpoint a killed run of this study left (`dem run` writes <output>.ckpt.h5 every
// checkpoint.every steps), if it is this run's (its parameters record the run's overrides).
std::optional<std::filesystem::path> resumable_checkpoint(const StudySpec& spec, const RunPoint& r,
                                                          const std::filesystem::path& dir);

}  // namespace magpile::studies
