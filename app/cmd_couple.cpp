// `magpile couple paired run1.h5 run2.h5 ... [--output paired.h5] [--group-by KEY] [--json]`: the paired
// DEM/continuum comparison of coupling/paired.hpp on DEM runs already made (a sweep in R with a zero-field
// run; with --group-by, one per value of KEY, coupling/paired_groups.hpp);
// the continuum's own keys (continuum.*) come from --config/--set, the shared ones from the runs.
// `magpile couple alongside [--set ...] (--mu MU | --zero-field r0.h5) -o run.h5 [--json]`: a DEM pile run
// with the continuum column following it event by event (coupling/alongside.hpp).
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/command.hpp"
#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/output_file.hpp"
#include "coupling/alongside.hpp"
#include "coupling/paired.hpp"
#include "coupling/paired_groups.hpp"
#include "particles/dem_params.hpp"
#include "particles/driver.hpp"
#include "studies/prediction_inputs.hpp"

namespace magpile::app {
namespace {

using coupling::table_number;

struct Opts {
  ParamOptions p;
  std::vector<std::string> runs;
  std::string output = "paired.h5";
  coupling::PairedOptions c;
  std::string group_by;
  bool json = false, force = false;
};

void require_finite_at_least(const std::string& option, double v, double least) {
  if (!std::isfinite(v) || v < least)
    throw InputError(option + " must be a finite number >= " + table_number(least) + ", got " + table_number(v));
}

// The comparison's settings, before any file is read. The continuum flows at alpha_max plus the
// excess angle: it must be a real tilt above the limit, and well short of a vertical column.
void validate(const coupling::PairedOptions& c) {
  require_finite_at_least("--alpha-tol", c.alpha_tol_deg, 0);
  require_finite_at_least("--lambda-tol", c.lambda_tol_rel, 0);
  require_finite_at_least("--slope-tol", c.slope_tol, 0);
  if (!std::isfinite(c.slope_R_min)) throw InputError("--R-min must be finite, got " + table_number(c.slope_R_min));
  if (!(c.excess_angle_deg > 0 && c.excess_angle_deg <= 45))
    throw InputError("--excess-angle must be in (0, 45] deg, got " + table_number(c.excess_angle_deg));
}

// Each run counts once in the fits: the same file named twice (or through another path) is refused.
void require_distinct_runs(const std::vector<std::string>& files) {
  std::vector<std::pair<std::string, std::pair<dev_t, ino_t>>> seen;
  for (const auto& f : files) {
    struct stat st {};
    if (::stat(f.c_str(), &st) != 0) continue;  // the reader says what is wrong with it
    for (const auto& [name, id] : seen)
      if (id == std::make_pair(st.st_dev, st.st_ino))
        throw InputError("run file '" + f + "' is '" + name + "' again; each DEM run counts once");
    seen.push_back({f, {st.st_dev, st.st_ino}});
  }
}

// The .h5 output and the tables beside it, all checked before the comparison runs.
void check_outputs(const std::vector<std::string>& paths, const std::vector<std::string>& inputs, bool force) {
  for (const auto& path : paths) {
    for (const auto& in : inputs) require_not_input("--output", path, in);
    require_writable_output("--output", path, force);
  }
}

// A group's label as a file-name part.
std::string safe_label(const std::string& label) {
  std::string safe;
  for (char c : label) safe += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return safe;
}

// --group-by KEY: one comparison per value of KEY among the runs (e.g. container.length, Fig 4.16), each
// written to <stem>_<KEY>_<value>.h5, and the table of d alpha/dR per group to the output file.
void run_grouped(const Opts& o, const Params& base, const std::vector<coupling::DemRun>& runs) {
  std::vector<std::string> labels;
  std::vector<double> values;
  for (const auto& f : o.runs) {
    const H5Reader r(f);
    if (!r.has_attr("/parameters", o.group_by))
      throw InputError("--group-by '" + o.group_by + "': the run '" + f + "' has no parameter of that name");
    std::ostringstream l;
    l.precision(10);
    l << o.group_by << "=";
    if (r.attr_is_string("/parameters", o.group_by)) {
      l << r.attr_string("/parameters", o.group_by);
      values.push_back(NAN);
    } else {
      values.push_back(r.attr_double("/parameters", o.group_by));
      l << values.back();
    }
    labels.push_back(l.str());
  }
  const std::string stem = o.output.ends_with(".h5") ? o.output.substr(0, o.output.size() - 3) : o.output;
  std::vector<std::string> outputs{o.output, stem + ".md", stem + ".csv"};
  for (const auto& l : labels) {
    const std::string path = stem + "_" + safe_label(l) + ".h5";
    if (std::find(outputs.begin(), outputs.end(), path) == outputs.end()) {
      const auto table = std::filesystem::path(path).replace_extension("").string();
      outputs.insert(outputs.end(), {path, table + ".md", table + ".csv"});
    }
  }
  check_outputs(outputs, o.runs, o.force);
  const auto groups = coupling::compare_grouped(runs, labels, values, base, o.c);
  nlohmann::json files = nlohmann::json::array();
  std::string tables;
  for (const auto& g : groups) {
    if (!g.note.empty()) continue;
    const std::string path = stem + "_" + safe_label(g.label) + ".h5";
    coupling::write_paired(g.result, base, path);
    files.push_back(path);
    tables += "### " + g.label + "\n\n" + coupling::markdown_table(g.result) + "\n";
  }
  H5Writer w(o.output, "coupling.paired_groups", &base);
  coupling::write_groups(w, "/paired_groups", o.group_by, groups);
  if (!runs.empty()) w.attr("/paired_groups", "grain_diameter_m", runs.front().physics.d_mean);
  w.commit();
  write_file_atomically(stem + ".md", "# Paired DEM / continuum comparison per " + o.group_by + "\n\n" + tables +
                                          coupling::groups_markdown(o.group_by, groups));
  coupling::write_groups_csv(stem + ".csv", o.group_by, groups);
  if (o.json) {
    auto j = coupling::groups_json(o.group_by, groups);
    j["output"] = o.output;
    j["group_files"] = files;
    print_json(j);
    return;
  }
  std::cout << tables << coupling::groups_markdown(o.group_by, groups) << "\nwrote " << o.output << " (+ .md, .csv) and "
            << files.size() << " per-group files\n";
}

void run(const Opts& o) {
  validate(o.c);
  const Params base = resolve(o.p);
  require_distinct_runs(o.runs);
  std::vector<coupling::DemRun> runs;
  for (const auto& f : o.runs) runs.push_back(coupling::read_dem_run(f));
  if (!o.group_by.empty()) return run_grouped(o, base, runs);
  const std::string table = std::filesystem::path(o.output).replace_extension("").string();
  check_outputs({o.output, table + ".md", table + ".csv"}, o.runs, o.force);
  const auto res = coupling::compare(runs, base, o.c);
  coupling::write_paired(res, base, o.output);
  // Beside the comparison with the continuum calibrated on each run, its forecast: calibrated at R = 0 only
  // (coupling/predict.hpp), each file one realisation of its R.
  const auto forecast = studies::forecast_of_runs(o.runs);
  const std::string forecast_md = forecast.contains("error") ? "Not possible: " + forecast["error"].get<std::string>() + "\n"
                                                             : forecast["markdown"].get<std::string>();
  write_file_atomically(table + ".md", "# Paired DEM / continuum comparison\n\n" + coupling::markdown_table(res) +
                                           "\n## The continuum's forecast, calibrated at R = 0\n\n" + forecast_md);
  if (o.json) {
    auto j = coupling::to_json(res);
    j["output"] = o.output;
    j["prediction"] = forecast;
    print_json(j);
    return;
  }
  std::cout << coupling::markdown_table(res) << "\nThe continuum's forecast, calibrated at R = 0 (coupling/predict.hpp):\n\n"
            << forecast_md << "\nwrote " << o.output << " (+ .md, .csv)\n";
}

struct AlongOpts {
  ParamOptions p;
  std::string output = "alongside-run.h5";
  std::optional<double> mu;
  std::optional<std::string> zero_field;
  bool json = false, quiet = false, force = false;
};

void run_alongside(const AlongOpts& o) {
  const Params p = resolve(o.p);
  if (o.mu.has_value() == o.zero_field.has_value())
    throw InputError("couple alongside: give exactly one of --mu (bulk friction) or --zero-field (a magnet.R = 0 run to take it from)");
  if (o.mu && (!std::isfinite(*o.mu) || *o.mu <= 0)) throw InputError("--mu must be a positive bulk friction, got " + table_number(*o.mu));
  dem::require_stable_time_step(dem::DemConfig::from(p));
  double mu = o.mu.value_or(0.0);
  if (o.zero_field) mu = coupling::calibrate({coupling::read_dem_run(*o.zero_field)}, 0.4).mu;
  coupling::Alongside along(p, mu);
  dem::RunOptions ro;
  ro.output = o.output;
  ro.checkpoint = o.output + ".ckpt.h5";
  ro.progress = !o.quiet;
  ro.on_event = [&](const dem::Simulation& sim, const dem::Observer& obs, std::size_t k) { along.on_event(sim, obs, k); };
  const std::string along_path = o.output.size() > 3 && o.output.ends_with(".h5")
                                     ? o.output.substr(0, o.output.size() - 3) + ".alongside.h5"
                                     : o.output + ".alongside.h5";
  const std::vector<std::string> inputs = o.zero_field ? std::vector<std::string>{*o.zero_field} : std::vector<std::string>{};
  check_outputs({o.output, along_path}, inputs, o.force);
  require_writable_output("--output", ro.checkpoint, true);
  const OutputLock output_lock(o.output);
  remove_stale_temporaries(o.output);
  remove_stale_temporaries(ro.checkpoint);
  auto j = dem::run_pile(p, ro);
  H5Writer w(along_path, "coupling.alongside", &p);
  along.write(w);
  w.attr("/alongside", "dem_run", o.output);
  w.commit();
  nlohmann::json out{{"dem", j}, {"alongside", along.summary()}, {"alongside_output", along_path}};
  if (o.json) {
    print_json(out);
    return;
  }
  std::cout << out["alongside"].dump(2) << "\nwrote " << o.output << " and " << along_path << "\n";
}

const RegisterCommand reg("couple", [](CLI::App& root) {
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand("couple", "compare DEM runs with the continuum on the same parameters");
  cmd->require_subcommand(1);
  auto* pr = cmd->add_subcommand("paired", "paired comparison of DEM runs (a sweep in R) with the calibrated continuum");
  pr->add_option("runs", o->runs, "DEM run files (kind dem.run); one must have magnet.R = 0")->required();
  add_param_options(pr, o->p);
  pr->add_option("--output,-o", o->output, "HDF5 output (a .md and .csv table are written beside it)")->capture_default_str();
  pr->add_option("--alpha-tol", o->c.alpha_tol_deg, "tolerance on alpha_r [deg]")->capture_default_str();
  pr->add_option("--lambda-tol", o->c.lambda_tol_rel, "relative tolerance on lambda")->capture_default_str();
  pr->add_option("--slope-tol", o->c.slope_tol, "tolerance on d alpha/dR [deg per unit R] (plus 2 sigma)")->capture_default_str();
  pr->add_option("--R-min", o->c.slope_R_min, "fit d alpha/dR over R >= this")->capture_default_str();
  pr->add_option("--excess-angle", o->c.excess_angle_deg, "continuum flow tilt above alpha_max [deg]")->capture_default_str();
  pr->add_option("--group-by", o->group_by,
                 "compare per value of this parameter (e.g. container.length: d alpha/dR per L, Fig 4.16); each group needs a magnet.R = 0 run");
  pr->add_flag("--json", o->json, "one JSON object on stdout");
  pr->add_flag("--force", o->force, "replace existing output files");
  pr->callback([o] { run(*o); });
  auto a = std::make_shared<AlongOpts>();
  auto* al = cmd->add_subcommand("alongside", "a DEM pile run with the continuum column following it, avalanche by avalanche");
  add_param_options(al, a->p);
  al->add_option("--output,-o", a->output, "DEM run file; the event table goes to <stem>.alongside.h5")->capture_default_str();
  al->add_option("--mu", a->mu, "calibrated bulk friction of the continuum (tan alpha_r(0))");
  al->add_option("--zero-field", a->zero_field, "a zero-field DEM run to take the bulk friction from");
  al->add_flag("--json", a->json, "one JSON object on stdout");
  al->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
  al->add_flag("--force", a->force, "replace existing output files");
  al->callback([a] { run_alongside(*a); });
});

}  // namespace
}  // namespace magpile::app
