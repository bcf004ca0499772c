// `magpile results ...`: what is built from the results ledger (results/<study>/<run>.json, studies/ledger.hpp):
//   table <study>                    the study's ensemble table (per point: mean over realisations, sd, sem,
//                                    within-run error; slopes with chi^2/dof and verdicts)
//   protocol <continued> <grown>     the continued-pile protocol against the thesis's (docs/results.md)
//   check <study> --candidate DIR    regression check of a new campaign's ledger against the references
//                                    (exit 0 pass, 1 fail)
//   docs                             docs/results.md from docs/results.md.in (--check: exit 1 if it differs)
//   ingest <study.toml> --out DIR    give complete run files their records without running anything
//   plot <study> -o fig.png          the ensemble figure of a study
//   predict <study>                  the continuum calibrated at R = 0 predicting alpha_r, lambda and the failure
//                                    depth at every R of the study's sweep, with verdicts and the ablation
//   avalanches <study>               the fed continuum column's stick-slip cycles against the DEM's avalanches
//                                    (rate, drop, duration, share of the feed), with verdicts
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app/command.hpp"
#include "core/errors.hpp"
#include "core/format.hpp"
#include "studies/ensemble_table.hpp"
#include "studies/fed_avalanche_inputs.hpp"
#include "studies/prediction_inputs.hpp"
#include "studies/results_report.hpp"
#include "studies/study_runner.hpp"

namespace fs = std::filesystem;

