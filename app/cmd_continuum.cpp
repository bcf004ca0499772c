// `magpile continuum`: the depth-resolved continuum column (continuum/, docs/continuum.md).
//   failure  static Mohr-Coulomb column: z*(alpha), alpha_max and where it fails, the margin profile
//   flow     dynamic column (nonlocal fluidity or mu(I)) on SUNDIALS + PETSc: v(z, t), lambda, events,
//            stick-slip cycles of a fed column (continuum.feed_rate, continuum.static_hold)
//   sweep-R  alpha_max(R) over --R a:b:step and d alpha_max/dR
// All on the shared keys (grain.*, gravity.g, magnet.R, friction.mu, walls.*) and continuum.*; the pieces
// `magpile slip` shares with it are in app/continuum_report.hpp.
#include <iostream>

#include <mpi.h>

#include "app/command.hpp"
#include "app/continuum_report.hpp"
#include "continuum/continuum_params.hpp"
#include "core/output_file.hpp"

namespace magpile::app {
namespace {


const RegisterSchema reg_schema(20, continuum::declare_continuum_parameters);

struct Opts {
  ParamOptions p;
  std::optional<std::string> output;
  std::string R_range = "0:10:1";
  bool json = false, quiet = false, dynamic = false, force = false;
};

// The output, if any, checked before the column is solved.
void check_output(const Opts& o) {
  if (o.output) require_writable_output("--output", *o.output, o.force);
}

void run_failure(const Opts& o) {
  const Params params = resolve(o.p);
  check_output(o);
  const auto c = continuum::column_from_params(params);
  const double alpha = params.real("continuum.alpha") / kDegPerRad;
  const auto j = cont::static_summary(c, params, alpha);
  if (o.output) {
    H5Writer w(*o.output, "continuum.failure", &params);
    cont::write_static(w, c, alpha, static_cast<int>(params.integer("continuum.cells")), j);
    w.commit();
  }
  if (o.json) return print_json(j);
  std::cout << "alpha_max = " << j["alpha_max_deg"].get<double>() << " deg, failing first at z = "
            << j["failure_depth_m"].get<double>() << " m (" << j["failure_location"].get<std::string>() << ")\n";
  if (j["first_failure_depth_m"].is_null())
    std::cout << "at alpha = " << alpha * kDegPerRad << " deg the column holds\n";
  else
    std::cout << "at alpha = " << alpha * kDegPerRad << " deg it yields below z* = " << j["first_failure_depth_m"].get<double>() << " m\n";
}

void run_sweep(const Opts& o) {
  Params params = resolve(o.p);
  const auto Rs = cont::parse_range(o.R_range, "--R");
  check_output(o);
  const auto s = continuum::sweep_R(params, Rs, o.dynamic, "sweep-R --dynamic");
  if (o.output) {
    H5Writer w(*o.output, "continuum.sweep_R", &params);
    cont::write_sweep(w, s, o.dynamic);
    w.commit();
  }
  if (o.json) return print_json(cont::sweep_json(s, o.dynamic));
  for (std::size_t i = 0; i < Rs.size(); ++i) {
    std::cout << "R = " << Rs[i] << "  alpha_max = " << s.alpha_max[i] << " deg  failure depth = " << s.failure_depth[i] << " m";
    if (o.dynamic) std::cout << "  alpha_r = " << s.alpha_r[i] << " deg";
    std::cout << "\n";
  }
  std::cout << "d alpha_max / dR = " << s.dalpha_dR << " deg\n";
  if (o.dynamic) std::cout << "d alpha_r / dR = " << s.dalpha_r_dR << " deg\n";
}

void run_flow_cmd(const Opts& o) {
  const Params params = resolve(o.p);
  check_output(o);
  const auto fr = continuum::run_flow(params, !o.quiet);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank != 0) return;
  const auto j = cont::flow_summary(fr);
  if (o.output) {
    H5Writer w(*o.output, "continuum.flow", &params);
    cont::write_flow(w, fr, j);
    w.commit();
  }
  if (o.json) return print_json(j);
  const auto& s = fr.res.stats;
  std::cout << "continuum flow (" << fr.so.integrator << "/" << fr.so.linear_solver << ", " << fr.res.ranks
            << " ranks): v_surface = " << j["v_surface_m_per_s"].get<double>() << " m/s (steady "
            << j["v_surface_steady_m_per_s"].get<double>() << "), " << fr.res.events.size() << " events, " << s.steps
            << " steps in " << s.wall_s << " s\n";
  for (const auto& e : fr.res.events)
    std::cout << "  " << e.kind << " t = " << e.t << " s, z = " << e.depth << " m, alpha = " << e.alpha * kDegPerRad << " deg\n";
  for (const auto& c : j["cycles"])
    std::cout << "  cycle: alpha_m = " << c["alpha_m_deg"].get<double>() << " deg -> alpha_r = " << c["alpha_r_deg"].get<double>()
              << " deg, failure depth " << c["failure_depth_m"].get<double>() << " m, " << c["duration_s"].get<double>() << " s\n";
  if (!j["decay_length"].is_null()) std::cout << "  creep decay length lambda = " << j["decay_length"]["lambda_d"].get<double>() << " d\n";
}

const RegisterCommand reg("continuum", [](CLI::App& root) {
  auto* cmd = root.add_subcommand("continuum", "depth-resolved continuum column: failure, flow, sweep-R");
  cmd->require_subcommand(1);
  auto add = [&](const char* name, const char* help, auto fn, bool sweep, bool flow) {
    auto o = std::make_shared<Opts>();
    auto* sc = cmd->add_subcommand(name, help);
    add_param_options(sc, o->p);
    sc->add_option("--output,-o", o->output, "HDF5 output file");
    sc->add_flag("--force", o->force, "replace an existing output file");
    if (sweep) {
      sc->add_option("--R", o->R_range, "cohesion strengths start:stop:step")->capture_default_str();
      sc->add_flag("--dynamic", o->dynamic, "also alpha_r(R): arrest angle of a flow lowered at continuum.tilt_rate");
    }
    if (flow) sc->add_flag("--quiet,-q", o->quiet, "no progress on stderr");
    sc->add_flag("--json", o->json, "one JSON object on stdout");
    sc->callback([o, fn] { fn(*o); });
  };
  add("failure", "static column: depth of first failure, alpha_max, margin profile", run_failure, false, false);
  add("flow", "dynamic column with SUNDIALS on PETSc: v(z, t), decay length, events, stick-slip cycles", run_flow_cmd, false, true);
  add("sweep-R", "alpha_max(R) and d alpha_max/dR", run_sweep, true, false);
});

}  // namespace
}  // namespace magpile::app
