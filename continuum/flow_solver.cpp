#include "continuum/flow_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <iostream>
#include <memory>

#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <ida/ida.h>
#include <nvector/nvector_petsc.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spbcgs.h>
#include <sunlinsol/sunlinsol_spfgmr.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunlinsol/sunlinsol_sptfqmr.h>

#include "continuum/check.hpp"
#include "continuum/flow_system.hpp"
#include "continuum/petsc_session.hpp"
#include "core/errors.hpp"
#include "core/progress.hpp"

namespace magpile::continuum {

void validate(const SolverOptions& o) {
  auto bad = [](const std::string& key, const std::string& v, const std::string& why) {
    throw InputError(key + " = " + v + ": " + why);
  };
  if (o.integrator != "ida" && o.integrator != "cvode" && o.integrator != "arkode")
    bad("continuum.integrator", o.integrator, "valid: ida, cvode, arkode");
  if (o.linear_solver != "spgmr" && o.linear_solver != "spfgmr" && o.linear_solver != "spbcgs" && o.linear_solver != "sptfqmr")
    bad("continuum.linear_solver", o.linear_solver, "valid: spgmr, spfgmr, spbcgs, sptfqmr");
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

struct Ctx {
  FlowSystem* sys;
  bool dae;
  double v_arrest;
};
Vec V(N_Vector n) { return N_VGetVector_Petsc(n); }

// Callbacks never let an exception cross SUNDIALS' C frames: a failure is a non-recoverable -1.
template <class F>
int guarded(F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    std::cerr << "continuum: " << e.what() << "\n";
    return -1;
  }
}

// 1 (recoverable: SUNDIALS retries with a smaller step) if a value is not finite.
int finite_or_retry(Vec v) {
  PetscReal n = 0;
  check(VecNorm(v, NORM_INFINITY, &n), "VecNorm", Lib::Petsc);
  return std::isfinite(n) ? 0 : 1;
}

int ida_res(double t, N_Vector y, N_Vector yp, N_Vector r, void* u) {
  return guarded([&] {
    auto* c = static_cast<Ctx*>(u);
    c->sys->rhs(t, V(y), V(r));
    const auto& m = c->sys->mass(true);
    PetscScalar* ra = nullptr;
    const PetscScalar* pa = nullptr;
    check(VecGetArray(V(r), &ra), "VecGetArray", Lib::Petsc);
    check(VecGetArrayRead(V(yp), &pa), "VecGetArrayRead", Lib::Petsc);
    for (std::size_t i = 0; i < m.size(); ++i) ra[i] = m[i] * pa[i] - ra[i];
    check(VecRestoreArrayRead(V(yp), &pa), "VecRestoreArrayRead", Lib::Petsc);
    check(VecRestoreArray(V(r), &ra), "VecRestoreArray", Lib::Petsc);
    return finite_or_retry(V(r));
  });
}
int ode_rhs(double t, N_Vector y, N_Vector ydot, void* u) {
  return guarded([&] {
    auto* c = static_cast<Ctx*>(u);
    c->sys->rhs(t, V(y), V(ydot));
    const auto& m = c->sys->mass(false);
    PetscScalar* a = nullptr;
    check(VecGetArray(V(ydot), &a), "VecGetArray", Lib::Petsc);
    for (std::size_t i = 0; i < m.size(); ++i) a[i] /= m[i];
    check(VecRestoreArray(V(ydot), &a), "VecRestoreArray", Lib::Petsc);
    return finite_or_retry(V(ydot));
  });
}
int ida_psetup(double t, N_Vector y, N_Vector, N_Vector, double cj, void* u) {
  return guarded([&] {
    auto* c = static_cast<Ctx*>(u);
    c->sys->jacobian(t, V(y), true);
    c->sys->factor(cj, 1.0, true);
    return 0;
  });
}
int ida_psolve(double, N_Vector, N_Vector, N_Vector, N_Vector r, N_Vector z, double, double, void* u) {
  return guarded([&] {
    static_cast<Ctx*>(u)->sys->solve(V(r), V(z), false, true);
    return 0;
  });
}
// P = I - gamma M^-1 df/dy, so P^-1 r = (M - gamma df/dy)^-1 M r.
int ode_psetup(double t, N_Vector y, N_Vector, int jok, int* jcur, double gamma, void* u) {
  return guarded([&] {
    auto* c = static_cast<Ctx*>(u);
    if (!jok) c->sys->jacobian(t, V(y), false);
    *jcur = !jok;
    c->sys->factor(1.0, gamma, false);
    return 0;
  });
}
int ode_psolve(double, N_Vector, N_Vector, N_Vector r, N_Vector z, double, double, int, void* u) {
  return guarded([&] {
    static_cast<Ctx*>(u)->sys->solve(V(r), V(z), true, false);
    return 0;
  });
}
int ida_root(double t, N_Vector y, N_Vector, double* g, void* u) {
  return guarded([&] {
    auto* c = static_cast<Ctx*>(u);
    c->sys->roots(t, V(y), c->v_arrest, g);
    return 0;
  });
}
int ode_root(double t, N_Vector y, double* g, void* u) {
  return guarded([&] {
    auto* c = static_cast<Ctx*>(u);
    c->sys->roots(t, V(y), c->v_arrest, g);
    return 0;
  });
}

// Krylov subspace size: the default (5) stalls when the integrator reuses an old preconditioner.
constexpr int kKrylovDim = 30;

SUNLinearSolver make_linear_solver(const std::string& name, N_Vector y, SUNContext ctx) {
  if (name == "spfgmr") return checked(SUNLinSol_SPFGMR(y, SUN_PREC_LEFT, kKrylovDim, ctx), "SUNLinSol_SPFGMR");
  if (name == "spbcgs") return checked(SUNLinSol_SPBCGS(y, SUN_PREC_LEFT, kKrylovDim, ctx), "SUNLinSol_SPBCGS");
  if (name == "sptfqmr") return checked(SUNLinSol_SPTFQMR(y, SUN_PREC_LEFT, kKrylovDim, ctx), "SUNLinSol_SPTFQMR");
  return checked(SUNLinSol_SPGMR(y, SUN_PREC_LEFT, kKrylovDim, ctx), "SUNLinSol_SPGMR");
}

// Owns everything SUNDIALS and PETSc allocate for one run, released in reverse order.
struct Resources {
  SUNContext ctx = nullptr;
  Vec Y = nullptr, YP = nullptr, seq = nullptr;
  VecScatter scatter = nullptr;
  N_Vector y = nullptr, yp = nullptr, atol = nullptr, id = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  std::string integrator;
  ~Resources() {
    if (mem) {
      if (integrator == "ida") IDAFree(&mem);
      else if (integrator == "cvode") CVodeFree(&mem);
      else ARKStepFree(&mem);
    }
    if (ls) SUNLinSolFree(ls);
    for (N_Vector* n : {&y, &yp, &atol, &id})
      if (*n) N_VDestroy(*n);
    if (scatter) VecScatterDestroy(&scatter);
    if (seq) VecDestroy(&seq);
    if (YP) VecDestroy(&YP);
    if (Y) VecDestroy(&Y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

// value(cell, dof); the height unknown of a feeding run is value(cells, 0).
void fill_owned(Vec v, const FlowSystem& sys, const std::function<double(long cell, int dof)>& value) {
  PetscScalar* a = nullptr;
  check(VecGetArray(v, &a), "VecGetArray", Lib::Petsc);
  for (long i = 0; i < sys.xm(); ++i)
    for (int q = 0; q < kDof; ++q) a[kDof * i + q] = value(sys.xs() + i, q);
  if (sys.owns_height()) a[kDof * sys.xm()] = value(sys.spec().cells, 0);
  check(VecRestoreArray(v, &a), "VecRestoreArray", Lib::Petsc);
}

}  // namespace

FlowResult run_flow(const FlowSpec& spec, const SolverOptions& o, const std::vector<double>* init) {
  validate(o);
  ensure_petsc();
  const auto wall0 = std::chrono::steady_clock::now();
  FlowSystem sys(spec);
  const bool dae = o.integrator == "ida";
  Ctx cx{&sys, dae, o.v_arrest};
  Resources r;
  r.integrator = o.integrator;
  MPI_Comm comm = PETSC_COMM_WORLD;
  check(SUNContext_Create(&comm, &r.ctx), "SUNContext_Create");
  int rank = 0;
  MPI_Comm_rank(comm, &rank);

  std::vector<double> y0 = init ? *init : rest_state(spec, spec.alpha0);
  if (y0.size() != static_cast<std::size_t>(kDof * spec.cells)) throw InputError("initial state has the wrong size");
  y0.push_back(spec.col.H);  // read only when feeding
  double v0max = 0;
  for (int i = 0; i < spec.cells; ++i) v0max = std::max(v0max, std::fabs(y0[kDof * i + kV]));
  sys.set_held(spec.static_hold && v0max <= o.v_arrest);
  r.Y = sys.create_global();
  fill_owned(r.Y, sys, [&](long c, int q) { return y0[kDof * c + q]; });
  r.y = checked(N_VMake_Petsc(r.Y, r.ctx), "N_VMake_Petsc");
  r.atol = checked(N_VClone(r.y), "N_VClone");
  const double scale[kDof] = {spec.velocity_scale(), spec.col.unit_stress() * spec.col.d, spec.fluidity_scale()};
  fill_owned(N_VGetVector_Petsc(r.atol), sys, [&](long c, int q) { return o.atol * (c == spec.cells ? spec.col.d : scale[q]); });
  r.ls = make_linear_solver(o.linear_solver, r.y, r.ctx);
  const int nroots = o.events ? sys.num_roots() : 0;
  // IDACalcIC scales its trial step with t1: keep it at the fastest physical time (elastic damping).
  const double t1 = std::min(o.t_end / o.outputs, spec.damping_time());

  std::function<int(double, double&)> advance;
  std::function<void(int*)> root_info;
  std::function<void(double)> reinit;  // restart at t after the static hold switched (the rhs jumps)
  if (dae) {
    r.YP = sys.create_global();
    check(VecSet(r.YP, 0.0), "VecSet", Lib::Petsc);
    r.yp = checked(N_VMake_Petsc(r.YP, r.ctx), "N_VMake_Petsc");
    r.id = checked(N_VClone(r.y), "N_VClone");
    fill_owned(N_VGetVector_Petsc(r.id), sys, [&](long c, int q) { return q == kG && c < spec.cells ? 0.0 : 1.0; });
    r.mem = checked(IDACreate(r.ctx), "IDACreate");
    check(IDAInit(r.mem, ida_res, 0.0, r.y, r.yp), "IDAInit", Lib::Ida);
    check(IDASVtolerances(r.mem, o.rtol, r.atol), "IDASVtolerances", Lib::Ida);
    check(IDASetUserData(r.mem, &cx), "IDASetUserData", Lib::Ida);
    check(IDASetId(r.mem, r.id), "IDASetId", Lib::Ida);
    check(IDASetMaxNumSteps(r.mem, o.max_steps), "IDASetMaxNumSteps", Lib::Ida);
    check(IDASetLinearSolver(r.mem, r.ls, nullptr), "IDASetLinearSolver", Lib::Ida);
    check(IDASetPreconditioner(r.mem, ida_psetup, ida_psolve), "IDASetPreconditioner", Lib::Ida);
    if (nroots) check(IDARootInit(r.mem, nroots, ida_root), "IDARootInit", Lib::Ida);
    check(IDACalcIC(r.mem, IDA_YA_YDP_INIT, t1), "IDACalcIC", Lib::Ida);
    check(IDAGetConsistentIC(r.mem, r.y, r.yp), "IDAGetConsistentIC", Lib::Ida);
    advance = [&](double tout, double& tret) {
      const int rc = IDASolve(r.mem, tout, &tret, r.y, r.yp, IDA_NORMAL);
      check(rc, "IDASolve", Lib::Ida);
      return rc == IDA_ROOT_RETURN ? 1 : 0;
    };
    root_info = [&](int* f) { check(IDAGetRootInfo(r.mem, f), "IDAGetRootInfo", Lib::Ida); };
    reinit = [&](double t) {
      check(IDAReInit(r.mem, t, r.y, r.yp), "IDAReInit", Lib::Ida);
      check(IDACalcIC(r.mem, IDA_YA_YDP_INIT, t + t1), "IDACalcIC", Lib::Ida);
      check(IDAGetConsistentIC(r.mem, r.y, r.yp), "IDAGetConsistentIC", Lib::Ida);
    };
  } else if (o.integrator == "cvode") {
    r.mem = checked(CVodeCreate(CV_BDF, r.ctx), "CVodeCreate");
    check(CVodeInit(r.mem, ode_rhs, 0.0, r.y), "CVodeInit", Lib::Cvode);
    check(CVodeSVtolerances(r.mem, o.rtol, r.atol), "CVodeSVtolerances", Lib::Cvode);
    check(CVodeSetUserData(r.mem, &cx), "CVodeSetUserData", Lib::Cvode);
    check(CVodeSetMaxNumSteps(r.mem, o.max_steps), "CVodeSetMaxNumSteps", Lib::Cvode);
    check(CVodeSetLinearSolver(r.mem, r.ls, nullptr), "CVodeSetLinearSolver", Lib::Cvode);
    check(CVodeSetPreconditioner(r.mem, ode_psetup, ode_psolve), "CVodeSetPreconditioner", Lib::Cvode);
    if (nroots) check(CVodeRootInit(r.mem, nroots, ode_root), "CVodeRootInit", Lib::Cvode);
    advance = [&](double tout, double& tret) {
      const int rc = CVode(r.mem, tout, r.y, &tret, CV_NORMAL);
      check(rc, "CVode", Lib::Cvode);
      return rc == CV_ROOT_RETURN ? 1 : 0;
    };
    root_info = [&](int* f) { check(CVodeGetRootInfo(r.mem, f), "CVodeGetRootInfo", Lib::Cvode); };
    reinit = [&](double t) { check(CVodeReInit(r.mem, t, r.y), "CVodeReInit", Lib::Cvode); };
  } else {
    r.mem = checked(ARKStepCreate(nullptr, ode_rhs, 0.0, r.y, r.ctx), "ARKStepCreate");
    check(ARKStepSVtolerances(r.mem, o.rtol, r.atol), "ARKStepSVtolerances", Lib::Arkode);
    check(ARKStepSetUserData(r.mem, &cx), "ARKStepSetUserData", Lib::Arkode);
    check(ARKStepSetMaxNumSteps(r.mem, o.max_steps), "ARKStepSetMaxNumSteps", Lib::Arkode);
    // Order 3 (ESDIRK) is more robust than the default order-4 method on this stiff, piecewise-smooth system.
    check(ARKStepSetOrder(r.mem, 3), "ARKStepSetOrder", Lib::Arkode);
    check(ARKStepSetLSetupFrequency(r.mem, 5), "ARKStepSetLSetupFrequency", Lib::Arkode);
    // Tighter stage solves keep the embedded error estimate free of Newton noise.
    check(ARKStepSetNonlinConvCoef(r.mem, 0.01), "ARKStepSetNonlinConvCoef", Lib::Arkode);
    check(ARKStepSetMaxErrTestFails(r.mem, 20), "ARKStepSetMaxErrTestFails", Lib::Arkode);
    check(ARKStepSetLinearSolver(r.mem, r.ls, nullptr), "ARKStepSetLinearSolver", Lib::Arkode);
    check(ARKStepSetPreconditioner(r.mem, ode_psetup, ode_psolve), "ARKStepSetPreconditioner", Lib::Arkode);
    if (nroots) check(ARKStepRootInit(r.mem, nroots, ode_root), "ARKStepRootInit", Lib::Arkode);
    advance = [&](double tout, double& tret) {
      const int rc = ARKStepEvolve(r.mem, tout, r.y, &tret, ARK_NORMAL);
      check(rc, "ARKStepEvolve", Lib::Arkode);
      return rc == ARK_ROOT_RETURN ? 1 : 0;
    };
    root_info = [&](int* f) { check(ARKStepGetRootInfo(r.mem, f), "ARKStepGetRootInfo", Lib::Arkode); };
    reinit = [&](double t) { check(ARKStepReInit(r.mem, nullptr, ode_rhs, t, r.y), "ARKStepReInit", Lib::Arkode); };
  }

  FlowResult res;
  check(MPI_Comm_size(comm, &res.ranks), "MPI_Comm_size", Lib::Petsc);
  for (int i = 0; i < spec.cells; ++i) {
    res.z_cell.push_back(spec.z_cell(i));
    res.z_face.push_back(spec.z_face(i));
  }
  check(VecScatterCreateToZero(r.Y, &r.scatter, &r.seq), "VecScatterCreateToZero", Lib::Petsc);
  auto store = [&](double t) {
    check(VecScatterBegin(r.scatter, r.Y, r.seq, INSERT_VALUES, SCATTER_FORWARD), "VecScatterBegin", Lib::Petsc);
    check(VecScatterEnd(r.scatter, r.Y, r.seq, INSERT_VALUES, SCATTER_FORWARD), "VecScatterEnd", Lib::Petsc);
    const double H = sys.height(r.Y);
    res.times.push_back(t);
    res.alpha.push_back(spec.alpha_at(t, H));
    res.height.push_back(H);
    if (rank != 0) return;
    const PetscScalar* a = nullptr;
    check(VecGetArrayRead(r.seq, &a), "VecGetArrayRead", Lib::Petsc);
    std::vector<double> v(spec.cells), tau(spec.cells), g(spec.cells);
    for (int i = 0; i < spec.cells; ++i) {
      v[i] = a[kDof * i + kV];
      tau[i] = a[kDof * i + kTau];
      g[i] = a[kDof * i + kG];
    }
    check(VecRestoreArrayRead(r.seq, &a), "VecRestoreArrayRead", Lib::Petsc);
    res.v.push_back(std::move(v));
    res.tau.push_back(std::move(tau));
    res.g.push_back(std::move(g));
  };
  store(0.0);

  Progress progress("continuum flow", o.t_end, "s", 2.0, o.progress && rank == 0);
  std::vector<int> found(nroots);
  SolverStats before_reinit;
  double onset_t = 0, onset_alpha = spec.alpha0;
  std::vector<double> touts;
  for (int k = 1; k <= o.outputs; ++k) touts.push_back(o.t_end * k / o.outputs);
  if (!o.output_times.empty()) touts = o.output_times;
  bool moving = false;
  if (nroots) {  // a run that starts in motion (continuum.initial = steady) has its onset at t = 0
    std::vector<double> g0(nroots);
    sys.roots(0.0, r.Y, o.v_arrest, g0.data());
    moving = g0[1] > 0;
  }
  for (const double tout : touts) {
    double tret = 0;
    while (advance(tout, tret) == 1) {
      root_info(found.data());
      double z_stress = 0, z_shear = 0;
      sys.critical_depths(tret, r.Y, z_stress, z_shear);
      const double H = sys.height(r.Y), a_now = spec.alpha_at(tret, H);
      // Returns false when the event is the repeat of one just recorded.
      auto add = [&](const char* kind, double depth) {
        // A crossing whose rounded margin sits at 0 is reported at the root and again just after it
        // (see FlowSystem::roots): keep one.
        for (auto it = res.events.rbegin(); it != res.events.rend() && tret - it->t <= 1e-9 * o.t_end; ++it)
          if (it->kind == kind && it->depth == depth) return false;
        res.events.push_back({tret, depth, a_now, 0.0, 0.0, H, kind});
        return true;
      };
      bool switched = false;
      if (found[0] < 0) {
        add("failure_onset", z_stress);
        if (sys.held()) { sys.set_held(false); switched = true; }  // the static margin failed: flow
      }
      if (found[0] > 0) add("restabilised", z_stress);
      if (found[1] > 0 && !moving) {
        add("motion_onset", z_shear);
        onset_t = tret;
        onset_alpha = a_now;
        moving = true;
      }
      if (found[1] < 0 && moving) {
        if (add("arrest", z_shear)) {  // the avalanche's duration and starting angle go on its own arrest row
          res.events.back().duration = tret - onset_t;
          res.events.back().alpha_start = onset_alpha;
        }
        if (spec.static_hold && !sys.held()) { sys.set_held(true); switched = true; }
        moving = false;
      }
      for (int j = 2; j < nroots; ++j)  // a layer below the base of a shrunk fed column is not a front
        if (found[j] && sys.layer_depth(j - 2) < H) add(found[j] < 0 ? "front_yield" : "front_heal", sys.layer_depth(j - 2));
      if (switched) {  // the integrator's counters restart: keep what it has done so far
        SolverStats part;
        collect_stats(r.mem, o.integrator, nroots > 0, part);
        before_reinit += part;
        reinit(tret);
      }
    }
    store(tout);
    long steps = 0;
    if (dae) IDAGetNumSteps(r.mem, &steps);
    else if (o.integrator == "cvode") CVodeGetNumSteps(r.mem, &steps);
    else ARKStepGetNumSteps(r.mem, &steps);
    progress.update(tout, "steps=" + std::to_string(steps + before_reinit.steps) + " events=" + std::to_string(res.events.size()));
  }

  collect_stats(r.mem, o.integrator, nroots > 0, res.stats);
  auto& s = res.stats;
  s += before_reinit;
  s.jac_evals = sys.jacobian_evals();
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace magpile::continuum
