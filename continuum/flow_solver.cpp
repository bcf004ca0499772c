#include "continuum/flow_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include <nvector/nvector_petsc.h>
#include <sundials/sundials_context.h>

#include "continuum/check.hpp"
#include "continuum/flow_system.hpp"
#include "continuum/integrator.hpp"
#include "continuum/petsc_session.hpp"
#include "core/errors.hpp"
#include "core/progress.hpp"

namespace magpile::continuum {

SolverStats& SolverStats::operator+=(const SolverStats& o) {
  steps += o.steps; rhs_evals += o.rhs_evals; nonlin_iters += o.nonlin_iters; nonlin_fails += o.nonlin_fails;
  lin_iters += o.lin_iters; prec_evals += o.prec_evals; prec_solves += o.prec_solves; root_evals += o.root_evals;
  err_test_fails += o.err_test_fails;
  return *this;
}

void validate(const SolverOptions& o) {
  auto bad = [](const std::string& key, const std::string& v, const std::string& why) {
    throw InputError(key + " = " + v + ": " + why);
  };
  (void)find_integrator(o.integrator);
  const auto ls = linear_solver_names();
  if (std::find(ls.begin(), ls.end(), o.linear_solver) == ls.end()) {
    std::string valid;
    for (const auto& n : ls) valid += (valid.empty() ? "" : ", ") + n;
    bad("continuum.linear_solver", o.linear_solver, "valid: " + valid);
  }
  if (!(o.rtol > 0) || !std::isfinite(o.rtol)) bad("continuum.rtol", std::to_string(o.rtol), "tolerances must be > 0");
  if (!(o.atol > 0) || !std::isfinite(o.atol)) bad("continuum.atol", std::to_string(o.atol), "tolerances must be > 0");
  if (!(o.t_end > 0) || !std::isfinite(o.t_end)) bad("continuum.t_end", std::to_string(o.t_end), "must be > 0");
  if (o.outputs < 1) bad("continuum.outputs", std::to_string(o.outputs), "must be >= 1");
  for (std::size_t k = 0; k < o.output_times.size(); ++k)
    if (!(o.output_times[k] > (k ? o.output_times[k - 1] : 0.0)) || o.output_times[k] > o.t_end)
      bad("output times", std::to_string(o.output_times[k]), "must increase within (0, continuum.t_end]");
  if (o.max_steps < 1) bad("continuum.max_steps", std::to_string(o.max_steps), "must be >= 1");
  if (!(o.v_arrest > 0)) bad("continuum.v_arrest", std::to_string(o.v_arrest), "must be > 0");
}

namespace {

// The context, state vectors and linear solver of one run, released in reverse order (after the
// integrator, which is declared after them and uses them).
struct Resources {
  SUNContext ctx = nullptr;
  Vec Y = nullptr;
  N_Vector y = nullptr, atol = nullptr;
  SUNLinearSolver ls = nullptr;
  ~Resources() {
    if (ls) SUNLinSolFree(ls);
    for (N_Vector* n : {&y, &atol})
      if (*n) N_VDestroy(*n);
    if (Y) VecDestroy(&Y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

// The kDof-interleaved initial state (init, else the rest state at alpha0) with the height appended
// (read only when feeding).
std::vector<double> initial_state(const FlowSpec& spec, const std::vector<double>* init) {
  std::vector<double> y0 = init ? *init : rest_state(spec, spec.alpha0);
  if (y0.size() != static_cast<std::size_t>(kDof * spec.cells)) throw InputError("initial state has the wrong size");
  y0.push_back(spec.col.H);
  return y0;
}
double max_speed(const FlowSpec& spec, const std::vector<double>& y) {
  double v = 0;
  for (int i = 0; i < spec.cells; ++i) v = std::max(v, std::fabs(y[kDof * i + kV]));
  return v;
}
std::vector<double> output_times(const SolverOptions& o) {
  if (!o.output_times.empty()) return o.output_times;
  std::vector<double> t;
  for (int k = 1; k <= o.outputs; ++k) t.push_back(o.t_end * k / o.outputs);
  return t;
}

// Stores the profiles at the output times, gathered on rank 0 (the angle and height on every rank).
class Recorder {
 public:
  Recorder(const FlowSpec& spec, const FlowSystem& sys, Vec Y, int rank, FlowResult& res)
      : spec_(spec), sys_(sys), Y_(Y), rank_(rank), res_(res) {
    for (int i = 0; i < spec.cells; ++i) {
      res.z_cell.push_back(spec.z_cell(i));
      res.z_face.push_back(spec.z_face(i));
    }
    check(VecScatterCreateToZero(Y, &scatter_, &seq_), "VecScatterCreateToZero", Lib::Petsc);
  }
  ~Recorder() {
    if (scatter_) VecScatterDestroy(&scatter_);
    if (seq_) VecDestroy(&seq_);
  }
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void store(double t) {
    check(VecScatterBegin(scatter_, Y_, seq_, INSERT_VALUES, SCATTER_FORWARD), "VecScatterBegin", Lib::Petsc);
    check(VecScatterEnd(scatter_, Y_, seq_, INSERT_VALUES, SCATTER_FORWARD), "VecScatterEnd", Lib::Petsc);
    const double H = sys_.height(Y_);
    res_.times.push_back(t);
    res_.alpha.push_back(spec_.alpha_at(t, H));
    res_.height.push_back(H);
    if (rank_ != 0) return;
    const PetscScalar* a = nullptr;
    check(VecGetArrayRead(seq_, &a), "VecGetArrayRead", Lib::Petsc);
    std::vector<double> v(spec_.cells), tau(spec_.cells), g(spec_.cells);
    for (int i = 0; i < spec_.cells; ++i) {
      v[i] = a[kDof * i + kV];
      tau[i] = a[kDof * i + kTau];
      g[i] = a[kDof * i + kG];
    }
    check(VecRestoreArrayRead(seq_, &a), "VecRestoreArrayRead", Lib::Petsc);
    res_.v.push_back(std::move(v));
    res_.tau.push_back(std::move(tau));
    res_.g.push_back(std::move(g));
  }

 private:
  const FlowSpec& spec_;
  const FlowSystem& sys_;
  Vec Y_;
  int rank_;
  FlowResult& res_;
  Vec seq_ = nullptr;
  VecScatter scatter_ = nullptr;
};

// Turns the root returns into events and switches the static hold at failure and arrest.
class EventLog {
 public:
  EventLog(const FlowSpec& spec, const SolverOptions& o, FlowSystem& sys, std::vector<Event>& events, bool moving)
      : spec_(spec), o_(o), sys_(sys), events_(events), moving_(moving), onset_alpha_(spec.alpha0) {}
  // found: the root crossings at tret (FlowSystem::roots' order). True when the hold switched, so the
  // right-hand side jumped and the integrator must restart.
  bool on_root(double tret, const std::vector<int>& found, Vec Y);

 private:
  // Returns false when the event is the repeat of one just recorded.
  bool add(const char* kind, double t, double depth, double alpha, double H);

  const FlowSpec& spec_;
  const SolverOptions& o_;
  FlowSystem& sys_;
  std::vector<Event>& events_;
  bool moving_;
  double onset_t_ = 0, onset_alpha_;
};

bool EventLog::add(const char* kind, double t, double depth, double alpha, double H) {
  // A crossing whose rounded margin sits at 0 is reported at the root and again just after it
  // (see FlowSystem::roots): keep one.
  for (auto it = events_.rbegin(); it != events_.rend() && t - it->t <= 1e-9 * o_.t_end; ++it)
    if (it->kind == kind && it->depth == depth) return false;
  events_.push_back({t, depth, alpha, 0.0, 0.0, H, kind});
  return true;
}

bool EventLog::on_root(double tret, const std::vector<int>& found, Vec Y) {
  double z_stress = 0, z_shear = 0;
  sys_.critical_depths(tret, Y, z_stress, z_shear);
  const double H = sys_.height(Y), a_now = spec_.alpha_at(tret, H);
  bool switched = false;
  if (found[0] < 0) {
    add("failure_onset", tret, z_stress, a_now, H);
    if (sys_.held()) { sys_.set_held(false); switched = true; }  // the static margin failed: flow
  }
  if (found[0] > 0) add("restabilised", tret, z_stress, a_now, H);
  if (found[1] > 0 && !moving_) {
    add("motion_onset", tret, z_shear, a_now, H);
    onset_t_ = tret;
    onset_alpha_ = a_now;
    moving_ = true;
  }
  if (found[1] < 0 && moving_) {
    if (add("arrest", tret, z_shear, a_now, H)) {  // the avalanche's duration and starting angle go on its own arrest row
      events_.back().duration = tret - onset_t_;
      events_.back().alpha_start = onset_alpha_;
    }
    if (spec_.static_hold && !sys_.held()) { sys_.set_held(true); switched = true; }
    moving_ = false;
  }
  for (std::size_t j = 2; j < found.size(); ++j)  // a layer below the base of a shrunk fed column is not a front
    if (found[j] && sys_.layer_depth(static_cast<int>(j - 2)) < H)
      add(found[j] < 0 ? "front_yield" : "front_heal", tret, sys_.layer_depth(static_cast<int>(j - 2)), a_now, H);
  return switched;
}

// A run that starts in motion (continuum.initial = steady) has its onset at t = 0.
bool starts_moving(FlowSystem& sys, Vec Y, double v_arrest, int nroots) {
  if (!nroots) return false;
  std::vector<double> g0(nroots);
  sys.roots(0.0, Y, v_arrest, g0.data());
  return g0[1] > 0;
}

}  // namespace

FlowResult run_flow(const FlowSpec& spec, const SolverOptions& o, const std::vector<double>* init) {
  validate(o);
  ensure_petsc();
  const auto wall0 = std::chrono::steady_clock::now();
  FlowSystem sys(spec);
  Resources r;
  MPI_Comm comm = PETSC_COMM_WORLD;
  check(SUNContext_Create(&comm, &r.ctx), "SUNContext_Create");
  int rank = 0;
  MPI_Comm_rank(comm, &rank);

  const std::vector<double> y0 = initial_state(spec, init);
  sys.set_held(spec.static_hold && max_speed(spec, y0) <= o.v_arrest);
  r.Y = sys.create_global();
  sys.fill_owned(r.Y, [&](long c, int q) { return y0[kDof * c + q]; });
  r.y = checked(N_VMake_Petsc(r.Y, r.ctx), "N_VMake_Petsc");
  r.atol = checked(N_VClone(r.y), "N_VClone");
  const double scale[kDof] = {spec.velocity_scale(), spec.col.unit_stress() * spec.col.d, spec.fluidity_scale()};
  sys.fill_owned(N_VGetVector_Petsc(r.atol), [&](long c, int q) { return o.atol * (c == spec.cells ? spec.col.d : scale[q]); });
  r.ls = make_linear_solver(o.linear_solver, r.y, r.ctx);
  const int nroots = o.events ? sys.num_roots() : 0;
  // The initial-condition solve's first output time: the fastest physical time (elastic damping).
  const double t_ic = std::min(o.t_end / o.outputs, spec.damping_time());
  const auto integ = find_integrator(o.integrator).make({&sys, r.ctx, r.y, r.atol, r.ls, o.rtol, o.max_steps, nroots, o.v_arrest, t_ic});

  FlowResult res;
  check(MPI_Comm_size(comm, &res.ranks), "MPI_Comm_size", Lib::Petsc);
  Recorder rec(spec, sys, r.Y, rank, res);
  rec.store(0.0);
  Progress progress("continuum flow", o.t_end, "s", 2.0, o.progress && rank == 0);
  EventLog log(spec, o, sys, res.events, starts_moving(sys, r.Y, o.v_arrest, nroots));
  std::vector<int> found(nroots);
  SolverStats before_reinit;
  for (const double tout : output_times(o)) {
    double tret = 0;
    while (integ->advance(tout, tret)) {
      integ->root_info(found.data());
      if (log.on_root(tret, found, r.Y)) {  // the integrator's counters restart: keep what it has done so far
        before_reinit += integ->stats();
        integ->reinit(tret);
      }
    }
    rec.store(tout);
    progress.update(tout, "steps=" + std::to_string(integ->steps() + before_reinit.steps) + " events=" + std::to_string(res.events.size()));
  }

  res.stats = integ->stats();
  res.stats += before_reinit;
  res.stats.jac_evals = sys.jacobian_evals();
  res.stats.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace magpile::continuum
