// `magpile couple paired run1.h5 run2.h5 ... [--output paired.h5] [--group-by KEY] [--json]`: the paired
// DEM/continuum comparison of coupling/paired.hpp on DEM runs already made (a sweep in R with a zero-field
// run; with --group-by, one per value of KEY, coupling/paired_groups.hpp);
// the continuum's own keys (continuum.*) come from --config/--set, the shared ones from the runs.
// `magpile couple alongside [--set ...] (--mu MU | --zero-field r0.h5) -o run.h5 [--json]`: a DEM pile run
// with the continuum column following it event by event (coupling/alongside.hpp).
#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/command.hpp"
#include "core/errors.hpp"
#include "core/h5.hpp"
#include "coupling/alongside.hpp"
#include "coupling/paired.hpp"
#include "coupling/paired_groups.hpp"
#include "particles/driver.hpp"

namespace magpile::app {
namespace {

struct Opts {
  ParamOptions p;
  std::vector<std::string> runs;
  std::string output = "paired.h5";
  coupling::PairedOptions c;
  std::string group_by;
  bool json = false;
};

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
  const auto groups = coupling::compare_grouped(runs, labels, values, base, o.c);
  const std::string stem = o.output.ends_with(".h5") ? o.output.substr(0, o.output.size() - 3) : o.output;
  nlohmann::json files = nlohmann::json::array();
  std::string tables;
  for (const auto& g : groups) {
    if (!g.note.empty()) continue;
    std::string safe;
    for (char c : g.label) safe += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
    const std::string path = stem + "_" + safe + ".h5";
    coupling::write_paired(g.result, base, path);
    files.push_back(path);
    tables += "### " + g.label + "\n\n" + coupling::markdown_table(g.result) + "\n";
  }
  H5Writer w(o.output, "coupling.paired_groups", &base);
  coupling::write_groups(w, "/paired_groups", o.group_by, groups);
  if (!runs.empty()) w.attr("/paired_groups", "grain_diameter_m", runs.front().d);
  w.commit();
  std::ofstream(stem + ".md") << "# Paired DEM / continuum comparison per " << o.group_by << "\n\n" << tables
                              << coupling::groups_markdown(o.group_by, groups);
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
  const Params base = resolve(o.p);
  std::vector<coupling::DemRun> runs;
  for (const auto& f : o.runs) runs.push_back(coupling::read_dem_run(f));
  if (!o.group_by.empty()) return run_grouped(o, base, runs);
  const auto res = coupling::compare(runs, base, o.c);
  coupling::write_paired(res, base, o.output);
  if (o.json) {
    auto j = coupling::to_json(res);
    j["output"] = o.output;
    print_json(j);
    return;
  }
  std::cout << coupling::markdown_table(res) << "\nwrote " << o.output << " (+ .md, .csv)\n";
}

struct AlongOpts {
  ParamOptions p;
  std::string output = "alongside-run.h5";
  std::optional<double> mu;
  std::optional<std::string> zero_field;
  bool json = false, quiet = false;
};

void run_alongside(const AlongOpts& o) {
  const Params p = resolve(o.p);
  if (o.mu.has_value() == o.zero_field.has_value())
    throw InputError("couple alongside: give exactly one of --mu (bulk friction) or --zero-field (a magnet.R = 0 run to take it from)");
  double mu = o.mu.value_or(0.0);
  if (o.zero_field) mu = coupling::calibrate({coupling::read_dem_run(*o.zero_field)}, 0.4).mu;
  coupling::Alongside along(p, mu);
  dem::RunOptions ro;
  ro.output = o.output;
  ro.checkpoint = o.output + ".ckpt.h5";
  ro.progress = !o.quiet;
  ro.on_event = [&](const dem::Simulation& sim, const dem::Observer& obs, std::size_t k) { along.on_event(sim, obs, k); };
  auto j = dem::run_pile(p, ro);
  const std::string along_path = o.output.size() > 3 && o.output.ends_with(".h5")
                                     ? o.output.substr(0, o.output.size() - 3) + ".alongside.h5"
                                     : o.output + ".alongside.h5";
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
  pr->callback([o] { run(*o); });
  auto a = std::make_shared<AlongOpts>();
  auto* al = cmd->add_subcommand("alongside", "a DEM pile run with the continuum column following it, avalanche by avalanche");
  add_param_options(al, a->p);
  al->add_option("--output,-o", a->output, "DEM run file; the event table goes to <stem>.alongside.h5")->capture_default_str();
  al->add_option("--mu", a->mu, "calibrated bulk friction of the continuum (tan alpha_r(0))");
  al->add_option("--zero-field", a->zero_field, "a zero-field DEM run to take the bulk friction from");
  al->add_flag("--json", a->json, "one JSON object on stdout");
  al->add_flag("-q,--quiet", a->quiet, "no progress on stderr");
  al->callback([a] { run_alongside(*a); });
});

}  // namespace
}  // namespace magpile::app
