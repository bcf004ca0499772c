#include "app/decay_report.hpp"

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "coupling/dem_run.hpp"

namespace magpile::app {

PileHeight pile_height_of(const std::string& path) {
  PileHeight h;
  const H5Reader r(path);
  const bool dem_run = r.has_attr("/", "kind") && r.attr_is_string("/", "kind") && r.attr_string("/", "kind") == "dem.run";
  if (!dem_run || !r.exists("/final/x")) {
    h.why = "not a DEM run file with a final configuration, so no pile height H";
    return h;
  }
  try {
    const auto run = coupling::read_dem_run(path);
    h.known = true;
    h.H_d = run.surface_height / run.physics.d_mean;
  } catch (const InputError& e) {
    h.why = e.what();
  }
  return h;
}

nlohmann::json decay_length_json(const slip::DecayLength& d, const PileHeight& h) {
  nlohmann::json j{{"definition", slip::kDecayDefinition}, {"found", d.found}};
  if (!d.found) j["reason"] = h.known ? d.reason : h.why;
  j["lambda"] = {{"value", d.found ? nlohmann::json(d.lambda) : nlohmann::json(nullptr)},
                 {"error", d.found ? nlohmann::json(d.lambda_err) : nlohmann::json(nullptr)},
                 {"unit", "d"}};
  j["pile_height_d"] = h.known ? nlohmann::json(h.H_d) : nlohmann::json(nullptr);
  j["window_d"] = h.known ? nlohmann::json{0.0, d.window_d} : nlohmann::json(nullptr);
  j["points"] = d.points;
  j["reduced_chi2"] = d.reduced_chi2;  // NaN (null) when no fit ran
  return j;
}

nlohmann::json identification_json(const slip::ProfileFit& f) {
  return {{"converged", f.lsq.converged}, {"identified", f.identified}, {"reason", f.reason}};
}

}  // namespace magpile::app
