// The summary of one DEM pile run that the results ledger keeps (docs/results.md): every observable a
// figure of thesis §4.2-4.3 needs, with its within-run error, and the compact profiles behind them
// (v(z) at L/4, F_total and F_net against height; in 3D the /profile3d profiles across the width and up the
// central strip, Figs 4.31-4.36), read from a dem.run file.
//
// The angle of repose alpha_r is the mean of the surface angle alpha(t) after its initial transient, cut
// by MSER (slipmodel/ensemble.hpp, on batches of 1/200 of the series) but never before the run's own
// averaging start (observables.average_from, the outflow), and not at all where MSER finds no end of a
// transient in the series' first half (alpha_settled false); its error is the autocorrelation-corrected
// sem of that mean. Roughness is
// averaged over the same samples. lambda is slipmodel/decay_length.hpp's definition.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace magpile::coupling {

// InputError for a file that is missing, truncated or not a dem.run file.
nlohmann::json summarize_dem_run(const std::string& path);

// A static 3D bed (`magpile dem bed`, thesis §4.3.3, Figs 4.22-4.23): the wall forces F_a and F_w with their
// grain-to-grain errors, whether and when the bed settled, its grains and 3D profiles. InputError for a
// file that is not a complete dem.bed file.
nlohmann::json summarize_dem_bed(const std::string& path);

}  // namespace magpile::coupling
