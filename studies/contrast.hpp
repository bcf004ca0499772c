// Contrasts between the sweeps of one study: how one model choice moves an observable, with the
// realisations' errors and a three-valued verdict against what the thesis says of it (§4.2.5, Figs 4.6-4.9:
// "Hertz above linear by a degree or two", "the friction model had no effect", "e had little effect",
// "13 deg in the absence of friction").
//
//   [contrast.<name>]
//   figure = "Fig 4.6"                          where the thesis shows it
//   claim = "Hertz above linear by 1-2 deg"     the thesis's words, shown beside the verdict
//   observable = "alpha_r_deg"                  a ledger observable (default alpha_r_deg)
//   a = { "contact.normal" = "hertz", "contact.damping" = "nonlinear" }   the runs of one side: every run
//                                               whose resolved parameters have these values
//   b = { "contact.normal" = "linear", "contact.damping" = "linear" }     the other side (left out: the
//                                               contrast is a against the thesis)
//   per = "magnet.R"                            one difference per value of this parameter (optional)
//   thesis = 1.5, tolerance = 1.0               the thesis's value of a - b (or of a) and the band; both
//                                               left out: a measurement beside the thesis's, no verdict
//
// Sides select by the runs' resolved parameters, not by the sweep that made them, so a side names the whole
// model it means (the selector of one sweep's runs must exclude the other sweeps' by a value that differs).
// The same run recorded under several sweep points (one parameter hash) counts once. At each value of `per`
// present on both sides the difference of the realisation means, with the error sqrt(sem_a^2 + sem_b^2) (sems
// from the realisations' scatter, never below the within-run errors: slipmodel/ensemble.hpp); the contrast
// is their weighted mean, its error scaled by sqrt(chi^2/dof) where the points scatter more than their
// errors. By default the two sides are taken as separate piles (a model change regrows the base pile): the
// difference is unpaired. Where both sides are continued from the same base piles (a change of R, of MTS k, of the
// field's direction: only the continuation differs),
//   matched = true                              the difference is taken per pile: each run of a against the run of
//                                               b continued from the same base (same base parameters, same
//                                               realisation), and the differences' ensemble is the point's value
//                                               (error: their sem, never below hypot of the two within-run errors).
// What the base pile fixes (its packing, its slope when the continuation starts) then cancels; W = 3 d piles at
// mu_w = 0 scatter by ~0.5 deg between realisations at R = 0 and R = 1.5 alike, by ~0.05 deg in their difference.
// Runs without a partner are left out and counted ("unmatched"). A pile is named by its base's parameter hash
// and realisation (pile_of): the engine is deterministic at any thread count (tested), so two studies that grew
// a base of the same parameters and seed grew the same pile (mts3d_check's and dip3d's W = 10 d bases agree to
// every digit). Each point also gets its own verdict; where the differences scatter about their mean with
// chi^2/dof > kVariesChi2 (three points or more), the contrast's verdict says that the difference varies with
// `per` (a model change whose effect grows with R is not summed up by one number).
#pragma once
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "slipmodel/ensemble.hpp"

namespace magpile::studies {

// chi^2/dof of the points about the weighted mean above which a contrast "varies with per": 4 is far beyond
// what 3-4 points scatter by chance (p < 0.01 for 2-3 degrees of freedom).
inline constexpr double kVariesChi2 = 4.0;

struct Contrast {
  std::string name, figure, claim, observable = "alpha_r_deg", per;
  std::vector<std::pair<std::string, std::string>> a, b;  // b empty: a level, not a difference
  double thesis = 0, tolerance = 0;
  bool matched = false;  // the difference per pile (see above), not of the two sides' means
};

// One run in a matched comparison: its value, within-run error, and the pile it continues (pile_of).
struct PileRun {
  double value = NAN, within = NAN;
  std::string pile;
};
// The pile a record's run continues: its base pile's hash and the realisation ("<hash>/r<k>"); empty for a
// run grown from empty (it shares no pile with any other run).
std::string pile_of(const nlohmann::json& record);
// matched = true: each a-run against the b-run continued from the same pile; the differences' ensemble
// (slip::ensemble), each difference with the error hypot(within_a, within_b). Runs without a partner (and a
// second a-run of a pile already matched) are left out and counted.
struct Matched {
  slip::EnsembleStat stat;
  std::size_t unmatched = 0;
  nlohmann::json pairs = nlohmann::json::array();  // [a, b] of each pair, for the figures
};
Matched matched_difference(const std::vector<PileRun>& a, const std::vector<PileRun>& b);

// Whether a run's resolved parameters have each selected value (a number within 1e-12 relative, a text, a
// boolean, or a vector as "0,0,1"): the selections of contrasts and of [compare] select.
bool selection_matches(const nlohmann::json& params, const std::vector<std::pair<std::string, std::string>>& sel);

// The [contrast.*] tables of a study file (none: empty). InputError naming the table and key for an
// unknown key, a missing a, a thesis without a tolerance (or the reverse), or a negative tolerance.
std::vector<Contrast> read_contrasts(const std::string& study_path);

// Each contrast over the study's current records (base piles left out), in the order given.
nlohmann::json contrast_results(const std::vector<Contrast>& contrasts, const std::vector<nlohmann::json>& records);

// One markdown table row per contrast; empty text for none.
std::string contrast_markdown(const nlohmann::json& results);
// What one contrast result compares, as its table names it ("alpha_r_deg: (a) - (b); both ...").
std::string contrast_label(const nlohmann::json& result);

}  // namespace magpile::studies
