// Small steps of launching a study's runs (studies/study_launch.cpp): linking a shared run into the study's
// folder, checking the study's run command, and the --only selection.
#pragma once
#include <string>

#include "studies/study_runner.hpp"
#include "studies/study_spec.hpp"

namespace magpile::studies::detail {

// A shared run appears in this study's folder as a hard link (same file, no copy); a copy where the file
// system refuses links. Its JSON summary and log come along when they exist; the .h5 comes last (it marks
// the run complete).
void link_run(const std::string& src, const std::string& dst);
// InputError naming [study] command unless `exe <command> --help` runs.
void require_command(const StudySpec& spec, const std::string& exe);
// --only key=value...: a point if each key it names has one of the values; a base pile always (the plan then
// leaves out the base piles that no selected point continues).
bool selected(const RunnerOptions& opts, const RunPoint& r);

}  // namespace magpile::studies::detail
