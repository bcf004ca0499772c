// CVODE on the ODE (relaxation) form dy/dt = M^-1 f with variable-order BDF (Hindmarsh et al., ACM TOMS 31,
// 363 (2005)); the fluidity relaxes over t_g (flow_model.hpp).
#include <cvode/cvode.h>

#include "continuum/check.hpp"
#include "continuum/integrator.hpp"
#include "continuum/integrator_callbacks.hpp"

namespace magpile::continuum {

namespace {

class CvodeIntegrator final : public Integrator {
 public:
  explicit CvodeIntegrator(const IntegratorSetup& s) : cb_{s.sys, s.v_arrest}, y_(s.y), roots_(s.nroots > 0) {}
  // Called on a constructed object, so that the destructor frees what a failing call leaves allocated.
  void init(const IntegratorSetup& s) {
    mem_ = checked(CVodeCreate(CV_BDF, s.ctx), "CVodeCreate");
    check(CVodeInit(mem_, ode_rhs, 0.0, s.y), "CVodeInit", Lib::Cvode);
    check(CVodeSVtolerances(mem_, s.rtol, s.atol), "CVodeSVtolerances", Lib::Cvode);
    check(CVodeSetUserData(mem_, &cb_), "CVodeSetUserData", Lib::Cvode);
    check(CVodeSetMaxNumSteps(mem_, s.max_steps), "CVodeSetMaxNumSteps", Lib::Cvode);
    check(CVodeSetLinearSolver(mem_, s.ls, nullptr), "CVodeSetLinearSolver", Lib::Cvode);
    check(CVodeSetPreconditioner(mem_, ode_psetup, ode_psolve), "CVodeSetPreconditioner", Lib::Cvode);
    if (roots_) check(CVodeRootInit(mem_, s.nroots, ode_root), "CVodeRootInit", Lib::Cvode);
  }
  ~CvodeIntegrator() override {
    if (mem_) CVodeFree(&mem_);
  }
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  bool advance(double tout, double& tret) override {
    const int rc = CVode(mem_, tout, y_, &tret, CV_NORMAL);
    check(rc, "CVode", Lib::Cvode);
    return rc == CV_ROOT_RETURN;
  }
  void root_info(int* found) override { check(CVodeGetRootInfo(mem_, found), "CVodeGetRootInfo", Lib::Cvode); }
  void reinit(double t) override { check(CVodeReInit(mem_, t, y_), "CVodeReInit", Lib::Cvode); }
  long steps() const override {
    long n = 0;
    check(CVodeGetNumSteps(mem_, &n), "CVodeGetNumSteps", Lib::Cvode);
    return n;
  }
  SolverStats stats() const override {
    SolverStats s;
    check(CVodeGetNumSteps(mem_, &s.steps), "CVodeGetNumSteps", Lib::Cvode);
    check(CVodeGetNumRhsEvals(mem_, &s.rhs_evals), "CVodeGetNumRhsEvals", Lib::Cvode);
    check(CVodeGetNumNonlinSolvIters(mem_, &s.nonlin_iters), "CVodeGetNumNonlinSolvIters", Lib::Cvode);
    check(CVodeGetNumNonlinSolvConvFails(mem_, &s.nonlin_fails), "CVodeGetNumNonlinSolvConvFails", Lib::Cvode);
    check(CVodeGetNumLinIters(mem_, &s.lin_iters), "CVodeGetNumLinIters", Lib::Cvode);
    check(CVodeGetNumPrecEvals(mem_, &s.prec_evals), "CVodeGetNumPrecEvals", Lib::Cvode);
    check(CVodeGetNumPrecSolves(mem_, &s.prec_solves), "CVodeGetNumPrecSolves", Lib::Cvode);
    check(CVodeGetNumErrTestFails(mem_, &s.err_test_fails), "CVodeGetNumErrTestFails", Lib::Cvode);
    if (roots_) check(CVodeGetNumGEvals(mem_, &s.root_evals), "CVodeGetNumGEvals", Lib::Cvode);
    return s;
  }

 private:
  CallbackData cb_;
  N_Vector y_;
  void* mem_ = nullptr;
  bool roots_;
};

}  // namespace

std::unique_ptr<Integrator> make_cvode_integrator(const IntegratorSetup& s) {
  auto p = std::make_unique<CvodeIntegrator>(s);
  p->init(s);
  return p;
}

}  // namespace magpile::continuum
