// `magpile fit`: slip-depth fits of a DEM velocity profile (thesis §4.2.7, Fig 4.13).
//   magpile fit run.h5 --model exp|linexp|linexp4|expgauss|all [--min-depth d] [--max-depth d] [--json]
//                      [--fraction f] [--quantity speed|vx] [--relative-weights] [--write fits.h5]
// First, labelled as such, the run's decay length by the one definition (slipmodel/decay_length.hpp),
// when the file is a DEM run with a pile height. Then the variants: the named models fitted to
// /profile/depth [d], /profile/speed [m/s] (or /profile/vx) weighted by /profile/speed_sem [m/s] if
// present, over the definition's window 0-0.8 H unless --min-depth/--max-depth set another, with
// standard errors, identification (fit_identify.hpp), goodness of fit, AIC/BIC over the identified
// fits and failure depths; --write puts the results in a new HDF5 file (docs/fits.md).
// `magpile fit-line`: alpha_r(R) straight-line fit -> d alpha_r/dR [deg per unit R] with its error,
// from --R/--alpha[/--alpha-err] lists or from datasets of an HDF5 file (--input).
// The settings are the fit.* parameters (slipmodel/fit_params.hpp); the flags are shorthands.
#include <cmath>
#include <iomanip>
#include <iostream>

#include "app/command.hpp"
#include "app/decay_report.hpp"
#include "core/errors.hpp"
#include "core/h5.hpp"
#include "core/output_file.hpp"
#include "slipmodel/fit_line.hpp"
#include "slipmodel/fit_params.hpp"
#include "slipmodel/fit_profile.hpp"
#include "slipmodel/profile_failure.hpp"

