// Static-bed mode of the 3D box (thesis §4.3.3, Figs 4.22-4.23): grains created on a regular
// grid filling the box (length L, width W, bed.layers layers) fall under gravity with the field
// on; once the kinetic energy per mobile grain is below bed.ke_threshold m g d (or after
// bed.max_time) the transverse magnetic force F_a on the near-wall grains and the wall normal
// force F_w per touching grain are averaged over bed.window (particles/observables_3d.hpp).
//
// The grid is body-centred (odd layers shifted by half a pitch in x, and centred with one row
// fewer across z), so that the falling layers nest instead of stacking into columns; each point
// gets a seeded random offset of up to bed.jitter d in x and z. Grains touching the base stick
// to it (§2.5.4), as in the pile. The engine's container has an open right edge; bed.right_wall
// closes it with a square grid (pitch d) of fixed, non-magnetic grains of diameter d at x = L - d/2.
#pragma once
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "core/params.hpp"

namespace magpile::dem {

class Simulation;

struct BedConfig {
  std::int64_t layers = 8;
  double pitch = 1.1, jitter = 0.05;  // largest diameters; d
  double ke_threshold = 1e-6;          // m g d per mobile grain
  double max_time = 2.0, window = 0.05;  // s
  bool right_wall = true;
  static BedConfig from(const Params& p);
};

// Places the grid (and the right wall) into an empty 3D simulation; returns the mobile grains.
std::size_t build_bed(Simulation& sim, const BedConfig& b);

// The whole mode: builds, settles, measures; writes `output` (kind dem.bed) unless empty.
nlohmann::json run_static_bed(const Params& p, const std::string& output, bool progress);

}  // namespace magpile::dem
