// Time integration of the dynamic column (equations in flow_model.hpp) with SUNDIALS on PETSc vectors
// (N_Vector_Petsc over the DMDA of flow_system.hpp), so a column runs on any number of MPI ranks.
//   integrator "ida":    the DAE form (v, tau differential; the elliptic fluidity equation algebraic),
//                        consistent initial fluidity from IDACalcIC;
//   integrator "cvode":  the ODE (relaxation) form with BDF;
//   integrator "arkode": the same ODE form with ARKStep's implicit (DIRK) methods
// (one class each behind continuum/integrator.hpp, chosen at run time by name).
// Newton iterations with a Krylov solver (spgmr, spfgmr, spbcgs, sptfqmr) preconditioned by the block-Jacobi
// exact local Jacobian. Root-finding records events: failure onset / restabilisation (the smallest margin
// mu_s - |tau|/p over the faces crosses zero), arrest / motion onset (max |v| crosses v_arrest), and the
// failure front crossing each layer boundary z_k = k d (the margin there crosses zero).
// Expected answers: a column at rest below its yield angle stays at rest; tilted at a constant rate w
// from a0 (no walls) it fails at t* = (a_y - a0) / w with tan a_y = mu_s + c / (phi rho g H cos a_y) (the
// closed form of column_static with mu = mu_s), at the base for load-independent cohesion; at a fixed tilt
// above yield it relaxes to steady_profile().
#pragma once
#include <string>
#include <vector>

#include "continuum/flow_model.hpp"

namespace magpile::continuum {

struct SolverOptions {
  std::string integrator = "ida";       // a name of integrators() (integrator.hpp): ida | cvode | arkode
  std::string linear_solver = "spgmr";  // a name of linear_solver_names(): spgmr | spfgmr | spbcgs | sptfqmr
  double rtol = 1e-8;
  double atol = 1e-10;  // scaled by sqrt(g d), phi rho g d and sqrt(g/d) for v, tau and g
  long max_steps = 100000;
  double t_end = 1.0;
  int outputs = 10;  // profiles stored at t_end * k / outputs, k = 0..outputs
  std::vector<double> output_times;  // if not empty: profiles stored at these times (increasing, in (0, t_end]) instead
  double v_arrest = 1e-4;
  bool progress = false;
  bool events = true;
};

struct Event {
  double t = 0, depth = 0, alpha = 0, duration = 0;
  double alpha_start = 0;  // arrest: the angle at the motion onset (alpha_m; alpha is then alpha_r)
  double height = 0;       // column height H at the event (changes when feeding)
  std::string kind;  // failure_onset, restabilised, arrest, motion_onset, front_yield, front_heal
};

struct SolverStats {
  long steps = 0, rhs_evals = 0, nonlin_iters = 0, nonlin_fails = 0, lin_iters = 0, prec_evals = 0,
       prec_solves = 0, root_evals = 0, err_test_fails = 0, jac_evals = 0;
  double wall_s = 0;
  SolverStats& operator+=(const SolverStats& o);  // counters only (a re-initialised integrator restarts them)
};

struct FlowResult {
  std::vector<double> times, alpha, height;      // output times, the tilt and the column height there
  std::vector<std::vector<double>> v, tau, g;    // [output][cell] (rank 0 only)
  std::vector<double> z_cell, z_face;            // at the initial height (feeding: scale by height[k] / height[0])
  std::vector<Event> events;
  SolverStats stats;
  int ranks = 1;
};

void validate(const SolverOptions& o);
// Collective over PETSC_COMM_WORLD; profiles are complete on rank 0. init: optional kDof-interleaved
// initial state (default: rest_state at alpha0); when feeding, the initial height col.H follows it.
FlowResult run_flow(const FlowSpec& spec, const SolverOptions& opts, const std::vector<double>* init = nullptr);

}  // namespace magpile::continuum
