#include "continuum/rheology_mui.hpp"

#include "core/errors.hpp"
#include "core/params.hpp"

namespace magpile::continuum {

double MuIRheology::local_fluidity(double mu, double p, double rho_s, double d) const {
  return slip::mui_fluidity(k_, mu, p, rho_s, d);
}

void MuIRheology::validate() const {
  if (!(k_.mu_2 > k_.mu_s))
    throw InputError("continuum.mui.mu_2 = " + std::to_string(k_.mu_2) + ": must exceed continuum.mui.mu_s");
}

void MuIRheology::declare(ParamSchema& s) {
  s.real("continuum.mui.mu_s", 0.38186, "1", 0, 10, "mu(I): static friction tan 20.9 deg", "Jop et al. 2006")
      .real("continuum.mui.mu_2", 0.64322, "1", 0, 10, "mu(I): limiting friction tan 32.76 deg", "Jop et al. 2006")
      .real("continuum.mui.I0", 0.279, "1", 0, 100, "mu(I): inertial number scale I_0", "Jop et al. 2006", true);
}

RheologyPtr MuIRheology::from_params(const Params& p) {
  return std::make_shared<MuIRheology>(
      slip::MuIConstants{p.real("continuum.mui.mu_s"), p.real("continuum.mui.mu_2"), p.real("continuum.mui.I0")});
}

}  // namespace magpile::continuum
