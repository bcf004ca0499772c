// Integrator statistics of a finished run (flow_solver.cpp), read through the SUNDIALS getters.
#include <arkode/arkode_arkstep.h>
#include <cvode/cvode.h>
#include <ida/ida.h>

#include "continuum/check.hpp"
#include "continuum/flow_solver.hpp"

namespace magpile::continuum {

SolverStats& SolverStats::operator+=(const SolverStats& o) {
  steps += o.steps; rhs_evals += o.rhs_evals; nonlin_iters += o.nonlin_iters; nonlin_fails += o.nonlin_fails;
  lin_iters += o.lin_iters; prec_evals += o.prec_evals; prec_solves += o.prec_solves; root_evals += o.root_evals;
  err_test_fails += o.err_test_fails;
  return *this;
}

void collect_stats(void* mem, const std::string& integrator, bool roots, SolverStats& s) {
  if (integrator == "ida") {
    check(IDAGetNumSteps(mem, &s.steps), "IDAGetNumSteps", Lib::Ida);
    check(IDAGetNumResEvals(mem, &s.rhs_evals), "IDAGetNumResEvals", Lib::Ida);
    check(IDAGetNumNonlinSolvIters(mem, &s.nonlin_iters), "IDAGetNumNonlinSolvIters", Lib::Ida);
    check(IDAGetNumNonlinSolvConvFails(mem, &s.nonlin_fails), "IDAGetNumNonlinSolvConvFails", Lib::Ida);
    check(IDAGetNumLinIters(mem, &s.lin_iters), "IDAGetNumLinIters", Lib::Ida);
    check(IDAGetNumPrecEvals(mem, &s.prec_evals), "IDAGetNumPrecEvals", Lib::Ida);
    check(IDAGetNumPrecSolves(mem, &s.prec_solves), "IDAGetNumPrecSolves", Lib::Ida);
    check(IDAGetNumErrTestFails(mem, &s.err_test_fails), "IDAGetNumErrTestFails", Lib::Ida);
    if (roots) check(IDAGetNumGEvals(mem, &s.root_evals), "IDAGetNumGEvals", Lib::Ida);
  } else if (integrator == "cvode") {
    check(CVodeGetNumSteps(mem, &s.steps), "CVodeGetNumSteps", Lib::Cvode);
    check(CVodeGetNumRhsEvals(mem, &s.rhs_evals), "CVodeGetNumRhsEvals", Lib::Cvode);
    check(CVodeGetNumNonlinSolvIters(mem, &s.nonlin_iters), "CVodeGetNumNonlinSolvIters", Lib::Cvode);
    check(CVodeGetNumNonlinSolvConvFails(mem, &s.nonlin_fails), "CVodeGetNumNonlinSolvConvFails", Lib::Cvode);
    check(CVodeGetNumLinIters(mem, &s.lin_iters), "CVodeGetNumLinIters", Lib::Cvode);
    check(CVodeGetNumPrecEvals(mem, &s.prec_evals), "CVodeGetNumPrecEvals", Lib::Cvode);
    check(CVodeGetNumPrecSolves(mem, &s.prec_solves), "CVodeGetNumPrecSolves", Lib::Cvode);
    check(CVodeGetNumErrTestFails(mem, &s.err_test_fails), "CVodeGetNumErrTestFails", Lib::Cvode);
    if (roots) check(CVodeGetNumGEvals(mem, &s.root_evals), "CVodeGetNumGEvals", Lib::Cvode);
  } else {
    long fe = 0;
    check(ARKStepGetNumSteps(mem, &s.steps), "ARKStepGetNumSteps", Lib::Arkode);
    check(ARKStepGetNumRhsEvals(mem, &fe, &s.rhs_evals), "ARKStepGetNumRhsEvals", Lib::Arkode);
    check(ARKStepGetNumNonlinSolvIters(mem, &s.nonlin_iters), "ARKStepGetNumNonlinSolvIters", Lib::Arkode);
    check(ARKStepGetNumNonlinSolvConvFails(mem, &s.nonlin_fails), "ARKStepGetNumNonlinSolvConvFails", Lib::Arkode);
    check(ARKStepGetNumLinIters(mem, &s.lin_iters), "ARKStepGetNumLinIters", Lib::Arkode);
    check(ARKStepGetNumPrecEvals(mem, &s.prec_evals), "ARKStepGetNumPrecEvals", Lib::Arkode);
    check(ARKStepGetNumPrecSolves(mem, &s.prec_solves), "ARKStepGetNumPrecSolves", Lib::Arkode);
    check(ARKStepGetNumErrTestFails(mem, &s.err_test_fails), "ARKStepGetNumErrTestFails", Lib::Arkode);
    if (roots) check(ARKStepGetNumGEvals(mem, &s.root_evals), "ARKStepGetNumGEvals", Lib::Arkode);
  }
}

}  // namespace magpile::continuum
