// The integrators continuum.integrator can name, and the Krylov solvers of continuum.linear_solver: one
// line each (integrator.hpp). Each factory is defined in its integrator's file.
#include <sunlinsol/sunlinsol_spbcgs.h>
#include <sunlinsol/sunlinsol_spfgmr.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunlinsol/sunlinsol_sptfqmr.h>

#include "continuum/check.hpp"
#include "continuum/integrator.hpp"
#include "core/errors.hpp"

namespace magpile::continuum {

std::unique_ptr<Integrator> make_ida_integrator(const IntegratorSetup& s);
std::unique_ptr<Integrator> make_cvode_integrator(const IntegratorSetup& s);
std::unique_ptr<Integrator> make_arkode_integrator(const IntegratorSetup& s);

const std::vector<IntegratorEntry>& integrators() {
  static const std::vector<IntegratorEntry> list = {
      {"ida", "DAE", &make_ida_integrator},
      {"cvode", "BDF", &make_cvode_integrator},
      {"arkode", "DIRK", &make_arkode_integrator},
  };
  return list;
}

std::vector<std::string> integrator_names() {
  std::vector<std::string> n;
  for (const auto& e : integrators()) n.push_back(e.name);
  return n;
}

namespace {
std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}
}  // namespace

const IntegratorEntry& find_integrator(const std::string& name) {
  for (const auto& e : integrators())
    if (e.name == name) return e;
  throw InputError("continuum.integrator = " + name + ": valid: " + joined(integrator_names()));
}

namespace {
// Krylov subspace size: the default (5) stalls when the integrator reuses an old preconditioner.
constexpr int kKrylovDim = 30;

struct LinearSolverEntry {
  const char* name;
  SUNLinearSolver (*make)(N_Vector, int, int, SUNContext);
  const char* call;
};
const LinearSolverEntry kLinearSolvers[] = {
    {"spgmr", &SUNLinSol_SPGMR, "SUNLinSol_SPGMR"},
    {"spfgmr", &SUNLinSol_SPFGMR, "SUNLinSol_SPFGMR"},
    {"spbcgs", &SUNLinSol_SPBCGS, "SUNLinSol_SPBCGS"},
    {"sptfqmr", &SUNLinSol_SPTFQMR, "SUNLinSol_SPTFQMR"},
};
}  // namespace

std::vector<std::string> linear_solver_names() {
  std::vector<std::string> n;
  for (const auto& e : kLinearSolvers) n.push_back(e.name);
  return n;
}

SUNLinearSolver make_linear_solver(const std::string& name, N_Vector y, SUNContext ctx) {
  for (const auto& e : kLinearSolvers)
    if (name == e.name) return checked(e.make(y, SUN_PREC_LEFT, kKrylovDim, ctx), e.call);
  throw InputError("continuum.linear_solver = " + name + ": valid: " + joined(linear_solver_names()));
}

}  // namespace magpile::continuum