namespace magpile::app {
namespace {

struct Opts {
  std::string study, other, candidate, tmpl = "docs/results.md.in", output, out_dir = "out/studies";
  std::string studies_dir = "studies", ledger = "results", figure, script;
  double family_alpha = 0.05, margin = 1.0;
  std::vector<std::string> observables;
  bool json = false, check = false, fast = false;
  coupling::PredictOptions predict;
  coupling::FedOptions fed;
};

studies::RunnerOptions runner_options(const Opts& o) {
  studies::RunnerOptions r;
  r.ledger_dir = o.ledger;
  r.out_dir = o.out_dir;
  r.fast = o.fast;
  r.resolve = [](const std::string& preset, const std::vector<std::pair<std::string, std::string>>& kv) {
    std::vector<std::string> texts;
    for (const auto& [k, v] : kv) texts.push_back(k + "=" + v);
    return Params::resolve(full_schema(), preset, std::nullopt, texts).to_json();
  };
  // The continuum keys' defaults (the fed column of the results document's avalanche comparison).
  static const Params defaults = Params::resolve(full_schema(), std::nullopt, std::nullopt, {});
  r.base = &defaults;
  return r;
}

studies::StudySpec named_study(const Opts& o, const std::string& name) {
  const fs::path p = name.ends_with(".toml") ? fs::path(name) : fs::path(o.studies_dir) / (name + ".toml");
  if (!fs::exists(p)) throw InputError("no study file '" + p.string() + "' (give a study name from --studies " + o.studies_dir + " or a .toml path)");
  return studies::load_study(p.string());
}

void need_ledger(const std::string& dir) {
  if (!fs::is_directory(dir)) throw InputError("results ledger folder '" + dir + "' does not exist");
}

void table(const Opts& o) {
  need_ledger(o.ledger);
  const auto spec = named_study(o, o.study);
  std::size_t stale = 0;
  auto t = studies::ensemble_table(spec, studies::current_records(spec, runner_options(o), &stale));
  t["stale_records"] = stale;
  if (o.json) return print_json(t);
  std::cout << "# " << spec.name << ": " << spec.title << "\n\n" << studies::ensemble_markdown(t);
  if (stale) std::cout << "\n(" << stale << " records of other parameter sets left out)\n";
}

void protocol(const Opts& o) {
  need_ledger(o.ledger);
  const auto c = named_study(o, o.study), g = named_study(o, o.other);
  const auto r = runner_options(o);
  const auto cmp = studies::protocol_comparison(c, studies::current_records(c, r), g, studies::current_records(g, r), o.margin);
  if (o.json) return print_json(cmp);
  std::cout << studies::protocol_markdown(cmp);
}

int check(const Opts& o) {
  need_ledger(o.ledger);
  need_ledger(o.candidate);
  const auto spec = named_study(o, o.study);
  auto r = runner_options(o);
  const auto ref = studies::current_records(spec, r);
  // The candidate may have been run in fast mode or with other seeds: its records are taken as they are.
  const auto cand = studies::Ledger(o.candidate).records(spec.name);
  if (cand.empty()) throw InputError("results check: the candidate ledger '" + o.candidate + "' has no records of study " + spec.name);
  const auto chk = studies::regression_check(spec, cand, ref, o.family_alpha, o.observables);
  if (o.json) print_json(chk);
  else std::cout << studies::regression_markdown(chk);
  return chk["pass"].get<bool>() ? 0 : 1;
}

int docs(const Opts& o) {
  need_ledger(o.ledger);
  std::ifstream in(o.tmpl);
  if (!in) throw InputError("cannot read the results template '" + o.tmpl + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  // Figures are looked for beside the template (docs/figures/... for docs/results.md.in).
  const std::string text =
      studies::results_document(ss.str(), o.ledger, o.studies_dir, runner_options(o), fs::path(o.tmpl).parent_path().string());
  const std::string target = o.output.empty() ? (fs::path(o.tmpl).replace_extension("").string()) : o.output;
  if (o.check) {
    std::ifstream cur(target);
    std::stringstream cs;
    cs << cur.rdbuf();
    const bool same = cur && cs.str() == text;
    if (o.json) print_json({{"file", target}, {"up_to_date", same}});
    else std::cout << target << (same ? " is what the ledger generates\n" : " differs from what the ledger generates: run `magpile results docs`\n");
    return same ? 0 : 1;
  }
  const std::string tmp = target + ".tmp";
  std::ofstream(tmp) << text;
  fs::rename(tmp, target);
  if (o.json) print_json({{"file", target}, {"bytes", text.size()}});
  else std::cout << "wrote " << target << "\n";
  return 0;
}

void ingest(const Opts& o) {
  const auto spec = studies::load_study(o.study);
  auto r = runner_options(o);
  r.record_only = true;
  r.ledger_dir = o.ledger;
  const auto out = studies::run_study(spec, r);
  if (o.json) return print_json(out);
  std::cout << "recorded " << out["recorded"].size() << " run(s) of " << spec.name << " in " << out["ledger"].get<std::string>() << "\n";
}

void plot(const Opts& o) {
  need_ledger(o.ledger);
  const auto spec = named_study(o, o.study);
  // --script: another of the figure scripts beside the study file (e.g. the 3D profiles of a dip study).
  if (!o.script.empty()) {
    if (!studies::is_plot_script_beside(spec.path, o.script))
      throw InputError("--script = '" + o.script + "': must name a plot_*.py file beside the study file (" +
                       fs::path(spec.path).parent_path().string() + ")");
  }
  const auto records = studies::current_records(spec, runner_options(o));
  // An empty figure is no figure: say so before drawing anything.
  if (records.empty()) throw InputError("results plot: study " + spec.name + " has no records of its current parameter sets in " + o.ledger);
  const auto t = studies::ensemble_table(spec, records);
  const std::string png = o.output.empty() ? spec.name + "_ensemble.png" : o.output;
  const std::string js = png + ".json.tmp";
  std::ofstream(js) << t.dump();
  const fs::path script = fs::path(spec.path).parent_path() / (o.script.empty() ? studies::ensemble_plot_script(spec) : o.script);
  const std::string cmd = std::string(MAGPILE_PYTHON) + " '" + script.string() + "' '" + js + "' '" + png + "'";
  const int rc = std::system(cmd.c_str());
  fs::remove(js);
  if (rc != 0) throw RunError("plotting failed: " + cmd);
  if (o.json) print_json({{"figure", png}});
  else std::cout << "wrote " << png << "\n";
}

// A report drawn by a figure script beside the study file (it reads the report's JSON, writes the PNG).
void draw_report(const studies::StudySpec& spec, const std::string& script_name, const nlohmann::json& rep, const std::string& png) {
  const std::string js = png + ".json.tmp";
  std::ofstream(js) << rep.dump();
  const fs::path script = fs::path(spec.path).parent_path() / script_name;
  const std::string cmd = std::string(MAGPILE_PYTHON) + " '" + script.string() + "' '" + js + "' '" + png + "'";
  const int rc = std::system(cmd.c_str());
  fs::remove(js);
  if (rc != 0) throw RunError("plotting failed: " + cmd);
}

void predict(const Opts& o) {
  need_ledger(o.ledger);
  const auto spec = named_study(o, o.study);
  const auto recs = studies::current_records(spec, runner_options(o));
  if (recs.empty()) throw InputError("results predict: the ledger '" + o.ledger + "' has no records of study " + spec.name);
  std::vector<nlohmann::json> zero;
  if (!o.other.empty()) {
    const auto zspec = named_study(o, o.other);
    zero = studies::current_records(zspec, runner_options(o));
    if (zero.empty()) throw InputError("results predict: --zero-field " + o.other + " has no records in the ledger '" + o.ledger + "'");
  }
  const auto rep = studies::prediction_report(spec, recs, o.predict, zero.empty() ? "" : o.other, zero);
  if (rep.contains("groups") && std::none_of(rep["groups"].begin(), rep["groups"].end(),
                                             [](const nlohmann::json& g) { return g.contains("points"); })) {
    std::string why;
    for (const auto& g : rep["groups"]) why += "; " + g["group"].get<std::string>() + ": " + g["error"].get<std::string>();
    throw InputError("results predict: no R sweep of study " + spec.name + " can be predicted" + why);
  }
  if (!o.output.empty()) {
    if (fs::exists(o.output)) throw InputError("results predict: -o " + o.output + " exists (remove it first)");
    std::ofstream(o.output + ".tmp") << rep.dump(1) << "\n";
    fs::rename(o.output + ".tmp", o.output);
  }
  if (!o.figure.empty()) {
    if (fs::exists(o.figure)) throw InputError("results predict: --figure " + o.figure + " exists (remove it first)");
    draw_report(spec, "plot_predict.py", rep, o.figure);
  }
  if (o.json) return print_json(rep);
  std::cout << "# " << spec.name << ": the continuum calibrated at R = 0, predicting every R\n\n"
            << studies::prediction_report_markdown(rep);
  if (!o.figure.empty()) std::cout << "\nwrote " << o.figure << "\n";
}

void avalanches(const Opts& o) {
  if (!(o.fed.t_skip < o.fed.t_end))
    throw InputError("results avalanches: --t-skip " + format_number(o.fed.t_skip, 6) + " s must be below --t-end " +
                     format_number(o.fed.t_end, 6) + " s");
  need_ledger(o.ledger);
  const auto spec = named_study(o, o.study);
  const auto ro = runner_options(o);
  const auto recs = studies::current_records(spec, ro);
  if (recs.empty()) throw InputError("results avalanches: the ledger '" + o.ledger + "' has no records of study " + spec.name);
  if (!o.figure.empty() && fs::exists(o.figure)) throw InputError("results avalanches: --figure " + o.figure + " exists (remove it first)");
  const auto rep = studies::fed_avalanche_study(spec, recs, *ro.base, o.fed);
  if (!o.figure.empty()) draw_report(spec, "plot_avalanches.py", rep, o.figure);
  if (o.json) return print_json(rep);
  std::cout << "# " << spec.name << ": the fed continuum column against the DEM's avalanches\n"
            << coupling::fed_avalanche_markdown(rep);
}

const RegisterCommand reg("results", [](CLI::App& root) {
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand("results", "tables, figures, checks and docs from the results ledger (results/)");
  cmd->require_subcommand(1);
  auto common = [o](CLI::App* c) {
    c->add_option("--ledger", o->ledger, "results ledger folder")->capture_default_str();
    c->add_option("--studies", o->studies_dir, "folder of the study files")->capture_default_str();
    c->add_flag("--json", o->json, "one JSON object on stdout");
    c->add_flag("--fast", o->fast, "the study's fast mode (its runs and parameter sets)");
  };
  auto* t = cmd->add_subcommand("table", "a study's ensemble table");
  t->add_option("study", o->study, "study name (studies/<name>.toml) or file")->required();
  common(t);
  t->callback([o] { table(*o); });
  auto* p = cmd->add_subcommand("protocol", "the continued-pile protocol against the thesis's, R by R");
  p->add_option("continued", o->study, "the study with [base] (e.g. fig4_5)")->required();
  p->add_option("grown", o->other, "the study of piles grown from empty (e.g. protocol_check)")->required();
  p->add_option("--margin", o->margin, "equivalence margin of the verdict [deg]")->capture_default_str()->check(CLI::PositiveNumber);
  common(p);
  p->callback([o] { protocol(*o); });
  auto* c = cmd->add_subcommand("check", "regression check of a candidate ledger against the references (exit 1 on failure)");
  c->add_option("study", o->study, "study name or file")->required();
  c->add_option("--candidate", o->candidate, "ledger folder of the new runs (e.g. out/studies/<study>-fast/ledger)")->required();
  c->add_option("--alpha", o->family_alpha, "probability that an unchanged model fails the check (Bonferroni over the comparisons)")
      ->capture_default_str()->check(CLI::Range(1e-9, 0.5));
  c->add_option("--observable", o->observables, "observables to compare (default alpha_r_deg, lambda_d, roughness_d)");
  common(c);
  c->callback([o] { if (const int rc = check(*o)) throw ExitCode(rc); });
  auto* d = cmd->add_subcommand("docs", "write docs/results.md from its template and the ledger");
  d->add_option("--template", o->tmpl, "template")->capture_default_str();
  d->add_option("-o,--output", o->output, "output (default: the template's name without .in)");
  d->add_flag("--check", o->check, "write nothing; exit 1 if the file differs from what the ledger generates");
  common(d);
  d->callback([o] { if (const int rc = docs(*o)) throw ExitCode(rc); });
  auto* i = cmd->add_subcommand("ingest", "record complete run files of a study in the ledger, running nothing");
  i->add_option("study", o->study, "study file")->required()->check(CLI::ExistingFile);
  i->add_option("--out,--output,-o", o->out_dir, "the output folder the runs are in")->capture_default_str();
  common(i);
  i->callback([o] { ingest(*o); });
  auto* pl = cmd->add_subcommand("plot", "the ensemble figure of a study (a study with [contrast] tables: one panel per contrast)");
  pl->add_option("study", o->study, "study name or file")->required();
  pl->add_option("-o,--output", o->output, "PNG file");
  pl->add_option("--script", o->script, "another figure script beside the study file (plot_*.py), e.g. plot_profiles3d.py");
  common(pl);
  pl->callback([o] { plot(*o); });
  auto* pr = cmd->add_subcommand("predict", "the continuum calibrated at R = 0 predicting alpha_r, lambda and failure depth at every R");
  pr->add_option("study", o->study, "study name or file (a 2D sweep of magnet.R with an R = 0 point)")->required();
  pr->add_option("--zero-field", o->other, "a study whose R = 0 piles are other zero-field conditions (feed_r0: feed rates; fig4_15_16: container lengths): A is fitted with mu_s");
  pr->add_option("--A", o->predict.A, "nonlocal amplitude A: fixed (not identified by one zero-field condition; Henann & Kamrin: 0.48)")
      ->capture_default_str()->check(CLI::Range(0.01, 10.0))->each([o](const std::string&) { o->predict.fit_A = false; });
  pr->add_option("--cells", o->predict.cells, "cells of the creep column")->capture_default_str()->check(CLI::Range(20, 20000));
  pr->add_flag("--constant-kappa", [o](std::int64_t) { o->predict.depth_resolved_kappa = false; },
               "replace kappa(z) by its bulk mean");
  pr->add_flag("--dem-tilt", [o](std::int64_t) { o->predict.flux_balance = false; },
               "take alpha_r(R) from the DEM (lambda and failure depth at the DEM's tilt)");
  pr->add_option("-o,--output", o->output, "also write the JSON report to this file (refused if it exists)");
  pr->add_option("--figure", o->figure, "also draw the prediction against the DEM into this PNG (refused if it exists)");
  common(pr);
  pr->callback([o] { predict(*o); });
  auto* av = cmd->add_subcommand("avalanches", "the fed continuum column's stick-slip cycles against the DEM's avalanches");
  av->add_option("study", o->study, "study name or file (2D piles whose records carry avalanche statistics)")->required();
  av->add_option("--t-end", o->fed.t_end, "seconds of feeding per column run [s]")->capture_default_str()->check(CLI::Range(0.1, 1000.0));
  av->add_option("--t-skip", o->fed.t_skip, "seconds left out of the rates at the start [s]")->capture_default_str()->check(CLI::Range(0.0, 1000.0));
  av->add_option("--cells", o->fed.cells, "cells of the column")->capture_default_str()->check(CLI::Range(20, 20000));
  av->add_option("--tolerance", o->fed.tolerance, "relative band of the rate and drop verdicts")->capture_default_str()->check(CLI::Range(0.01, 10.0));
  av->add_option("--figure", o->figure, "also draw the comparison into this PNG (refused if it exists)");
  common(av);
  av->callback([o] { avalanches(*o); });
});

}  // namespace
}  // namespace magpile::app
