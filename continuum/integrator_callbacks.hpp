// The SUNDIALS callbacks shared by the integrators (integrator_*.cpp): each forwards to FlowSystem, and
// none lets an exception cross SUNDIALS' C frames.
#pragma once
#include <exception>
#include <iostream>

#include <nvector/nvector_petsc.h>

#include "continuum/flow_system.hpp"

namespace magpile::continuum {

struct CallbackData {
  FlowSystem* sys = nullptr;
  double v_arrest = 0;
};

inline Vec petsc(N_Vector n) { return N_VGetVector_Petsc(n); }

// A failure inside a callback is reported and returned as SUNDIALS' non-recoverable -1.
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
int finite_or_retry(Vec v);

// The ODE form (CVODE, ARKStep): dy/dt = M^-1 f, preconditioner P = I - gamma M^-1 df/dy.
int ode_rhs(double t, N_Vector y, N_Vector ydot, void* u);
int ode_psetup(double t, N_Vector y, N_Vector fy, int jok, int* jcur, double gamma, void* u);
int ode_psolve(double t, N_Vector y, N_Vector fy, N_Vector r, N_Vector z, double gamma, double delta, int lr, void* u);
int ode_root(double t, N_Vector y, double* g, void* u);

}  // namespace magpile::continuum
