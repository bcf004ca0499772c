// `magpile slip`: everything the continuum slip solver says about one parameter set, in one
// file — the static failure (alpha_max, failure depth), a flow run (v(z) at chosen times, the creep decay
// length lambda, the root-found events, the stick-slip cycles of a fed column), alpha_r, and with
// --sweep R=a:b:step alpha_max(R), alpha_r(R) and their slopes. The same functions as `magpile continuum`
// (app/continuum_report.hpp); layout in docs/hdf5-schema.md (kind continuum.slip).
#include <cmath>
#include <iostream>

#include <mpi.h>

#include "app/command.hpp"
#include "app/continuum_report.hpp"
#include "core/errors.hpp"
#include "core/output_file.hpp"

namespace magpile::app {
namespace {


struct SlipOpts {
  ParamOptions p;
  std::optional<std::string> out, sweep, times;
  bool json = false, quiet = false, force = false;
};

void run_slip(const SlipOpts& o) {
  const Params params = resolve(o.p);
  std::vector<double> Rs, times;
  if (o.sweep) {
    if (o.sweep->rfind("R=", 0) != 0) throw InputError("--sweep '" + *o.sweep + "': expected R=start:stop:step (only R is swept)");
    Rs = cont::parse_range(o.sweep->substr(2), "--sweep");
  }
  if (o.times) times = cont::parse_times(*o.times, "--times");
  (void)continuum::flow_from_params(params);  // the flow's settings are checked before any solving
  if (o.out) require_writable_output("--out", *o.out, o.force);
  const auto c = continuum::column_from_params(params);
  const double alpha = params.real("continuum.alpha") / kDegPerRad;
  const auto st = cont::static_summary(c, params, alpha);
  const auto fr = continuum::run_flow(params, !o.quiet, times);
  // alpha_r: the arrests of the stick-slip cycles when the run has them, else a slowly lowered steady flow.
  const auto fj_all = cont::flow_summary(fr);  // rank-0 data; evaluated on every rank for the collective below
  double alpha_r = std::nan("");
  std::string alpha_r_from = "cycles";
  if (!fj_all["cycles"].empty()) {
    double sum = 0;
    for (const auto& cy : fj_all["cycles"]) sum += cy["alpha_r_deg"].get<double>();
    alpha_r = sum / static_cast<double>(fj_all["cycles"].size());
  } else {
    alpha_r = continuum::dynamic_repose_angle(params, "slip");
    alpha_r_from = "lowered steady flow";
  }
  continuum::SweepResult sw;
  if (o.sweep) sw = continuum::sweep_R(params, Rs, true, "slip --sweep");
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) return;
  nlohmann::json j{{"alpha_max_deg", st["alpha_max_deg"]}, {"failure_depth_m", st["failure_depth_m"]},
                   {"failure_location", st["failure_location"]}, {"alpha_r_deg", alpha_r}, {"alpha_r_from", alpha_r_from},
                   {"lambda_m", fj_all["decay_length"].is_null() ? nlohmann::json(nullptr) : fj_all["decay_length"]["lambda_m"]},
                   {"static", st}, {"flow", fj_all}};
  if (o.sweep) j["sweep"] = cont::sweep_json(sw, true);
  if (o.out) {
    H5Writer w(*o.out, "continuum.slip", &params);
    cont::write_static(w, c, alpha, static_cast<int>(params.integer("continuum.cells")), st);
    cont::write_flow(w, fr, fj_all);
    w.attr("/flow", "alpha_r_deg", alpha_r);
    w.attr("/flow", "alpha_r_from", alpha_r_from);
    if (o.sweep) cont::write_sweep(w, sw, true);
    w.commit();
  }
  if (o.json) return print_json(j);
  std::cout << "alpha_max = " << st["alpha_max_deg"].get<double>() << " deg, failing first at z = "
            << st["failure_depth_m"].get<double>() << " m (" << st["failure_location"].get<std::string>() << ")\n"
            << "alpha_r = " << alpha_r << " deg (" << alpha_r_from << ")\n";
  if (!fj_all["decay_length"].is_null())
    std::cout << "creep decay length lambda = " << fj_all["decay_length"]["lambda_d"].get<double>() << " d\n";
  std::cout << fr.res.events.size() << " events, " << fj_all["cycles"].size() << " stick-slip cycles, "
            << fr.res.stats.steps << " steps in " << fr.res.stats.wall_s << " s\n";
  if (o.sweep) std::cout << "d alpha_max/dR = " << sw.dalpha_dR << " deg, d alpha_r/dR = " << sw.dalpha_r_dR << " deg\n";
}

const RegisterCommand reg("slip", [](CLI::App& root) {
  auto o = std::make_shared<SlipOpts>();
  auto* cmd = root.add_subcommand("slip", "continuum slip solver: alpha_max, failure depth, alpha_r, v(z), lambda, events");
  add_param_options(cmd, o->p);
  cmd->add_option("--output,--out,-o", o->out, "HDF5 output file (kind continuum.slip)");
  cmd->add_flag("--force", o->force, "replace an existing output file");
  cmd->add_option("--sweep", o->sweep, "R=start:stop:step: alpha_max(R), alpha_r(R) and their slopes");
  cmd->add_option("--times", o->times, "comma-separated times (s) at which to store v(z) (default: continuum.outputs even steps)");
  cmd->add_flag("--quiet,-q", o->quiet, "no progress on stderr");
  cmd->add_flag("--json", o->json, "one JSON object on stdout");
  cmd->callback([o] { run_slip(*o); });
});

}  // namespace
}  // namespace magpile::app
