#include "studies/study_ensemble.hpp"

#include <cstdlib>
#include <fstream>

#include "studies/campaign_beside.hpp"
#include "studies/ensemble_table.hpp"

namespace magpile::studies {
namespace fs = std::filesystem;

void draw_figure(const StudySpec& spec, const std::string& script, const std::string& input, const std::string& png,
                 const std::string& key, nlohmann::json& out) {
  const fs::path s = fs::path(spec.path).parent_path() / script;
  if (!fs::exists(s)) return;
  const std::string cmd = std::string(MAGPILE_PYTHON) + " '" + s.string() + "' '" + input + "' '" + png + "'";
  if (std::system(cmd.c_str()) == 0) out[key] = png;
  else out[key + "_error"] = "plotting failed: " + cmd;
}

void ensemble_part(const StudySpec& spec, const RunnerOptions& opts, const fs::path& dir, nlohmann::json& out,
                   nlohmann::json& verdicts) {
  // The ensemble over realisations, from this study's ledger records of the current parameter sets.
  const auto et = ensemble_table(spec, current_records(spec, opts));
  nlohmann::json et_figure = et;  // what the ensemble figure draws (the campaign's points beside, if any)
  out["ensemble"] = et;
  out["ensemble_table"] = ensemble_markdown(et);
  for (const auto& f : et["fits"]) verdicts.push_back(f);
  for (const auto& c : et["contrasts"]) verdicts.push_back(c);
  out["comparisons"] = verdicts;
  if (!spec.campaign.empty()) {
    StudySpec campaign;
    const auto campaign_et = campaign_ensemble(spec, opts, campaign);
    const auto beside = campaign_beside(spec, et, campaign, campaign_et);
    out["campaign_beside"] = beside;
    out["campaign_table"] = campaign_beside_markdown(beside);
    et_figure["campaign"] = {{"study", campaign.name}, {"points", campaign_et["points"]}};
  }
  std::ofstream(dir / "ensemble.json") << et.dump(1) << "\n";
  std::ofstream(dir / "ensemble.md") << "# " << spec.name << ": " << spec.title << "\n\n" << out["ensemble_table"].get<std::string>()
                                     << (out.contains("campaign_table") ? "\n" + out["campaign_table"].get<std::string>() : std::string());
  out["ensemble_json"] = (dir / "ensemble.json").string();
  if (opts.plot) {
    const fs::path js = dir / "ensemble_figure.json";
    std::ofstream(js) << et_figure.dump() << "\n";
    draw_figure(spec, ensemble_plot_script(spec), js.string(),
                (dir / (spec.name + "_ensemble.png")).string(), "ensemble_figure", out);
  }
}

}  // namespace magpile::studies
