#include "core/common_params.hpp"

#include "core/errors.hpp"

namespace magpile {

WallModel wall_model(const std::string& name) {
  if (name == "none") return WallModel::None;
  if (name == "fraction") return WallModel::Fraction;
  if (name == "drag") return WallModel::Drag;
  throw InputError("walls.model = " + name + ": valid: none, fraction, drag");
}

PilePhysics PilePhysics::from(const Params& p) {
  return read([&](const char* k) { return p.real(k); }, [&](const char* k) { return p.integer(k); },
              [&](const char* k) { return p.choice(k); });
}

void declare_common_parameters(ParamSchema& s) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  s.integer("sim.dimension", 2, 2, 3, "spatial dimension of the pile (2: grains confined to the x-y plane)", "§2.5, §2.6")
      .integer("sim.seed", 12345, 0, 9.2e18, "seed of the random generator (diameters, perturbations); recorded so a run is reproducible")
      // Grains (Table 2.1 / §2.5): Gaussian diameters, truncated.
      .real("grain.diameter", 0.8e-3, "m", 0, 0.1, "mean grain diameter d", "Table 2.1", true)
      .real("grain.diameter_sigma", 0.03e-3, "m", 0, 0.01, "standard deviation of the Gaussian diameter distribution", "§2.5")
      .real("grain.diameter_cut", 3.35, "1", 0, 10, "truncation of the diameter distribution, in standard deviations", "§2.5")
      .real("grain.density", 7500, "kg m^-3", 0, 1e5, "grain mass density rho", "Table 2.1", true)
      .real("gravity.g", 9.81, "m s^-2", 0, 1e4, "acceleration due to gravity (or effective gravity g~, eq. A.14)", "Table 2.1", true)
      // Magnetic cohesion (§2.5.3).
      .real("magnet.R", 0.0, "1", 0, 1000, "cohesion strength R = F_v/(m g) at the mean diameter", "eq. 2.15")
      .vector3("magnet.field_direction", {0, 1, 0}, "1", -inf, inf,
               "direction of the uniform field B (normalised internally); y is vertical", "§2.5.3")
      // Friction shared by both sides.
      .real("friction.mu", 0.5, "1", 0, 10, "particle-particle Coulomb friction coefficient mu", "Table 2.1")
      // Container (§2.5.4, §2.6).
      .real("container.length", 40e-3, "m", 0, 10, "container length L (open right edge at x = L)", "Table 2.1", true)
      .real("container.width", 0.0, "m", 0, 1, "3D: distance W between front and back walls (0 in 2D)", "Table 2.2")
      // Front/back walls (§2.5.5): none; a fraction p of each normal force pressed on the walls with
      // friction mu_w; or a constant drag beta m g against the motion.
      .choice("walls.model", "none", {"none", "fraction", "drag"},
              "2D treatment of the front/back walls: none, fraction (mu_w p F_n), drag (beta m g)", "§2.5.5")
      .real("walls.mu", 0.5, "1", 0, 10, "particle-wall friction coefficient mu_w", "Table 2.1")
      .real("walls.p", 0.0, "1", 0, 1, "fraction p of each normal contact force pressed on the front/back walls", "§2.5.5")
      .real("walls.beta", 0.0, "1", 0, 10, "constant drag coefficient beta (force beta m g against the motion)", "§2.5.5");

  s.preset("2d", "thesis Table 2.1: two-dimensional pile, L = 40 mm = 50 d", {});
  s.preset("3d", "thesis Table 2.2: three-dimensional pile, L = 20 mm = 25 d, front and back walls",
           {{"sim.dimension", "3"}, {"container.length", "20e-3"}, {"container.width", "2.4e-3"}});
}

}  // namespace magpile
