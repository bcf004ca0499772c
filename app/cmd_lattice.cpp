// `magpile lattice`: dipole lattice sums and continuum integrals of thesis §3.4-3.5 and §4.2.6.
// Heights in grain diameters, forces in units of F_v; attraction is negative (as in Fig 3.16).
//   --geometry hexagon|square|row : force on a probe at --height above a layer of --rings rings
//   --geometry radial             : sum of F.r^ over the first --rings rings of a close-packed
//                                   hexagon in the plane of the field (1: F_6, 2: F_18)
//   --geometry sheet|rod|halfspace: the continuum integrals, with quadrature error estimates
// --heights and --rings-sweep give a sweep (Figs 3.16-3.18); --output writes it to HDF5.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "app/command.hpp"
#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/output_file.hpp"
#include "particles/lattice_sums.hpp"

namespace magpile::app {
namespace {

struct Opts {
  std::string geometry = "hexagon";
  int rings = 50;
  double height = 1.0;
  std::vector<double> heights;
  std::vector<int> rings_sweep;
  double field_angle_deg = 0.0;
  std::optional<std::string> output;
  bool json = false, force = false;
};

const std::vector<std::string> kGeometries = {"hexagon", "square", "row", "radial", "sheet", "rod", "halfspace"};

lattice::Layer layer_of(const std::string& g) {
  if (g == "hexagon") return lattice::Layer::Hexagon;
  if (g == "square") return lattice::Layer::Square;
  return lattice::Layer::Row;
}

// A layer's sites are held in memory (24 bytes each) while they are summed; rings are refused past
// this, 1 GiB (a hexagon of 3861 rings; the sums have converged long before, Fig 3.17).
constexpr double kMaxLayerBytes = 1024.0 * 1024.0 * 1024.0;

double layer_grains(lattice::Layer layer, double rings) {
  switch (layer) {
    case lattice::Layer::Hexagon: return 3.0 * rings * (rings + 1.0) + 1.0;
    case lattice::Layer::Square: return (2.0 * rings + 1.0) * (2.0 * rings + 1.0);
    case lattice::Layer::Row: return 2.0 * rings + 1.0;
  }
  return 0;
}

void require_affordable(lattice::Layer layer, const std::string& geometry, int rings) {
  const double bytes = layer_grains(layer, rings) * double(sizeof(Vec3));
  if (bytes <= kMaxLayerBytes) return;
  const auto fits = [&](int r) { return layer_grains(layer, r) * double(sizeof(Vec3)) <= kMaxLayerBytes; };
  int most = 0, too_many = 1;
  while (fits(too_many)) {
    most = too_many;
    too_many *= 2;
  }
  while (too_many - most > 1) {
    const int mid = most + (too_many - most) / 2;
    (fits(mid) ? most : too_many) = mid;
  }
  throw InputError("--rings " + std::to_string(rings) + ": a " + geometry + " layer of that many rings needs " +
                   std::to_string(static_cast<long long>(bytes / 1048576.0)) + " MiB; at most " + std::to_string(most) +
                   " rings (1 GiB) are allowed");
}

void validate(const Opts& o) {
  if (std::find(kGeometries.begin(), kGeometries.end(), o.geometry) == kGeometries.end()) {
    std::string v;
    for (const auto& g : kGeometries) v += (v.empty() ? "" : ", ") + g;
    throw InputError("unknown --geometry '" + o.geometry + "'; valid: " + v);
  }
  if (o.rings < 0) throw InputError("--rings must be >= 0, got " + std::to_string(o.rings));
  for (int r : o.rings_sweep)
    if (r < 0) throw InputError("--rings-sweep values must be >= 0, got " + std::to_string(r));
  if (!std::isfinite(o.field_angle_deg)) throw InputError("--field-angle must be finite, got " + std::to_string(o.field_angle_deg));
  // Checked for every geometry, even those whose result does not depend on it: a NaN is a mistake.
  for (double h : o.heights.empty() ? std::vector<double>{o.height} : o.heights)
    if (!(h > 0) || !std::isfinite(h)) throw InputError("--height must be a positive number of diameters, got " + std::to_string(h));
  if (o.geometry == "radial") {
    require_affordable(lattice::Layer::Hexagon, "hexagon", o.rings);
  } else if (o.geometry == "hexagon" || o.geometry == "square" || o.geometry == "row") {
    require_affordable(layer_of(o.geometry), o.geometry, o.rings);
    for (int r : o.rings_sweep) require_affordable(layer_of(o.geometry), o.geometry, r);
  }
  if (o.output) require_writable_output("--output", *o.output, o.force);
}

void run(const Opts& o) {
  validate(o);
  const double ang = o.field_angle_deg * std::numbers::pi / 180.0;
  // Field tilted from the vertical (y) towards x.
  const Vec3 b{std::sin(ang), std::cos(ang), 0.0};
  nlohmann::json j{{"geometry", o.geometry}, {"units", {{"height", "d"}, {"force", "F_v"}}}};

  if (o.geometry == "sheet" || o.geometry == "rod" || o.geometry == "halfspace") {
    const auto I = o.geometry == "sheet" ? lattice::sheet_vertical_force()
                   : o.geometry == "rod" ? lattice::rod_vertical_force()
                                         : lattice::halfspace_transverse_force();
    j["value"] = I.value;
    j["error_estimate"] = I.error;
    j["exact"] = I.exact;
    j["units"] = I.units;
    j["formula"] = I.formula;
    if (o.output) {
      const Params defaults(full_schema());
      H5Writer w(*o.output, "lattice.integral", &defaults);
      w.group("/integral");
      w.attr("/integral", "geometry", o.geometry);
      w.attr("/integral", "value", I.value);
      w.attr("/integral", "error_estimate", I.error);
      w.attr("/integral", "exact", I.exact);
      w.attr("/integral", "units", I.units);
      w.commit();
    }
    if (o.json) print_json(j);
    else std::cout << o.geometry << ": " << I.value << " +- " << I.error << " [" << I.units << "], exact " << I.exact << "\n  " << I.formula << "\n";
    return;
  }

  if (o.geometry == "radial") {
    const int rings = o.rings == 50 ? 2 : o.rings;  // default for radial: F_18
    if (rings < 1) throw InputError("--rings must be >= 1 for the radial sum");
    const auto s = lattice::hexagon_radial_sum(rings, ang);
    j["rings"] = rings;
    j["neighbours"] = s.neighbours;
    j["hexagon_angle_deg"] = o.field_angle_deg;
    j["radial_sum"] = s.value;
    if (o.json) print_json(j);
    else std::cout << "F_" << s.neighbours << " = " << s.value << " F_v (sum of F.r^ over " << s.neighbours
                   << " neighbours, hexagon rotated " << o.field_angle_deg << " deg)\n";
    return;
  }

  const auto layer = layer_of(o.geometry);
  std::vector<double> hs = o.heights.empty() ? std::vector<double>{o.height} : o.heights;
  std::vector<int> rs = o.rings_sweep.empty() ? std::vector<int>{o.rings} : o.rings_sweep;
  std::vector<double> fx, fy, fz;
  nlohmann::json rows = nlohmann::json::array();
  for (int r : rs)
    for (double h : hs) {
      const Vec3 f = lattice::probe_force(layer, r, h, b);
      fx.push_back(f.x); fy.push_back(f.y); fz.push_back(f.z);
      rows.push_back({{"rings", r}, {"height", h}, {"force_vertical", f.y}, {"force", {f.x, f.y, f.z}},
                      {"grains", lattice::layer_sites(layer, r).size()}});
    }
  j["field_angle_deg"] = o.field_angle_deg;
  if (rows.size() == 1) {
    j.update(rows[0]);
  } else {
    j["sweep"] = rows;
  }
  if (o.output) {
    const Params defaults(full_schema());
    H5Writer w(*o.output, "lattice.layer", &defaults);
    std::vector<double> hh, rr;
    for (int r : rs) for (double h : hs) { hh.push_back(h); rr.push_back(r); }
    w.dataset("/lattice/height", hh, "d", "probe height above the central grain");
    w.dataset("/lattice/rings", rr, "1", "rings of the layer");
    w.dataset("/lattice/force_vertical", fy, "F_v", "vertical force on the probe (negative: attraction)");
    w.dataset("/lattice/force_x", fx, "F_v", "force along x");
    w.dataset("/lattice/force_z", fz, "F_v", "force along z");
    w.attr("/lattice", "geometry", o.geometry);
    w.attr("/lattice", "field_angle_deg", o.field_angle_deg);
    w.commit();
  }
  if (o.json) {
    print_json(j);
    return;
  }
  std::cout << "# " << o.geometry << " layer, field " << o.field_angle_deg << " deg from vertical; forces in F_v\n"
            << "# rings  height[d]  F_vertical[F_v]\n";
  for (const auto& r : rows) std::cout << r["rings"] << "  " << r["height"] << "  " << r["force_vertical"] << "\n";
}

const RegisterCommand reg("lattice", [](CLI::App& root) {
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand("lattice", "dipole lattice sums and continuum integrals (thesis Ch. 3, §4.2.6)");
  cmd->add_option("--geometry", o->geometry, "hexagon, square, row, radial, sheet, rod, halfspace")->capture_default_str();
  cmd->add_option("--rings", o->rings, "rings of the layer around the central grain (>= 0)")->capture_default_str();
  cmd->add_option("--height", o->height, "probe height above the layer [d]")->capture_default_str();
  cmd->add_option("--heights", o->heights, "several heights (sweep)")->delimiter(',');
  cmd->add_option("--rings-sweep", o->rings_sweep, "several ring counts (sweep)")->delimiter(',');
  cmd->add_option("--field-angle", o->field_angle_deg, "field angle from the vertical [deg]; for radial, the hexagon's rotation")->capture_default_str();
  cmd->add_option("--output,-o", o->output, "write the result to this HDF5 file");
  cmd->add_flag("--force", o->force, "replace an existing output file");
  cmd->add_flag("--json", o->json, "one JSON object on stdout");
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace magpile::app
