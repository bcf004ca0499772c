// The discrete column on PETSc: a 1D DMDA (kDof = 3 unknowns per cell, stencil width 1) distributed over
// the ranks of PETSC_COMM_WORLD, the right-hand side of flow_model.hpp evaluated on ghosted local arrays,
// and the preconditioner every SUNDIALS integrator uses: block Jacobi over ranks, each block the exact
// local Jacobian a M - b df/dy (finite differences with a 9-colour stencil colouring) factored by Eigen's
// sparse LU. On one rank it is the exact Newton matrix, so the Krylov solver converges in ~1 iteration;
// on several ranks the Krylov iterations recover the couplings between blocks, and the answer is the
// same to the solver tolerances.
// Feeding (spec.feeding()): the column height H is one more unknown, held after the cells on the last rank
// (the global vector is then a plain MPI Vec whose owned cells alias a DMDA vector; a scatter to rank 0
// reads the cells in natural order, then H). Its block-Jacobi row is exact (dH/dt = feed - q/upstream is
// linear in v); its column is differenced on the last rank and dropped elsewhere, and the advection speed
// dH/dt is frozen within the preconditioner (a rank-one coupling the Krylov iterations recover).
#pragma once
#include <functional>
#include <memory>
#include <vector>

#include <petscdmda.h>

#include "continuum/flow_model.hpp"

namespace magpile::continuum {

class FlowSystem {
 public:
  explicit FlowSystem(const FlowSpec& spec);
  ~FlowSystem();
  FlowSystem(const FlowSystem&) = delete;
  FlowSystem& operator=(const FlowSystem&) = delete;

  const FlowSpec& spec() const { return spec_; }
  DM dm() const { return da_; }
  long xs() const { return xs_; }
  long xm() const { return xm_; }
  const std::vector<double>& mass(bool dae) const { return dae ? mass_dae_ : mass_ode_; }
  bool owns_height() const { return owns_h_; }
  long owned_size() const { return kDof * xm_ + (owns_h_ ? 1 : 0); }

  Vec create_global() const;
  // Sets the owned part of a global vector to value(cell, dof); the height unknown of a feeding run is
  // value(cells, 0).
  void fill_owned(Vec v, const std::function<double(long cell, int dof)>& value) const;
  // Ghosted copy of a global vector (values of cells gxs .. gxs + gxm - 1); returns the column height H
  // (the unknown when feeding, else spec().col.H) on every rank.
  double ghosted(Vec global, std::vector<double>& yg) const;
  double height(Vec global) const;  // collective
  // f(t, y) of M dy/dt = f into the owned part of `out`.
  void rhs(double t, Vec y, Vec out);
  // Hdot: dH/dt of the state (feeding; collective: the flux is a global sum), used by rhs_local.
  double height_rate(const std::vector<double>& yg, double H) const;
  void rhs_local(double t, const std::vector<double>& yg, double H, double Hdot, std::vector<double>& f) const;

  // Preconditioner: jacobian() evaluates df/dy at (t, y); factor() forms and factors a M - b df/dy;
  // solve() applies its inverse to r (times M first if premultiply).
  void jacobian(double t, Vec y, bool dae);
  void factor(double a, double b, bool dae);
  void solve(Vec r, Vec z, bool premultiply_mass, bool dae) const;
  long jacobian_evals() const { return jac_evals_; }

  // Root functions for events: [0] min over faces of mu_s - |tau|/p, [1] max |v| - v_arrest,
  // [2 + k] mu_s - |tau|/p at the layer boundary z_k = (k + 1) d. Global values on every rank.
  int num_roots() const { return 2 + static_cast<int>(layers_.size()); }
  void roots(double t, Vec y, double v_arrest, double* out) const;
  double layer_depth(int k) const { return layers_[k]; }
  // Static hold (flow_model.hpp): while held, root [0] and the layer roots are the static margin per unit
  // depth, M(z) / (phi rho g z) of column_static with the elastic stress, over min_depth <= z <= H.
  bool held() const { return held_; }
  void set_held(bool h);
  // Depth of the most over-stressed face (held: the smallest static margin) and of the largest shear rate (global).
  void critical_depths(double t, Vec y, double& most_stressed, double& max_shear) const;

 private:
  FlowSpec spec_;
  DM da_ = nullptr;
  Vec local_ = nullptr, da_global_ = nullptr;  // da_global_: aliases the cells of a feeding vector
  bool owns_h_ = false, held_ = false;
  int h_rank_ = 0;
  long xs_ = 0, xm_ = 0, gxs_ = 0, gxm_ = 0;
  std::vector<double> mass_dae_, mass_ode_, layers_;
  mutable std::vector<double> last_sign_;  // of each root function, for exact zeros (roots())
  struct Lu;
  std::unique_ptr<Lu> lu_;
  long jac_evals_ = 0;
};

}  // namespace magpile::continuum
