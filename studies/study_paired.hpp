// The paired part of a study's aggregation (paired = true): the DEM runs against the calibrated
// continuum (coupling/paired.hpp). A sweep over R alone gives one comparison (paired.h5, .md, .csv and
// <name>_paired.png). A sweep over R and other keys (fig4_15_16: container.length x magnet.R) gives one
// comparison per value of the other keys (paired_<group>.h5 and <name>_paired_<group>.png), each calibrated
// from its own zero-field run, and the table of d alpha/dR per group (coupling/paired_groups.hpp) that
// the summary files and Fig 4.16 carry.
#pragma once
#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "coupling/paired_groups.hpp"
#include "studies/study_runner.hpp"

namespace magpile::studies {

struct PairedPart {
  nlohmann::json json;                     // keys paired / paired_h5 / paired_table / paired_figure, or paired_groups
  std::string group_key;                   // empty: not grouped
  std::vector<coupling::PairedGroup> groups;
  double d = NAN;                          // grain diameter of the runs [m] (Fig 4.16 draws L in d)
};

// files[i] are the completed run files; table[k][i] the value of sweep key k in run i (codes[k] names the
// values of a choice parameter by index).
PairedPart paired_part(const StudySpec& spec, const RunnerOptions& opts, const std::filesystem::path& dir,
                       const std::vector<std::string>& files, const std::vector<std::string>& sweep_keys,
                       std::map<std::string, std::vector<double>>& table,
                       const std::map<std::string, std::vector<std::string>>& codes);

}  // namespace magpile::studies
