// The index of the thesis's figures in docs/results.md ("@@figures STUDY ...@@"): one row per comparison
// with the thesis that the named studies make from the results ledger — each [compare] slope or mean (with
// the slopes per group, their trend and law: studies/slope_fits.hpp) and each [contrast] (studies/
// contrast.hpp) — naming the figure, the quantity, the thesis's value and band, magpile's value with its
// realisation error, and the three-valued verdict, ordered by figure. Nothing in it is computed anew: the
// rows are the studies' ensemble tables (studies/ensemble_table.hpp), read side by side.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace magpile::studies {

// tables: (study name, its ensemble table) in the directive's order. Rows: figure, study, quantity, thesis
// (text), value, error, verdict.
nlohmann::json figure_index(const std::vector<std::pair<std::string, nlohmann::json>>& tables);
std::string figure_index_markdown(const nlohmann::json& rows);

}  // namespace magpile::studies
