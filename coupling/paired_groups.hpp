// Paired comparisons grouped by a second sweep variable (thesis §4.2.9, Figs 4.15-4.16): a study that
// sweeps container.length x magnet.R gets one alpha_r(R) line per container length, on both sides,
// each group calibrated from its own zero-field run (mu = tan alpha_r(0) of that L) and the continuum
// column taking H from each DEM run (H grows with L and with R). The per-group slopes d alpha/dR(L)
// with their standard errors are Fig 4.16.
//
// The continuum's slope falls as 1/H: with the magnetic cohesion c = mu kappa R phi rho g d (no walls,
// slipmodel/cohesion_laws.hpp) the column fails at its base at tan a = mu + c / (phi rho g H cos a)
// = mu + mu kappa R d / (H cos a) (continuum/column_static.hpp), whose derivative at R -> 0 is
// sec^2 a0 a' = mu kappa d / (H cos a0), i.e. d a/dR = mu kappa (d / H) cos a0 = kappa (d / H) sin a0
// (radians; tan a0 = mu). `small_R_slope` is that law at the group's zero-field height H0, drawn next to
// the fitted slopes (which also see H grow with R: in a small container the pile's height at L/4 grows
// with its angle, and R / H varies less than R).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "coupling/paired.hpp"

namespace magpile {
class H5Writer;
}

namespace magpile::coupling {

struct PairedGroup {
  std::string label;        // e.g. "container.length=0.01"
  double value = NAN;       // the group variable's value (NaN if it is not one number)
  std::size_t runs = 0;
  double H_mean_d = NAN;      // mean DEM pile height at the profile column over the group's runs [d]
  double H0_d = NAN;          // that height in the group's zero-field run(s) [d]
  double small_R_slope = NAN; // kappa (d / H0) sin alpha_r(0), in deg per unit R
  PairedResult result;                  // empty points if the group could not be compared
  std::string note;                     // why not (e.g. no zero-field run), empty if compared
};

// group_of_run[i], value_of_run[i]: the group label and value of runs[i]. Groups keep the order of
// their first run; a group without a zero-field run is reported with a note, not compared.
std::vector<PairedGroup> compare_grouped(const std::vector<DemRun>& runs, const std::vector<std::string>& group_of_run,
                                         const std::vector<double>& value_of_run, const Params& base,
                                         const PairedOptions& opts);

// The d alpha/dR(group) table: HDF5 datasets under `root` (units attributes), JSON, markdown, CSV.
void write_groups(H5Writer& w, const std::string& root, const std::string& key, const std::vector<PairedGroup>& g);
nlohmann::json groups_json(const std::string& key, const std::vector<PairedGroup>& g);
std::string groups_markdown(const std::string& key, const std::vector<PairedGroup>& g);
void write_groups_csv(const std::string& path, const std::string& key, const std::vector<PairedGroup>& g);

}  // namespace magpile::coupling
