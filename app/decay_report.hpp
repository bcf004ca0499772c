// What `magpile fit` and `magpile analyze` share about a run's decay length (slipmodel/decay_length.hpp):
// the pile height H that sets the definition's depth window, read from a DEM run file the way the
// coupling reads it (coupling/dem_run.hpp), and one JSON form of the result and of a variant fit's
// identification, so that both commands report them alike.
#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "slipmodel/decay_length.hpp"
#include "slipmodel/fit_profile.hpp"

namespace magpile::app {

struct PileHeight {
  bool known = false;
  double H_d = 0;    // pile height at the profile column [d]
  std::string why;  // when not known: what the file lacks
};

// H from the final configuration of a dem.run file; not known (with the reason) for any other file,
// e.g. a profile written without a pile.
PileHeight pile_height_of(const std::string& path);

// {definition, found, reason, lambda {value, error, unit}, window_d [0, 0.8 H], pile_height_d, points, reduced_chi2}
nlohmann::json decay_length_json(const slip::DecayLength& d, const PileHeight& h);

// {converged, identified, reason}
nlohmann::json identification_json(const slip::ProfileFit& f);

}  // namespace magpile::app
