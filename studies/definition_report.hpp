// The slope of alpha_r(R) under the thesis's definition of the surface line (§2.5.4: the highest grain in each
// bin over the whole container), from the ledger: a campaign's slope by magpile's definition (the insertion
// zone and the foot left out: its [compare] alpha_r_deg fit, realisation errors), plus the difference of the
// two definitions measured pile by pile on a study whose runs record both (alpha_r_full_deg - alpha_r_deg of
// the same samples: paired, so its spread between piles is small), fitted against R over the same range.
// The sum is compared with the thesis's slope by the three-valued verdict (slipmodel/ensemble.hpp).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/study_spec.hpp"

namespace magpile::studies {

// InputError if the campaign has no [compare] slope of alpha_r_deg.
nlohmann::json definition_comparison(const StudySpec& campaign, const std::vector<nlohmann::json>& campaign_records,
                                     const std::vector<nlohmann::json>& paired_records);
std::string definition_markdown(const nlohmann::json& cmp);

}  // namespace magpile::studies
