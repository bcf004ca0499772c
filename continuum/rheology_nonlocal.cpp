#include "continuum/rheology_nonlocal.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

#include "core/errors.hpp"
#include "core/params.hpp"

namespace magpile::continuum {

double NonlocalRheology::local_fluidity(double mu, double p, double rho_s, double d) const {
  return slip::local_fluidity(k_, mu, p, rho_s, d);
}

double NonlocalRheology::fluidity_residual(const FluidityCell& c) const {
  const double A2 = k_.A * k_.A * c.d * c.d / (c.dz * c.dz);
  return A2 * (c.g_up - 2 * c.g + c.g_down) -
         slip::yield_distance(k_, c.mu) * (c.g - (c.held ? 0.0 : local_fluidity(c.mu, c.p, c.rho_s, c.d)));
}

std::vector<double> NonlocalRheology::fluidity(const std::vector<double>& mu, const std::vector<double>& p, double rho_s,
                                               double d, double dz) const {
  return solve_fluidity(k_, d, rho_s, dz, mu, p);
}

void NonlocalRheology::declare(ParamSchema& s) {
  s.real("continuum.fluidity.mu_s", 0.3819, "1", 0, 10, "static friction coefficient mu_s (glass beads)", "Henann & Kamrin 2013")
      .real("continuum.fluidity.b", 0.9377, "1", 0, 100, "rate coefficient b of g_loc", "Henann & Kamrin 2013", true)
      .real("continuum.fluidity.A", 0.48, "1", 0, 100, "nonlocal amplitude A of xi = A d / sqrt|mu - mu_s|", "Henann & Kamrin 2013");
}

RheologyPtr NonlocalRheology::from_params(const Params& p) {
  slip::FluidityConstants k;
  k.mu_s = p.real("continuum.fluidity.mu_s");
  k.b = p.real("continuum.fluidity.b");
  k.A = p.real("continuum.fluidity.A");
  return std::make_shared<NonlocalRheology>(k);
}

std::vector<double> solve_fluidity(const slip::FluidityConstants& k, double d, double rho_s, double dz,
                                   const std::vector<double>& mu, const std::vector<double>& p,
                                   std::optional<double> surface_fluidity) {
  const int n = static_cast<int>(mu.size());
  if (n < 2 || p.size() != mu.size()) throw InputError("solve_fluidity: need >= 2 cells and matching mu, p");
  const double A2 = k.A * k.A * d * d / (dz * dz);
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd rhs(n);
  for (int i = 0; i < n; ++i) {
    const double dm = slip::yield_distance(k, mu[i]);
    const int nb = (i > 0) + (i < n - 1);  // Neumann ends: the mirrored neighbour cancels
    t.emplace_back(i, i, -A2 * nb - dm);
    if (i > 0) t.emplace_back(i, i - 1, A2);
    if (i < n - 1) t.emplace_back(i, i + 1, A2);
    rhs[i] = -dm * slip::local_fluidity(k, mu[i], p[i], rho_s, d);
  }
  if (surface_fluidity) {  // ghost g_{-1} = 2 g_s - g_0 in row 0: one more -A2 on the diagonal, 2 A2 g_s moved right
    t.emplace_back(0, 0, -2 * A2);
    rhs[0] -= 2 * A2 * *surface_fluidity;
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(A);
  if (lu.info() != Eigen::Success) throw RunError("solve_fluidity: sparse LU failed");
  const Eigen::VectorXd g = lu.solve(rhs);
  return {g.data(), g.data() + n};
}

}  // namespace magpile::continuum
