// The results ledger (docs/results.md): one small JSON record per completed run, in
// <ledger>/<study>/<run id>.json, written by `study run` as each run completes and never edited by hand.
// A record holds the study, point, realisation and protocol, the hash of the run's full resolved parameter
// set, the provenance of the code that ran it (commit, build, vector ISA, command line), its CPU and wall
// time, every summary observable with its within-run error and the compact profiles the figures need
// (coupling/run_summary.hpp). One file per record makes each append atomic (a temporary file linked into
// place, which fails if the record exists) and lets campaigns on many machines merge without conflicts.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/study_spec.hpp"

namespace magpile::studies {

inline constexpr const char* kRecordSchema = "magpile.results.record/1";

// The values of a resolved parameter set ({key: {value, unit, doc}}, Params::to_json) as {key: value}:
// units and docs are left out, so that rewording a parameter's doc does not change a run's identity.
nlohmann::json parameter_values(const nlohmann::json& params_json);

// FNV-1a (64 bit) of the canonical text of the values, as 16 hex digits. A continued run's hash also
// covers the hash of the pile it continues (base_hash), so it names the whole history of the run.
std::string parameter_hash(const nlohmann::json& values, const std::string& base_hash = "");

// A record made before a parameter was added to the schema still describes the same run when every
// parameter it records has the same value now and every parameter it lacks is one the run leaves at its
// default (not among its overrides). Its hash differs; this is what `study run` and the results commands
// then accept as the same parameter set.
bool same_parameters(const nlohmann::json& recorded_values, const nlohmann::json& current_values,
                     const std::vector<std::pair<std::string, std::string>>& overrides);

class Ledger {
 public:
  explicit Ledger(std::filesystem::path dir) : dir_(std::move(dir)) {}
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path record_path(const std::string& study, const std::string& run_id) const;
  std::optional<nlohmann::json> find(const std::string& study, const std::string& run_id) const;
  std::vector<nlohmann::json> records(const std::string& study) const;  // sorted by run id
  std::vector<std::string> studies() const;                             // sorted
  // Writes the record atomically; false (and nothing written) if this run already has a record.
  bool append(const nlohmann::json& record) const;

 private:
  std::filesystem::path dir_;
};

// The record of a completed run, from its file. hash: the run's parameter hash (parameter_hash of the
// file's own parameters, with base_hash for a continued run). InputError if the file is not a dem.run.
nlohmann::json make_record(const StudySpec& spec, const RunPoint& run, const std::string& run_file, const std::string& hash,
                           const std::string& base_run, const std::string& base_hash);

// This study's record of a run that is another study's (`[study] reuse`): the other's record under this
// study's identity (run id, point, swept values, protocol), with shared_from = "<study>/<run id>".
nlohmann::json shared_record(const StudySpec& spec, const RunPoint& run, const nlohmann::json& other, const std::string& base_run,
                             const std::string& base_hash);

// The parameter hash a run file records (its /parameters@json), with base_hash for a continued run.
std::string file_hash(const std::string& run_file, const std::string& base_hash = "");

}  // namespace magpile::studies
