#include "continuum/integrator_callbacks.hpp"

#include <cmath>

#include "continuum/check.hpp"

namespace magpile::continuum {

int finite_or_retry(Vec v) {
  PetscReal n = 0;
  check(VecNorm(v, NORM_INFINITY, &n), "VecNorm", Lib::Petsc);
  return std::isfinite(n) ? 0 : 1;
}

int ode_rhs(double t, N_Vector y, N_Vector ydot, void* u) {
  return guarded([&] {
    auto* c = static_cast<CallbackData*>(u);
    c->sys->rhs(t, petsc(y), petsc(ydot));
    const auto& m = c->sys->mass(false);
    PetscScalar* a = nullptr;
    check(VecGetArray(petsc(ydot), &a), "VecGetArray", Lib::Petsc);
    for (std::size_t i = 0; i < m.size(); ++i) a[i] /= m[i];
    check(VecRestoreArray(petsc(ydot), &a), "VecRestoreArray", Lib::Petsc);
    return finite_or_retry(petsc(ydot));
  });
}

// P^-1 r = (M - gamma df/dy)^-1 M r.
int ode_psetup(double t, N_Vector y, N_Vector, int jok, int* jcur, double gamma, void* u) {
  return guarded([&] {
    auto* c = static_cast<CallbackData*>(u);
    if (!jok) c->sys->jacobian(t, petsc(y), false);
    *jcur = !jok;
    c->sys->factor(1.0, gamma, false);
    return 0;
  });
}

int ode_psolve(double, N_Vector, N_Vector, N_Vector r, N_Vector z, double, double, int, void* u) {
  return guarded([&] {
    static_cast<CallbackData*>(u)->sys->solve(petsc(r), petsc(z), true, false);
    return 0;
  });
}

int ode_root(double t, N_Vector y, double* g, void* u) {
  return guarded([&] {
    auto* c = static_cast<CallbackData*>(u);
    c->sys->roots(t, petsc(y), c->v_arrest, g);
    return 0;
  });
}

}  // namespace magpile::continuum
