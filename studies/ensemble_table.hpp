// A study's results as an ensemble table, computed from its records in the results ledger
// (studies/ledger.hpp): per sweep point the mean over realisations of each observable, their sd and sem,
// the within-run error and which of the two dominates (slipmodel/ensemble.hpp); per [compare] slope the
// straight-line fit across points weighted by the realisation sems, with chi^2/dof, the mean of the
// realisations' own slopes beside it, and the three-valued verdict against the thesis.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/study_spec.hpp"

namespace magpile::studies {

// The observables an ensemble table carries, each with the record field of its within-run error ("" if none).
struct ObservableColumn {
  const char* name;
  const char* within_err;  // the record's within-run error of `name`; "a|b": a where the record has it, else b
  const char* unit;
  const char* doc;
};
const std::vector<ObservableColumn>& ensemble_columns();

// records: the study's ledger records (base piles included; they form the point "base"). x: the sweep key
// along which slopes are fitted (the study's [aggregate] x).
nlohmann::json ensemble_table(const StudySpec& spec, const std::vector<nlohmann::json>& records);

// A readable table (markdown) of ensemble_table's result.
std::string ensemble_markdown(const nlohmann::json& table);

}  // namespace magpile::studies
