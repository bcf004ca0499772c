#include "coupling/paired_groups.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/output_file.hpp"
#include "core/units.hpp"

namespace magpile::coupling {

namespace {

}  // namespace

std::vector<PairedGroup> compare_grouped(const std::vector<DemRun>& runs, const std::vector<std::string>& group_of_run,
                                         const std::vector<double>& value_of_run, const Params& base,
                                         const PairedOptions& opts) {
  if (group_of_run.size() != runs.size() || value_of_run.size() != runs.size())
    throw InputError("compare_grouped: one group label and value per run are needed");
  std::vector<PairedGroup> out;
  std::vector<std::vector<DemRun>> members;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::size_t k = 0;
    while (k < out.size() && out[k].label != group_of_run[i]) ++k;
    if (k == out.size()) {
      out.push_back({});
      out.back().label = group_of_run[i];
      out.back().value = value_of_run[i];
      members.emplace_back();
    }
    members[k].push_back(runs[i]);
  }
  for (std::size_t k = 0; k < out.size(); ++k) {
    auto& g = out[k];
    const auto& m = members[k];
    g.runs = m.size();
    double hs = 0, h0 = 0;
    int n0 = 0;
    for (const auto& r : m) {
      hs += r.surface_height / r.physics.d_mean;
      if (r.physics.R == 0) { h0 += r.surface_height / r.physics.d_mean; ++n0; }
    }
    g.H_mean_d = hs / double(m.size());
    if (n0 == 0) {
      g.note = "no zero-field run (magnet.R = 0) in this group to calibrate mu from";
      continue;
    }
    g.H0_d = h0 / n0;
    try {
      g.result = compare(m, base, opts);
    } catch (const InputError& e) {
      g.note = e.what();  // one group that cannot be compared does not hide the others
      g.result = PairedResult{};
      continue;
    }
    // d a/dR at R -> 0 of tan a = mu (1 + kappa R d / (H cos a)): sec^2 a0 a' = mu kappa d / (H cos a0).
    const double a0 = std::atan(g.result.cal.mu);
    g.small_R_slope = kDegPerRad * g.result.cal.kappa * std::sin(a0) / g.H0_d;
  }
  return out;
}

nlohmann::json groups_json(const std::string& key, const std::vector<PairedGroup>& gs) {
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& g : gs) {
    const auto& r = g.result;
    arr.push_back({{"group", g.label}, {"value", g.value}, {"runs", g.runs}, {"H_mean_d", g.H_mean_d}, {"H0_d", g.H0_d},
                   {"dem_dalpha_dR", r.dem_slope}, {"dem_dalpha_dR_err", r.dem_slope_err},
                   {"cont_dalpha_dR", r.cont_slope}, {"cont_dalpha_dR_err", r.cont_slope_err},
                   {"cont_small_R_dalpha_dR", g.small_R_slope}, {"verdict", g.note.empty() ? r.slope_verdict : g.note},
                   {"mu", r.cal.mu}, {"kappa", r.cal.kappa}});
  }
  return {{"key", key}, {"groups", arr}};
}

void write_groups(H5Writer& w, const std::string& root, const std::string& key, const std::vector<PairedGroup>& gs) {
  auto col = [&](const std::string& name, auto get, const char* units, const std::string& doc) {
    std::vector<double> v;
    for (const auto& g : gs) v.push_back(get(g));
    w.dataset(root + "/" + name, v, units, doc);
  };
  col("value", [](const PairedGroup& g) { return g.value; }, "see key", "value of the group variable (attribute key)");
  col("runs", [](const PairedGroup& g) { return double(g.runs); }, "1", "DEM runs in the group");
  col("H_mean", [](const PairedGroup& g) { return g.H_mean_d; }, "d", "mean DEM pile height at the profile column");
  col("H0", [](const PairedGroup& g) { return g.H0_d; }, "d", "pile height of the zero-field run(s)");
  col("dem_dalpha_dR", [](const PairedGroup& g) { return g.result.dem_slope; }, "deg", "DEM d alpha_r/dR (weighted line fit), per unit R");
  col("dem_dalpha_dR_err", [](const PairedGroup& g) { return g.result.dem_slope_err; }, "deg", "its standard error");
  col("cont_dalpha_dR", [](const PairedGroup& g) { return g.result.cont_slope; }, "deg", "continuum d alpha_max/dR, per unit R");
  col("cont_dalpha_dR_err", [](const PairedGroup& g) { return g.result.cont_slope_err; }, "deg", "its standard error");
  col("cont_small_R_dalpha_dR", [](const PairedGroup& g) { return g.small_R_slope; }, "deg",
      "continuum d alpha_max/dR at R -> 0: kappa (d/H0) sin alpha_r(0), the 1/H law");
  col("mu", [](const PairedGroup& g) { return g.result.cal.mu; }, "1", "bulk friction tan alpha_r(0) of the group");
  col("kappa", [](const PairedGroup& g) { return g.result.cal.kappa; }, "1", "cancellation factor of the group");
  std::vector<std::string> labels, verdicts;
  for (const auto& g : gs) {
    labels.push_back(g.label);
    verdicts.push_back(g.note.empty() ? g.result.slope_verdict : g.note);
  }
  w.dataset_strings(root + "/group", labels, "group label, one per row");
  w.dataset_strings(root + "/verdict", verdicts, "slope verdict (DEM against continuum) or why the group was not compared");
  w.attr(root, "key", key);
  if (!gs.empty()) w.attr(root, "R_min", gs.front().result.opts.slope_R_min);
}

std::string groups_markdown(const std::string& key, const std::vector<PairedGroup>& gs) {
  std::ostringstream md;
  md.precision(3);
  md << std::fixed;
  md << "\n## d alpha/dR per " << key << " (paired, Fig 4.16)\n\n| " << key
     << " | runs | H0 [d] | d alpha_r/dR DEM [deg] | d alpha_max/dR continuum [deg] | kappa d sin(a0)/H0 [deg] | verdict |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const auto& g : gs) {
    const auto& r = g.result;
    md << "| " << table_number(g.value) << " | " << g.runs << " | " << g.H0_d << " | " << r.dem_slope << " +- " << r.dem_slope_err << " | "
       << r.cont_slope << " +- " << r.cont_slope_err << " | " << g.small_R_slope << " | "
       << (g.note.empty() ? r.slope_verdict : g.note) << " |\n";
  }
  md << "\nThesis (Fig 4.16): d alpha_r/dR decreases (roughly exponentially) with the container length; "
        "the continuum's falls as 1/H.\n";
  return md.str();
}

void write_groups_csv(const std::string& path, const std::string& key, const std::vector<PairedGroup>& gs) {
  std::ostringstream csv;
  csv << key << ",runs,H_mean_d,H0_d,dem_dalpha_dR_deg,dem_dalpha_dR_err_deg,cont_dalpha_dR_deg,cont_dalpha_dR_err_deg,"
                "cont_small_R_dalpha_dR_deg,mu,kappa\n";
  for (const auto& g : gs) {
    const auto& r = g.result;
    csv << table_number(g.value) << "," << g.runs << "," << table_number(g.H_mean_d) << "," << table_number(g.H0_d) << "," << table_number(r.dem_slope) << ","
        << table_number(r.dem_slope_err) << "," << table_number(r.cont_slope) << "," << table_number(r.cont_slope_err) << "," << table_number(g.small_R_slope)
        << "," << table_number(r.cal.mu) << "," << table_number(r.cal.kappa) << "\n";
  }
  write_file_atomically(path, csv.str());
}

}  // namespace magpile::coupling
