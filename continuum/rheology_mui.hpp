// Local mu(I) rheology (GDR MiDi, EPJE 14, 341 (2004); Jop, Forterre & Pouliquen, Nature 441, 727 (2006)):
//   mu(I) = mu_s + (mu_2 - mu_s) / (I_0 / I + 1),  I = gamma_dot d / sqrt(p / rho_s),
// inverted I(mu) = I_0 (mu - mu_s) / (mu_2 - mu), so the fluidity is g_loc = I(mu) sqrt(p / rho_s) / (d mu)
// (continued linearly near mu_2: slipmodel/rheology_fluidity.hpp). Local: F_i = g_loc,i - g_i.
// Keys: continuum.mui.mu_s, .mu_2, .I0.
#pragma once
#include "continuum/rheology.hpp"
#include "slipmodel/rheology_fluidity.hpp"

namespace magpile::continuum {

class MuIRheology final : public LocalRheology {
 public:
  explicit MuIRheology(const slip::MuIConstants& k = {}) : k_(k) {}
  std::string name() const override { return "mu_i"; }
  double mu_s() const override { return k_.mu_s; }
  RheologyPtr with_mu_s(double mu_s) const override {
    auto k = k_;
    k.mu_s = mu_s;
    return std::make_shared<MuIRheology>(k);
  }
  double local_fluidity(double mu, double p, double rho_s, double d) const override;
  void validate() const override;  // mu_2 > mu_s
  const slip::MuIConstants& constants() const { return k_; }

  static void declare(ParamSchema& s);
  static RheologyPtr from_params(const Params& p);

 private:
  slip::MuIConstants k_;
};

}  // namespace magpile::continuum
