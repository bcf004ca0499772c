// Feeding a pile column (thesis §4.2.7-4.2.8; Restagno, Bocquet & Charlaix, EPJE 14, 177 (2004)):
// the alternative to the slow tilt. Grains are added at the top of the heap (§4.2.7: at the left wall) and
// leave it at its open foot (the right wall, x = container.length).
//
// Geometry (the closure that lets a 1D column lose mass): the heap surface stays a plane through its foot, the
// point where it meets the open edge x = L at the foot height h_f (0: the floor; a DEM heap's surface meets the
// edge above the floor, its lowest layers stuck to the base). The column starts at height H0 and slope a0, so
// it stands lever = (H0 - h_f) / tan a0 upstream of the edge, and at every instant
//     alpha = atan((H - h_f) / lever)               (a taller heap is a steeper heap)
// Mass balance of the heap upstream of the column (the part that feeds it; x_c = L - lever from the left wall):
// its area is A_up = h_f x_c + tan a (L x_c - x_c^2 / 2), so dA_up = upstream dH with
// upstream = x_c (lever + x_c / 2) / lever (whatever h_f), and
//     dH/dt = feed_rate - q / upstream,   q = int_0^H v dz   (bulk volume flux per unit width through the column)
// feed_rate is the rate at which the fed grains raise H while nothing flows. Load-independent (magnetic)
// cohesion makes a tall column fail deep (Restagno et al.: the failure plane runs through the heap and the
// failure angle falls with its size, tan a_m = mu + c / (phi rho g H cos a_m)), so feeding raises H and a
// together until the margin vanishes; the avalanche carries mass out (q > 0) and lowers H and a until the
// column arrests at a_r < a_m; then the feed rebuilds the height H_m - H_r in (H_m - H_r) / feed_rate:
// stick-slip cycles.
// Depth is resolved on a grid stretched with H (zeta = z / H fixed): a material point keeps its height
// above the base, so in the grid's frame it moves in depth at u = (1 - zeta) dH/dt (flow_model.hpp).
#pragma once
#include <vector>

#include "continuum/flow_solver.hpp"

namespace magpile::continuum {

struct FeedGeometry {
  double lever = 0;     // m, horizontal distance of the column from the heap's foot
  double upstream = 0;  // m, heap area upstream of the column per unit column height
  double foot = 0;      // m, the foot's height h_f
};
// InputError (naming the key) unless the column lies inside the container (0 < lever < length) above its
// foot (0 <= foot < H0).
FeedGeometry feed_geometry(double H0, double alpha0, double length, double foot = 0);

// First failure of a fed column with load-independent cohesion c and no walls (the closed form of
// column_static with H = h_f + lever tan a): tan a* = mu + c / (phi rho g H* cos a*), i.e.
// (tan a* - mu) (h_f cos a* + lever sin a*) = c / (phi rho g). unit_stress = phi rho g.
struct FeedFailure {
  double alpha = 0, height = 0;
};
FeedFailure feed_failure_point(double mu, double c, double unit_stress, double lever, double foot = 0);

// One stick-slip cycle, assembled from the root-found events: a failure onset after the column was at rest,
// then the arrest that ends the avalanche.
struct Cycle {
  double t_fail = 0, alpha_m = 0, height_m = 0, depth = 0;  // at the failure onset (depth: most stressed face)
  double t_arrest = 0, alpha_r = 0, height_r = 0;           // at the arrest
  double duration = 0;                                      // t_arrest - t_fail
  double loading_time = 0;                                  // t_fail - previous arrest (or run start)
};
std::vector<Cycle> stick_slip_cycles(const std::vector<Event>& events);

}  // namespace magpile::continuum
