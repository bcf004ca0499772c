// Nonlocal granular fluidity (Kamrin & Koval, PRL 108, 178301 (2012); Henann & Kamrin, PNAS 110, 6730 (2013)):
//   gamma_dot = g mu,   xi^2 d2g/dz2 = g - g_loc,   xi = A d / sqrt|mu - mu_s|,
//   g_loc = sqrt(p / (rho_s d^2)) (mu - mu_s) / (b mu)  for mu > mu_s, else 0,
// written multiplied through by |mu - mu_s| so it stays regular at mu = mu_s (kernels and constants:
// slipmodel/rheology_fluidity.hpp). On the cell grid, with the 3-point Laplacian and mirrored ends:
//   F_i = (A d / dz)^2 (g_{i-1} - 2 g_i + g_{i+1}) - |mu_i - mu_s| (g_i - g_loc,i).
// Keys: continuum.fluidity.mu_s, .b, .A.
#pragma once
#include <optional>

#include "continuum/rheology.hpp"
#include "slipmodel/rheology_fluidity.hpp"

namespace magpile::continuum {

class NonlocalRheology final : public Rheology {
 public:
  explicit NonlocalRheology(const slip::FluidityConstants& k = {}) : k_(k) {}
  std::string name() const override { return "nonlocal"; }
  double mu_s() const override { return k_.mu_s; }
  RheologyPtr with_mu_s(double mu_s) const override {
    auto k = k_;
    k.mu_s = mu_s;
    return std::make_shared<NonlocalRheology>(k);
  }
  double local_fluidity(double mu, double p, double rho_s, double d) const override;
  double fluidity_residual(const FluidityCell& c) const override;
  // The linear tridiagonal problem F = 0 (solve_fluidity).
  std::vector<double> fluidity(const std::vector<double>& mu, const std::vector<double>& p, double rho_s, double d,
                               double dz) const override;
  const slip::FluidityConstants& constants() const { return k_; }

  static void declare(ParamSchema& s);
  static RheologyPtr from_params(const Params& p);

 private:
  slip::FluidityConstants k_;
};

// Fluidity of the nonlocal model for a given mu(z_i), p(z_i) on the cell grid: a linear tridiagonal
// problem, solved with Eigen's sparse LU. dg/dz = 0 at the base; at the free surface dg/dz = 0 too, or,
// with surface_fluidity, g = g_s on the surface face (the ghost cell g_{-1} = 2 g_s - g_0): the fluidity
// that an agitated surface layer imposes on the column below it (continuum/creep_column.hpp).
std::vector<double> solve_fluidity(const slip::FluidityConstants& k, double d, double rho_s, double dz,
                                   const std::vector<double>& mu, const std::vector<double>& p,
                                   std::optional<double> surface_fluidity = std::nullopt);

}  // namespace magpile::continuum
