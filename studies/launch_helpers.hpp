// Small steps of launching a study's runs (studies/study_launch.cpp): linking a shared run into the study's
// folder, checking the study's run command, and the --only selection.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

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
// The order the planned runs (indices into runs) launch in: the study's own initial pile (initial_run_id,
// empty if none) first, then realisation by realisation, each one's base piles before the points that
// continue them, in the study's order within each. A study stopped part-way (a campaign cut off with its
// machine) then holds whole realisations rather than every base pile and few points, and with --jobs 1 a
// realisation's points start as soon as its base pile is grown.
std::vector<std::size_t> realisation_order(const std::vector<RunPoint>& runs, std::vector<std::size_t> planned,
                                           const std::string& initial_run_id);

}  // namespace magpile::studies::detail
