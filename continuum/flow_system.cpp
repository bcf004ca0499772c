#include "continuum/flow_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include "continuum/check.hpp"
#include "core/errors.hpp"

namespace magpile::continuum {

struct FlowSystem::Lu {
  std::vector<Eigen::Triplet<double>> jac;  // df/dy of the local block
  Eigen::SparseMatrix<double> A;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  bool analysed = false;
};

FlowSystem::FlowSystem(const FlowSpec& spec) : spec_(spec), lu_(std::make_unique<Lu>()) {
  validate(spec_);
  int size = 1;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (spec_.cells < 2 * size)
    throw InputError("continuum.cells = " + std::to_string(spec_.cells) + ": need at least 2 cells per MPI rank (" +
                     std::to_string(size) + " ranks)");
  check(DMDACreate1d(PETSC_COMM_WORLD, DM_BOUNDARY_GHOSTED, spec_.cells, kDof, 1, nullptr, &da_), "DMDACreate1d", Lib::Petsc);
  check(DMSetUp(da_), "DMSetUp", Lib::Petsc);
  PetscInt xs, xm, gxs, gxm;
  check(DMDAGetCorners(da_, &xs, nullptr, nullptr, &xm, nullptr, nullptr), "DMDAGetCorners", Lib::Petsc);
  check(DMDAGetGhostCorners(da_, &gxs, nullptr, nullptr, &gxm, nullptr, nullptr), "DMDAGetGhostCorners", Lib::Petsc);
  xs_ = xs; xm_ = xm; gxs_ = gxs; gxm_ = gxm;
  check(DMCreateLocalVector(da_, &local_), "DMCreateLocalVector", Lib::Petsc);
  if (spec_.feeding()) {
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    h_rank_ = size - 1;
    owns_h_ = rank == h_rank_;
    check(DMCreateGlobalVector(da_, &da_global_), "DMCreateGlobalVector", Lib::Petsc);
  }
  mass_dae_.assign(owned_size(), 1.0);  // the height row (feeding) is dH/dt = ...
  mass_ode_.assign(owned_size(), 1.0);
  flow_mass(spec_, xs_, xm_, true, mass_dae_.data());
  flow_mass(spec_, xs_, xm_, false, mass_ode_.data());
  for (int k = 1; k * spec_.col.d < spec_.col.H * (1 - 1e-9); ++k) layers_.push_back(k * spec_.col.d);
  last_sign_.assign(2 + layers_.size(), 1.0);
}

FlowSystem::~FlowSystem() {
  if (da_global_) VecDestroy(&da_global_);
  if (local_) VecDestroy(&local_);
  if (da_) DMDestroy(&da_);
}

Vec FlowSystem::create_global() const {
  Vec v = nullptr;
  if (!spec_.feeding()) {
    check(DMCreateGlobalVector(da_, &v), "DMCreateGlobalVector", Lib::Petsc);
    return v;
  }
  check(VecCreateMPI(PETSC_COMM_WORLD, static_cast<PetscInt>(owned_size()), PETSC_DETERMINE, &v), "VecCreateMPI", Lib::Petsc);
  return v;
}

void FlowSystem::fill_owned(Vec v, const std::function<double(long cell, int dof)>& value) const {
  PetscScalar* a = nullptr;
  check(VecGetArray(v, &a), "VecGetArray", Lib::Petsc);
  for (long i = 0; i < xm_; ++i)
    for (int q = 0; q < kDof; ++q) a[kDof * i + q] = value(xs_ + i, q);
  if (owns_h_) a[kDof * xm_] = value(spec_.cells, 0);
  check(VecRestoreArray(v, &a), "VecRestoreArray", Lib::Petsc);
}

double FlowSystem::height(Vec global) const {
  if (!spec_.feeding()) return spec_.col.H;
  double H = 0;
  if (owns_h_) {
    const PetscScalar* a = nullptr;
    check(VecGetArrayRead(global, &a), "VecGetArrayRead", Lib::Petsc);
    H = a[kDof * xm_];
    check(VecRestoreArrayRead(global, &a), "VecRestoreArrayRead", Lib::Petsc);
  }
  MPI_Bcast(&H, 1, MPI_DOUBLE, h_rank_, PETSC_COMM_WORLD);
  return H;
}

double FlowSystem::ghosted(Vec global, std::vector<double>& yg) const {
  Vec cells = global;
  const PetscScalar* ga = nullptr;
  if (spec_.feeding()) {  // the owned cells come first in the feeding vector: alias them as a DMDA vector
    check(VecGetArrayRead(global, &ga), "VecGetArrayRead", Lib::Petsc);
    check(VecPlaceArray(da_global_, ga), "VecPlaceArray", Lib::Petsc);
    cells = da_global_;
  }
  check(DMGlobalToLocalBegin(da_, cells, INSERT_VALUES, local_), "DMGlobalToLocalBegin", Lib::Petsc);
  check(DMGlobalToLocalEnd(da_, cells, INSERT_VALUES, local_), "DMGlobalToLocalEnd", Lib::Petsc);
  if (spec_.feeding()) {
    check(VecResetArray(da_global_), "VecResetArray", Lib::Petsc);
    check(VecRestoreArrayRead(global, &ga), "VecRestoreArrayRead", Lib::Petsc);
  }
  const PetscScalar* a = nullptr;
  check(VecGetArrayRead(local_, &a), "VecGetArrayRead", Lib::Petsc);
  yg.assign(a, a + kDof * gxm_);
  check(VecRestoreArrayRead(local_, &a), "VecRestoreArrayRead", Lib::Petsc);
  return height(global);
}

double FlowSystem::height_rate(const std::vector<double>& yg, double H) const {
  if (!spec_.feeding()) return 0.0;
  double q_loc = 0, q = 0;
  for (long i = xs_; i < xs_ + xm_; ++i) q_loc += yg[kDof * (i - gxs_) + kV];
  q_loc *= H / spec_.cells;
  MPI_Allreduce(&q_loc, &q, 1, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  return spec_.feed_rate - q / spec_.feed_upstream;
}

void FlowSystem::rhs_local(double t, const std::vector<double>& yg, double H, double Hdot, std::vector<double>& f) const {
  f.resize(owned_size());
  if (!spec_.feeding()) return flow_rhs(spec_, t, yg.data(), gxs_, xs_, xm_, f.data(), 0.0, held_);
  flow_rhs(spec_.at_height(H), t, yg.data(), gxs_, xs_, xm_, f.data(), Hdot, held_);
  if (owns_h_) f[kDof * xm_] = Hdot;
}

void FlowSystem::rhs(double t, Vec y, Vec out) {
  std::vector<double> yg, f;
  const double H = ghosted(y, yg);
  rhs_local(t, yg, H, height_rate(yg, H), f);
  PetscScalar* o = nullptr;
  check(VecGetArray(out, &o), "VecGetArray", Lib::Petsc);
  std::copy(f.begin(), f.end(), o);
  check(VecRestoreArray(out, &o), "VecRestoreArray", Lib::Petsc);
}

void FlowSystem::jacobian(double t, Vec y, bool dae) {
  (void)dae;
  std::vector<double> yg, f0, f1;
  const double H = ghosted(y, yg);
  const double Hdot = height_rate(yg, H);  // frozen below
  rhs_local(t, yg, H, Hdot, f0);
  const double typ[kDof] = {1e-3 * spec_.velocity_scale(), 1e-3 * spec_.col.unit_stress() * spec_.col.d,
                            1e-3 * spec_.fluidity_scale()};
  auto& J = lu_->jac;
  J.clear();
  for (int colour = 0; colour < 3; ++colour)
    for (int q = 0; q < kDof; ++q) {
      std::vector<double> yp = yg;
      std::vector<double> h(xm_, 0.0);
      for (long j = xs_; j < xs_ + xm_; ++j)
        if (j % 3 == colour) {
          double& yj = yp[kDof * (j - gxs_) + q];
          h[j - xs_] = 1.5e-8 * std::max(std::fabs(yj), typ[q]);
          yj += h[j - xs_];
        }
      rhs_local(t, yp, H, Hdot, f1);
      for (long i = xs_; i < xs_ + xm_; ++i)
        for (long j = std::max(i - 1, xs_); j <= std::min(i + 1, xs_ + xm_ - 1); ++j)
          if (j % 3 == colour)
            for (int r = 0; r < kDof; ++r) {
              const double d = (f1[kDof * (i - xs_) + r] - f0[kDof * (i - xs_) + r]) / h[j - xs_];
              if (d != 0.0)
                J.emplace_back(static_cast<int>(kDof * (i - xs_) + r), static_cast<int>(kDof * (j - xs_) + q), d);
            }
    }
  if (owns_h_) {
    const int row = static_cast<int>(kDof * xm_);
    const double hH = 1.5e-8 * std::max(H, spec_.col.d);
    rhs_local(t, yg, H + hH, Hdot, f1);
    for (int r = 0; r < row; ++r)
      if (const double d = (f1[r] - f0[r]) / hH; d != 0.0) J.emplace_back(r, row, d);
    // dH/dt = feed - (H/N) sum v / upstream, exactly.
    for (long j = 0; j < xm_; ++j) J.emplace_back(row, static_cast<int>(kDof * j + kV), -H / spec_.cells / spec_.feed_upstream);
    J.emplace_back(row, row, -(spec_.feed_rate - Hdot) / H);
  }
  ++jac_evals_;
}

void FlowSystem::factor(double a, double b, bool dae) {
  const int n = static_cast<int>(owned_size());
  const auto& m = mass(dae);
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(lu_->jac.size() + n);
  for (const auto& e : lu_->jac) t.emplace_back(e.row(), e.col(), -b * e.value());
  // Every diagonal entry is stored (possibly 0) so that the sparsity pattern never changes.
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, a * m[i]);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  if (!lu_->analysed || A.nonZeros() != lu_->A.nonZeros()) {
    lu_->lu.analyzePattern(A);
    lu_->analysed = true;
  }
  lu_->A = std::move(A);
  lu_->lu.factorize(lu_->A);
  if (lu_->lu.info() != Eigen::Success) throw RunError("preconditioner: sparse LU factorisation failed");
}

void FlowSystem::solve(Vec r, Vec z, bool premultiply_mass, bool dae) const {
  const int n = static_cast<int>(owned_size());
  const PetscScalar* ra = nullptr;
  check(VecGetArrayRead(r, &ra), "VecGetArrayRead", Lib::Petsc);
  Eigen::VectorXd b(n);
  const auto& m = mass(dae);
  for (int i = 0; i < n; ++i) b[i] = premultiply_mass ? m[i] * ra[i] : ra[i];
  check(VecRestoreArrayRead(r, &ra), "VecRestoreArrayRead", Lib::Petsc);
  const Eigen::VectorXd x = lu_->lu.solve(b);
  PetscScalar* za = nullptr;
  check(VecGetArray(z, &za), "VecGetArray", Lib::Petsc);
  for (int i = 0; i < n; ++i) za[i] = x[i];
  check(VecRestoreArray(z, &za), "VecRestoreArray", Lib::Petsc);
}

void FlowSystem::set_held(bool h) {
  held_ = h;
  std::fill(last_sign_.begin(), last_sign_.end(), h ? 1.0 : -1.0);
}

namespace {
// Static margin per unit depth at depth z for a shear stress tau (column_static's M(z) with the actual stress).
double static_margin_rate(const ColumnSpec& c, double z, double alpha, double tau) {
  const double sn = c.sigma_n(z, alpha);
  return (c.mu * sn + c.cohesion(sn) + c.wall_stress(z, alpha) - std::fabs(tau)) / (c.unit_stress() * z);
}
}  // namespace

void FlowSystem::roots(double t, Vec y, double v_arrest, double* out) const {
  std::vector<double> yg;
  const double H = ghosted(y, yg);
  const FlowSpec s = spec_.feeding() ? spec_.at_height(H) : spec_;
  const double a = s.alpha(t), mus = s.mu_yield(), dz = s.dz();
  auto tau = [&](long j) { return j < 0 ? 0.0 : yg[kDof * (j - gxs_) + kTau]; };
  double local_min = 1e300, local_vmax = 0;
  for (long i = xs_; i < xs_ + xm_; ++i) {
    const double zf = s.z_face(static_cast<int>(i));
    if (!held_) local_min = std::min(local_min, mus - std::fabs(tau(i)) / s.pressure(zf, a));
    else if (zf >= s.hold.min_depth * (1 - 1e-12)) local_min = std::min(local_min, static_margin_rate(s.hold, zf, a, tau(i)));
    local_vmax = std::max(local_vmax, std::fabs(yg[kDof * (i - gxs_) + kV]));
  }
  const int K = static_cast<int>(layers_.size());
  std::vector<double> layer(K, 0.0);
  for (int k = 0; k < K; ++k) {
    const double z = layers_[k];
    const long j = std::min<long>(static_cast<long>(std::ceil(z / dz)) - 1, spec_.cells - 1);  // face j at or below z
    if (j < xs_ || j >= xs_ + xm_) continue;
    const double zu = j == 0 ? 0.0 : s.z_face(static_cast<int>(j - 1)), zl = s.z_face(static_cast<int>(j));
    // A layer below the base of a fed column that has shrunk reads the base (continuous as H passes it).
    const double w = std::min((z - zu) / (zl - zu), 1.0);
    const double tz = (1 - w) * tau(j - 1) + w * tau(j), zz = std::min(z, s.col.H);
    layer[k] = held_ ? static_margin_rate(s.hold, zz, a, tz) : mus - std::fabs(tz) / s.pressure(zz, a);
  }
  double gmin = 0, gvmax = 0;
  MPI_Allreduce(&local_min, &gmin, 1, MPI_DOUBLE, MPI_MIN, PETSC_COMM_WORLD);
  MPI_Allreduce(&local_vmax, &gvmax, 1, MPI_DOUBLE, MPI_MAX, PETSC_COMM_WORLD);
  if (K > 0) MPI_Allreduce(layer.data(), out + 2, K, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  out[0] = gmin;
  out[1] = gvmax - v_arrest;
  // A margin is a difference of O(mu_s) numbers, so it rounds to exactly 0 on a plateau of states. IDA
  // treats a root function that is 0 both at a root and just after it as an error (CLOSERT), so an exact 0
  // keeps the sign it last had: the crossing is then reported as soon as the rounded value changes sign.
  for (int k = 0; k < 2 + K; ++k) {
    if (out[k] == 0.0) out[k] = last_sign_[k] * 1e-14;  // far above denormals, which upset IDA's secant steps
    else last_sign_[k] = out[k] > 0 ? 1.0 : -1.0;
  }
}

void FlowSystem::critical_depths(double t, Vec y, double& most_stressed, double& max_shear) const {
  std::vector<double> yg;
  const double H = ghosted(y, yg);
  const FlowSpec sp = spec_.feeding() ? spec_.at_height(H) : spec_;
  const double a = sp.alpha(t);
  struct { double v; int i; } s_loc{-1e300, 0}, g_loc{-1e300, 0}, s_glob{}, g_glob{};
  for (long i = xs_; i < xs_ + xm_; ++i) {
    const double zf = sp.z_face(static_cast<int>(i)), tf = yg[kDof * (i - gxs_) + kTau];
    double ratio = std::fabs(tf) / sp.pressure(zf, a);
    if (held_) ratio = zf >= sp.hold.min_depth * (1 - 1e-12) ? -static_margin_rate(sp.hold, zf, a, tf) : -1e300;
    if (ratio > s_loc.v) s_loc = {ratio, static_cast<int>(i)};
    const double vl = i + 1 < spec_.cells ? yg[kDof * (i + 1 - gxs_) + kV] : 0.0;
    const double shear = std::fabs(yg[kDof * (i - gxs_) + kV] - vl);
    if (shear > g_loc.v) g_loc = {shear, static_cast<int>(i)};
  }
  MPI_Allreduce(&s_loc, &s_glob, 1, MPI_DOUBLE_INT, MPI_MAXLOC, PETSC_COMM_WORLD);
  MPI_Allreduce(&g_loc, &g_glob, 1, MPI_DOUBLE_INT, MPI_MAXLOC, PETSC_COMM_WORLD);
  most_stressed = sp.z_face(s_glob.i);
  max_shear = sp.z_face(g_glob.i);
}

}  // namespace magpile::continuum
