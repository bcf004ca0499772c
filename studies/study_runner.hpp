// Runs a study: every sweep point as its own magpile process (up to --jobs at once; under `mpirun -n N`
// each rank takes every N-th run), skipping runs whose output file already exists (outputs are written
// atomically, so an existing file is a complete run and a killed study resumes where it stopped).
// Then aggregates the runs into summary.h5 / summary.csv / summary.md, compares with the thesis's
// numbers, and draws the PNG figure with the study's plotting script.
#pragma once
#include <functional>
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
  // The results ledger (studies/ledger.hpp). Empty: <repo>/results for a study file in a folder named
  // studies/ (full mode), else <out>/<study>[-fast]/ledger (fast mode never writes the repository's ledger).
  std::string ledger_dir;
  bool record_only = false;  // run nothing: only give complete run files their ledger records (`results ingest`)
  bool plan_only = false;    // run and write nothing: what is done, shared, to run, and its estimated CPU time (--plan)
  // Resolves one run's parameters (preset, --set pairs) to Params::to_json: every run is resolved, and so
  // checked, before the first one starts; the ledger identifies runs by the hash of what it returns.
  std::function<nlohmann::json(const std::string& preset, const std::vector<std::pair<std::string, std::string>>& sets)> resolve;
};

// Returns a JSON summary: runs (done, skipped, failed), files written, comparison verdicts.
nlohmann::json run_study(const StudySpec& spec, const RunnerOptions& opts);

// The ledger folder a run of this study writes to (RunnerOptions::ledger_dir's rule).
std::string ledger_dir_for(const StudySpec& spec, const RunnerOptions& opts);

// This study's ledger records that describe its current runs (the same parameter hash, or the same
// parameters by same_parameters, for the run and the pile it continues), in run order; *stale counts the
// records of other parameter sets, which are left out.
std::vector<nlohmann::json> current_records(const StudySpec& spec, const RunnerOptions& opts, std::size_t* stale = nullptr);

// Aggregation alone (also used after runs): reads the run files, writes the summary files.
nlohmann::json aggregate_study(const StudySpec& spec, const RunnerOptions& opts);

}  // namespace magpile::studies
