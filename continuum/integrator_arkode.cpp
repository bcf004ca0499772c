// ARKStep on the ODE (relaxation) form dy/dt = M^-1 f, fully implicit with an ESDIRK method (Reynolds et
// al., ACM TOMS 49, 19 (2023); the order-3 table ARK324L2SA of Kennedy & Carpenter, Appl. Numer. Math. 44,
// 139 (2003)).
#include <arkode/arkode_arkstep.h>

#include "continuum/check.hpp"
#include "continuum/integrator.hpp"
#include "continuum/integrator_callbacks.hpp"

namespace magpile::continuum {

namespace {

class ArkodeIntegrator final : public Integrator {
 public:
  explicit ArkodeIntegrator(const IntegratorSetup& s) : cb_{s.sys, s.v_arrest}, y_(s.y), roots_(s.nroots > 0) {}
  // Called on a constructed object, so that the destructor frees what a failing call leaves allocated.
  void init(const IntegratorSetup& s) {
    mem_ = checked(ARKStepCreate(nullptr, ode_rhs, 0.0, s.y, s.ctx), "ARKStepCreate");
    check(ARKStepSVtolerances(mem_, s.rtol, s.atol), "ARKStepSVtolerances", Lib::Arkode);
    check(ARKStepSetUserData(mem_, &cb_), "ARKStepSetUserData", Lib::Arkode);
    check(ARKStepSetMaxNumSteps(mem_, s.max_steps), "ARKStepSetMaxNumSteps", Lib::Arkode);
    // Order 3 (ESDIRK) is more robust than the default order-4 method on this stiff, piecewise-smooth system.
    check(ARKStepSetOrder(mem_, 3), "ARKStepSetOrder", Lib::Arkode);
    check(ARKStepSetLSetupFrequency(mem_, 5), "ARKStepSetLSetupFrequency", Lib::Arkode);
    // Tighter stage solves keep the embedded error estimate free of Newton noise.
    check(ARKStepSetNonlinConvCoef(mem_, 0.01), "ARKStepSetNonlinConvCoef", Lib::Arkode);
    check(ARKStepSetMaxErrTestFails(mem_, 20), "ARKStepSetMaxErrTestFails", Lib::Arkode);
    check(ARKStepSetLinearSolver(mem_, s.ls, nullptr), "ARKStepSetLinearSolver", Lib::Arkode);
    check(ARKStepSetPreconditioner(mem_, ode_psetup, ode_psolve), "ARKStepSetPreconditioner", Lib::Arkode);
    if (roots_) check(ARKStepRootInit(mem_, s.nroots, ode_root), "ARKStepRootInit", Lib::Arkode);
  }
  ~ArkodeIntegrator() override {
    if (mem_) ARKStepFree(&mem_);
  }
  ArkodeIntegrator(const ArkodeIntegrator&) = delete;
  ArkodeIntegrator& operator=(const ArkodeIntegrator&) = delete;

  bool advance(double tout, double& tret) override {
    const int rc = ARKStepEvolve(mem_, tout, y_, &tret, ARK_NORMAL);
    check(rc, "ARKStepEvolve", Lib::Arkode);
    return rc == ARK_ROOT_RETURN;
  }
  void root_info(int* found) override { check(ARKStepGetRootInfo(mem_, found), "ARKStepGetRootInfo", Lib::Arkode); }
  void reinit(double t) override { check(ARKStepReInit(mem_, nullptr, ode_rhs, t, y_), "ARKStepReInit", Lib::Arkode); }
  long steps() const override {
    long n = 0;
    check(ARKStepGetNumSteps(mem_, &n), "ARKStepGetNumSteps", Lib::Arkode);
    return n;
  }
  SolverStats stats() const override {
    SolverStats s;
    long fe = 0;  // explicit-part evaluations: none, the whole right-hand side is implicit
    check(ARKStepGetNumSteps(mem_, &s.steps), "ARKStepGetNumSteps", Lib::Arkode);
    check(ARKStepGetNumRhsEvals(mem_, &fe, &s.rhs_evals), "ARKStepGetNumRhsEvals", Lib::Arkode);
    check(ARKStepGetNumNonlinSolvIters(mem_, &s.nonlin_iters), "ARKStepGetNumNonlinSolvIters", Lib::Arkode);
    check(ARKStepGetNumNonlinSolvConvFails(mem_, &s.nonlin_fails), "ARKStepGetNumNonlinSolvConvFails", Lib::Arkode);
    check(ARKStepGetNumLinIters(mem_, &s.lin_iters), "ARKStepGetNumLinIters", Lib::Arkode);
    check(ARKStepGetNumPrecEvals(mem_, &s.prec_evals), "ARKStepGetNumPrecEvals", Lib::Arkode);
    check(ARKStepGetNumPrecSolves(mem_, &s.prec_solves), "ARKStepGetNumPrecSolves", Lib::Arkode);
    check(ARKStepGetNumErrTestFails(mem_, &s.err_test_fails), "ARKStepGetNumErrTestFails", Lib::Arkode);
    if (roots_) check(ARKStepGetNumGEvals(mem_, &s.root_evals), "ARKStepGetNumGEvals", Lib::Arkode);
    return s;
  }

 private:
  CallbackData cb_;
  N_Vector y_;
  void* mem_ = nullptr;
  bool roots_;
};

}  // namespace

std::unique_ptr<Integrator> make_arkode_integrator(const IntegratorSetup& s) {
  auto p = std::make_unique<ArkodeIntegrator>(s);
  p->init(s);
  return p;
}

}  // namespace magpile::continuum
