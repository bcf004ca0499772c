// What the study runner's two halves share: study_runner.cpp (aggregation, records) and
// study_launch.cpp (running the runs). Not part of the library's interface.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/ledger.hpp"
#include "studies/study_runner.hpp"
#include "studies/study_spec.hpp"

namespace magpile::studies::detail {

std::filesystem::path study_dir(const StudySpec& s, const RunnerOptions& o);
bool is_pile_study(const StudySpec& spec);
// A study of static beds (`dem bed`); the studies whose runs the ledger records (piles and beds), and the
// kind of their run files.
bool is_bed_study(const StudySpec& spec);
bool records_in_ledger(const StudySpec& spec);
std::string run_file_kind(const StudySpec& spec);
// Each run's parameter hash (studies/ledger.hpp), every run resolved before any starts (an InputError
// names the run). A continued run's hash covers its base pile's.
std::map<std::string, std::string> run_hashes(const StudySpec& spec, const RunnerOptions& opts, const std::vector<RunPoint>& runs,
                                              const std::string& initial_hash);
// The record describes this run as the study now defines it (see current_records).
bool record_is_current(const StudySpec& spec, const RunnerOptions& opts, const std::vector<RunPoint>& runs,
                       const std::map<std::string, std::string>& hashes, const Ledger& ledger, const RunPoint& run,
                       const nlohmann::json& rec);

}  // namespace magpile::studies::detail
