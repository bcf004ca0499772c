// Runs a study: every sweep point as its own magpile process (up to --jobs at once; under `mpirun -n N`
// each rank takes every N-th run), skipping runs whose output file already exists (outputs are written
// atomically, so an existing file is a complete run and a killed study resumes where it stopped).
// Then aggregates the runs into summary.h5 / summary.csv / summary.md, compares with the thesis's
// numbers, and draws the PNG figure with the study's plotting script.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/params.hpp"
#include "studies/study_spec.hpp"

namespace magpile::studies {

struct RunnerOptions {
  std::string out_dir = "out/studies";
  int jobs = 1;
  bool fast = false;
  bool plot = true;
  std::string exe;  // the magpile binary that runs each point (default: this executable)
  const Params* base = nullptr;  // continuum keys for a paired study (the CLI's resolved defaults)
  // --only key=v1,v2: run only the points whose sweep value of key is one of these (base piles always run);
  // a campaign can do its most wanted points first. The aggregate still covers every completed run.
  std::vector<std::pair<std::string, std::vector<std::string>>> only;
};

// Returns a JSON summary: runs (done, skipped, failed), files written, comparison verdicts.
nlohmann::json run_study(const StudySpec& spec, const RunnerOptions& opts);

// Aggregation alone (also used after runs): reads the run files, writes the summary files.
nlohmann::json aggregate_study(const StudySpec& spec, const RunnerOptions& opts);

}  // namespace magpile::studies
