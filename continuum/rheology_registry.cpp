// The rheologies continuum.rheology can name: one line each (rheology.hpp).
#include "continuum/rheology.hpp"

#include "continuum/rheology_mui.hpp"
#include "continuum/rheology_nonlocal.hpp"
#include "core/errors.hpp"
#include "core/params.hpp"

namespace magpile::continuum {

const std::vector<RheologyEntry>& rheologies() {
  static const std::vector<RheologyEntry> list = {
      {"nonlocal", "nonlocal granular fluidity", "Kamrin & Koval 2012", &NonlocalRheology::declare, &NonlocalRheology::from_params},
      {"mu_i", "local mu(I)", "Jop et al. 2006", &MuIRheology::declare, &MuIRheology::from_params},
  };
  return list;
}

std::vector<std::string> rheology_names() {
  std::vector<std::string> n;
  for (const auto& r : rheologies()) n.push_back(r.name);
  return n;
}

RheologyPtr rheology_from_params(const Params& p) {
  const std::string& kind = p.choice("continuum.rheology");
  for (const auto& r : rheologies())
    if (r.name == kind) return r.from_params(p);
  throw InputError("continuum.rheology = " + kind + ": not a registered rheology");
}

RheologyPtr default_rheology() {
  static const RheologyPtr law = std::make_shared<NonlocalRheology>();
  return law;
}

double LocalRheology::fluidity_residual(const FluidityCell& c) const {
  return (c.held ? 0.0 : local_fluidity(c.mu, c.p, c.rho_s, c.d)) - c.g;
}

std::vector<double> LocalRheology::fluidity(const std::vector<double>& mu, const std::vector<double>& p, double rho_s,
                                            double d, double) const {
  std::vector<double> g(mu.size());
  for (std::size_t i = 0; i < mu.size(); ++i) g[i] = local_fluidity(mu[i], p[i], rho_s, d);
  return g;
}

}  // namespace magpile::continuum
