#include "studies/study_paired.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/h5.hpp"
#include "coupling/paired.hpp"
#include "studies/prediction_inputs.hpp"

namespace fs = std::filesystem;

namespace magpile::studies {

namespace {

std::string file_safe(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return o;
}

// Draws a paired figure with plot_paired.py beside the study file; returns the PNG path or "".
std::string plot_paired(const StudySpec& spec, const RunnerOptions& opts, const std::string& h5, const std::string& png) {
  const fs::path ps = fs::path(spec.path).parent_path() / "plot_paired.py";
  if (!opts.plot || !fs::exists(ps)) return "";
  const std::string cmd = std::string(MAGPILE_PYTHON) + " '" + ps.string() + "' '" + h5 + "' '" + png + "'";
  return std::system(cmd.c_str()) == 0 ? png : "";
}

}  // namespace

PairedPart paired_part(const StudySpec& spec, const RunnerOptions& opts, const fs::path& dir,
                       const std::vector<std::string>& files, const std::vector<std::string>& sweep_keys,
                       std::map<std::string, std::vector<double>>& table,
                       const std::map<std::string, std::vector<std::string>>& codes) {
  PairedPart out;
  std::vector<coupling::DemRun> dem;
  for (const auto& f : files) dem.push_back(coupling::read_dem_run(f));
  if (!dem.empty()) out.d = dem.front().physics.d_mean;
  coupling::PairedOptions po;
  po.slope_R_min = spec.paired_R_min;

  // The other swept keys that take more than one value among the completed runs define the groups.
  std::vector<std::string> keys;
  for (const auto& k : sweep_keys) {
    if (k == "magnet.R" || !table.count(k)) continue;
    const auto& v = table[k];
    for (double x : v)
      if (x != v.front()) { keys.push_back(k); break; }
  }
  if (keys.empty()) {
    const auto res = coupling::compare(dem, *opts.base, po);
    const std::string h5 = (dir / "paired.h5").string();
    coupling::write_paired(res, *opts.base, h5);
    out.json["paired"] = coupling::to_json(res);
    out.json["paired_h5"] = h5;
    out.json["paired_table"] = coupling::markdown_table(res);
    // The continuum's forecast from the same runs, calibrated at R = 0 only (coupling/predict.hpp).
    out.json["prediction"] = forecast_of_runs(files);
    const auto png = plot_paired(spec, opts, h5, (dir / (spec.name + "_paired.png")).string());
    if (!png.empty()) out.json["paired_figure"] = png;
    return out;
  }

  std::vector<std::string> labels;
  std::vector<double> values;
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::ostringstream l;
    for (const auto& k : keys) {
      const double v = table[k][i];
      const auto c = codes.find(k);
      l << (l.tellp() > 0 ? "," : "") << k << "=";
      if (c != codes.end()) l << c->second.at(std::size_t(v));
      else l << v;
    }
    labels.push_back(l.str());
    values.push_back(keys.size() == 1 && !codes.count(keys[0]) ? table[keys[0]][i] : NAN);
  }
  for (const auto& k : keys) out.group_key += (out.group_key.empty() ? "" : ",") + k;
  out.groups = coupling::compare_grouped(dem, labels, values, *opts.base, po);
  nlohmann::json per = nlohmann::json::array();
  std::string tables;
  for (const auto& g : out.groups) {
    nlohmann::json e{{"group", g.label}};
    if (!g.note.empty()) {
      e["note"] = g.note;
      per.push_back(e);
      continue;
    }
    const std::string stem = "paired_" + file_safe(g.label);
    const std::string h5 = (dir / (stem + ".h5")).string();
    coupling::write_paired(g.result, *opts.base, h5);
    e["paired"] = coupling::to_json(g.result);
    e["paired_h5"] = h5;
    const auto png = plot_paired(spec, opts, h5, (dir / (spec.name + "_" + stem + ".png")).string());
    if (!png.empty()) e["paired_figure"] = png;
    tables += "### " + g.label + "\n\n" + coupling::markdown_table(g.result) + "\n";
    per.push_back(e);
  }
  out.json["paired_groups"] = coupling::groups_json(out.group_key, out.groups);
  out.json["paired_groups"]["per_group"] = per;
  out.json["paired_table"] = tables + coupling::groups_markdown(out.group_key, out.groups);
  return out;
}

}  // namespace magpile::studies
