// A quick study beside the campaign it shortens ([study] campaign = "NAME"): for each point both have, the
// quick study's ensemble mean of alpha_r and of the decay lengths next to the campaign's (from the
// repository's results ledger) and the thesis's; for the slope fits of [compare], the quick slope, the
// campaign's, and the thesis's. The difference quick - campaign gets the three-valued verdict against an
// equivalence margin (kCampaignMargins): "agrees" only when its whole 2 sigma interval lies within the
// margin, so a quick study with few realisations is "inconclusive" rather than "agrees".
// The quick study of the main job continues the campaign's own base piles (with other seeds), so the two
// are not independent: agreement says the shorter protocol loses nothing, not that the physics is right.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "studies/study_runner.hpp"
#include "studies/study_spec.hpp"

namespace magpile::studies {

struct CampaignMargin {
  const char* observable;
  double margin;  // in the observable's unit
};
// alpha_r: 0.5 deg (half the pile-to-pile sd of a thesis-length pile); decay lengths: 0.5 d (the band of
// the thesis comparison of lambda(0)); the slope d alpha/dR: 0.1 deg per unit R.
inline constexpr CampaignMargin kCampaignMargins[] = {{"alpha_r_deg", 0.5}, {"alpha_r_full_deg", 0.5}, {"lambda_d", 0.5}, {"lambda_vx_d", 0.5}, {"slope", 0.1}};

// quick_et, campaign_et: ensemble_table()s of the two studies.
nlohmann::json campaign_beside(const StudySpec& quick, const nlohmann::json& quick_et, const StudySpec& campaign,
                               const nlohmann::json& campaign_et);
std::string campaign_beside_markdown(const nlohmann::json& beside);

// The campaign's study file (beside the quick one's) and its records in the repository's ledger
// (results/, whatever ledger the quick study writes to); its ensemble table. InputError naming
// [study] campaign if the file is missing.
nlohmann::json campaign_ensemble(const StudySpec& quick, const RunnerOptions& opts, StudySpec& campaign_out);

}  // namespace magpile::studies
