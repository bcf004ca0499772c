// The time integrators of the dynamic column (flow_solver.hpp) behind one interface, so that run_flow reads
// the same whichever SUNDIALS package advances it:
//   ida    (integrator_ida.cpp):    the DAE form, the fluidity row algebraic; consistent initial fluidity from
//                                   IDACalcIC (Hindmarsh et al., ACM TOMS 31, 363 (2005));
//   cvode  (integrator_cvode.cpp):  the ODE (relaxation) form with variable-order BDF (same reference);
//   arkode (integrator_arkode.cpp): the ODE form with ARKStep's ESDIRK methods (Reynolds et al., ACM TOMS 49,
//                                   19 (2023)).
// Each class creates and owns its SUNDIALS memory (freed in its destructor), sets the tolerances, the Krylov
// solver with the block-Jacobi preconditioner of FlowSystem, and the root functions, and reports its
// counters as SolverStats. Every SUNDIALS return code goes through continuum/check.hpp. The choice stays a
// run-time keyword (continuum.integrator), looked up in one registry (integrator_registry.cpp) that the
// parameter schema's choice list and validate(SolverOptions) read: a new integrator is its own file plus
// one registry line (docs/continuum.md, "Adding a rheology or an integrator").
#pragma once
#include <memory>
#include <string>
#include <vector>

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_nvector.h>

#include "continuum/flow_solver.hpp"

namespace magpile::continuum {

class FlowSystem;

// What an integrator is built from. The state, the tolerance vector and the linear solver belong to the
// caller and outlive the integrator; the state is advanced in place.
struct IntegratorSetup {
  FlowSystem* sys = nullptr;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;     // state at t = 0 in, the solution out
  N_Vector atol = nullptr;  // absolute tolerance per unknown
  SUNLinearSolver ls = nullptr;
  double rtol = 0;
  long max_steps = 0;
  int nroots = 0;     // root functions of FlowSystem::roots (0: no events)
  double v_arrest = 0;
  double t_ic = 0;    // the fastest physical time: a DAE's initial-condition solve scales its trial step with it
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Advance towards tout; tret is the time reached. True when a root function crossed zero at tret.
  virtual bool advance(double tout, double& tret) = 0;
  virtual void root_info(int* found) = 0;  // sign of each root function's crossing at the last root return
  // Restart at t from the current state (the right-hand side jumped: the static hold switched).
  virtual void reinit(double t) = 0;
  virtual long steps() const = 0;
  // Counters since the last (re)initialisation; jac_evals and wall_s are the caller's.
  virtual SolverStats stats() const = 0;
};

struct IntegratorEntry {
  std::string name, doc;
  std::unique_ptr<Integrator> (*make)(const IntegratorSetup&);
};
// Every integrator, in the order of the continuum.integrator choice list (the first is the default).
const std::vector<IntegratorEntry>& integrators();
std::vector<std::string> integrator_names();
// InputError naming continuum.integrator if `name` is not registered.
const IntegratorEntry& find_integrator(const std::string& name);

// The Krylov solvers continuum.linear_solver can name (left-preconditioned, subspace kKrylovDim).
std::vector<std::string> linear_solver_names();
SUNLinearSolver make_linear_solver(const std::string& name, N_Vector y, SUNContext ctx);

}  // namespace magpile::continuum
