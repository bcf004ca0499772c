#include "continuum/continuum_params.hpp"

#include "continuum/integrator.hpp"
#include "continuum/rheology.hpp"

namespace magpile::continuum {

namespace {
std::string rheology_doc() {
  std::string doc = "flow law:";
  for (const auto& r : rheologies()) doc += (doc.back() == ':' ? " " : " or ") + r.doc + " (" + r.name + ")";
  return doc;
}
std::string rheology_sources() {
  std::string src;
  for (const auto& r : rheologies()) src += (src.empty() ? "" : "; ") + r.source;
  return src;
}
std::string integrator_doc() {
  std::string doc = "SUNDIALS integrator:";
  for (const auto& e : integrators()) doc += (doc.back() == ':' ? " " : ", ") + e.name + " (" + e.doc + ")";
  return doc;
}
}  // namespace

void declare_continuum_parameters(ParamSchema& s) {
  // Column geometry and packing.
  s.real("continuum.height", 16e-3, "m", 0, 10,
         "column height H; default: the depth of the thesis's 2D pile (L = 40 mm, alpha ~ 28 deg) a quarter "
         "length from the left wall, 0.75 L tan alpha ~ 20 d", "§4.2.7, Fig. 4.13", true)
      .real("continuum.phi", 0.55, "1", 0, 1,
            "solid volume fraction phi (2D: monolayer of spheres, 2/3 of the disc area fraction ~0.82)", "docs/coupling.md", true)
      .real("continuum.alpha", 25.0, "deg", 0, 89.999999, "slope angle alpha (initial angle for flow runs)", "§4.2.8")
      .choice("continuum.initial", "rest", {"rest", "steady"},
              "initial state of a flow run: at rest under the static stress, or the steady flow at alpha", "flow_model.hpp")
      .real("continuum.tilt_rate", 0.0, "deg s^-1", -1e3, 1e3, "rate d alpha/dt of a slow tilt (flow runs)", "flow_model.hpp")
      .real("continuum.feed_rate", 0.0, "m s^-1", 0, 1,
            "feeding (flow runs): rate at which grains added on top raise the column height H while nothing flows; "
            "the heap stays a plane through its foot at container.length (alpha = atan((H - foot_height) / lever)) and the flux "
            "out of the column lowers H (continuum/feeding.hpp). 0: off", "§4.2.7; Restagno et al. 2004")
      .real("continuum.foot_height", 0.0, "m", 0, 1,
            "feeding: height at which the heap's surface plane meets the open edge x = container.length (0: the floor; "
            "a DEM heap's surface meets it above the floor); alpha = atan((H - foot_height) / lever)",
            "continuum/feeding.hpp")
      .boolean("continuum.static_hold", false,
               "flow runs: hold the column rigid at rest until the static Mohr-Coulomb margin (friction.mu, as in "
               "continuum failure) fails, and again after each arrest; with friction.mu > mu_s a slow drive gives "
               "stick-slip cycles", "§1.4, §4.2.8")
      .real("continuum.min_layer", 1.0, "1", 0, 1e6,
            "thinnest layer that can slide, in grain diameters (0: down to the surface limit)", "§4.2.8 layers")
      // Cohesion laws (slipmodel/cohesion_laws.hpp).
      .choice("continuum.cohesion", "magnetic", {"none", "magnetic", "liquid_bridge", "affine"},
              "cohesion law: magnetic c = mu kappa R phi rho g d; liquid_bridge c = k sigma_n; affine c0 + k sigma_n",
              "§4.2.6-4.2.8; Restagno et al. 2004")
      .real("continuum.kappa", 0.4, "1", 0, 10, "cancellation factor kappa = F_net/F_v of the magnetic bonds", "§4.2.6, Fig. 4.12")
      .real("continuum.cohesion_k", 0.0, "1", 0, 100, "load-proportional cohesion k (liquid_bridge, affine)", "Restagno et al. 2004")
      .real("continuum.cohesion_c0", 0.0, "Pa", 0, 1e9, "load-independent cohesion c0 (affine)", "Restagno et al. 2004")
      // Walls beyond the shared walls.* keys.
      .boolean("continuum.janssen", false, "Janssen redirection: wall friction saturates the overburden with depth", "Janssen")
      .real("continuum.janssen_K", 1.0, "1", 0, 10, "3D: lateral stress ratio K on the front/back walls", "Janssen")
      .real("continuum.wall_attraction", 0.0, "F_v", -1, 1,
            "3D: transverse magnetic force a_w = F_a/F_v on a wall-layer grain, positive towards the bulk; it takes "
            "n_w F_a = a_w f_c R phi rho g d off the front/back wall normal stress, sigma_w = max(0, K sigma_n - n_w F_a) "
            "(the DEM measures F_a/F_v = 0.08 at R -> 0 to 0.19 at R = 10 for W = 3 d, negative below R ~ 1.5 for "
            "W >= 6 d; to be calibrated from the DEM's F_a as kappa is from F_net)",
            "§4.3.3-4.3.5, Figs. 4.22, 4.27-4.29")
      .real("continuum.wall_contacts", 1.0, "1", 0, 1,
            "3D: fraction f_c of the wall layer's grains touching the wall; the wall layer holds 6 phi/(pi d^2) "
            "grains per unit area (one layer of thickness d at volume fraction phi), so n_w = 6 f_c phi/(pi d^2)",
            "column_static.hpp")
      .real("continuum.wall_mobilisation", 1.0, "1", 0, 1,
            "3D: fraction m_w of the Coulomb wall friction mu_w sigma_w the static column mobilises at failure. 1: "
            "the limit state, every wall contact of the failing layer sliding (as the bulk's mu sigma_n; Jop et al. "
            "2005 for flows). Below 1 if part of the Coulomb budget is held elsewhere, e.g. wall friction still "
            "carrying weight vertically from the bed's settling (Janssen) must reverse before it resists the slide",
            "§4.3.4; Jop, Forterre & Pouliquen 2005")
      // Rheology (continuum/rheology.hpp): the registry's laws, each declaring its own keys.
      .choice("continuum.rheology", rheology_names().front(), rheology_names(), rheology_doc(), rheology_sources());
  for (const auto& r : rheologies()) r.declare(s);
  s.real("continuum.modulus", 1e6, "Pa", 0, 1e12, "elastic shear modulus G of the stress relaxation (steady flow does not depend on it)", "flow_model.hpp", true)
      .real("continuum.damping_ratio", 1.0, "1", 0, 100, "damping ratio of the slowest elastic mode", "flow_model.hpp")
      .real("continuum.relax_time", 1e-3, "s", 0, 1e3, "ODE form (cvode, arkode): fluidity relaxation time t_g", "flow_model.hpp", true)
      .real("continuum.wall_v_reg", 1e-5, "m s^-1", 0, 1,
            "velocity regularising the wall friction sign (smaller is stiffer; alpha_r with walls depends on it)", "flow_model.hpp", true)
      // Discretisation and solver.
      .integer("continuum.cells", 200, 2, 1e7, "finite volumes in depth", "flow_model.hpp")
      .choice("continuum.integrator", integrator_names().front(), integrator_names(), integrator_doc(), "")
      .choice("continuum.linear_solver", linear_solver_names().front(), linear_solver_names(), "SUNDIALS Krylov solver", "")
      .real("continuum.rtol", 1e-8, "1", 0, 1,
            "relative tolerance (front-crossing events can be missed above ~1e-7)", "", true)
      .real("continuum.atol", 1e-10, "1", 0, 1, "absolute tolerance, in units of sqrt(g d), phi rho g d and sqrt(g/d)", "", true)
      .real("continuum.t_end", 1.0, "s", 0, 1e7, "end time of a flow run", "", true)
      .integer("continuum.outputs", 20, 1, 1e6, "profiles stored at t_end k / outputs", "")
      .integer("continuum.max_steps", 100000, 1, 1e12, "maximum steps between outputs", "")
      .real("continuum.v_arrest", 1e-4, "m s^-1", 0, 10, "arrest threshold on the largest velocity", "flow_model.hpp", true);
  s.preset("3d", "", {{"continuum.phi", "0.6"}});
}

}  // namespace magpile::continuum
