// The minimum of an observable along the study's x ([compare] minimum = ..., thesis §4.3, Figs 4.24-4.26:
// alpha_r(R) of a 3D pile dips to a minimum near R = 1.5 before cohesion raises it): where it lies and how
// deep it is, per value of a swept key (group = "container.width": one dip per width).
//
// The estimate: the point with the lowest realisation mean and its two neighbours along x; the parabola
// through those three means (y = a + b x + c x^2, exact through three points; c > 0 because the middle one is
// the lowest) has its vertex at x_min = -b / (2 c) with the value y_min there. Its errors propagate the three
// means' realisation sems (the derivatives of the vertex by each mean, by central differences); x_min's adds
// in quadrature the parabola's own uncertainty as a model of the curve between the points, the vertex
// taken as uniform over the half-spacing either side of the lowest point (sd (x_{k+1} - x_{k-1}) / (4 sqrt 3):
// a sparse sweep cannot locate a minimum finely, whatever its errors). The depth is
// y(x = lowest x of the sweep) - y_min, its error the first point's sem, y_min's and the parabola's reach below
// the lowest measured mean (y_k - y_min, its model part) in quadrature. Beside it
// the realisations' own vertices (each realisation's values through the same three x), whose spread
// carries the correlation of one realisation's points (they share a base pile). A lowest point at either
// end of the sweep has no interior minimum: no vertex, verdict "no minimum inside the sweep".
// The verdict is x_min's against the thesis's location and tolerance (slipmodel/ensemble.hpp).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/slope_fits.hpp"

namespace magpile::studies {

// The parabola's vertex through three points (x ascending, y[1] below the chord): {x_min, y_min}.
struct Vertex {
  double x = 0, y = 0;
};
Vertex parabola_vertex(const double x[3], const double y[3]);

// One [compare] minimum of `obs` along `xkey` (with cmp.group: one per group value).
nlohmann::json minimum_comparison(const Comparison& cmp, const std::string& obs, const std::string& xkey, const std::vector<SlopePoint>& pts,
                                  const std::vector<nlohmann::json>& records);

std::string minimum_markdown(const nlohmann::json& fit);

}  // namespace magpile::studies
