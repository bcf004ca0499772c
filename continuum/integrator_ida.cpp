// IDA on the DAE form M y' = f(t, y): v and tau differential, the fluidity row algebraic (M = 0), its
// consistent initial value from IDACalcIC (Hindmarsh et al., ACM TOMS 31, 363 (2005)). Residual
// F(t, y, y') = M y' - f; Newton matrix a M - df/dy with a = cj.
#include <ida/ida.h>

#include "continuum/check.hpp"
#include "continuum/integrator.hpp"
#include "continuum/integrator_callbacks.hpp"

namespace magpile::continuum {

namespace {

int ida_res(double t, N_Vector y, N_Vector yp, N_Vector r, void* u) {
  return guarded([&] {
    auto* c = static_cast<CallbackData*>(u);
    c->sys->rhs(t, petsc(y), petsc(r));
    const auto& m = c->sys->mass(true);
    PetscScalar* ra = nullptr;
    const PetscScalar* pa = nullptr;
    check(VecGetArray(petsc(r), &ra), "VecGetArray", Lib::Petsc);
    check(VecGetArrayRead(petsc(yp), &pa), "VecGetArrayRead", Lib::Petsc);
    for (std::size_t i = 0; i < m.size(); ++i) ra[i] = m[i] * pa[i] - ra[i];
    check(VecRestoreArrayRead(petsc(yp), &pa), "VecRestoreArrayRead", Lib::Petsc);
    check(VecRestoreArray(petsc(r), &ra), "VecRestoreArray", Lib::Petsc);
    return finite_or_retry(petsc(r));
  });
}
int ida_psetup(double t, N_Vector y, N_Vector, N_Vector, double cj, void* u) {
  return guarded([&] {
    auto* c = static_cast<CallbackData*>(u);
    c->sys->jacobian(t, petsc(y), true);
    c->sys->factor(cj, 1.0, true);
    return 0;
  });
}
int ida_psolve(double, N_Vector, N_Vector, N_Vector, N_Vector r, N_Vector z, double, double, void* u) {
  return guarded([&] {
    static_cast<CallbackData*>(u)->sys->solve(petsc(r), petsc(z), false, true);
    return 0;
  });
}
int ida_root(double t, N_Vector y, N_Vector, double* g, void* u) {
  return guarded([&] {
    auto* c = static_cast<CallbackData*>(u);
    c->sys->roots(t, petsc(y), c->v_arrest, g);
    return 0;
  });
}

class IdaIntegrator final : public Integrator {
 public:
  explicit IdaIntegrator(const IntegratorSetup& s) : cb_{s.sys, s.v_arrest}, y_(s.y), t_ic_(s.t_ic), roots_(s.nroots > 0) {}
  // Called on a constructed object, so that the destructor frees what a failing call leaves allocated.
  void init(const IntegratorSetup& s) {
    const FlowSystem& sys = *s.sys;
    YP_ = sys.create_global();
    check(VecSet(YP_, 0.0), "VecSet", Lib::Petsc);
    yp_ = checked(N_VMake_Petsc(YP_, s.ctx), "N_VMake_Petsc");
    id_ = checked(N_VClone(s.y), "N_VClone");
    const long cells = sys.spec().cells;
    sys.fill_owned(petsc(id_), [&](long c, int q) { return q == kG && c < cells ? 0.0 : 1.0; });
    mem_ = checked(IDACreate(s.ctx), "IDACreate");
    check(IDAInit(mem_, ida_res, 0.0, s.y, yp_), "IDAInit", Lib::Ida);
    check(IDASVtolerances(mem_, s.rtol, s.atol), "IDASVtolerances", Lib::Ida);
    check(IDASetUserData(mem_, &cb_), "IDASetUserData", Lib::Ida);
    check(IDASetId(mem_, id_), "IDASetId", Lib::Ida);
    check(IDASetMaxNumSteps(mem_, s.max_steps), "IDASetMaxNumSteps", Lib::Ida);
    check(IDASetLinearSolver(mem_, s.ls, nullptr), "IDASetLinearSolver", Lib::Ida);
    check(IDASetPreconditioner(mem_, ida_psetup, ida_psolve), "IDASetPreconditioner", Lib::Ida);
    if (roots_) check(IDARootInit(mem_, s.nroots, ida_root), "IDARootInit", Lib::Ida);
    consistent_ic(t_ic_);
  }
  ~IdaIntegrator() override {
    if (mem_) IDAFree(&mem_);
    if (yp_) N_VDestroy(yp_);
    if (id_) N_VDestroy(id_);
    if (YP_) VecDestroy(&YP_);
  }
  IdaIntegrator(const IdaIntegrator&) = delete;
  IdaIntegrator& operator=(const IdaIntegrator&) = delete;

  bool advance(double tout, double& tret) override {
    const int rc = IDASolve(mem_, tout, &tret, y_, yp_, IDA_NORMAL);
    check(rc, "IDASolve", Lib::Ida);
    return rc == IDA_ROOT_RETURN;
  }
  void root_info(int* found) override { check(IDAGetRootInfo(mem_, found), "IDAGetRootInfo", Lib::Ida); }
  void reinit(double t) override {
    check(IDAReInit(mem_, t, y_, yp_), "IDAReInit", Lib::Ida);
    consistent_ic(t + t_ic_);
  }
  long steps() const override {
    long n = 0;
    check(IDAGetNumSteps(mem_, &n), "IDAGetNumSteps", Lib::Ida);
    return n;
  }
  SolverStats stats() const override {
    SolverStats s;
    check(IDAGetNumSteps(mem_, &s.steps), "IDAGetNumSteps", Lib::Ida);
    check(IDAGetNumResEvals(mem_, &s.rhs_evals), "IDAGetNumResEvals", Lib::Ida);
    check(IDAGetNumNonlinSolvIters(mem_, &s.nonlin_iters), "IDAGetNumNonlinSolvIters", Lib::Ida);
    check(IDAGetNumNonlinSolvConvFails(mem_, &s.nonlin_fails), "IDAGetNumNonlinSolvConvFails", Lib::Ida);
    check(IDAGetNumLinIters(mem_, &s.lin_iters), "IDAGetNumLinIters", Lib::Ida);
    check(IDAGetNumPrecEvals(mem_, &s.prec_evals), "IDAGetNumPrecEvals", Lib::Ida);
    check(IDAGetNumPrecSolves(mem_, &s.prec_solves), "IDAGetNumPrecSolves", Lib::Ida);
    check(IDAGetNumErrTestFails(mem_, &s.err_test_fails), "IDAGetNumErrTestFails", Lib::Ida);
    if (roots_) check(IDAGetNumGEvals(mem_, &s.root_evals), "IDAGetNumGEvals", Lib::Ida);
    return s;
  }

 private:
  // The algebraic fluidity (and y') consistent with v, tau; tout1 scales IDACalcIC's trial step.
  void consistent_ic(double tout1) {
    check(IDACalcIC(mem_, IDA_YA_YDP_INIT, tout1), "IDACalcIC", Lib::Ida);
    check(IDAGetConsistentIC(mem_, y_, yp_), "IDAGetConsistentIC", Lib::Ida);
  }

  CallbackData cb_;
  N_Vector y_;
  Vec YP_ = nullptr;
  N_Vector yp_ = nullptr, id_ = nullptr;
  void* mem_ = nullptr;
  double t_ic_;
  bool roots_;
};

}  // namespace

std::unique_ptr<Integrator> make_ida_integrator(const IntegratorSetup& s) {
  auto p = std::make_unique<IdaIntegrator>(s);
  p->init(s);
  return p;
}

}  // namespace magpile::continuum
