// Parameters shared by the particle and continuum sides (the grains, gravity, magnetic
// cohesion, container and front/back-wall friction), and the presets "2d" (thesis Table 2.1)
// and "3d" (Table 2.2). Each side declares its own parameters on top of these; the CLI builds
// one schema from all of them (app/schema.cpp).
//
// PilePhysics is the typed form of the shared block: the DEM's EngineConfig and the continuum's
// ColumnInputs both embed it, read by one function from the same keys, so the two sides of a
// paired study cannot read them differently. (friction.mu is shared as a key but not embedded:
// the continuum's bulk friction is calibrated against the DEM pile, coupling/calibration.hpp.)
#pragma once
#include <string>

#include "core/params.hpp"

namespace magpile {

void declare_common_parameters(ParamSchema& schema);

// walls.model (§2.5.5): the 2D treatment of the front/back walls.
enum class WallModel { None, Fraction, Drag };
WallModel wall_model(const std::string& name);  // InputError naming walls.model and the valid names

struct PilePhysics {
  int dim = 2;                          // sim.dimension
  double d_mean = 0.8e-3;               // grain.diameter (m)
  double density = 7500;                // grain.density (kg m^-3)
  double g = 9.81;                      // gravity.g (m s^-2)
  double R = 0;                         // magnet.R, F_v / (m g) at d_mean
  double length = 40e-3, width = 0;     // container.length, container.width (m; width 0 in 2D)
  WallModel walls = WallModel::None;    // walls.model
  double walls_mu = 0.5, walls_p = 0, walls_beta = 0;  // walls.mu, walls.p, walls.beta
  static PilePhysics from(const Params& p);
  // The same block through any lookup by key: real(key), integer(key), text(key) (a Params, or the
  // /parameters attributes of a run file, coupling/dem_run.cpp).
  template <class Real, class Integer, class Text>
  static PilePhysics read(Real real, Integer integer, Text text);
};

template <class Real, class Integer, class Text>
PilePhysics PilePhysics::read(Real real, Integer integer, Text text) {
  PilePhysics c;
  c.dim = int(integer("sim.dimension"));
  c.d_mean = real("grain.diameter");
  c.density = real("grain.density");
  c.g = real("gravity.g");
  c.R = real("magnet.R");
  c.length = real("container.length");
  c.width = real("container.width");
  c.walls = wall_model(text("walls.model"));
  c.walls_mu = real("walls.mu");
  c.walls_p = real("walls.p");
  c.walls_beta = real("walls.beta");
  return c;
}

}  // namespace magpile
