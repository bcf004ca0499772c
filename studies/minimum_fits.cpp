#include "studies/minimum_fits.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "studies/table_text.hpp"

namespace magpile::studies {

namespace {

struct Series {
  std::vector<double> x, y, e;  // ascending x
};

// The index of the lowest y with a neighbour either side, or -1 when the lowest lies at an end.
int interior_lowest(const std::vector<double>& y) {
  if (y.size() < 3) return -1;
  const auto lo = std::min_element(y.begin(), y.end()) - y.begin();
  return lo == 0 || lo + 1 == static_cast<long>(y.size()) ? -1 : static_cast<int>(lo);
}

nlohmann::json minimum_of(const Comparison& cmp, const Series& s, const std::map<int, Series>& per_realisation) {
  nlohmann::json f{{"points", s.x.size()}, {"thesis", json_number(cmp.expected)}, {"tolerance", cmp.tolerance}};
  const int k = interior_lowest(s.y);
  if (k < 0) {
    // Where the lowest point is, once there are enough points to say it is an end.
    f["x_min"] = s.x.size() < 3 ? nlohmann::json(nullptr) : nlohmann::json(s.x[std::min_element(s.y.begin(), s.y.end()) - s.y.begin()]);
    f["x_min_error"] = nullptr;
    f["depth"] = nullptr;
    f["depth_error"] = nullptr;
    f["verdict"] = s.x.size() < 3 ? "no data" : "no minimum inside the sweep (its lowest point is an end)";
    return f;
  }
  const double x3[3] = {s.x[k - 1], s.x[k], s.x[k + 1]};
  double y3[3] = {s.y[k - 1], s.y[k], s.y[k + 1]};
  const Vertex v = parabola_vertex(x3, y3);
  // The vertex's sensitivity to each of the three means, by central differences of a tenth of its sem.
  double vx = 0, vy = 0;
  for (int i = 0; i < 3; ++i) {
    const double h = 0.1 * s.e[k - 1 + i];
    if (!(h > 0)) continue;
    double up[3] = {y3[0], y3[1], y3[2]}, dn[3] = {y3[0], y3[1], y3[2]};
    up[i] += h;
    dn[i] -= h;
    const Vertex a = parabola_vertex(x3, up), b = parabola_vertex(x3, dn);
    vx += std::pow((a.x - b.x) / (2 * h) * s.e[k - 1 + i], 2);
    vy += std::pow((a.y - b.y) / (2 * h) * s.e[k - 1 + i], 2);
  }
  // The parabola is a model of the curve between points: its vertex is trusted to within the half-spacing
  // either side of the lowest point (uniform there, sd = spacing / (4 sqrt 3)), in quadrature with the means'.
  const double grid = (x3[2] - x3[0]) / (4 * std::sqrt(3.0));
  f["x_min"] = v.x;
  f["x_min_error"] = std::sqrt(vx + grid * grid);
  f["x_min_error_means"] = std::sqrt(vx);
  f["x_min_error_grid"] = grid;
  f["value_min"] = v.y;
  f["value_min_error"] = std::sqrt(vy);
  f["x_first"] = s.x.front();
  f["depth"] = s.y.front() - v.y;
  // The depth's model part: how far the parabola's minimum lies below the lowest measured mean (small where
  // the points are dense round the minimum, large where the parabola reaches into an unsampled gap).
  const double below = y3[1] - v.y;
  f["depth_error"] = std::sqrt(vy + s.e.front() * s.e.front() + below * below);
  std::vector<double> xs;
  for (const auto& [r, rs] : per_realisation) {
    // The realisation's values at the three x of the ensemble's minimum.
    double ry[3];
    int found = 0;
    for (int i = 0; i < 3; ++i)
      for (std::size_t j = 0; j < rs.x.size(); ++j)
        if (rs.x[j] == x3[i]) { ry[i] = rs.y[j]; ++found; break; }
    if (found == 3 && ry[1] < ry[0] + (ry[2] - ry[0]) * (x3[1] - x3[0]) / (x3[2] - x3[0])) xs.push_back(parabola_vertex(x3, ry).x);
  }
  const auto st = slip::ensemble(xs);
  f["realisation_minima"] = {{"n", st.n}, {"mean", json_number(st.mean)}, {"sd", json_number(st.sd)}, {"sem", json_number(st.sem)}};
  f["verdict"] = std::isfinite(cmp.expected) ? slip::verdict(v.x, std::sqrt(vx + grid * grid), cmp.expected, cmp.tolerance)
                                             : std::string("no thesis value (a measurement beside the thesis's)");
  return f;
}

}  // namespace

Vertex parabola_vertex(const double x[3], const double y[3]) {
  // Newton's divided differences: y = y0 + d01 (x - x0) + c (x - x0)(x - x1), c = (d12 - d01) / (x2 - x0).
  const double d01 = (y[1] - y[0]) / (x[1] - x[0]), d12 = (y[2] - y[1]) / (x[2] - x[1]);
  const double c = (d12 - d01) / (x[2] - x[0]);
  const double b = d01 - c * (x[0] + x[1]);  // y = a + b x + c x^2
  const double xv = -b / (2 * c);
  return {xv, y[0] + d01 * (xv - x[0]) + c * (xv - x[0]) * (xv - x[1])};
}

nlohmann::json minimum_comparison(const Comparison& cmp, const std::string& obs, const std::string& xkey, const std::vector<SlopePoint>& pts,
                                  const std::vector<nlohmann::json>& records) {
  // No group: one minimum over all the points (the null group value).
  const std::vector<nlohmann::json> values = cmp.group.empty() ? std::vector<nlohmann::json>{nullptr} : group_values(pts, cmp.group);
  auto in_group = [&](const nlohmann::json& sw, const nlohmann::json& g) { return g.is_null() || (sw.contains(cmp.group) && sw[cmp.group] == g); };
  nlohmann::json out{{"observable", obs}, {"kind", "minimum"}, {"x", xkey}, {"group", cmp.group}, {"groups", nlohmann::json::array()}};
  for (const auto& g : values) {
    Series s;
    for (const auto& p : pts)  // pts are in ascending x
      if (in_group(p.swept, g) && std::isfinite(p.x) && p.x >= cmp.x_min && p.x <= cmp.x_max && std::isfinite(p.stat.mean) && p.stat.sem > 0) {
        s.x.push_back(p.x);
        s.y.push_back(p.stat.mean);
        s.e.push_back(p.stat.sem);
      }
    std::map<int, Series> per;
    for (const auto& r : records) {
      if (is_base_point(r.value("point", std::string()))) continue;
      const auto& sw = r.value("swept", nlohmann::json::object());
      const double x = number_in(sw, xkey), y = number_in(r.value("observables", nlohmann::json::object()), obs);
      if (!in_group(sw, g) || !std::isfinite(x) || !std::isfinite(y)) continue;
      per[r.value("realisation", -1)].x.push_back(x);
      per[r.value("realisation", -1)].y.push_back(y);
    }
    auto f = minimum_of(cmp, s, per);
    f["group_value"] = g;
    out["groups"].push_back(f);
  }
  return out;
}

std::string minimum_markdown(const nlohmann::json& f) {
  std::ostringstream md;
  const std::string group = f["group"].get<std::string>();
  md << "| minimum of " << f["observable"].get<std::string>() << " along " << f["x"].get<std::string>() << (group.empty() ? "" : " at " + group)
     << " | points | where: magpile | realisations' own | thesis | tolerance | verdict | depth below the first point |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& g : f["groups"]) {
    const auto rm = g.value("realisation_minima", nlohmann::json::object());
    md << "| " << (g["group_value"].is_null() ? std::string("-") : g["group_value"].is_number() ? shortest(g["group_value"].get<double>())
                                                                                               : g["group_value"].dump())
       << " | " << g["points"] << " | " << fmt(g["x_min"], 2) << " ± " << fmt(g["x_min_error"], 2) << " | "
       << (rm.empty() ? std::string("-") : fmt(rm["mean"], 2) + " ± " + fmt(rm["sem"], 2) + " (n = " + std::to_string(rm["n"].get<std::size_t>()) + ")")
       << " | " << fmt(g["thesis"], 2) << " | " << (g["thesis"].is_number() ? fmt(g["tolerance"], 2) : std::string("-")) << " | "
       << g["verdict"].get<std::string>() << " | " << fmt(g["depth"], 2) << " ± " << fmt(g["depth_error"], 2) << " |\n";
  }
  return md.str();
}

}  // namespace magpile::studies