namespace magpile::app {
namespace {

const RegisterSchema reg_schema(60, slip::declare_fit_parameters);

nlohmann::json value_error(double v, double e, const std::string& unit) {
  return {{"value", v}, {"error", e}, {"unit", unit}};
}

// ---------------------------------------------------------------- profile fits
struct FitOpts {
  ParamOptions p;
  std::string input;
  std::optional<std::string> model, write;
  std::optional<double> min_depth, max_depth, fraction;
  std::string quantity = "speed";
  bool relative = false, json = false, force = false;
};

std::vector<double> read_1d(const H5Reader& r, const std::string& path) {
  std::vector<std::size_t> dims;
  auto v = r.doubles(path, &dims);
  if (dims.size() != 1)
    throw InputError("file '" + r.path() + "': dataset '" + path + "' must be 1-D, has " + std::to_string(dims.size()) +
                     " dimensions");
  return v;
}

// --write names a new file: never the file being read, and an existing one only with --force.
void check_write_target(const std::string& input, const std::optional<std::string>& output, bool force) {
  if (!output) return;
  require_not_input("--write", *output, input);
  require_writable_output("--write", *output, force);
}

nlohmann::json fit_json(const slip::ProfileFit& f, double dA, double dB, double w) {
  const auto& m = *f.model;
  const auto& r = f.lsq;
  nlohmann::json params = nlohmann::json::object(), cov = nlohmann::json::array();
  for (int i = 0; i < m.n_params(); ++i) {
    const auto u = static_cast<std::size_t>(i);
    params[m.param_names[u]] = value_error(r.p[u], r.err[u], m.param_units[u]);
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < m.n_params(); ++j) row.push_back(r.cov_at(i, j));
    cov.push_back(row);
  }
  nlohmann::json j{{"formula", m.formula}, {"params", params}, {"covariance", cov},
                   {"covariance_scaled_by_reduced_chi2", r.cov_scaled}, {"converged", r.converged},
                   {"identified", f.identified}, {"reason", f.reason}, {"status", r.status_text}, {"starts", f.starts}, {"n", r.n}, {"chi2", r.chi2}, {"dof", r.dof},
                   {"reduced_chi2", r.reduced_chi2}, {"r2", r.r2}, {"p_value", r.p_value}, {"aic", r.aic},
                   {"aicc", r.aicc}, {"bic", r.bic}, {"delta_aic", dA}, {"delta_bic", dB}, {"akaike_weight", w},
                   {"surface_speed", value_error(f.surface_speed, f.surface_speed_err, "m s^-1")},
                   {"lambda", value_error(f.lambda, f.lambda_err, "d")},
                   {"failure_depth", value_error(f.failure_depth, f.failure_depth_err, "d")}};
  if (m.kink_index >= 0) {
    j["kink_depth"] = value_error(f.kink_depth, f.kink_depth_err, "d");
    j["kink_resolved"] = f.kink_resolved;
  }
  return j;
}

// The variants' depth window: fit.min_depth / fit.max_depth where they are set (an explicit variant),
// else the definition's 0-0.8 H when the file gives H, else the whole profile.
struct Window {
  double lo, hi;
  std::string source;
};

Window variant_window(const slip::FitSettings& st, const Params& params, const PileHeight& h) {
  const auto def = [&](const char* key) { return std::get<double>(params.schema().at(key).def); };
  if (st.min_depth != def("fit.min_depth") || st.max_depth != def("fit.max_depth"))
    return {st.min_depth, st.max_depth, "fit.min_depth, fit.max_depth"};
  if (h.known) return {0.0, slip::kDecayWindowFraction * h.H_d, "the definition's 0-0.8 H"};
  return {st.min_depth, st.max_depth, "no cut (no pile height in the file)"};
}

void write_fits(const std::string& path, const Params& params, const std::string& source, const slip::Profile& prof,
                const std::string& quantity, std::size_t dropped, const slip::ModelSelection& sel, const slip::DataFailureDepth& fd,
                const slip::FitSettings& st, const Window& win, const slip::DecayLength& lam, const PileHeight& h) {
  H5Writer w(path, "fit.profile", &params);
  w.dataset("/fit/input/depth", prof.depth, "d", "depths of the fitted profile points, below the free surface");
  w.dataset("/fit/input/speed", prof.speed, "m s^-1", "fitted speeds");
  if (!prof.sem.empty()) w.dataset("/fit/input/speed_sem", prof.sem, "m s^-1", "standard errors used as weights");
  w.attr("/fit", "source_file", source);
  w.attr("/fit", "decay_length_definition", std::string(slip::kDecayDefinition));
  w.attr("/fit", "decay_length_found", static_cast<std::int64_t>(lam.found));
  w.attr("/fit", "decay_length_d", lam.found ? lam.lambda : NAN);
  w.attr("/fit", "decay_length_err_d", lam.found ? lam.lambda_err : NAN);
  w.attr("/fit", "decay_length_reason", lam.found ? std::string() : h.known ? lam.reason : h.why);
  w.attr("/fit", "pile_height_d", h.known ? h.H_d : NAN);
  w.attr("/fit", "dropped_points", static_cast<std::int64_t>(dropped));
  w.attr("/fit", "quantity", quantity);
  w.attr("/fit", "failure_fraction", st.failure_fraction);
  w.attr("/fit", "min_depth_d", win.lo);
  w.attr("/fit", "max_depth_d", win.hi);
  w.attr("/fit", "depth_window_source", win.source);
  w.attr("/fit", "best_aic", sel.best_aic >= 0 ? sel.fits[static_cast<std::size_t>(sel.best_aic)].model->name : "none");
  w.attr("/fit", "best_bic", sel.best_bic >= 0 ? sel.fits[static_cast<std::size_t>(sel.best_bic)].model->name : "none");
  w.attr("/fit", "failure_depth_data_d", fd.depth);
  w.attr("/fit", "failure_depth_data_found", static_cast<std::int64_t>(fd.found));
  w.attr("/fit", "failure_depth_data_interpolation", st.interpolation);
  for (std::size_t i = 0; i < sel.fits.size(); ++i) {
    const auto& f = sel.fits[i];
    const auto& m = *f.model;
    const auto& r = f.lsq;
    const std::string g = "/fit/" + m.name;
    const auto k = static_cast<std::size_t>(m.n_params());
    w.dataset(g + "/params", r.p, "see param_units", "best-fit parameters, in the order of param_names");
    w.dataset(g + "/errors", r.err, "see param_units", "standard errors of the parameters");
    w.dataset(g + "/covariance", r.cov, {k, k}, "products of param_units", "parameter covariance matrix");
    w.dataset_strings(g + "/param_names", m.param_names, "parameter names");
    w.dataset_strings(g + "/param_units", m.param_units, "parameter units");
    w.dataset(g + "/fitted", f.fitted, "m s^-1", "model speed at /fit/input/depth");
    w.dataset(g + "/residual", f.residual, "m s^-1", "data minus model");
    w.attr(g, "formula", m.formula);
    w.attr(g, "converged", static_cast<std::int64_t>(r.converged));
    w.attr(g, "identified", static_cast<std::int64_t>(f.identified));
    w.attr(g, "reason", f.reason);
    w.attr(g, "status", r.status_text);
    w.attr(g, "covariance_scaled_by_reduced_chi2", static_cast<std::int64_t>(r.cov_scaled));
    for (const auto& [name, v] : std::vector<std::pair<std::string, double>>{
             {"chi2", r.chi2}, {"dof", r.dof}, {"reduced_chi2", r.reduced_chi2}, {"r2", r.r2}, {"p_value", r.p_value},
             {"aic", r.aic}, {"aicc", r.aicc}, {"bic", r.bic}, {"delta_aic", sel.delta_aic[i]},
             {"delta_bic", sel.delta_bic[i]}, {"akaike_weight", sel.akaike_weight[i]},
             {"surface_speed_m_per_s", f.surface_speed}, {"surface_speed_err_m_per_s", f.surface_speed_err},
             {"lambda_d", f.lambda}, {"lambda_err_d", f.lambda_err}, {"failure_depth_d", f.failure_depth},
             {"failure_depth_err_d", f.failure_depth_err}})
      w.attr(g, name, v);
    if (m.kink_index >= 0) {
      w.attr(g, "kink_depth_d", f.kink_depth);
      w.attr(g, "kink_depth_err_d", f.kink_depth_err);
      w.attr(g, "kink_resolved", static_cast<std::int64_t>(f.kink_resolved));
    }
  }
  w.commit();
}

// The run's decay length by the definition, on /profile/speed with its sem whatever --quantity says.
slip::DecayLength definition_of(const H5Reader& rd, const PileHeight& h) {
  if (!h.known) return {};
  slip::Profile p{read_1d(rd, "/profile/depth"), read_1d(rd, "/profile/speed"), {}};
  if (rd.exists("/profile/speed_sem")) p.sem = read_1d(rd, "/profile/speed_sem");
  return slip::decay_length(p, h.H_d);
}

void print_definition(const slip::DecayLength& lam, const PileHeight& h) {
  std::cout << "decay length of the run (" << slip::kDecayDefinition << "):\n  ";
  if (!h.known) {
    std::cout << "not available: " << h.why << "\n";
    return;
  }
  if (lam.found)
    std::cout << "lambda = " << lam.lambda << " +- " << lam.lambda_err << " d";
  else
    std::cout << "not available: " << lam.reason;
  std::cout << "   (H = " << h.H_d << " d, window 0-" << lam.window_d << " d, " << lam.points << " points, reduced chi2 "
            << lam.reduced_chi2 << ")\n";
}

void print_variants(const slip::ModelSelection& sel, const slip::FitSettings& st, const slip::Profile& prof,
                    std::size_t dropped, const Window& win) {
  std::cout << "\nvariants (named models; not the run's lambda): " << prof.depth.size() << " points (" << dropped
            << " NaN or unweighable dropped), depth window [" << win.lo << ", ";
  if (win.hi >= 1e6) std::cout << "no cut";
  else std::cout << win.hi;
  std::cout << "] d (" << win.source << "), "
            << (prof.sem.empty() ? "unweighted" : st.absolute_sigma ? "weighted by speed_sem (absolute)" : "weighted by speed_sem (relative)")
            << "\n";
  for (std::size_t i = 0; i < sel.fits.size(); ++i) {
    const auto& f = sel.fits[i];
    const auto& r = f.lsq;
    std::cout << "\n" << f.model->name << ": " << f.model->formula
              << (r.converged ? f.identified ? "" : "   [NOT IDENTIFIED: " + f.reason + "]" : "   [NOT CONVERGED: " + r.status_text + "]")
              << "\n";
    for (int j = 0; j < f.model->n_params(); ++j) {
      const auto u = static_cast<std::size_t>(j);
      std::cout << "  " << std::left << std::setw(8) << f.model->param_names[u] << " = " << std::setw(12) << r.p[u]
                << " +- " << std::setw(12) << r.err[u] << " " << f.model->param_units[u] << "\n";
    }
    std::cout << "  chi2 = " << r.chi2 << ", dof = " << r.dof << ", reduced chi2 = " << r.reduced_chi2 << ", R2 = " << r.r2
              << "\n  AIC = " << r.aic << " (dAIC " << sel.delta_aic[i] << ", weight " << sel.akaike_weight[i]
              << "), BIC = " << r.bic << " (dBIC " << sel.delta_bic[i] << ")\n  failure depth (v = " << st.failure_fraction
              << " v(0)) = " << f.failure_depth << " +- " << f.failure_depth_err << " d";
    if (f.model->kink_index >= 0)
      std::cout << "\n  kink depth = " << f.kink_depth << " +- " << f.kink_depth_err << " d"
                << (f.kink_resolved ? "" : " (not resolved inside the data)");
    std::cout << "\n";
  }
}

void run_fit(const FitOpts& o) {
  Params params = resolve(o.p);
  if (o.model) params.set_value("fit.model", *o.model, "--model");
  if (o.min_depth) params.set_value("fit.min_depth", *o.min_depth, "--min-depth");
  if (o.max_depth) params.set_value("fit.max_depth", *o.max_depth, "--max-depth");
  if (o.fraction) params.set_value("fit.failure_fraction", *o.fraction, "--fraction");
  if (o.relative) params.set_value("fit.absolute_sigma", false, "--relative-weights");
  const slip::FitSettings st = slip::fit_settings(params);
  const H5Reader rd(o.input);
  check_write_target(o.input, o.write, o.force);

  if (o.quantity != "speed" && o.quantity != "vx")
    throw InputError("unknown --quantity '" + o.quantity + "'; valid: speed, vx");
  const std::string q = "/profile/" + o.quantity;
  slip::Profile all{read_1d(rd, "/profile/depth"), read_1d(rd, q), {}};
  if (rd.exists(q + "_sem")) all.sem = read_1d(rd, q + "_sem");
  const PileHeight h = pile_height_of(o.input);
  const slip::DecayLength lam = definition_of(rd, h);
  const Window win = variant_window(st, params, h);
  std::size_t dropped = 0;
  const slip::Profile prof = slip::depth_window(all, win.lo, win.hi, &dropped);
  std::vector<std::string> names;
  if (st.model == "all")
    for (const auto& m : slip::profile_models()) names.push_back(m.name);
  else
    names.push_back(st.model);
  slip::ProfileFitOptions fo{st.failure_fraction, st.absolute_sigma};
  if (h.known) fo.length_bound = h.H_d;
  for (const auto& n : names) {
    const auto k = static_cast<std::size_t>(slip::profile_model(n).n_params());
    if (prof.depth.size() <= k)
      throw InputError("file '" + o.input + "': " + std::to_string(prof.depth.size()) + " profile points in the depth window [" +
                       std::to_string(win.lo) + ", " + std::to_string(win.hi) + "] d (" + std::to_string(dropped) +
                       " dropped as NaN or with a non-positive speed_sem); model '" + n + "' needs at least " +
                       std::to_string(k + 1));
  }
  const auto sel = slip::select_profile_model(prof, names, fo);
  const auto fd = slip::failure_depth_from_data(prof.depth, prof.speed, st.failure_fraction,
                                                slip::interpolation_from(st.interpolation));
  if (o.write) write_fits(*o.write, params, o.input, prof, q, dropped, sel, fd, st, win, lam, h);

  const auto best = [&](int i) { return i >= 0 ? sel.fits[static_cast<std::size_t>(i)].model->name : std::string("none"); };
  if (o.json) {
    nlohmann::json fits = nlohmann::json::object();
    for (std::size_t i = 0; i < sel.fits.size(); ++i)
      fits[sel.fits[i].model->name] = fit_json(sel.fits[i], sel.delta_aic[i], sel.delta_bic[i], sel.akaike_weight[i]);
    print_json({{"file", o.input}, {"decay_length", decay_length_json(lam, h)}, {"quantity", q},
                {"n_points", prof.depth.size()}, {"dropped_points", dropped}, {"depth_window_d", {win.lo, win.hi}},
                {"depth_window_source", win.source}, {"weighted", !prof.sem.empty()},
                {"absolute_sigma", st.absolute_sigma && !prof.sem.empty()}, {"failure_fraction", st.failure_fraction},
                {"fits", fits}, {"best_aic", best(sel.best_aic)}, {"best_bic", best(sel.best_bic)},
                {"failure_depth_data", {{"depth", fd.depth}, {"found", fd.found}, {"unit", "d"},
                                        {"surface_speed", fd.surface_speed}, {"interpolation", st.interpolation}}},
                {"output", o.write ? nlohmann::json(*o.write) : nlohmann::json(nullptr)}});
    return;
  }
  std::cout << "# " << o.input << "\n";
  print_definition(lam, h);
  print_variants(sel, st, prof, dropped, win);
  std::cout << "\nbest by AIC: " << best(sel.best_aic) << ", by BIC: " << best(sel.best_bic) << " (identified fits only)\n"
            << "failure depth from the data (" << st.interpolation << " interpolation): "
            << (fd.found ? std::to_string(fd.depth) + " d" : "not reached (v stays above the threshold)") << "\n";
  if (o.write) std::cout << "wrote " << *o.write << "\n";
}

// ---------------------------------------------------------------- alpha_r(R) line fits
struct LineOpts {
  ParamOptions p;
  std::vector<double> R, alpha, alpha_err;
  std::optional<std::string> input, write;
  std::string r_dataset, alpha_dataset, alpha_err_dataset;
  std::optional<double> r_min, r_max;
  bool relative = false, json = false, force = false;
};

void run_line(const LineOpts& o) {
  Params params = resolve(o.p);
  if (o.r_min) params.set_value("fit.alpha_r_min", *o.r_min, "--r-min");
  if (o.r_max) params.set_value("fit.alpha_r_max", *o.r_max, "--r-max");
  if (o.relative) params.set_value("fit.absolute_sigma", false, "--relative-weights");
  const slip::FitSettings st = slip::fit_settings(params);
  std::vector<double> R = o.R, a = o.alpha, e = o.alpha_err;
  if (o.input) {
    if (!R.empty() || !a.empty()) throw InputError("give either --input or --R/--alpha lists, not both");
    if (o.r_dataset.empty() || o.alpha_dataset.empty())
      throw InputError("--input needs --r-dataset and --alpha-dataset (HDF5 paths of R and alpha_r [deg])");
    const H5Reader rd(*o.input);
    check_write_target(*o.input, o.write, o.force);
    R = read_1d(rd, o.r_dataset);
    a = read_1d(rd, o.alpha_dataset);
    if (!o.alpha_err_dataset.empty()) e = read_1d(rd, o.alpha_err_dataset);
  }
  if (R.empty()) throw InputError("no data: give --R and --alpha (comma-separated), or --input with dataset names");
  if (!o.input && o.write) require_writable_output("--write", *o.write, o.force);
  const auto f = slip::fit_line(R, a, e, {st.alpha_r_min, st.alpha_r_max, st.absolute_sigma});
  if (o.write) {
    H5Writer w(*o.write, "fit.alpha_r", &params);
    std::vector<double> rr, aa;
    for (auto i : f.used) { rr.push_back(R[i]); aa.push_back(a[i]); }
    w.dataset("/fit_line/R", rr, "1", "cohesion strengths inside the fitted window");
    w.dataset("/fit_line/alpha_r", aa, "deg", "repose angles fitted");
    for (const auto& [name, v] : std::vector<std::pair<std::string, double>>{
             {"slope_deg_per_R", f.slope}, {"slope_err_deg_per_R", f.slope_err}, {"intercept_deg", f.intercept},
             {"intercept_err_deg", f.intercept_err}, {"cov_intercept_slope", f.cov_intercept_slope},
             {"slope_ci95_low", f.slope_ci95_low}, {"slope_ci95_high", f.slope_ci95_high}, {"chi2", f.chi2},
             {"dof", f.dof}, {"reduced_chi2", f.reduced_chi2}, {"r2", f.r2}, {"p_value", f.p_value},
             {"r_min", st.alpha_r_min}, {"r_max", st.alpha_r_max}})
      w.attr("/fit_line", name, v);
    w.commit();
  }
  if (o.json) {
    print_json({{"n", f.n}, {"R_window", {st.alpha_r_min, st.alpha_r_max}}, {"weighted", f.weighted},
                {"covariance_scaled_by_reduced_chi2", f.cov_scaled},
                {"dalpha_dR", value_error(f.slope, f.slope_err, "deg per unit R")},
                {"dalpha_dR_ci95", {f.slope_ci95_low, f.slope_ci95_high}},
                {"alpha_at_R0", value_error(f.intercept, f.intercept_err, "deg")},
                {"cov_intercept_slope", f.cov_intercept_slope}, {"chi2", f.chi2}, {"dof", f.dof},
                {"reduced_chi2", f.reduced_chi2}, {"r2", f.r2}, {"p_value", f.p_value},
                {"output", o.write ? nlohmann::json(*o.write) : nlohmann::json(nullptr)}});
    return;
  }
  std::cout << "alpha_r(R) = a + b R over R in [" << st.alpha_r_min << ", " << st.alpha_r_max << "], " << f.n << " points\n"
            << "  d alpha_r/dR = " << f.slope << " +- " << f.slope_err << " deg per unit R (95%: " << f.slope_ci95_low
            << " .. " << f.slope_ci95_high << ")\n  alpha_r(0) extrapolated = " << f.intercept << " +- " << f.intercept_err
            << " deg\n  chi2 = " << f.chi2 << ", dof = " << f.dof << ", R2 = " << f.r2 << "\n";
}

const RegisterCommand reg("fit", [](CLI::App& root) {
  auto o = std::make_shared<FitOpts>();
  auto* cmd = root.add_subcommand("fit", "fit slip-depth models to a DEM velocity profile (/profile/* of an HDF5 file)");
  cmd->add_option("file", o->input, "HDF5 file with /profile/depth, /profile/speed [, /profile/speed_sem]")->required();
  cmd->add_option("--model", o->model, "exp, linexp, linexp4, expgauss or all (= fit.model)");
  cmd->add_option("--min-depth", o->min_depth,
                  "shallowest depth of the variant fits [d] (= fit.min_depth; default: the definition's 0-0.8 H)");
  cmd->add_option("--max-depth", o->max_depth,
                  "deepest depth of the variant fits [d] (= fit.max_depth; default: the definition's 0-0.8 H)");
  cmd->add_option("--fraction", o->fraction, "failure depth where v = fraction v(0) (= fit.failure_fraction)");
  cmd->add_option("--quantity", o->quantity, "speed (/profile/speed, default) or vx (/profile/vx, the horizontal velocity)")
      ->capture_default_str();
  cmd->add_flag("--relative-weights", o->relative, "speed_sem are relative weights: scale errors by the reduced chi2");
  cmd->add_option("--write,--output,-o", o->write, "write the fit results to this new HDF5 file (an existing one only with --force)");
  cmd->add_flag("--force", o->force, "let --write replace an existing file (never the input)");
  cmd->add_flag("--json", o->json, "one JSON object on stdout");
  add_param_options(cmd, o->p);
  cmd->callback([o] { run_fit(*o); });

  auto l = std::make_shared<LineOpts>();
  auto* lc = root.add_subcommand("fit-line", "fit alpha_r(R) with a straight line: d alpha_r/dR with its uncertainty");
  lc->add_option("--R", l->R, "cohesion strengths, comma-separated")->delimiter(',');
  lc->add_option("--alpha", l->alpha, "repose angles [deg], comma-separated")->delimiter(',');
  lc->add_option("--alpha-err", l->alpha_err, "standard errors of the angles [deg] (absent: unweighted)")->delimiter(',');
  lc->add_option("--input", l->input, "HDF5 file to read R and alpha_r from");
  lc->add_option("--r-dataset", l->r_dataset, "dataset of R in --input");
  lc->add_option("--alpha-dataset", l->alpha_dataset, "dataset of alpha_r [deg] in --input");
  lc->add_option("--alpha-err-dataset", l->alpha_err_dataset, "dataset of the angles' standard errors [deg]");
  lc->add_option("--r-min", l->r_min, "smallest R fitted (= fit.alpha_r_min, default 2)");
  lc->add_option("--r-max", l->r_max, "largest R fitted (= fit.alpha_r_max)");
  lc->add_flag("--relative-weights", l->relative, "--alpha-err are relative weights: scale errors by the reduced chi2");
  lc->add_option("--write,--output,-o", l->write, "write the fit to this new HDF5 file (an existing one only with --force)");
  lc->add_flag("--force", l->force, "let --write replace an existing file (never the input)");
  lc->add_flag("--json", l->json, "one JSON object on stdout");
  add_param_options(lc, l->p);
  lc->callback([l] { run_line(*l); });
});

}  // namespace
}  // namespace magpile::app
