// `magpile cohesion`: cohesion strength R, F_v, the induced moment and effective gravity for a
// material (thesis Tables 3.1, 6.1, 6.2) in a field B, dry or immersed (eqs. 2.15, 5.2, 6.5, A.14).
// With --R instead of --field it inverts: the field that gives cohesion strength R.
#include <cmath>
#include <iostream>
#include <numbers>

#include "app/command.hpp"
#include "core/errors.hpp"
#include "core/magnetism.hpp"
#include "core/materials.hpp"

namespace magpile::app {
namespace {

struct Opts {
  std::string material = "bismuth";
  std::string fluid = "air";
  std::optional<double> chi, density, field, R;
  double diameter = 0;
  double bdbdz = 0;
  double g = 9.81;
  bool json = false;
};

void require_positive(const char* name, double v) {
  if (!(v > 0) || !std::isfinite(v))
    throw InputError(std::string("--") + name + " must be a positive finite number, got " + std::to_string(v));
}

void run(const Opts& o) {
  namespace mg = magnetism;
  const Material& grain = material(o.material);
  const Material& fluid = material(o.fluid);
  if (!fluid.fluid) throw InputError("--fluid '" + o.fluid + "' is not a fluid; use air, water or mncl2-*");
  require_positive("diameter", o.diameter);
  require_positive("g", o.g);
  if (!std::isfinite(o.bdbdz)) throw InputError("--bdbdz must be finite");
  // A value given on the command line is judged as given; only a missing table entry is "unknown".
  if (o.chi && (!std::isfinite(*o.chi) || *o.chi == 0))
    throw InputError("--chi must be a finite, non-zero susceptibility, got " + std::to_string(*o.chi));
  if (o.density) require_positive("density", *o.density);
  const double chi = o.chi.value_or(grain.chi);
  const double rho = o.density.value_or(grain.density);
  if (!std::isfinite(chi) || chi == 0) throw InputError("susceptibility of '" + o.material + "' is zero or unknown; pass --chi");
  if (!(rho > 0) || !std::isfinite(rho)) throw InputError("density of '" + o.material + "' is unknown; pass --density");
  const double rho_f = fluid.key == "air" ? 0.0 : fluid.density;  // air's buoyancy is below the tables' precision
  const double dchi = chi - fluid.chi;
  const double drho = rho - rho_f;
  if (!(drho > 0)) throw InputError("grain density must exceed the fluid's (" + std::to_string(rho) + " <= " + std::to_string(rho_f) + ")");
  const double g_eff = mg::effective_gravity(o.g, dchi, drho, o.bdbdz);
  if (!(g_eff > 0)) throw InputError("effective gravity is not positive (the grain levitates): g~ = " + std::to_string(g_eff));
  if (o.field && o.R) throw InputError("give either --field or --R, not both");
  if (!o.field && !o.R) throw InputError("give --field (tesla) or --R (cohesion strength)");
  double B = 0, R = 0;
  if (o.field) {
    B = *o.field;
    if (!(B >= 0) || !std::isfinite(B)) throw InputError("--field must be a non-negative number of tesla, got " + std::to_string(B));
    R = mg::cohesion_R(dchi, B, o.diameter, drho, g_eff);
  } else {
    R = *o.R;
    if (!(R >= 0) || !std::isfinite(R)) throw InputError("--R must be non-negative, got " + std::to_string(R));
    B = mg::field_for_R(R, dchi, o.diameter, drho, g_eff);
  }
  const double Fv = mg::contact_force(dchi, B, o.diameter);
  const double m = mg::induced_moment(dchi, B, o.diameter);
  const double weight = drho * mg::sphere_volume(o.diameter) * g_eff;
  nlohmann::json j{{"material", grain.key}, {"fluid", fluid.key}, {"chi", chi}, {"delta_chi", dchi},
                   {"density", rho}, {"delta_rho", drho}, {"diameter_m", o.diameter}, {"field_T", B},
                   {"B_dBdz_T2_per_m", o.bdbdz}, {"g", o.g}, {"g_eff_m_per_s2", g_eff}, {"R", R},
                   {"F_v_N", Fv}, {"F_h_N", Fv / 2}, {"weight_N", weight}, {"moment_A_m2", m},
                   {"critical_column_height", R + 1}};
  if (o.json) {
    print_json(j);
    return;
  }
  std::cout << grain.name << " in " << fluid.name << ", d = " << o.diameter << " m, B = " << B << " T\n"
            << "  delta chi = " << dchi << ", delta rho = " << drho << " kg/m^3, g~ = " << g_eff << " m/s^2\n"
            << "  R = F_v/(m g~) = " << R << "\n"
            << "  F_v = " << Fv << " N (attraction along B), F_h = " << Fv / 2 << " N (repulsion across B)\n"
            << "  induced moment m = " << m << " A m^2\n";
}

const RegisterCommand reg("cohesion", [](CLI::App& root) {
  auto o = std::make_shared<Opts>();
  auto* cmd = root.add_subcommand("cohesion", "cohesion strength R, F_v, moment and effective gravity of a material");
  std::string names;
  for (const auto& m : materials()) names += (names.empty() ? "" : ", ") + m.key;
  cmd->add_option("--material", o->material, "grain material: " + names)->capture_default_str();
  cmd->add_option("--fluid", o->fluid, "surrounding medium (air, water, mncl2-*)")->capture_default_str();
  cmd->add_option("--diameter", o->diameter, "grain diameter d [m]")->required();
  cmd->add_option("--field", o->field, "magnetic field B [T]");
  cmd->add_option("--R", o->R, "target cohesion strength (prints the field that gives it)");
  cmd->add_option("--bdbdz", o->bdbdz, "field-gradient product B dB/dz [T^2/m] for effective gravity")->capture_default_str();
  cmd->add_option("--g", o->g, "gravity [m/s^2]")->capture_default_str();
  cmd->add_option("--chi", o->chi, "override the grain's volume susceptibility");
  cmd->add_option("--density", o->density, "override the grain's density [kg/m^3]");
  cmd->add_flag("--json", o->json, "one JSON object on stdout");
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace magpile::app
