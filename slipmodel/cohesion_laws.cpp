#include "slipmodel/cohesion_laws.hpp"

#include "core/errors.hpp"

namespace magpile::slip {

CohesionLaw cohesion_law(const CohesionInputs& in, double mu, double phi, double rho, double g, double d) {
  switch (in.kind) {
    case CohesionKind::Magnetic: return magnetic_law(mu, in.R, in.kappa, phi, rho, g, d);
    case CohesionKind::LiquidBridge: return liquid_bridge_law(in.k);
    case CohesionKind::Affine: return affine_law(in.c0, in.k);
    default: return {};
  }
}

const char* to_string(CohesionKind k) {
  switch (k) {
    case CohesionKind::Magnetic: return "magnetic";
    case CohesionKind::LiquidBridge: return "liquid_bridge";
    case CohesionKind::Affine: return "affine";
    default: return "none";
  }
}

CohesionKind cohesion_kind(const std::string& name, const std::string& key) {
  for (auto k : {CohesionKind::None, CohesionKind::Magnetic, CohesionKind::LiquidBridge, CohesionKind::Affine})
    if (name == to_string(k)) return k;
  throw InputError(key + " = " + name + ": valid: none, magnetic, liquid_bridge, affine");
}

}  // namespace magpile::slip
