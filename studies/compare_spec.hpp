// One [compare] entry of a study file, read into a Comparison (studies/study_spec.hpp documents the keys).
#pragma once
#include <string>

#include <toml++/toml.h>

#include "studies/study_spec.hpp"

namespace magpile::studies {

// table: the entry's value; column: its key ("alpha_r_deg#dip"); s: the study read so far (its sweeps, for
// group, and [study] reproduces, the default figure). InputError naming the field and value on bad input.
Comparison read_comparison(const toml::table& table, const std::string& column, const StudySpec& s, const std::string& path);

}  // namespace magpile::studies
