// Uses the installed magpile libraries: parameter resolution (core), the cohesion formulas (core headers)
// and the lattice sums (particles), each checked against the thesis. Exit 0 when all agree, 1 otherwise.
#include <cmath>
#include <cstdio>

#include "core/common_params.hpp"
#include "core/magnetism.hpp"
#include "core/params.hpp"
#include "particles/lattice_sums.hpp"

namespace {

int failures = 0;

void check(const char* what, double got, double want, double tol) {
  const bool ok = std::abs(got - want) <= tol;
  std::printf("%s %s: %.6g (thesis %.6g)\n", ok ? "ok  " : "FAIL", what, got, want);
  if (!ok) ++failures;
}

}  // namespace

int main() {
  using namespace magpile;
  ParamSchema schema;
  declare_common_parameters(schema);
  const Params p3 = Params::resolve(schema, "3d", std::nullopt, {"magnet.R=5"});
  check("Table 2.2 container length [m]", p3.real("container.length"), 20e-3, 1e-15);
  check("--set magnet.R", p3.real("magnet.R"), 5.0, 0.0);
  const double d = p3.real("grain.diameter"), rho = p3.real("grain.density"), g = p3.real("gravity.g");
  const double chi = 1e-3, B = magnetism::field_for_R(5.0, chi, d, rho, g);
  check("R from the field that gives R = 5 (eq. 2.15)", magnetism::cohesion_R(chi, B, d, rho, g), 5.0, 1e-12);
  check("grain on a hexagonal layer, 50 rings [F_v] (Fig 3.17)",
        lattice::probe_force(lattice::Layer::Hexagon, 50, 1.0).y, -0.2746, 5e-5);
  check("F_6 [F_v] (section 4.2.6)", lattice::hexagon_radial_sum(1, 0.3).value, -1.5, 1e-12);
  return failures == 0 ? 0 : 1;
}
